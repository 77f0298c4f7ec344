//! The sample counter recovers from every way it can go wrong: a corrupt number, a counter
//! reset, a wrap and a real gap are each recognised within two samples, the genuine stream
//! is taken again and the clock stays on true time.
//!
//! The stream is a static IMU (every sample the same), so a bridged sample is exactly the
//! one it replaces and the state of a recovered run must equal the clean twin's bit for
//! bit; any sample lost, doubled or mis-timed shows in the clock or the counters.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::ins::{InitialState, Ins, InsConfig, InsError};
use rins_core::sensors::{ImuSample, ImuStatus};

const DT_S: f64 = 0.01;

fn good(seq: u32) -> ImuSample {
    ImuSample {
        dtheta_rad: [0.0, 5.6e-7, 4.7e-7],
        dvel_m_per_s: [0.0, 0.0, 0.098],
        dt_s: DT_S,
        seq,
        status: ImuStatus::OK,
    }
}

fn ins() -> Ins {
    let init = InitialState {
        lat_rad: 0.7,
        ..InitialState::default()
    };
    // Perfect sensors and an ideal encoder: the stream is exact, and a bridged sample must be
    // the one it replaces bit for bit.
    let cfg = InsConfig {
        encoder_resolution_rad: 0.0,
        gyro_arw_rad_per_sqrt_s: 0.0,
        accel_vrw_m_per_s_per_sqrt_s: 0.0,
        ..InsConfig::default()
    };
    Ins::new(cfg, init).unwrap()
}

/// Feeds samples `0 … n` with sequence numbers `seq(k)` (None: not delivered); returns the
/// loop and the refusals.
fn run(n: u32, seq: impl Fn(u32) -> Option<u32>) -> (Ins, Vec<InsError>) {
    let mut ins = ins();
    let mut refused = Vec::new();
    for k in 0..n {
        if let Some(s) = seq(k) {
            if let Err(e) = ins.feed_sample(&good(s), 0.0) {
                refused.push(e);
            }
        }
    }
    (ins, refused)
}

const N: u32 = 2_000;
const AT: u32 = 1_001;

#[test]
fn every_single_bit_flip_costs_at_most_two_samples_and_no_time() {
    let (clean, none) = run(N, Some);
    assert!(none.is_empty());
    for bit in 0..32 {
        let (ins, refused) = run(N, |k| Some(if k == AT { k ^ (1 << bit) } else { k }));
        let st = ins.solution().status;
        // A flip up to a number inside the bridging window (0.5 s) is held as
        // the sample after a gap, and withdrawn when the genuine next one arrives inside that
        // gap: nothing refused, one slot bridged. Further off it is refused alone and bridged
        // by the next genuine sample.
        let seen = refused.len() + st.withdrawn_samples as usize;
        assert_eq!(seen, 1, "bit {bit}: {refused:?} {st:?}");
        // (Withdrawn: a flip up, 0 → 1, by at most 51; AT = 1001 has bits 0, 3, 5 … 9 set.)
        let up_inside = AT & (1 << bit) == 0 && (1u32 << bit) <= 51;
        assert_eq!(st.withdrawn_samples == 1, up_inside, "bit {bit}");
        assert_eq!(st.filled_samples as usize, seen, "bit {bit}");
        assert_eq!(st.lost_samples, 0, "bit {bit}");
        // The clock: every period integrated once, none lost or doubled.
        assert_eq!(ins.time_s(), clean.time_s(), "bit {bit}");
        assert_eq!(ins.updates(), clean.updates(), "bit {bit}");
        assert_eq!(ins.nav(), clean.nav(), "bit {bit}");
    }
}

#[test]
fn a_counter_reset_is_rejoined_at_the_second_sample() {
    let (clean, _) = run(N, Some);
    // From sample AT on the sensor counts from 0 again.
    let (ins, refused) = run(N, |k| Some(if k >= AT { k - AT } else { k }));
    assert_eq!(
        refused,
        [InsError::OutOfOrder {
            expected: AT,
            got: 0
        }]
    );
    let st = ins.solution().status;
    // The restarted counter's first sample is refused (it cannot be told from a stray
    // number alone); its period is bridged once the next one confirms the new count.
    assert_eq!((st.filled_samples, st.lost_samples), (1, 0));
    assert_eq!(ins.time_s(), clean.time_s());
    assert_eq!(ins.nav(), clean.nav());
    // And from then on every sample is taken.
    assert_eq!(st.rejected_samples, 1);
}

#[test]
fn a_narrow_counter_wrapping_unextended_is_a_reset() {
    // A 16-bit counter passed on without extension: 65 535 → 0 looks like a reset, and is
    // handled as one: no time lost.
    let (clean, _) = run(N, Some);
    let (ins, refused) = run(N, |k| Some((k + 65_536 - AT) & 0xffff));
    assert_eq!(refused.len(), 1, "{refused:?}");
    assert_eq!(ins.time_s(), clean.time_s());
    assert_eq!(ins.nav(), clean.nav());
}

#[test]
fn the_32_bit_counter_wraps_without_a_refusal() {
    let (clean, _) = run(N, Some);
    let (ins, refused) = run(N, |k| Some(k.wrapping_add(u32::MAX - AT)));
    assert!(refused.is_empty(), "{refused:?}");
    assert!(!ins.solution().status.is_degraded());
    assert_eq!(ins.time_s(), clean.time_s());
    assert_eq!(ins.nav(), clean.nav());
}

#[test]
fn a_real_gap_is_rejoined_with_its_time_on_the_clock() {
    let (clean, _) = run(N, Some);
    // 150 samples never arrive (beyond max_gap_fill = 2).
    let (ins, refused) = run(N, |k| (!(AT..AT + 150).contains(&k)).then_some(k));
    assert_eq!(
        refused,
        [InsError::SequenceGap {
            expected: AT,
            got: AT + 150,
            lost: 151
        }]
    );
    let st = ins.solution().status;
    // The first sample after the gap is refused until the second confirms the new count;
    // then the 150 missing periods and its own go on the clock, unintegrated.
    assert_eq!((st.filled_samples, st.lost_samples), (0, 151));
    let dt_clock = ins.time_s() - clean.time_s();
    assert!(dt_clock.abs() < 1e-9, "clock off by {dt_clock} s");
    // 2 000 − 151 samples integrated: 924 updates and one sample pending.
    assert_eq!(ins.updates(), u64::from((N - 151) / 2));
}

#[test]
fn a_stray_number_never_moves_the_clock() {
    // The fault of the review: bit 30 flipped once moved the clock by 10 737 418 s and locked
    // out every later sample. Now: one refusal, the clock on true time.
    let (clean, _) = run(N, Some);
    let (ins, refused) = run(N, |k| Some(if k == AT { k ^ (1 << 30) } else { k }));
    assert!(matches!(refused[..], [InsError::SequenceGap { .. }]));
    assert_eq!(ins.time_s(), clean.time_s());
}

#[test]
fn a_refused_update_leaves_the_whole_loop_as_it_was() {
    // Flying north at 5 km/s from 89.8995° N: the second update crosses 89.9° and is refused.
    let init = InitialState {
        lat_rad: 89.8995_f64.to_radians(),
        v_enu_m_per_s: [0.0, 5000.0, 0.0],
        ..InitialState::default()
    };
    let mut ins = Ins::new(InsConfig::default(), init).unwrap();
    ins.feed_sample(&good(0), 0.0).unwrap();
    let before = ins.clone();
    let same = |a: &Ins, b: &Ins| {
        let (mut a, mut b) = (a.clone(), b.clone());
        a.reset_counters();
        b.reset_counters();
        a == b
    };
    // 1: refused. 2: one sample after the gap that 1's refusal left, held until its
    // successor confirms the stream. 3: completes the bridge (1 rebuilt, 2, 3), whose update
    // is refused: put back to holding 2.
    let mut refusals = 0;
    for seq in [1, 2, 3] {
        let was = ins.clone();
        match ins.feed_sample(&good(seq), 0.0) {
            Err(InsError::Diverged(_)) => {
                refusals += 1;
                // Nothing moved: clock, buffer, sequence, bridge memory, state.
                assert!(same(&ins, &was), "seq {seq}");
            }
            Ok(false) if seq == 2 => assert!(ins.holds_a_sample()),
            other => panic!("seq {seq}: {other:?}"),
        }
    }
    assert_eq!(refusals, 2);
    assert!(ins.holds_a_sample());
    let st = ins.solution().status;
    // Each refusal is counted as a refused update and a rejected sample …
    assert_eq!((st.refused_updates, st.rejected_samples), (2, 2));
    // … and the clock and the state are those before.
    assert_eq!(ins.time_s(), before.time_s());
    assert_eq!(ins.updates(), before.updates());
    assert_eq!(ins.nav(), before.nav());
    // At the end of the data the held sample is bridged from the history alone: refused too.
    let was = ins.clone();
    assert!(matches!(ins.flush(), Err(InsError::Diverged(_))));
    assert!(same(&ins, &was));
}

#[test]
fn a_reset_whose_first_samples_are_refused_for_their_data_keeps_the_clock() {
    // The restarted counter's sample 1 fails its CRC: 0 and 2 are refused candidates of one
    // chain, and the rejoin at 3 accounts for every period since 0 (bridged up to
    // max_gap_fill = 2, the rest on the clock).
    let (clean, _) = run(N, Some);
    let mut ins = ins();
    for k in 0..N {
        let mut s = good(if k >= AT { k - AT } else { k });
        if k == AT + 1 {
            s.status = ImuStatus(ImuStatus::CRC_ERROR);
        }
        let _ = ins.feed_sample(&s, 0.0);
    }
    let st = ins.solution().status;
    assert_eq!(st.filled_samples + st.lost_samples, 3, "{st:?}");
    // The gap report counts the same periods, bridged and lost together.
    assert_eq!(ins.solution().gap.periods, 3, "{:?}", ins.solution().gap);
    assert!(
        (ins.time_s() - clean.time_s()).abs() < 1e-9,
        "{} vs {}",
        ins.time_s(),
        clean.time_s()
    );
}

#[test]
fn stale_frames_re_read_are_refused_not_taken_for_a_reset() {
    // …, 9, 10, then frames 5 and 6 read again, then 11, 12: the stale pair is refused (it is
    // only 5 behind, far less than a reset), nothing is integrated twice and the clock holds.
    let stream: Vec<u32> = (0..11).chain([5, 6]).chain(11..100).collect();
    let mut ins = ins();
    let mut refused = Vec::new();
    for s in &stream {
        if let Err(e) = ins.feed_sample(&good(*s), 0.0) {
            refused.push(e);
        }
    }
    assert_eq!(refused.len(), 2, "{refused:?}");
    assert!(refused
        .iter()
        .all(|e| matches!(e, InsError::OutOfOrder { .. })));
    let (clean, _) = run(100, Some);
    assert_eq!(ins.time_s(), clean.time_s());
    assert_eq!(ins.nav(), clean.nav());
    assert!(!ins.solution().status.is_degraded() || ins.solution().status.filled_samples == 0);
}

#[test]
fn a_high_bit_stuck_from_now_on_is_a_reset_not_a_46_hour_gap() {
    // Bit 30 sticks at sample AT: every number from then on is 2³⁰ ahead. It is rejoined at
    // the second sample as a counter that jumped (no time on the clock), not as 10 737 418 s
    // of silence.
    let (clean, _) = run(N, Some);
    let (ins, refused) = run(N, |k| Some(if k >= AT { k | (1 << 30) } else { k }));
    assert_eq!(refused.len(), 1, "{refused:?}");
    assert_eq!(ins.time_s(), clean.time_s());
    assert_eq!(ins.nav(), clean.nav());
}

#[test]
fn a_reset_partly_bridged_and_partly_held_reports_all_its_periods() {
    // As above, with max_gap_fill = 2: the reset's chain of three periods is bridged for two
    // and put on the clock, body held, for one. The counters and the gap report count all
    // three, and the clock stays on true time.
    let (clean, _) = run(N, Some);
    let mut ins = Ins::new(
        InsConfig {
            encoder_resolution_rad: 0.0,
            gyro_arw_rad_per_sqrt_s: 0.0,
            accel_vrw_m_per_s_per_sqrt_s: 0.0,
            max_gap_fill: 2,
            ..InsConfig::default()
        },
        InitialState {
            lat_rad: 0.7,
            ..InitialState::default()
        },
    )
    .unwrap();
    for k in 0..N {
        let mut s = good(if k >= AT { k - AT } else { k });
        if k == AT + 1 {
            s.status = ImuStatus(ImuStatus::CRC_ERROR);
        }
        let _ = ins.feed_sample(&s, 0.0);
    }
    let st = ins.solution().status;
    assert_eq!((st.filled_samples, st.lost_samples), (2, 1), "{st:?}");
    assert_eq!(ins.solution().gap.periods, 3, "{:?}", ins.solution().gap);
    assert!((ins.time_s() - clean.time_s()).abs() < 1e-9);
}
