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
    // 0 … 9, then 5 … 7 again: a controller reset resumed the counter from its checkpoint.
    for seq in (0..10u32).chain(5..8) {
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
    assert_eq!(sum.frames, 10);
    assert_eq!(sum.solutions, 4);
    assert_eq!(sum.bad_frames.iter().map(|(_, n)| n).sum::<u64>(), 1);
    // Frame 3 was refused and 6 never sent: the counter jumps 2 → 4, 5 → 7 and, after the
    // restart at 9 → 5, 5 → 7 again; the restart itself loses nothing (it counted 4e9).
    assert_eq!(sum.lost_frames, 3);
    assert_eq!(sum.counter_restarts, 1);
    assert_eq!(rows.len(), 4);
    assert!(rows.iter().all(|r| r.dpos_m == 0.0));
}

#[test]
fn alignment_frames_are_decoded_into_rows_and_the_end_of_fine_alignment() {
    use rins_core::attitude::Euler;
    use rins_telemetry::{AlignMode, AlignmentCounters, AlignmentReport};
    let sc = scenario::load("zero-error-tilted").unwrap();
    let report = |t: f64, mode: AlignMode, yaw_rad: f64| AlignmentReport {
        mode,
        time_s: t,
        attitude_b: Euler {
            yaw_rad,
            ..Euler::default()
        },
        sigma_level_rad: (mode != AlignMode::CoarseAlign).then_some([1e-5, 2e-5]),
        sigma_heading_rad: (mode != AlignMode::CoarseAlign).then_some(1e-3),
        drift_s_rad_per_s: [1e-9, 0.0, 0.0],
        bias_s_m_per_s2: [9.80665e-6, 0.0, 0.0],
        sigma_drift_s_rad_per_s: None,
        sigma_bias_s_m_per_s2: None,
        counters: AlignmentCounters {
            zero_velocity_accepted: t as u32,
            ..AlignmentCounters::default()
        },
    };
    let modes = [
        AlignMode::CoarseAlign,
        AlignMode::CoarseAlign,
        AlignMode::FineAlign,
        AlignMode::Navigate,
        AlignMode::Navigate,
    ];
    let mut stream = Vec::new();
    let mut buf = [0u8; MAX_WIRE_LEN];
    for (i, m) in modes.into_iter().enumerate() {
        // 1 arcmin of heading error at the end of fine alignment, 2 after.
        let yaw = (i as f64 - 2.0).max(0.0) * (1.0f64 / 60.0).to_radians();
        let f = Frame {
            seq: i as u32,
            sample: 200 * (i as u32 + 1),
            msg: Message::Alignment(report(i as f64, m, yaw)),
        };
        stream.extend_from_slice(encode(&f, &mut buf).unwrap());
    }
    let (sum, rows) = decode_stream(&mut stream.as_slice(), &sc).unwrap();
    assert!(rows.is_empty());
    assert_eq!(sum.frames, 5);
    assert_eq!(sum.alignment_frames, 5);
    assert_eq!(
        sum.mode_changes,
        vec![
            (200, AlignMode::CoarseAlign),
            (600, AlignMode::FineAlign),
            (800, AlignMode::Navigate)
        ]
    );
    assert_eq!(sum.alignment_end.map(|a| a.time_s), Some(3.0));
    let h = sum.alignment_end_heading_error_arcmin.unwrap();
    assert!((h - 1.0).abs() < 1e-9, "{h}");
    let r = &sum.alignment_rows;
    assert_eq!(r.len(), 5);
    assert_eq!(r[0].sigma_heading_arcmin, 0.0);
    assert!((r[2].bias_ug[0] - 1.0).abs() < 1e-9, "1 µg");
    assert!((r[4].heading_error_arcmin - 2.0).abs() < 1e-9);
    let dir = std::env::temp_dir().join(format!("rins-telemetry-align-{}", std::process::id()));
    rins_sim::telemetry::write(&dir, "t", &sum, &rows).unwrap();
    let csv = std::fs::read_to_string(dir.join("alignment.csv")).unwrap();
    assert_eq!(csv.lines().count(), 6);
    assert!(dir.join("alignment.png").exists());
    let json = std::fs::read_to_string(dir.join("telemetry.json")).unwrap();
    assert!(json.contains("alignment_end") && !json.contains("alignment_rows"));
    std::fs::remove_dir_all(&dir).unwrap();
}
