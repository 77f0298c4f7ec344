//! Classical coning motion against the theoretical residual of the N = 2 algorithm
//! (docs/physics.md §4).
//!
//! Body attitude `q(t) = [cos(α/2), sin(α/2)·(0, cosΩt, sinΩt)]`; body rate
//! `ω = [−2Ω sin²(α/2), −Ω sinα sinΩt, Ω sinα cosΩt]`, whose increments are closed form.
//! The per-interval residual of the two-sample form is `α²·(x⁵/30 + O(x⁷))`, x = Ωh, i.e. a
//! drift rate `α²Ω(ΩT)⁴/960`; with φ = Δθ alone it is `α²·(2x³/3)` per interval, 20/x² times
//! larger (series in the doc of `strapdown::coning`).
#![allow(missing_docs, clippy::indexing_slicing)]

use rins_core::attitude::{quat_from_rotvec, rotvec_from_quat};
use rins_core::strapdown::coning_rotation_vector;
use rins_core::{Quat, Vec3};

struct Cone {
    alpha: f64,
    omega: f64,
}

impl Cone {
    fn truth(&self, t: f64) -> Quat {
        let (s, c) = ((self.alpha / 2.0).sin(), (self.alpha / 2.0).cos());
        Quat::new(
            c,
            0.0,
            s * (self.omega * t).cos(),
            s * (self.omega * t).sin(),
        )
    }

    fn increment(&self, t1: f64, t2: f64) -> Vec3 {
        let (w, a) = (self.omega, self.alpha);
        Vec3::new(
            -2.0 * w * (a / 2.0).sin().powi(2) * (t2 - t1),
            a.sin() * ((w * t2).cos() - (w * t1).cos()),
            a.sin() * ((w * t2).sin() - (w * t1).sin()),
        )
    }

    /// Attitude-error drift rate (rad/s) of N-sample updates at sample period h over
    /// `periods` cone periods; `compensate` false uses φ = ΣΔθ.
    fn drift_rate(&self, h: f64, n: usize, periods: u32, compensate: bool) -> f64 {
        let period = 2.0 * std::f64::consts::PI / self.omega;
        let updates = (f64::from(periods) * period / (h * n as f64)).round() as u64;
        let mut q = self.truth(0.0);
        let mut k = 0u64;
        let prev = Vec3::zeros();
        for _ in 0..updates {
            let subs: Vec<Vec3> = (0..n)
                .map(|i| {
                    let t1 = (k + i as u64) as f64 * h;
                    self.increment(t1, t1 + h)
                })
                .collect();
            let phi = if compensate {
                coning_rotation_vector(&subs, &prev)
            } else {
                subs.iter().sum()
            };
            q *= quat_from_rotvec(&phi);
            q /= q.norm();
            k += n as u64;
        }
        let t_end = k as f64 * h;
        let err = rotvec_from_quat(&(self.truth(t_end).conjugate() * q));
        err.norm() / t_end
    }
}

#[test]
fn two_sample_coning_residual_matches_theory() {
    // α = 0.02 rad (higher orders in α shift the rate by ~α² = 4e-4), Ω = 2π·5 rad/s,
    // 100 Hz: x = Ωh = 0.314, where the next series term changes the rate by x²·30/252 ≈ 1.2 %.
    let cone = Cone {
        alpha: 0.02,
        omega: 2.0 * std::f64::consts::PI * 5.0,
    };
    let h = 0.01;
    let t = 2.0 * h;
    let theory = cone.alpha.powi(2) * cone.omega * (cone.omega * t).powi(4) / 960.0;
    let got = cone.drift_rate(h, 2, 500, true);
    // Measured within 1 %; the next series term is 1.2 %, so 3 % (the issue allowed 20 %):
    // a wrong coefficient (1/900 instead of 1/960 is 7 %) fails.
    assert!(
        (got / theory - 1.0).abs() < 0.03,
        "drift {got:e} rad/s vs theory {theory:e}"
    );
    let uncompensated = cone.drift_rate(h, 2, 500, false);
    assert!(
        uncompensated > 100.0 * got,
        "uncompensated {uncompensated:e} vs compensated {got:e}"
    );
}

#[test]
fn three_sample_residual_matches_theory_and_four_is_lower() {
    // Per-interval residuals α²·(x⁵/30, 3x⁷/280, x⁹/315) for N = 2, 3, 4 (symbolic series).
    // At α = 0.02, Ω = 2π·2, x = 0.126: N = 2 and 3 match within a few %; N = 4's own term
    // (2.5e-13 rad/s) sits below an O(α⁴) residual that the first-order design leaves
    // (measured 2.7e-11), so for N = 4 only "lower than N = 3" is a physical claim.
    let cone = Cone {
        alpha: 0.02,
        omega: 2.0 * std::f64::consts::PI * 2.0,
    };
    let x: f64 = cone.omega * 0.01;
    let rates: Vec<f64> = (2..=4)
        .map(|n| cone.drift_rate(0.01, n, 60, true))
        .collect();
    for (i, c) in [1.0 / 30.0, 3.0 / 280.0].iter().enumerate() {
        let n = i + 2;
        let theory = cone.alpha.powi(2) * c * x.powi(2 * n as i32 + 1) / (0.01 * n as f64);
        // Measured within 1 % (N = 2) and 3 % (N = 3); bound 5 %.
        assert!(
            (rates[i] / theory - 1.0).abs() < 0.05,
            "N = {n}: {:e} vs {theory:e}",
            rates[i]
        );
    }
    assert!(rates[2] < 0.5 * rates[1], "{rates:?}");
}
