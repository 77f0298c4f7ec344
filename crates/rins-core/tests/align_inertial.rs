//! Inertial-frame coarse alignment on a swaying base (docs/physics.md §9): a body rolling
//! ±5° (rates ≈ 0.03 rad/s) on the spot, where the static double vector refuses, aligns to
//! the truth with perfect sensors (table at rest or turning) and to the §9 accuracy class
//! with drift and bias.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::align::{AlignError, AlignField, InertialAlign, StaticAlign};
use rins_core::earth::WGS84_OMEGA_IE_RAD_PER_S;
use rins_core::{Mat3, Vec3};
use synth::{misalignment, Angle, Truth, DEG, DEG_PER_H, UG};

// The truth synthesis shared by these tests (tests/synth/mod.rs).
mod synth;

const LAT: f64 = 39.95 * DEG;
const ARCMIN: f64 = DEG / 60.0;

/// Moored ship: roll ±5° over 18 s (peak rate 0.030 rad/s), pitch ±2° over 7 s
/// (0.031 rad/s), yaw 37° ± 1° over 25 s, about a 1°/−2° mean attitude.
fn swaying() -> Truth {
    Truth {
        pitch: Angle {
            a0: 1.0 * DEG,
            amp: 2.0 * DEG,
            period_s: 7.0,
            phase: 0.4,
        },
        roll: Angle {
            a0: -2.0 * DEG,
            amp: 5.0 * DEG,
            period_s: 18.0,
            phase: 1.1,
        },
        yaw: Angle {
            a0: 37.0 * DEG,
            amp: 1.0 * DEG,
            period_s: 25.0,
            phase: 0.0,
        },
        ..Truth::static_at(LAT, [0.0, 0.0, 0.0])
    }
}

/// Feeds `seconds` of `t` to an inertial aligner (t1 = half the span) and a static one.
fn run(t: &Truth, seconds: f64) -> (InertialAlign, StaticAlign) {
    let mut ia = InertialAlign::new(t.lat_rad, t.height_m, &t.axis_b, 0.5 * seconds).unwrap();
    let mut sa = StaticAlign::new(t.lat_rad, t.height_m, &t.axis_b).unwrap();
    let n = (seconds / t.dt_s).round() as u64;
    let mut angle = t.table_angle(0.0);
    for k in 0..n {
        let (s, end) = t.sample(k);
        ia.add(&s, angle, end).unwrap();
        sa.add(&s, angle, end).unwrap();
        angle = end;
    }
    (ia, sa)
}

fn error_at_end(t: &Truth, ia: &InertialAlign) -> Vec3 {
    let c: Mat3 = ia.solve().unwrap();
    misalignment(&c, &t.c_bn(ia.time_s()))
}

#[test]
fn swaying_base_aligns_where_the_static_method_refuses() {
    let cases = [
        ("table at rest", Vec3::z(), 0.0),
        ("z at 6 °/s", Vec3::z(), 6.0 * DEG),
        (
            "tilted axis at 6 °/s",
            Vec3::new(-0.857, 0.0, 0.514).normalize(),
            6.0 * DEG,
        ),
    ];
    for (name, axis, rate) in cases {
        let t = Truth {
            axis_b: axis,
            table_rate_rad_per_s: rate,
            ..swaying()
        };
        let (ia, sa) = run(&t, 120.0);
        assert!(
            matches!(sa.solve(), Err(AlignError::NotStatic { .. })),
            "{name}: {:?}",
            sa.solve()
        );
        let phi = error_at_end(&t, &ia);
        println!("{name}: φ = {:?} ″", phi / (DEG / 3600.0));
        // 1e-7 rad (0.02″): perfect data; what is left is the integration of C_s^{is0} and
        // V^{is0} (one-sample coning and sculling: the sway's coning rate ≈ ω²·dt²/12 gives
        // ≈ 1e-10 rad over 120 s) and the heading's amplification of rounding by
        // 1/(angle between the two vectors ≈ 1.7e-3 rad).
        assert!(phi.norm() < 1e-7, "{name}: {phi:?}");
    }
}

/// The span average of C_b^n (the sway moves the drift and bias between the n axes).
fn mean_c_bn(t: &Truth, seconds: f64) -> Mat3 {
    let n = (seconds / t.dt_s).round() as u64;
    (0..n)
        .map(|k| t.c_bn((k as f64 + 0.5) * t.dt_s))
        .sum::<Mat3>()
        / n as f64
}

/// §9's static closed form with the errors in b expressed in n by `c_bn`.
fn static_closed_form(t: &Truth, c_bn: &Mat3, eps_b: &Vec3, bias_b: &Vec3) -> Vec3 {
    let (e, b) = (c_bn * eps_b, c_bn * bias_b);
    let g = t.gravity();
    Vec3::new(
        -b.y / g,
        b.x / g,
        b.x / g * LAT.tan() - e.x / (WGS84_OMEGA_IE_RAD_PER_S * LAT.cos()),
    )
}

#[test]
fn drift_and_bias_stay_in_the_coarse_accuracy_class() {
    let drift = Vec3::new(0.005, 0.005, 0.005) * DEG_PER_H;
    let bias = Vec3::new(50.0, 50.0, 50.0) * UG;
    let c_mean = mean_c_bn(&swaying(), 120.0);
    let run_with = |d: Vec3, b: Vec3| {
        let t = Truth {
            drift_s: d,
            bias_s: b,
            ..swaying()
        };
        let (ia, _) = run(&t, 120.0);
        (
            error_at_end(&t, &ia),
            static_closed_form(&t, &c_mean, &d, &b),
        )
    };
    // Drift only. The computed attitude error grows as ε·t, so the measured V^{is0} gains
    // `−g t²/2·(ε^n × z)`: its north part against the Earth-rate sweep `g ω cosL t²/2`
    // (east) is a heading error ε_E/(ω cosL) at every t — the static closed form. 5 % (2 % measured):
    // the ε·T ≈ 3e-6 rad accumulated in the integrated attitude and the sway's modulation
    // of ε^n (±5° moves 9 % of ε_U into ε_E) are first-order corrections of that size.
    let (phi, cf) = run_with(drift, Vec3::zeros());
    println!(
        "drift only: φ = {:?}′, static closed form {:?}′",
        phi / ARCMIN,
        cf / ARCMIN
    );
    assert!((phi.z / cf.z - 1.0).abs() < 0.05, "{phi:?} vs {cf:?}");
    // Bias only. Level: the primary vector is tilted by ∇_h/g as in the static case (10 %
    // of the level magnitude). Heading: the sway turns ∇_U into an oscillating horizontal
    // bias (±4 µg) whose integral (≈ 1e-4 m/s) against the Earth-rate sweep (≈ 1 m/s at
    // t1) shifts the heading by ≈ 1e-4 rad, unlike the static case: bounded by 1′.
    let (phi, cf) = run_with(Vec3::zeros(), bias);
    println!(
        "bias only: φ = {:?}′, static closed form {:?}′",
        phi / ARCMIN,
        cf / ARCMIN
    );
    let level = cf.xy().norm();
    assert!(
        (phi.xy() - cf.xy()).norm() < 0.1 * level,
        "{phi:?} vs {cf:?}"
    );
    assert!(phi.z.abs() < ARCMIN, "{phi:?}");
    // Both: §9's accuracy class, level ≈ ∇/g (< 1′), heading arcminutes (< 2′).
    let (phi, cf) = run_with(drift, bias);
    println!(
        "drift + bias: φ = {:?}′, static closed form {:?}′",
        phi / ARCMIN,
        cf / ARCMIN
    );
    assert!(
        phi.xy().norm() < ARCMIN && phi.z.abs() < 2.0 * ARCMIN,
        "{phi:?}"
    );
}

#[test]
fn too_little_data_and_bad_input_are_typed() {
    let t = swaying();
    // Before t1 = 30 s: no first vector yet.
    let (ia, _) = run(&t, 20.0);
    let mut ia_short = InertialAlign::new(LAT, 0.0, &Vec3::z(), 30.0).unwrap();
    for k in 0..2000 {
        let (s, end) = t.sample(k);
        ia_short
            .add(&s, t.table_angle(k as f64 * 0.01), end)
            .unwrap();
    }
    assert!(matches!(
        ia_short.solve(),
        Err(AlignError::TooLittleData { .. })
    ));
    // t2 − t1 < t1/4: t1 = 16 s, t2 = 20 s.
    let _ = ia;
    let mut ia2 = InertialAlign::new(LAT, 0.0, &Vec3::z(), 17.0).unwrap();
    for k in 0..2000 {
        let (s, end) = t.sample(k);
        ia2.add(&s, 0.0, end).unwrap();
    }
    assert!(
        matches!(ia2.solve(), Err(AlignError::TooLittleData { .. })),
        "{:?}",
        ia2.solve()
    );
    // Below the minimum span (10 s) even with t1 passed.
    let mut ia3 = InertialAlign::new(LAT, 0.0, &Vec3::z(), 2.0).unwrap();
    for k in 0..800 {
        let (s, end) = t.sample(k);
        ia3.add(&s, 0.0, end).unwrap();
    }
    assert!(matches!(ia3.solve(), Err(AlignError::TooLittleData { .. })));

    // Non-finite input: typed, nothing changed.
    let before = ia2.clone();
    let (s, _) = t.sample(2000);
    let th = Vec3::from(s.dtheta_rad);
    let dv = Vec3::from(s.dvel_m_per_s);
    assert_eq!(
        ia2.add_increments(&Vec3::new(f64::NAN, 0.0, 0.0), &dv, 0.01, 0.0, 0.0),
        Err(AlignError::NonFinite {
            field: AlignField::Dtheta
        })
    );
    assert_eq!(
        ia2.add_increments(&th, &dv, 0.01, 0.0, f64::NEG_INFINITY),
        Err(AlignError::NonFinite {
            field: AlignField::TableAngle
        })
    );
    assert_eq!(
        ia2.add_increments(&th, &dv, 0.0, 0.0, 0.0),
        Err(AlignError::BadPeriod { dt_s: 0.0 })
    );
    assert_eq!(ia2, before);

    assert_eq!(
        InertialAlign::new(-89.95 * DEG, 0.0, &Vec3::z(), 30.0).err(),
        Some(AlignError::Latitude {
            lat_rad: -89.95 * DEG
        })
    );
    assert_eq!(
        InertialAlign::new(LAT, 0.0, &Vec3::z(), 0.0).err(),
        Some(AlignError::OutOfRange {
            field: AlignField::FirstInstant
        })
    );
    assert_eq!(
        InertialAlign::new(LAT, 0.0, &Vec3::z(), f64::NAN).err(),
        Some(AlignError::NonFinite {
            field: AlignField::FirstInstant
        })
    );
}
