//! Static-base coarse alignment (docs/physics.md §9) against exact synthetic increments:
//! perfect sensors give the truth to rounding whether the table rests or turns; drift and
//! bias give the closed-form level and heading errors of §9; every refusal is typed.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::align::{AlignError, AlignField, AlignLimits, StaticAlign};
use rins_core::earth::WGS84_OMEGA_IE_RAD_PER_S;
use rins_core::{Mat3, Vec3};
use synth::{misalignment, Angle, Truth, DEG, DEG_PER_H, UG};

// The truth synthesis shared by these tests (tests/synth/mod.rs).
mod synth;

const LAT: f64 = 39.95 * DEG;

fn tilted_axis() -> Vec3 {
    Vec3::new(-0.857, 0.0, 0.514).normalize()
}

fn truth() -> Truth {
    Truth::static_at(LAT, [1.0, -2.0, 37.0])
}

/// Runs `seconds` of `truth` through a fresh aligner.
fn align(truth: &Truth, seconds: f64) -> (StaticAlign, Result<Mat3, AlignError>) {
    let mut a = StaticAlign::new(truth.lat_rad, truth.height_m, &truth.axis_b).unwrap();
    let n = (seconds / truth.dt_s).round() as u64;
    let mut angle = truth.table_angle(0.0);
    for k in 0..n {
        let (s, end) = truth.sample(k);
        a.add(&s, angle, end).unwrap();
        angle = end;
    }
    let r = a.solve();
    (a, r)
}

fn table_cases() -> [(&'static str, Vec3, f64); 3] {
    [
        ("at rest", Vec3::z(), 0.0),
        ("z at 5 °/s", Vec3::z(), 5.0 * DEG),
        ("tilted axis at 5 °/s", tilted_axis(), 5.0 * DEG),
    ]
}

#[test]
fn perfect_sensors_give_the_truth_with_the_table_at_rest_or_turning() {
    for (name, axis, rate) in table_cases() {
        let t = Truth {
            axis_b: axis,
            table_rate_rad_per_s: rate,
            table0_rad: 0.3,
            ..truth()
        };
        let (a, c) = align(&t, 120.0);
        let phi = misalignment(&c.unwrap(), &t.c_bn(0.0));
        // 1e-9 rad: the increments are exact to rounding and the turn into b is exact for a
        // constant table rate (the sinc rescaling); what is left is the rounding of 12 000
        // sums (≈ 1e-13 relative of ω_ie, i.e. 1e-13 rad of heading).
        assert!(phi.norm() < 1e-9, "{name}: φ = {phi:?}");
        // The table's rotation is removed, so the body looks static: the rate RMS is at
        // rounding level, far below the 20·ω_ie limit.
        assert!(
            a.rate_rms_rad_per_s() < 1e-9,
            "{name}: {}",
            a.rate_rms_rad_per_s()
        );
        println!("{name}: |φ| = {:.2e} rad", phi.norm());
    }
}

#[test]
fn drift_and_bias_give_the_closed_form_errors() {
    let eps_s = Vec3::new(0.004, -0.006, 0.005) * DEG_PER_H;
    let bias_s = Vec3::new(40.0, -60.0, 50.0) * UG;
    for (name, axis, rate) in table_cases() {
        let t = Truth {
            axis_b: axis,
            table_rate_rad_per_s: rate,
            drift_s: eps_s,
            bias_s,
            ..truth()
        };
        let span = 120.0;
        let (_, c) = align(&t, span);
        let phi = misalignment(&c.unwrap(), &t.c_bn(0.0));
        let m = synth::mean_rotation(&axis, 0.0, rate, span);
        let want = t.coarse_closed_form(&(m * eps_s), &(m * bias_s));
        println!(
            "{name}: φ = {:?} ″, closed form {:?} ″",
            phi / (DEG / 3600.0),
            want / (DEG / 3600.0)
        );
        // 1 % (+1e-8 rad): the closed forms are first order; the neglected terms are
        // products of two error angles (|φ| ≤ 5e-4 rad, i.e. ≤ 0.05 % relative) and the
        // rounding floor of the perfect case.
        for i in 0..3 {
            let tol = 0.01 * want[i].abs() + 1e-8;
            assert!(
                (phi[i] - want[i]).abs() < tol,
                "{name} axis {i}: {phi:?} vs {want:?}"
            );
        }
    }
    // At rest the heading term is the textbook one and dominates: check its size so the
    // comparison above cannot pass on zeros (ε_E/(ω cosL) for these errors is ≈ 1.5′).
    let t = Truth {
        drift_s: eps_s,
        bias_s,
        ..truth()
    };
    let want = t.coarse_closed_form(&eps_s, &bias_s);
    assert!(
        want.z.abs() > 1e-4 && want.x.abs() > 1e-5 && want.y.abs() > 1e-5,
        "{want:?}"
    );
}

#[test]
fn a_swaying_base_is_refused_as_not_static() {
    let t = Truth {
        roll: Angle {
            a0: -2.0 * DEG,
            amp: 5.0 * DEG,
            period_s: 10.0,
            phase: 0.0,
        },
        ..truth()
    };
    let (a, r) = align(&t, 60.0);
    let limit = 20.0 * WGS84_OMEGA_IE_RAD_PER_S;
    match r {
        // RMS of a 5° × 2π/10 s sinusoidal rate: 0.0873·0.628/√2 ≈ 0.039 rad/s.
        Err(AlignError::NotStatic {
            rate_rms_rad_per_s,
            limit_rad_per_s,
        }) => {
            assert!((limit_rad_per_s - limit).abs() < 1e-15);
            assert!(
                (rate_rms_rad_per_s / 0.0388 - 1.0).abs() < 0.02,
                "{rate_rms_rad_per_s}"
            );
        }
        other => panic!("expected NotStatic, got {other:?}"),
    }
    assert!(a.rate_rms_rad_per_s() > limit);
}

#[test]
fn a_specific_force_off_gravity_is_refused() {
    let t = truth();
    let mut a = StaticAlign::new(LAT, 0.0, &Vec3::z()).unwrap();
    for k in 0..2000 {
        let (mut s, end) = t.sample(k);
        for x in &mut s.dvel_m_per_s {
            *x *= 1.02; // 2 % > the 1 % limit
        }
        a.add(&s, 0.0, end).unwrap();
    }
    match a.solve() {
        Err(AlignError::SpecificForce {
            magnitude_m_per_s2,
            gravity_m_per_s2,
        }) => assert!((magnitude_m_per_s2 / gravity_m_per_s2 - 1.02).abs() < 1e-9),
        other => panic!("{other:?}"),
    }
}

#[test]
fn too_little_data_is_refused_by_time_and_by_count() {
    let (_, r) = align(&truth(), 5.0);
    assert!(
        matches!(
            r,
            Err(AlignError::TooLittleData {
                samples: 500,
                min_samples: 100,
                ..
            })
        ),
        "{r:?}"
    );
    // 12 s in 60 samples of 0.2 s: long enough, too few samples.
    let t = Truth {
        dt_s: 0.2,
        ..truth()
    };
    let (_, r) = align(&t, 12.0);
    assert!(
        matches!(r, Err(AlignError::TooLittleData { samples: 60, .. })),
        "{r:?}"
    );
}

#[test]
fn bad_input_is_typed_and_changes_nothing() {
    let t = truth();
    let mut a = StaticAlign::new(LAT, 0.0, &Vec3::z()).unwrap();
    for k in 0..1500 {
        let (s, end) = t.sample(k);
        a.add(&s, 0.0, end).unwrap();
    }
    let before = a.clone();
    let (good, _) = t.sample(1500);
    let nan = f64::NAN;
    let cases: [(Vec3, Vec3, f64, f64, AlignError); 7] = [
        (
            Vec3::new(nan, 0.0, 0.0),
            Vec3::from(good.dvel_m_per_s),
            0.01,
            0.0,
            AlignError::NonFinite {
                field: AlignField::Dtheta,
            },
        ),
        (
            Vec3::from(good.dtheta_rad),
            Vec3::new(0.0, f64::INFINITY, 0.0),
            0.01,
            0.0,
            AlignError::NonFinite {
                field: AlignField::Dvel,
            },
        ),
        (
            Vec3::from(good.dtheta_rad),
            Vec3::from(good.dvel_m_per_s),
            nan,
            0.0,
            AlignError::NonFinite {
                field: AlignField::Period,
            },
        ),
        (
            Vec3::from(good.dtheta_rad),
            Vec3::from(good.dvel_m_per_s),
            0.01,
            nan,
            AlignError::NonFinite {
                field: AlignField::TableAngle,
            },
        ),
        (
            Vec3::from(good.dtheta_rad),
            Vec3::from(good.dvel_m_per_s),
            0.0,
            0.0,
            AlignError::BadPeriod { dt_s: 0.0 },
        ),
        (
            Vec3::from(good.dtheta_rad),
            Vec3::from(good.dvel_m_per_s),
            -0.01,
            0.0,
            AlignError::BadPeriod { dt_s: -0.01 },
        ),
        (
            Vec3::from(good.dtheta_rad),
            Vec3::from(good.dvel_m_per_s),
            2.0,
            0.0,
            AlignError::BadPeriod { dt_s: 2.0 },
        ),
    ];
    for (th, dv, dt, angle_end, want) in cases {
        assert_eq!(a.add_increments(&th, &dv, dt, 0.0, angle_end), Err(want));
        assert_eq!(a, before, "refused input changed the aligner");
    }
    assert_eq!(a.solve(), before.solve());
}

#[test]
fn constructor_refusals() {
    assert_eq!(
        StaticAlign::new(89.95 * DEG, 0.0, &Vec3::z()).err(),
        Some(AlignError::Latitude {
            lat_rad: 89.95 * DEG
        })
    );
    assert_eq!(
        StaticAlign::new(f64::NAN, 0.0, &Vec3::z()).err(),
        Some(AlignError::NonFinite {
            field: AlignField::Latitude
        })
    );
    assert_eq!(
        StaticAlign::new(LAT, 0.0, &Vec3::new(0.0, 0.0, 1.1)).err(),
        Some(AlignError::OutOfRange {
            field: AlignField::TableAxis
        })
    );
    assert_eq!(
        StaticAlign::new(LAT, f64::INFINITY, &Vec3::z()).err(),
        Some(AlignError::NonFinite {
            field: AlignField::Height
        })
    );
    let bad = AlignLimits {
        min_time_s: -1.0,
        ..AlignLimits::default()
    };
    assert_eq!(
        StaticAlign::with_limits(LAT, 0.0, &Vec3::z(), bad).err(),
        Some(AlignError::OutOfRange {
            field: AlignField::Limits
        })
    );
    // 89.9° itself is accepted (the documented bound is inclusive).
    assert!(StaticAlign::new(89.9 * DEG, 0.0, &Vec3::z()).is_ok());
}

#[test]
fn a_rate_parallel_to_the_specific_force_is_degenerate() {
    // f ∥ ω: the double vector has no heading.
    let mut a = StaticAlign::new(LAT, 0.0, &Vec3::z()).unwrap();
    let g = truth().gravity();
    for _ in 0..2000 {
        let th = Vec3::new(0.0, 0.0, 5e-7);
        let dv = Vec3::new(0.0, 0.0, g * 0.01);
        a.add_increments(&th, &dv, 0.01, 0.0, 0.0).unwrap();
    }
    assert_eq!(a.solve(), Err(AlignError::Degenerate));
}

#[test]
fn an_encoder_that_wraps_at_two_pi_is_read_the_short_way_round() {
    // The simulator's and most encoders' angle lives in [0, 2π): a sample crossing 2π → 0
    // must count as a small turn, not −2π (which once refused a turning table as
    // `NotStatic` with an 8 rad/s "rate").
    let t = Truth {
        table_rate_rad_per_s: 6.0 * DEG,
        table0_rad: 0.3,
        ..truth()
    };
    let wrap = |a: f64| a.rem_euclid(core::f64::consts::TAU);
    let mut plain = StaticAlign::new(t.lat_rad, t.height_m, &t.axis_b).unwrap();
    let mut wrapped = StaticAlign::new(t.lat_rad, t.height_m, &t.axis_b).unwrap();
    let mut angle = t.table_angle(0.0);
    // 120 s at 6 °/s: the encoder wraps twice.
    for k in 0..12_000 {
        let (s, end) = t.sample(k);
        plain.add(&s, angle, end).unwrap();
        wrapped.add(&s, wrap(angle), wrap(end)).unwrap();
        angle = end;
    }
    let (a, b) = (plain.solve().unwrap(), wrapped.solve().unwrap());
    // The same turns and the same mid-sample angles up to 2π's rounding: 1e-12.
    assert!((a - b).abs().max() < 1e-12, "{}", (a - b).abs().max());
    assert!(wrapped.rate_rms_rad_per_s() < 1e-9);
}

#[test]
fn zero_limits_are_refused_and_a_nearly_unit_axis_is_normalised() {
    let t = truth();
    for limits in [
        AlignLimits {
            max_rate_rms_rad_per_s: 0.0,
            ..AlignLimits::default()
        },
        AlignLimits {
            max_gravity_misfit: 0.0,
            ..AlignLimits::default()
        },
        AlignLimits {
            min_time_s: 0.0,
            ..AlignLimits::default()
        },
    ] {
        assert_eq!(
            StaticAlign::with_limits(t.lat_rad, t.height_m, &t.axis_b, limits).err(),
            Some(AlignError::OutOfRange {
                field: AlignField::Limits
            })
        );
    }
    // An axis 9e-7 off unit length is accepted and normalised: the table's turn removed along
    // it must be along the unit axis, or 5 °/s leaves 1.6e-7 rad/s of false rate (a 10′
    // heading error); with perfect data the solution stays exact.
    let turning = Truth {
        table_rate_rad_per_s: 5.0 * DEG,
        ..truth()
    };
    let mut a = StaticAlign::new(t.lat_rad, t.height_m, &(Vec3::z() * (1.0 + 9e-7))).unwrap();
    let mut angle = turning.table_angle(0.0);
    for k in 0..12_000 {
        let (s, end) = turning.sample(k);
        a.add(&s, angle, end).unwrap();
        angle = end;
    }
    let phi = misalignment(&a.solve().unwrap(), &turning.c_bn(0.0));
    assert!(phi.norm() < 1e-9, "{phi:?}");
}
