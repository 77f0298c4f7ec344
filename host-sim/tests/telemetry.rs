//! `rins-sim telemetry`: frames encoded as the firmware does are decoded, a corrupted one is
//! counted and skipped, a lost one is noticed by the frame counter.
#![allow(missing_docs, clippy::unwrap_used)]

use rins_core::ins::{InitialState, Ins, InsConfig};
use rins_sim::scenario;
use rins_sim::telemetry::decode_stream;
use rins_telemetry::{encode, Frame, Message, StatusReport, MAX_WIRE_LEN};

#[test]
fn a_stream_with_a_corrupt_and_a_lost_frame() {
    let sc = scenario::load("zero-error-tilted").unwrap();
    let ins = Ins::new(
        InsConfig::default(),
        InitialState {
            lat_rad: sc.lat_rad,
            lon_rad: sc.lon_rad,
            ..InitialState::default()
        },
    )
    .unwrap();
    let mut stream = Vec::new();
    let mut buf = [0u8; MAX_WIRE_LEN];
    for seq in 0..10u32 {
        if seq == 6 {
            continue; // lost on the link
        }
        let msg = if seq % 2 == 0 {
            Message::Solution(ins.solution())
        } else {
            Message::Status(StatusReport::default())
        };
        let wire = encode(
            &Frame {
                seq,
                sample: seq * 100,
                msg,
            },
            &mut buf,
        )
        .unwrap()
        .to_vec();
        let mut wire = wire;
        if seq == 3 {
            wire[5] ^= 0x10; // a flipped bit
        }
        stream.extend_from_slice(&wire);
    }
    let (sum, rows) = decode_stream(&mut stream.as_slice(), &sc).unwrap();
    assert_eq!(sum.frames, 8);
    assert_eq!(sum.solutions, 4);
    assert_eq!(sum.bad_frames.iter().map(|(_, n)| n).sum::<u64>(), 1);
    // Frame 3 was refused and 6 never sent: the counter jumps 2 → 4 and 5 → 7.
    assert_eq!(sum.lost_frames, 2);
    assert_eq!(rows.len(), 4);
    assert!(rows.iter().all(|r| r.dpos_m == 0.0));
}
