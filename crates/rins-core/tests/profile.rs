//! The profile generator: limits, continuity, and no drift after 72 h (issue 3 §2).

use core::f64::consts::{PI, TAU};

use proptest::prelude::*;
use rins_core::turntable::angle::wrap_pi;
use rins_core::turntable::{Profile, ProfileGenerator, Schedule, Segment};

const Z: [f64; 3] = [0.0, 0.0, 1.0];

/// (rate, accel) limit of segment `i`; (0, 0) for a dwell.
fn limits(s: &Schedule, i: u8) -> (f64, f64) {
    s.segments()
        .get(usize::from(i))
        .map_or((0.0, 0.0), Segment::limits)
}

fn segment() -> impl Strategy<Value = Segment> {
    prop_oneof![
        (0.1f64..7.0, any::<bool>(), 0.05f64..1.0, 0.05f64..2.0).prop_map(|(a, neg, r, c)| {
            Segment::Rotate {
                angle_rad: if neg { -a } else { a },
                rate_rad_per_s: r,
                accel_rad_per_s2: c,
            }
        }),
        (0.0f64..20.0).prop_map(|time_s| Segment::Dwell { time_s }),
    ]
}

fn schedule() -> impl Strategy<Value = Schedule> {
    (
        proptest::collection::vec(segment(), 1..6),
        proptest::option::of((0.1f64..1.0, 0.05f64..2.0)),
    )
        .prop_filter_map("valid", |(mut segs, spin)| {
            if let Some((r, c)) = spin {
                segs.push(Segment::Continuous {
                    rate_rad_per_s: r,
                    accel_rad_per_s2: c,
                });
            }
            Schedule::new(Z, &segs).ok()
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Within the limits of the segment being run, and continuous in angle and rate: between
    /// ticks the angle moves by at most (rate limit)·dt and the rate by (accel limit)·dt.
    /// The 1e-9 slack covers rounding of θ0 + ω·τ at joins (|θ| < 50 rad, ulp ~1e-14).
    #[test]
    fn within_limits_and_continuous(s in schedule(), hz in 20.0f64..200.0) {
        let p = Profile::new(&s);
        let dt = 1.0 / hz;
        let mut g = ProfileGenerator::new(p.clone(), dt);
        let ticks = ((p.prologue_s() + 2.0 * p.cycle_s()) * hz) as u64 + 2;
        let mut prev = g.next_setpoint();
        prop_assert_eq!(prev.angle_rad, 0.0);
        for _ in 0..ticks {
            let sp = g.next_setpoint();
            let (r, c) = limits(&s, sp.segment);
            prop_assert!(sp.rate_rad_per_s.abs() <= r * (1.0 + 1e-12) + 1e-15);
            prop_assert!(sp.accel_rad_per_s2.abs() <= c);
            let (rp, cp) = limits(&s, prev.segment);
            let dth = wrap_pi(sp.angle_rad - prev.angle_rad).abs();
            prop_assert!(dth <= r.max(rp) * dt + 1e-9, "angle step {}", dth);
            let drate = (sp.rate_rad_per_s - prev.rate_rad_per_s).abs();
            prop_assert!(drate <= c.max(cp) * dt + 1e-9, "rate step {}", drate);
            prev = sp;
        }
    }
}

/// Runs `s` for 72 h at 100 Hz and returns the largest distance of any dwell tick from the
/// nearest of `nominal` (rad).
fn dwell_error_after_72h(s: &Schedule, nominal: &[f64]) -> (f64, usize) {
    let mut g = ProfileGenerator::new(Profile::new(s), 0.01);
    let (mut worst, mut dwell_ticks) = (0.0f64, 0);
    for _ in 0..(72 * 3600 * 100) {
        let sp = g.next_setpoint();
        let dwelling = matches!(
            s.segments().get(usize::from(sp.segment)),
            Some(Segment::Dwell { .. })
        );
        if dwelling {
            dwell_ticks += 1;
            let d = nominal
                .iter()
                .map(|n| wrap_pi(sp.angle_rad - n).abs())
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(d);
        }
    }
    (worst, dwell_ticks)
}

#[test]
fn indexed_positions_do_not_drift_in_72_hours() {
    let deg = PI / 180.0;
    // 10 °/s, 20 °/s², 17.3 s dwell: a cycle that is not a whole number of ticks.
    let four = Schedule::four_position(Z, 10.0 * deg, 20.0 * deg, 17.3).unwrap();
    let (e, n) = dwell_error_after_72h(&four, &[0.0, PI, PI / 2.0, 1.5 * PI]);
    println!("four-position: worst dwell error {e:e} rad over {n} dwell ticks");
    assert!(
        n > 1_000_000 && e < 1e-9,
        "four-position: {e:e} rad over {n} dwell ticks"
    );
    let eight = Schedule::eight_position(Z, 10.0 * deg, 20.0 * deg, 9.1).unwrap();
    let eighths: Vec<f64> = (0..8).map(|k| f64::from(k) * PI / 4.0).collect();
    let (e, n) = dwell_error_after_72h(&eight, &eighths);
    assert!(n > 1_000_000 && e < 1e-9, "eight-position: {e:e} rad");
    // A user sequence whose cycle nets +90°: the dwell walks 0, 90, 180, 270, 0, …
    let walk = Schedule::new(
        Z,
        &[
            Segment::Dwell { time_s: 5.55 },
            Segment::Rotate {
                angle_rad: PI / 2.0,
                rate_rad_per_s: 0.2,
                accel_rad_per_s2: 0.3,
            },
        ],
    )
    .unwrap();
    let (e, n) = dwell_error_after_72h(&walk, &[0.0, PI / 2.0, PI, 1.5 * PI]);
    assert!(n > 1_000_000 && e < 1e-9, "walking sequence: {e:e} rad");
}

#[test]
fn continuous_rotation_keeps_its_phase_for_72_hours() {
    let w = 5.0 * PI / 180.0;
    let s = Schedule::continuous(Z, w, 0.1).unwrap();
    let p = Profile::new(&s);
    let ramp_s = w / 0.1;
    let dt = 0.01;
    let mut g = ProfileGenerator::new(p, dt);
    let n = 72 * 3600 * 100u64;
    for _ in 0..n {
        g.next_setpoint();
    }
    let sp = g.next_setpoint();
    // Closed form: ½w²/a during the ramp, then w per second.
    let t = n as f64 * dt;
    let truth = (0.5 * w * ramp_s + w * (t - ramp_s)).rem_euclid(TAU);
    // ulp of w·t ≈ 2e4 rad is 4e-12; allow 1e-9 (the bound).
    assert!(wrap_pi(sp.angle_rad - truth).abs() < 1e-9);
    assert!((sp.rate_rad_per_s - w).abs() < 1e-15);
}

#[test]
fn short_moves_are_triangles() {
    // 0.1 rad at 1 rad/s and 1 rad/s²: the peak rate is √(0.1) < 1.
    let s = Schedule::new(
        Z,
        &[Segment::Rotate {
            angle_rad: 0.1,
            rate_rad_per_s: 1.0,
            accel_rad_per_s2: 1.0,
        }],
    )
    .unwrap();
    let p = Profile::new(&s);
    assert_eq!(p.pieces().len(), 2);
    assert!((p.cycle_s() - 2.0 * 0.1f64.sqrt()).abs() < 1e-15);
    let mid = p.at(0.1f64.sqrt());
    assert!((mid.rate_rad_per_s - 0.1f64.sqrt()).abs() < 1e-15);
    assert!((mid.angle_rad - 0.05).abs() < 1e-15);
}
