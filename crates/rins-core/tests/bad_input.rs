//! Every class of bad input gives its typed error and leaves the navigation state as it was.
//!
//! The strongest form of "loses nothing": an `Ins` that is fed a bad sample and then the
//! good retransmission of it ends bit-identical to a twin that only saw the good one.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::ins::{
    ConfigField, ConfigProblem, InitialState, Ins, InsConfig, InsError, SampleField, Step,
};
use rins_core::sensors::{ImuSample, ImuStatus};
use rins_core::strapdown::{Diverged, Vertical};

/// A static sample at 40° N (increments roughly right; exactness is not needed here).
fn good(seq: u32) -> ImuSample {
    ImuSample {
        dtheta_rad: [0.0, 5.6e-7, 4.7e-7],
        dvel_m_per_s: [0.0, 0.0, 0.098],
        dt_s: 0.01,
        seq,
        status: ImuStatus::OK,
    }
}

fn ins() -> Ins {
    let init = InitialState {
        lat_rad: 0.7,
        ..InitialState::default()
    };
    // A bridging window of 2 samples, so that the window's edges are close at hand, and an
    // ideal encoder and perfect sensors (the table angle is 0 throughout; the samples are
    // exact): the bridge then takes the data's rotation about U as it is.
    let cfg = InsConfig {
        max_gap_fill: 2,
        encoder_resolution_rad: 0.0,
        gyro_arw_rad_per_sqrt_s: 0.0,
        accel_vrw_m_per_s_per_sqrt_s: 0.0,
        ..InsConfig::default()
    };
    let mut ins = Ins::new(cfg, init).unwrap();
    for k in 0..5 {
        ins.feed(&good(k), 0.0).unwrap();
    }
    ins
}

/// Feeds `bad` (expecting `want`), then `good(5)`: the result must equal a clean twin's.
fn refused_and_lossless(bad: ImuSample, angle: f64, want: InsError) {
    let mut a = ins();
    let mut b = ins();
    let before = a.solution();
    assert_eq!(a.feed(&bad, angle), Err(want));
    assert_eq!(
        a.solution().nav,
        before.nav,
        "state changed by a refused sample"
    );
    // The whole loop (clock, buffer, bridge memory, tracker) is as it was, but for the
    // refusal counter and, for a stray sequence number, the tracker's candidate.
    if !matches!(
        want,
        InsError::OutOfOrder { .. } | InsError::SequenceGap { .. }
    ) {
        let (mut x, mut y) = (a.clone(), b.clone());
        assert_eq!(x.solution().status.rejected_samples, 1);
        x.reset_counters();
        y.reset_counters();
        assert_eq!(x, y, "a refused sample changed the loop");
    }
    let ra = a.feed(&good(5), 0.0).unwrap();
    let rb = b.feed(&good(5), 0.0).unwrap();
    match (ra, rb) {
        (Step::Updated(x), Step::Updated(y)) => {
            assert_eq!(x.nav, y.nav);
            assert_eq!(x.time_s, y.time_s);
            assert_eq!(x.status.rejected_samples, y.status.rejected_samples + 1);
        }
        other => panic!("both should update: {other:?}"),
    }
}

#[test]
fn non_finite_increments_period_and_angle() {
    let fields = [
        (SampleField::DthetaX, 0),
        (SampleField::DthetaY, 1),
        (SampleField::DthetaZ, 2),
        (SampleField::DvelX, 3),
        (SampleField::DvelY, 4),
        (SampleField::DvelZ, 5),
    ];
    for (field, i) in fields {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut s = good(5);
            match i {
                0..=2 => s.dtheta_rad[i] = v,
                _ => s.dvel_m_per_s[i - 3] = v,
            }
            refused_and_lossless(s, 0.0, InsError::NonFinite { field });
        }
    }
    let mut s = good(5);
    s.dt_s = f64::NAN;
    refused_and_lossless(
        s,
        0.0,
        InsError::NonFinite {
            field: SampleField::Period,
        },
    );
    refused_and_lossless(
        good(5),
        f64::NAN,
        InsError::NonFinite {
            field: SampleField::TableAngle,
        },
    );
}

#[test]
fn increments_beyond_the_sensor_range() {
    let cfg = InsConfig::default();
    let mut s = good(5);
    s.dtheta_rad[1] = 0.08; // 8 rad/s over 10 ms, range 7 rad/s
    refused_and_lossless(
        s,
        0.0,
        InsError::OutOfRange {
            field: SampleField::DthetaY,
            value: 0.08,
            limit: cfg.gyro_range_rad_per_s * 0.01,
        },
    );
    let mut s = good(5);
    s.dvel_m_per_s[2] = -2.0; // 200 m/s² over 10 ms, range 160 m/s²
    refused_and_lossless(
        s,
        0.0,
        InsError::OutOfRange {
            field: SampleField::DvelZ,
            value: -2.0,
            limit: cfg.accel_range_m_per_s2 * 0.01,
        },
    );
}

#[test]
fn zero_negative_and_irregular_periods() {
    for dt in [0.0, -0.01] {
        let mut s = good(5);
        s.dt_s = dt;
        refused_and_lossless(s, 0.0, InsError::BadPeriod { dt_s: dt });
    }
    let mut s = good(5);
    s.dt_s = 0.0102; // 2 % off, tolerance 1 %
    refused_and_lossless(
        s,
        0.0,
        InsError::IrregularPeriod {
            dt_s: 0.0102,
            nominal_s: 0.01,
        },
    );
}

#[test]
fn sensor_status_faults() {
    for bit in [
        ImuStatus::GYRO_FAULT,
        ImuStatus::ACCEL_FAULT,
        ImuStatus::SATURATED,
        ImuStatus::CRC_ERROR,
        ImuStatus::STALE,
    ] {
        let mut s = good(5);
        s.status = ImuStatus(bit);
        refused_and_lossless(
            s,
            0.0,
            InsError::SensorFault {
                status: ImuStatus(bit),
            },
        );
    }
}

#[test]
fn repeated_and_out_of_order_sequence_numbers() {
    refused_and_lossless(good(4), 0.0, InsError::RepeatedSequence { seq: 4 });
    refused_and_lossless(
        good(2),
        0.0,
        InsError::OutOfOrder {
            expected: 5,
            got: 2,
        },
    );
}

#[test]
fn short_gap_is_bridged_and_flagged() {
    // Static increments are all equal, so the bridge (a polynomial through the samples on
    // both sides) rebuilds the lost sample exactly but for rounding: the run with sample 5
    // missing ends equal to the clean run to 1e-15 (a few ulps of the quaternion and of
    // the velocity's 1e-2 m/s), with one fill counted. The sample after the gap waits for
    // its successor: pending, and the clock still before the gap.
    let mut a = ins();
    let mut b = ins();
    for k in 5..9 {
        b.feed(&good(k), 0.0).unwrap();
        if k != 5 {
            a.feed(&good(k), 0.0).unwrap();
        }
        if k == 6 {
            assert!(a.holds_a_sample());
            assert!(a.time_s() < b.time_s());
        }
    }
    assert!(!a.holds_a_sample());
    let (na, nb) = (a.solution().nav, b.solution().nav);
    let dq = na.q_sn.iter().zip(nb.q_sn).map(|(x, y)| (x - y).abs());
    let dv = na
        .v_n_m_per_s
        .iter()
        .zip(nb.v_n_m_per_s)
        .map(|(x, y)| (x - y).abs());
    let worst = dq.chain(dv).fold(0.0, f64::max);
    assert!(worst < 1e-15, "{worst:e}");
    assert!((na.lat_rad - nb.lat_rad).abs() < 1e-18 && (na.lon_rad - nb.lon_rad).abs() < 1e-18);
    assert_eq!(a.solution().time_s, b.solution().time_s);
    assert_eq!(a.solution().status.filled_samples, 1);
    assert!(a.solution().status.is_degraded() && !b.solution().status.is_degraded());
}

#[test]
fn long_gap_is_refused_and_the_counter_rejoins_at_the_next_sample() {
    let mut a = ins();
    let before = a.clone();
    // max_gap_fill = 2: a jump from 4 to 9 is refused and kept as a candidate: nothing else
    // changes (a stray number must not move the clock).
    assert_eq!(
        a.feed(&good(9), 0.0),
        Err(InsError::SequenceGap {
            expected: 5,
            got: 9,
            lost: 5
        })
    );
    assert_eq!(a.solution().nav, before.solution().nav);
    assert_eq!(a.time_s(), before.time_s());
    assert_eq!(a.solution().status.lost_samples, 0);
    // 10 follows the candidate: the gap was real. Its 5 periods (5 … 9) go on the clock
    // unintegrated, and 10 is taken.
    assert!(a.feed(&good(10), 0.0).is_ok());
    assert_eq!(a.solution().status.lost_samples, 5);
    assert!((a.time_s() - (before.time_s() + 0.06)).abs() < 1e-15);
}

#[test]
fn sequence_counter_wraps() {
    let init = InitialState {
        lat_rad: 0.7,
        ..InitialState::default()
    };
    let mut ins = Ins::new(InsConfig::default(), init).unwrap();
    ins.feed(&good(u32::MAX), 0.0).unwrap();
    assert!(matches!(ins.feed(&good(0), 0.0), Ok(Step::Updated(_))));
    assert!(!ins.solution().status.is_degraded());
}

#[test]
fn an_update_into_the_pole_is_refused() {
    // Start at 89.8995° N flying north at 5 km/s: 100 m (0.0009°) in one update crosses 89.9°.
    let init = InitialState {
        lat_rad: 89.8995_f64.to_radians(),
        v_enu_m_per_s: [0.0, 5000.0, 0.0],
        ..InitialState::default()
    };
    let mut ins = Ins::new(InsConfig::default(), init).unwrap();
    let before = ins.solution();
    ins.feed(&good(0), 0.0).unwrap();
    assert_eq!(
        ins.feed(&good(1), 0.0),
        Err(InsError::Diverged(Diverged::PolarRegion))
    );
    assert_eq!(ins.solution().nav, before.nav);
    assert_eq!(ins.solution().status.refused_updates, 1);
}

#[test]
fn invalid_configurations_name_their_field() {
    let init = InitialState::default();
    let cases: [(InsConfig, ConfigField, ConfigProblem); 9] = [
        (
            InsConfig {
                imu_rate_hz: 0.0,
                ..InsConfig::default()
            },
            ConfigField::ImuRateHz,
            ConfigProblem::OutOfRange,
        ),
        (
            InsConfig {
                imu_rate_hz: f64::NAN,
                ..InsConfig::default()
            },
            ConfigField::ImuRateHz,
            ConfigProblem::NonFinite,
        ),
        (
            InsConfig {
                samples_per_update: 0,
                ..InsConfig::default()
            },
            ConfigField::SamplesPerUpdate,
            ConfigProblem::OutOfRange,
        ),
        (
            InsConfig {
                samples_per_update: 6,
                ..InsConfig::default()
            },
            ConfigField::SamplesPerUpdate,
            ConfigProblem::OutOfRange,
        ),
        (
            InsConfig {
                period_tolerance: 0.0,
                ..InsConfig::default()
            },
            ConfigField::PeriodTolerance,
            ConfigProblem::OutOfRange,
        ),
        (
            InsConfig {
                gyro_range_rad_per_s: -1.0,
                ..InsConfig::default()
            },
            ConfigField::GyroRange,
            ConfigProblem::OutOfRange,
        ),
        (
            InsConfig {
                table_axis_b: [0.0, 0.0, 0.0],
                ..InsConfig::default()
            },
            ConfigField::TableAxis,
            ConfigProblem::NotUnit,
        ),
        (
            InsConfig {
                table_axis_b: [1.0, 1.0, 0.0],
                ..InsConfig::default()
            },
            ConfigField::TableAxis,
            ConfigProblem::NotUnit,
        ),
        (
            InsConfig {
                vertical: Vertical::Damped {
                    time_constant_s: 0.0,
                },
                ..InsConfig::default()
            },
            ConfigField::VerticalTimeConstant,
            ConfigProblem::OutOfRange,
        ),
    ];
    for (cfg, field, problem) in cases {
        let e = Ins::new(cfg, init).unwrap_err();
        assert_eq!((e.field, e.problem), (field, problem), "{cfg:?}");
    }
    let polar = InitialState {
        lat_rad: 1.5700,
        ..InitialState::default()
    };
    assert_eq!(
        Ins::new(InsConfig::default(), polar).unwrap_err().field,
        ConfigField::Latitude
    );
    // An axis within 1e-6 of unit length is accepted and normalised.
    let near = InsConfig {
        table_axis_b: [0.0, 0.0, 1.0 + 5e-7],
        ..InsConfig::default()
    };
    let ins = Ins::new(near, init).unwrap();
    assert_eq!(ins.config().table_axis_b, [0.0, 0.0, 1.0]);
}

#[test]
fn frozen_data_while_the_table_turns_is_refused() {
    // `good(k)` repeats itself: at rest (angle 0) that is legitimate and accepted (the
    // `ins()` fixture fed five of them). Once the encoder shows a turn, a bit-identical
    // repeat of the last accepted sample is frozen data and is refused without touching the
    // state; the next genuine sample is accepted.
    let mut a = ins();
    let before = a.solution();
    let turned = 1e-3;
    assert_eq!(
        a.feed(&good(5), turned),
        Err(InsError::FrozenData {
            table_turn_rad: turned
        })
    );
    assert_eq!(a.solution().nav, before.nav);
    let mut fresh = good(5);
    fresh.dtheta_rad[2] += 1e-12;
    assert!(a.feed(&fresh, turned).is_ok());
    // With the check off, the repeat is accepted.
    let cfg = InsConfig {
        detect_frozen: false,
        ..InsConfig::default()
    };
    let init = InitialState {
        lat_rad: 0.7,
        ..InitialState::default()
    };
    let mut b = Ins::new(cfg, init).unwrap();
    b.feed(&good(0), 0.0).unwrap();
    assert!(b.feed(&good(1), turned).is_ok());
}

#[test]
fn feed_sample_is_feed_without_the_solution() {
    // The allocation-free form the simulator's loop uses must step exactly like `feed`:
    // true on every N-th sample, the same state bits, the same clock, the same refusals.
    let (mut a, mut b) = (ins(), ins());
    for k in 5..41 {
        let s = if k == 20 {
            ImuSample {
                dt_s: f64::NAN,
                ..good(k)
            }
        } else {
            good(k)
        };
        let (nav_before, updates_before) = (*b.nav(), b.updates());
        let ra = a.feed(&s, 0.0);
        let rb = b.feed_sample(&s, 0.0);
        // `true` exactly when an update ran, and the state moves only then.
        // (The sample after the NaN's gap is held; the next completes the bridge and runs
        // every update it covers.)
        let ran = b.updates() > updates_before;
        assert_eq!(rb == Ok(true), ran, "sample {k}");
        if !ran {
            assert_eq!(*b.nav(), nav_before, "sample {k}");
        }
        match (ra, rb) {
            (Ok(Step::Updated(x)), Ok(true)) => {
                assert_eq!(&x.nav, b.nav());
                // The update's instant: the last sample's, but when the held sample after a
                // gap completes a bridge whose last update came one sample earlier.
                assert_eq!(x.time_s, b.solution().time_s);
                assert!(x.time_s <= b.time_s() && x.time_s >= b.time_s() - 0.011);
            }
            (Ok(Step::Pending), Ok(false)) => {}
            (Err(x), Err(y)) => assert_eq!(x, y),
            other => panic!("sample {k}: {other:?}"),
        }
    }
    assert_eq!(a.solution(), b.solution());
}

#[test]
fn a_duplicate_is_a_repeated_sequence_even_when_the_table_turned() {
    // The sequence check comes before the frozen-data check: a duplicate delivered with a
    // newer encoder angle is what it is, a repeated number, not frozen data.
    let mut a = ins();
    assert_eq!(
        a.feed(&good(4), 1e-3),
        Err(InsError::RepeatedSequence { seq: 4 })
    );
}

#[test]
fn frozen_data_is_caught_with_the_sensor_compensation_on() {
    // The filter's ε̂, ∇̂ are removed from every sample; a bit-identical raw repeat is still a
    // repeat after that, and is refused while the table turns.
    let mut a = ins();
    a.set_sensor_compensation([1e-8, -2e-8, 3e-8], [1e-4, 0.0, -1e-4])
        .unwrap();
    assert!(a.feed(&good(5), 0.0).is_ok());
    assert!(matches!(
        a.feed(&good(6), 1e-3),
        Err(InsError::FrozenData { .. })
    ));
    // A non-finite compensation is refused and changes nothing.
    let before = a.clone();
    assert_eq!(
        a.set_sensor_compensation([f64::NAN, 0.0, 0.0], [0.0; 3]),
        Err(InsError::NonFinite {
            field: SampleField::Compensation
        })
    );
    assert_eq!(a, before);
}

#[test]
fn a_repeat_with_the_table_at_rest_at_any_angle_is_not_frozen() {
    // The check looks at the turn since the last sample, not at the angle itself: parked at
    // 1 rad a still, noiseless IMU may repeat itself; across the ±π wrap a tiny turn is
    // tiny; a real 2 rad turn with a repeated sample is frozen data.
    let init = InitialState {
        lat_rad: 0.7,
        ..InitialState::default()
    };
    for parked in [1.0, core::f64::consts::PI - 1e-9] {
        let mut a = Ins::new(InsConfig::default(), init).unwrap();
        assert!(a.feed(&good(0), parked).is_ok(), "{parked}");
        assert!(a.feed(&good(1), parked).is_ok(), "{parked}");
        let across = a.feed(&good(2), -parked);
        if parked > 3.0 {
            assert!(across.is_ok(), "{parked}: {across:?}");
        } else {
            assert!(
                matches!(across, Err(InsError::FrozenData { .. })),
                "{parked}: {across:?}"
            );
        }
    }
}

#[test]
fn a_repeat_is_frozen_only_beyond_the_encoder_threshold() {
    // The threshold is a turn of more than 1e-7 rad (about the LSB of a 26-bit encoder): a
    // repeated sample with the table turned by exactly 1e-7 is still a table at rest to the
    // check, one turned by 2e-7 is frozen data.
    let init = InitialState {
        lat_rad: 0.7,
        ..InitialState::default()
    };
    let mut a = Ins::new(InsConfig::default(), init).unwrap();
    assert!(a.feed(&good(0), 0.0).is_ok());
    assert!(a.feed(&good(1), 1e-7).is_ok(), "exactly at the threshold");
    assert!(matches!(
        a.feed(&good(2), 3e-7),
        Err(InsError::FrozenData { .. })
    ));
}

#[test]
fn each_refusal_names_its_own_kind() {
    // `InsError::kind` is what the simulator tallies refusals by: it must be the variant's
    // name, for every kind a bad sample can produce.
    let mut a = ins();
    let mut bad = |f: &dyn Fn(&mut ImuSample), angle: f64| {
        let mut s = good(5);
        f(&mut s);
        a.feed(&s, angle).unwrap_err()
    };
    let errors = [
        bad(&|s| s.dtheta_rad[0] = f64::NAN, 0.0),
        bad(&|s| s.dvel_m_per_s[2] = 1e9, 0.0),
        bad(&|s| s.dt_s = -0.01, 0.0),
        bad(&|s| s.dt_s = 0.02, 0.0),
        bad(&|s| s.seq = 3, 0.0),
        bad(&|s| s.seq = 4, 0.0),
        bad(&|s| s.status = ImuStatus(ImuStatus::CRC_ERROR), 0.0),
        bad(&|_| {}, 1e-3),
    ];
    let mut kinds: Vec<&str> = errors.iter().map(|e| e.kind()).collect();
    for e in &errors {
        let debug = format!("{e:?}");
        assert!(debug.starts_with(e.kind()), "{debug} is not a {}", e.kind());
    }
    kinds.sort_unstable();
    kinds.dedup();
    assert!(kinds.len() >= 7, "{kinds:?}");
    let nav = rins_core::navigator::NavigatorError::Ins(errors[0]);
    assert_eq!(nav.kind(), "NonFinite");
    assert_eq!(
        rins_core::navigator::NavigatorError::FilterBusy.kind(),
        "FilterBusy"
    );
}
