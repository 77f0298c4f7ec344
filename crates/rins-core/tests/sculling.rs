//! Classical sculling motion against the theoretical residual of the N = 2 algorithm
//! (docs/physics.md §4).
//!
//! Angular oscillation `ω_x = αΩ cosΩt` (so the body is at `R_x(α sinΩt)`, exactly) in phase
//! with a specific force `f_y = A sinΩt`: the non-rotating frame sees a rectified
//! acceleration along z of mean `A·J1(α)`. The per-interval residual of the two-sample
//! rotation + sculling form, averaged over phase, is `αA/Ω·(x⁵/30 + O(x⁷))`, x = Ωh, a rate
//! `αA(ΩT)⁴/960` (the coning/sculling equivalence); with Δv alone it is `αA/Ω·(2x³/3)`.
#![allow(missing_docs)]

use rins_core::attitude::rodrigues;
use rins_core::strapdown::velocity_increment_s;
use rins_core::Vec3;

/// Bessel J1 by its power series (α ≪ 1 here).
fn bessel_j1(x: f64) -> f64 {
    let (mut term, mut sum) = (x / 2.0, 0.0);
    for k in 0..12 {
        sum += term;
        term *= -(x * x / 4.0) / (f64::from(k + 1) * f64::from(k + 2));
    }
    sum
}

/// z-velocity error rate (m/s²) after `periods` periods of N = 2 updates at 100 Hz.
fn drift_rate(alpha: f64, a: f64, omega: f64, periods: u32, compensate: bool) -> f64 {
    let h = 0.01;
    let period = 2.0 * std::f64::consts::PI / omega;
    let updates = (f64::from(periods) * period / (2.0 * h)).round() as u64;
    let dth =
        |t1: f64, t2: f64| Vec3::new(alpha * ((omega * t2).sin() - (omega * t1).sin()), 0.0, 0.0);
    let dv = |t1: f64, t2: f64| {
        Vec3::new(
            0.0,
            a / omega * ((omega * t1).cos() - (omega * t2).cos()),
            0.0,
        )
    };
    let mut v = Vec3::zeros();
    let mut k = 0u64;
    for _ in 0..updates {
        let t0 = k as f64 * h;
        let th = [dth(t0, t0 + h), dth(t0 + h, t0 + 2.0 * h)];
        let vv = [dv(t0, t0 + h), dv(t0 + h, t0 + 2.0 * h)];
        let inc = if compensate {
            velocity_increment_s(&th, &vv, &Vec3::zeros(), &Vec3::zeros())
        } else {
            vv[0] + vv[1]
        };
        // Single-axis motion: the attitude at the interval start is exact.
        v += rodrigues(&Vec3::x(), alpha * (omega * t0).sin()) * inc;
        k += 2;
    }
    let t_end = k as f64 * h;
    // Over whole periods the truth is exactly v_z = A·J1(α)·t, v_y = 0.
    (v.z - a * bessel_j1(alpha) * t_end) / t_end
}

#[test]
fn two_sample_sculling_residual_matches_theory() {
    // α = 0.01 rad, A = 1 m/s², Ω = 2π·5 rad/s, 100 Hz: x = 0.314; next term ≈ 1.2 %.
    let (alpha, a, omega) = (0.01, 1.0, 2.0 * std::f64::consts::PI * 5.0);
    let theory = alpha * a * (omega * 0.02f64).powi(4) / 960.0;
    let got = drift_rate(alpha, a, omega, 500, true);
    // The algorithm under-integrates the rectification: the error is negative.
    assert!(got < 0.0, "{got:e}");
    // Measured within 1 %, next term 1.2 %: bound 3 % (a 7 % coefficient error fails).
    assert!(
        (got.abs() / theory - 1.0).abs() < 0.03,
        "drift {got:e} m/s² vs theory {theory:e}"
    );
    let uncompensated = drift_rate(alpha, a, omega, 500, false);
    assert!(
        uncompensated.abs() > 100.0 * got.abs(),
        "{uncompensated:e} vs {got:e}"
    );
}
