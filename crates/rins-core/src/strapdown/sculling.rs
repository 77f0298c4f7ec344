//! Specific-force velocity increment in the s frame of the interval start, docs/physics.md §4.
//!
//! `Δv_sf^s = Δv + Δv_rot + Δv_scul` with
//! - rotation `Δv_rot = ½·Δθ × Δv + (1/6)·Δθ × (Δθ × Δv)`; the second-order term is the next
//!   term of the exact rotation compensation (Savage, *Strapdown Analytics*, §7.2.2.2,
//!   `(1 − sin α/α)/α²·α×(α×υ)`), and it removes the `T³ω²f` velocity bias that a spinning
//!   IMU otherwise integrates into metres of position error (docs/physics.md §4, the trap);
//! - sculling `Δv_scul = (Σ_{i<N} k_i Δθ_i) × Δv_N + (Σ_{i<N} k_i Δv_i) × Δθ_N`, the same
//!   weights as coning; for N = 2, `(2/3)(Δθ1 × Δv2 + Δv1 × Δθ2)`.

use super::coning::weighted_and_last;
use crate::Vec3;

/// Velocity increment in the interval-start s frame (m/s), docs/physics.md §4.
///
/// `prev_dtheta_rad` / `prev_dvel_m_per_s` are the previous interval's totals (N = 1 only).
#[inline]
pub fn velocity_increment_s(
    dtheta_rad: &[Vec3],
    dvel_m_per_s: &[Vec3],
    prev_dtheta_rad: &Vec3,
    prev_dvel_m_per_s: &Vec3,
) -> Vec3 {
    let dtheta = dtheta_rad.iter().fold(Vec3::zeros(), |a, x| a + x);
    let dvel = dvel_m_per_s.iter().fold(Vec3::zeros(), |a, x| a + x);
    velocity_with_totals(
        &dtheta,
        &dvel,
        dtheta_rad,
        dvel_m_per_s,
        prev_dtheta_rad,
        prev_dvel_m_per_s,
    )
}

/// [`velocity_increment_s`] with the totals Δθ and Δv already summed.
#[inline]
pub(crate) fn velocity_with_totals(
    dtheta: &Vec3,
    dvel: &Vec3,
    dtheta_rad: &[Vec3],
    dvel_m_per_s: &[Vec3],
    prev_dtheta_rad: &Vec3,
    prev_dvel_m_per_s: &Vec3,
) -> Vec3 {
    let theta_x_v = dtheta.cross(dvel);
    let rotation = theta_x_v * 0.5 + dtheta.cross(&theta_x_v) * (1.0 / 6.0);
    let (w_theta, last_theta) = weighted_and_last(dtheta_rad, prev_dtheta_rad);
    let (w_vel, last_vel) = weighted_and_last(dvel_m_per_s, prev_dvel_m_per_s);
    let sculling = w_theta.cross(&last_vel) + w_vel.cross(&last_theta);
    dvel + rotation + sculling
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_rate_spin_with_fixed_body_force_is_exact_to_third_order() {
        // s spins at constant ω while f is fixed in the non-spinning frame: the exact
        // answer is T·f0. The first-order rotation and sculling terms leave a T³ω²f error;
        // the second-order term takes it to O(T⁴).
        let w = Vec3::new(0.3, -0.2, 0.6);
        let f0 = Vec3::new(1.0, 2.0, 9.8);
        let h = 0.01;
        let rot = |t: f64| crate::attitude::rodrigues(&w.normalize(), -w.norm() * t);
        // Exact sub-interval increments of f^s(t) = R(−ωt)·f0 by 8-point Simpson refinement.
        let integ = |a: f64, b: f64| {
            let n = 64;
            let step = (b - a) / f64::from(n);
            (0..=n).fold(Vec3::zeros(), |acc, i| {
                let wgt = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                acc + rot(a + step * f64::from(i)) * f0 * wgt
            }) * (step / 3.0)
        };
        let dth = [w * h, w * h];
        let dv = [integ(0.0, h), integ(h, 2.0 * h)];
        let got = velocity_increment_s(&dth, &dv, &Vec3::zeros(), &Vec3::zeros());
        let err = (got - f0 * (2.0 * h)).norm();
        // Leading residual is O(T⁴ω³f) ≈ 1.6e-7·0.34·10 ≈ 5e-7·… < 1e-8 m/s here, and the
        // first-order-only form is off by T³ω²f/6 ≈ 4.9e-6 m/s (≥ 100× larger).
        assert!(err < 1e-8, "{err}");
        let first_order_only = dv[0]
            + dv[1]
            + (w * 2.0 * h).cross(&(dv[0] + dv[1])) * 0.5
            + ((w * h).cross(&dv[1]) + dv[0].cross(&(w * h))) * (2.0 / 3.0);
        assert!((first_order_only - f0 * (2.0 * h)).norm() > 100.0 * err);
    }
}
