//! Fuzz body of the uplink decoder (the UART receive side): `rins_telemetry::decode_uplink`,
//! `UplinkSplitter::push` and `Uplink::validate` over arbitrary bytes, plus the same bytes as
//! a postcard payload behind a valid CRC and COBS (so the fuzzer reaches the payload decoder
//! and the validation without forging a CRC-32).
//!
//! Shared by the cargo-fuzz target `uplink` and the stable smoke test
//! `crates/rins-telemetry/tests/uplink_fuzz_smoke.rs` (included there with `#[path]`).

use rins_telemetry::{cobs, decode_uplink, encode_uplink, DecodeError, Uplink, UplinkError};
use rins_telemetry::{UplinkFrame, UplinkSplitter, MAX_UPLINK_PAYLOAD_LEN, MAX_UPLINK_WIRE_LEN};

const CRC32: crc::Crc<u32> = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC);

/// What one input decoded to (canonical wire bytes), and what validation said of it.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    /// The input decoded as one frame: its canonical wire form and its validation.
    pub wire: Option<(Vec<u8>, Result<(), UplinkError>)>,
    /// The input decoded as a postcard payload.
    pub payload: Option<(Vec<u8>, Result<(), UplinkError>)>,
}

/// The canonical wire form of `f`, delimiter included.
pub fn wire_of(f: &UplinkFrame) -> Vec<u8> {
    let mut buf = [0u8; MAX_UPLINK_WIRE_LEN];
    encode_uplink(f, &mut buf)
        .expect("a frame that decoded encodes")
        .to_vec()
}

fn same(a: &Result<UplinkFrame, DecodeError>, b: &Result<UplinkFrame, DecodeError>) -> bool {
    match (a, b) {
        (Ok(x), Ok(y)) => wire_of(x) == wire_of(y),
        (Err(x), Err(y)) => x == y,
        _ => false,
    }
}

/// The validation against a model of its rules.
fn check_validate(m: &Uplink) -> Result<(), UplinkError> {
    let got = m.validate();
    let (lat, lon, h, s) = match *m {
        Uplink::SetPosition {
            lat_rad,
            lon_rad,
            height_m,
        } => (lat_rad, lon_rad, height_m, 1.0),
        Uplink::PositionFix {
            lat_rad,
            lon_rad,
            height_m,
            sigma_m,
        } => (lat_rad, lon_rad, height_m, sigma_m),
    };
    let want = if ![lat, lon, h, s].iter().all(|x| x.is_finite()) {
        Err(UplinkError::NonFinite)
    } else if lat.abs() > 89.9f64.to_radians() {
        Err(UplinkError::Latitude)
    } else if lon.abs() > std::f64::consts::PI {
        Err(UplinkError::Longitude)
    } else if h.abs() >= 1e5 {
        Err(UplinkError::Height)
    } else if !(s > 0.0 && s < 1e6) {
        Err(UplinkError::Sigma)
    } else {
        Ok(())
    };
    assert_eq!(got, want, "{m:?}");
    got
}

/// A decoded frame re-encodes to a fixed point, decodes the same without the delimiter, and
/// goes through a splitter whole.
fn check_frame(f: &UplinkFrame) -> (Vec<u8>, Result<(), UplinkError>) {
    let w = wire_of(f);
    let (last, body) = w.split_last().expect("never empty");
    assert_eq!(*last, 0);
    assert!(!body.contains(&0), "COBS body holds a zero: {w:02x?}");
    assert!(w.len() <= MAX_UPLINK_WIRE_LEN);
    let again = decode_uplink(&w).expect("a re-encoded frame decodes");
    assert_eq!(wire_of(&again), w, "re-encoding is not a fixed point");
    assert!(same(&decode_uplink(body), &Ok(again)));
    let mut s = UplinkSplitter::default();
    let got: Vec<_> = w.iter().filter_map(|b| s.push(*b)).collect();
    assert_eq!(got.len(), 1);
    assert!(same(&got[0], &Ok(again)));
    (w, check_validate(&f.msg))
}

/// The splitter against a model: one result per non-empty run between zeros, `TooLong` for
/// a run longer than a frame, otherwise `decode_uplink` of the run.
fn check_splitter(data: &[u8]) {
    let mut s = UplinkSplitter::default();
    let mut got = Vec::new();
    for b in data {
        if let Some(r) = s.push(*b) {
            assert_eq!(*b, 0, "a result at a non-delimiter byte");
            got.push(r);
        }
    }
    let mut runs: Vec<&[u8]> = data.split(|b| *b == 0).collect();
    runs.pop();
    let want: Vec<_> = runs
        .into_iter()
        .filter(|r| !r.is_empty())
        .map(|r| {
            if r.len() > MAX_UPLINK_WIRE_LEN {
                Err(DecodeError::TooLong)
            } else {
                decode_uplink(r)
            }
        })
        .collect();
    assert_eq!(got.len(), want.len(), "results per frame");
    for (g, w) in got.iter().zip(&want) {
        assert!(same(g, w), "splitter {g:?}, decode {w:?}");
    }
}

/// Runs every check on one input; panics on a broken invariant.
pub fn check(data: &[u8]) -> Outcome {
    let mut out = Outcome::default();
    let r = decode_uplink(data);
    let body = data.strip_suffix(&[0]).unwrap_or(data);
    match &r {
        Ok(f) => {
            assert!(data.len() <= MAX_UPLINK_WIRE_LEN);
            out.wire = Some(check_frame(f));
        }
        Err(DecodeError::Crc { received, computed }) => {
            let mut raw = [0u8; MAX_UPLINK_WIRE_LEN];
            let n = cobs::decode(body, &mut raw).expect("the CRC was reached");
            let (payload, crc) = raw[..n].split_at(n - 4);
            assert_eq!(*computed, CRC32.checksum(payload));
            assert_eq!(received.to_le_bytes(), crc);
            assert_ne!(received, computed);
        }
        Err(_) if body.contains(&0) => {
            assert!(
                matches!(r, Err(DecodeError::Cobs | DecodeError::TooLong)),
                "{r:?}"
            );
        }
        Err(_) => {}
    }
    check_splitter(data);
    if data.len() <= MAX_UPLINK_PAYLOAD_LEN {
        let mut raw = data.to_vec();
        raw.extend_from_slice(&CRC32.checksum(data).to_le_bytes());
        let mut wire = [0u8; MAX_UPLINK_WIRE_LEN];
        let n = cobs::encode(&raw, &mut wire).expect("a payload of the maximum length fits");
        let r = decode_uplink(&wire[..n]);
        assert!(
            matches!(
                r,
                Ok(_) | Err(DecodeError::Payload | DecodeError::TrailingBytes)
            ),
            "{r:?}"
        );
        if let Ok(f) = &r {
            out.payload = Some(check_frame(f));
        }
        check_splitter(&wire[..=n]);
    }
    out
}
