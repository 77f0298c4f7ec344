//! Rotation vector ↔ quaternion, physics.md §1: `q(φ) = [cos(|φ|/2), φ/|φ|·sin(|φ|/2)]`.

use crate::{Quat, Vec3};

/// Below this |φ|² the Taylor series is exact to f64 rounding (its first dropped term is
/// |φ|⁸/10⁷ ≈ 1e-23 at the bound), and it avoids the 0/0 of the closed form.
const SERIES_MAX_ANGLE2: f64 = 1e-4;

/// Quaternion of the rotation vector `phi_rad` (physics.md §1). Unit length to rounding.
///
/// Small angles use the series `cos(x/2) = 1 − x²/8 + x⁴/384 − x⁶/46080` and
/// `sin(x/2)/x = 1/2 − x²/48 + x⁴/3840 − x⁶/645120`, which is also the fast path of the
/// navigation update.
#[inline]
pub fn quat_from_rotvec(phi_rad: &Vec3) -> Quat {
    let x2 = phi_rad.norm_squared();
    let (c, s_over_x) = if x2 < SERIES_MAX_ANGLE2 {
        (
            1.0 - x2 * (1.0 / 8.0 - x2 * (1.0 / 384.0 - x2 * (1.0 / 46080.0))),
            0.5 - x2 * (1.0 / 48.0 - x2 * (1.0 / 3840.0 - x2 * (1.0 / 645_120.0))),
        )
    } else {
        let x = libm::sqrt(x2);
        (libm::cos(0.5 * x), libm::sin(0.5 * x) / x)
    };
    Quat::new(
        c,
        s_over_x * phi_rad.x,
        s_over_x * phi_rad.y,
        s_over_x * phi_rad.z,
    )
}

/// [`quat_from_rotvec`] for the tiny n-frame rotation of one update (|φ| ~ 1e-6 rad):
/// `[1 − |φ|²/8, φ/2·(1 − |φ|²/24)]`, whose first dropped terms (|φ|⁴/384) are below
/// 1e-26 for |φ| < 1e-4. Larger angles take the general path.
#[inline]
pub fn quat_from_small_rotvec(phi_rad: &Vec3) -> Quat {
    let x2 = phi_rad.norm_squared();
    if x2 < 1e-8 {
        // Multiplying by the rounded reciprocal (not dividing): a division costs as much as
        // a dozen products, and the term it scales is 1e-14 of the result.
        let s = 0.5 - x2 * (1.0 / 48.0);
        Quat::new(
            1.0 - x2 * 0.125,
            s * phi_rad.x,
            s * phi_rad.y,
            s * phi_rad.z,
        )
    } else {
        quat_from_rotvec(phi_rad)
    }
}

/// Rotation vector of a unit quaternion, the inverse of [`quat_from_rotvec`].
///
/// The result has |φ| ≤ π (the quaternion's sign is chosen so that w ≥ 0).
pub fn rotvec_from_quat(q: &Quat) -> Vec3 {
    let (w, v) = if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    };
    let s = v.norm();
    // |φ| = 2·atan2(|v|, w) is well conditioned for every angle.
    let angle = 2.0 * libm::atan2(s, w);
    if s < 1e-300 {
        // Series of angle/s = 2/w·(1 + s²/(3w²)…); s is negligible here.
        return v * (2.0 / w.max(f64::MIN_POSITIVE));
    }
    v * (angle / s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_and_closed_form_agree_at_the_switch() {
        // Both branches evaluated just around |φ| = 0.01 rad must agree to rounding.
        let below = Vec3::new(0.0099999, 0.0, 0.0);
        let q = quat_from_rotvec(&below);
        let x = below.norm();
        assert!((q.w - libm::cos(x / 2.0)).abs() < 1e-16);
        assert!((q.i - libm::sin(x / 2.0)).abs() < 1e-16);
    }

    #[test]
    fn small_rotation_matches_the_general_form() {
        for x in [1e-9, 3e-7, 5e-6, 9.9e-5, 2e-4] {
            let phi = Vec3::new(0.6, -0.8, 0.0) * x;
            assert!((quat_from_small_rotvec(&phi) - quat_from_rotvec(&phi)).norm() < 1e-17);
        }
    }

    #[test]
    fn round_trip_over_angles() {
        for k in 0..200 {
            let a = -3.1 + 6.2 * f64::from(k) / 199.0;
            let phi = Vec3::new(0.3, -0.5, 0.81).normalize() * a;
            let back = rotvec_from_quat(&quat_from_rotvec(&phi));
            // 1e-14 rad: a few ulps of π accumulated over norm, atan2 and the scaling.
            assert!(
                (back - phi).norm() < 1e-14,
                "angle {a}: {back:?} vs {phi:?}"
            );
        }
        let tiny = Vec3::new(1e-12, -2e-12, 3e-12);
        assert!((rotvec_from_quat(&quat_from_rotvec(&tiny)) - tiny).norm() < 1e-27);
    }
}
