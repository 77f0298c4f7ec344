//! Bounded, deterministic "smoke fuzz" of the telemetry decoder for CI (issue 6 §3): the
//! body of the cargo-fuzz target `telemetry` (fuzz/src/telemetry.rs) over valid frames and
//! a few thousand mutants of them (bit flips, truncation, splicing, streams). The long runs
//! are `cargo +nightly fuzz run telemetry` (fuzz/README.md).
#![allow(missing_docs)]

mod common;
#[path = "../../../fuzz/src/mutate.rs"]
mod mutate;
#[path = "../../../fuzz/src/telemetry.rs"]
mod telemetry;

use rins_core::turntable::{TableFault, TableMode};
use rins_telemetry::{AlignMode, Frame, Message, StatusReport, MAX_PAYLOAD_LEN};

/// Frames covering the three messages, short and long varints, and the None/Some options.
fn frames() -> Vec<Frame> {
    let solution = common::solution();
    let mut out = Vec::new();
    for (i, seq) in [0u32, 1, 127, 128, 16_383, 16_384, u32::MAX]
        .into_iter()
        .enumerate()
    {
        out.push(Frame {
            seq,
            sample: seq.wrapping_mul(3),
            msg: Message::Solution(solution),
        });
        out.push(Frame {
            seq,
            sample: u32::MAX - seq,
            msg: Message::Status(StatusReport {
                imu_samples: seq,
                imu_crc_errors: 3,
                imu_max_load_permille: 512,
                table_mode: match i % 3 {
                    0 => None,
                    1 => Some(TableMode::Running),
                    _ => Some(TableMode::Safe(TableFault::EncoderJump)),
                },
                table_faults: i as u32,
                ..StatusReport::default()
            }),
        });
        let mode = [
            AlignMode::CoarseAlign,
            AlignMode::FineAlign,
            AlignMode::Navigate,
        ][i % 3];
        out.push(Frame {
            seq,
            sample: seq ^ 0x5555,
            msg: Message::Alignment(common::alignment(mode)),
        });
    }
    out
}

#[test]
fn decoder_survives_mutants_and_never_accepts_a_corrupted_frame() {
    let t0 = std::time::Instant::now();
    let wires: Vec<Vec<u8>> = frames().iter().map(telemetry::wire_of).collect();
    let payloads: Vec<Vec<u8>> = frames()
        .iter()
        .map(|f| {
            let mut buf = [0u8; MAX_PAYLOAD_LEN];
            postcard::to_slice(f, &mut buf).expect("fits").to_vec()
        })
        .collect();
    // Every valid frame decodes, as a wire and as a payload.
    for (w, p) in wires.iter().zip(&payloads) {
        assert_eq!(telemetry::check(w).wire.as_ref(), Some(w));
        assert_eq!(telemetry::check(p).payload.as_ref(), Some(w));
    }
    let (mut wire_ok, mut payload_ok, mut n) = (0, 0, 0);
    for (pool, seed) in [(&wires, 0x5EED_0001), (&payloads, 0x5EED_0002)] {
        for m in mutate::mutants(pool, 10_000, seed) {
            let out = telemetry::check(&m);
            // A mutant decodes only if it still is a valid frame byte for byte (truncated
            // delimiter, or a splice that rebuilt one): a different frame would need a CRC-32
            // collision, p ≈ 2^-32 per mutant, and with these fixed seeds there is none.
            if let Some(w) = &out.wire {
                assert!(
                    wires.contains(w),
                    "a mutant decoded to a new frame: {m:02x?}"
                );
                wire_ok += 1;
            }
            payload_ok += usize::from(out.payload.is_some());
            n += 1;
        }
    }
    // The mutants do reach the payload decoder and its Ok path.
    assert!(
        wire_ok >= wires.len() && payload_ok > payloads.len(),
        "{wire_ok} {payload_ok}"
    );
    eprintln!(
        "{n} inputs, {wire_ok} decoded as frames, {payload_ok} as payloads, in {:?}",
        t0.elapsed()
    );
}

#[test]
fn single_bit_flips_are_always_caught() {
    // CRC-32 detects every 1–3 bit error at these lengths; in COBS the flip may also break
    // the framing. Either way no flip of a valid frame's body decodes.
    for w in frames().iter().map(telemetry::wire_of) {
        for bit in 0..8 * (w.len() - 1) {
            let mut m = w.clone();
            m[bit / 8] ^= 1 << (bit % 8);
            let out = telemetry::check(&m);
            assert!(out.wire.is_none(), "bit {bit} of {w:02x?}");
        }
    }
}
