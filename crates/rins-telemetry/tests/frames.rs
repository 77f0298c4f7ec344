//! Round trips and every corruption's own error.

mod common;

use rins_core::turntable::{TableFault, TableMode};
use rins_telemetry::{
    decode, encode, write_frame, DecodeError, Frame, FrameSplitter, Message, StatusReport,
    MAX_WIRE_LEN,
};

fn solution_frame() -> Frame {
    Frame {
        seq: 7,
        sample: 1234,
        msg: Message::Solution(common::solution()),
    }
}

fn status_frame() -> Frame {
    Frame {
        seq: u32::MAX,
        sample: 99,
        msg: Message::Status(StatusReport {
            imu_samples: 100_000,
            imu_crc_errors: 3,
            imu_overruns: 1,
            imu_max_load_permille: 512,
            table_mode: Some(TableMode::Safe(TableFault::EncoderJump)),
            table_faults: 1,
            ..StatusReport::default()
        }),
    }
}

/// An `embedded_io::Write` into a growable buffer.
#[derive(Default)]
struct Sink(Vec<u8>);

impl embedded_io::ErrorType for Sink {
    type Error = core::convert::Infallible;
}

impl embedded_io::Write for Sink {
    fn write(&mut self, buf: &[u8]) -> Result<usize, Self::Error> {
        self.0.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> Result<(), Self::Error> {
        Ok(())
    }
}

#[test]
fn frames_round_trip_bit_for_bit() {
    for f in [solution_frame(), status_frame()] {
        let mut buf = [0u8; MAX_WIRE_LEN];
        let wire = encode(&f, &mut buf).unwrap().to_vec();
        assert_eq!(wire.last(), Some(&0));
        assert!(!wire[..wire.len() - 1].contains(&0));
        assert_eq!(decode(&wire).unwrap(), f);
        assert_eq!(decode(&wire[..wire.len() - 1]).unwrap(), f);
    }
}

#[test]
fn a_flipped_bit_is_a_crc_error() {
    let mut buf = [0u8; MAX_WIRE_LEN];
    let wire = encode(&solution_frame(), &mut buf).unwrap().to_vec();
    for i in 1..wire.len() - 1 {
        let mut bad = wire.clone();
        bad[i] ^= 0x10;
        if bad[i] == 0 {
            continue;
        }
        match decode(&bad) {
            Err(DecodeError::Crc { received, computed }) => assert_ne!(received, computed),
            Err(DecodeError::Cobs | DecodeError::TooShort) => {} // a code byte was hit
            other => panic!("byte {i}: {other:?}"),
        }
    }
}

#[test]
fn malformed_short_and_long_bodies_have_their_own_errors() {
    let mut buf = [0u8; MAX_WIRE_LEN];
    let wire = encode(&status_frame(), &mut buf).unwrap().to_vec();
    // A code byte pointing past the end.
    let mut bad = wire[..wire.len() - 1].to_vec();
    bad[0] = 0xFE;
    assert_eq!(decode(&bad), Err(DecodeError::Cobs));
    assert_eq!(decode(&[0x03, 1, 2]), Err(DecodeError::TooShort));
    assert_eq!(decode(&[0xFF; 400]), Err(DecodeError::TooLong));
    // A valid CRC over bytes that are not a frame.
    let payload = [0xFFu8, 0xFF, 0xFF];
    let crc = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC).checksum(&payload);
    let mut raw = payload.to_vec();
    raw.extend_from_slice(&crc.to_le_bytes());
    let mut enc = [0u8; 16];
    let n = rins_telemetry::cobs::encode(&raw, &mut enc).unwrap();
    assert_eq!(decode(&enc[..n]), Err(DecodeError::Payload));
}

#[test]
fn a_stream_resynchronises_after_garbage() {
    let mut sink = Sink::default();
    sink.0.extend_from_slice(&[0x42, 0x17, 0x99]); // joined mid-frame
    sink.0.push(0);
    let frames = [solution_frame(), status_frame(), solution_frame()];
    for f in &frames {
        write_frame(&mut sink, f).unwrap();
    }
    let mut splitter = FrameSplitter::default();
    let out: Vec<_> = sink.0.iter().filter_map(|&b| splitter.push(b)).collect();
    assert!(out[0].is_err());
    let good: Vec<Frame> = out[1..].iter().map(|r| r.unwrap()).collect();
    assert_eq!(good, frames);
}

#[test]
fn the_longest_alignment_frame_round_trips_and_fits() {
    use rins_telemetry::{AlignMode, MAX_PAYLOAD_LEN};
    for mode in [
        AlignMode::CoarseAlign,
        AlignMode::FineAlign,
        AlignMode::Navigate,
    ] {
        let f = Frame {
            seq: u32::MAX,
            sample: u32::MAX,
            msg: Message::Alignment(common::alignment(mode)),
        };
        let mut payload = [0u8; MAX_PAYLOAD_LEN];
        let n = postcard::to_slice(&f, &mut payload).unwrap().len();
        assert!(n <= MAX_PAYLOAD_LEN, "{n}");
        let mut buf = [0u8; MAX_WIRE_LEN];
        let wire = encode(&f, &mut buf).unwrap().to_vec();
        assert_eq!(decode(&wire).unwrap(), f);
    }
    // Before the filter runs the σ's are absent, and that round-trips too.
    let mut a = common::alignment(AlignMode::CoarseAlign);
    a.sigma_level_rad = None;
    a.sigma_heading_rad = None;
    a.sigma_drift_s_rad_per_s = None;
    a.sigma_bias_s_m_per_s2 = None;
    let f = Frame {
        seq: 0,
        sample: 200,
        msg: Message::Alignment(a),
    };
    let mut buf = [0u8; MAX_WIRE_LEN];
    let wire = encode(&f, &mut buf).unwrap().to_vec();
    assert_eq!(decode(&wire).unwrap(), f);
}
