//! Rotation vector ↔ quaternion, docs/physics.md §1: `q(φ) = [cos(|φ|/2), φ/|φ|·sin(|φ|/2)]`.

use crate::{Quat, Vec3};

/// Below this |φ|² the Taylor series is exact to f64 rounding (its first dropped term is
/// |φ|⁸/10⁷ ≈ 1e-23 at the bound), and it avoids the 0/0 of the closed form.
const SERIES_MAX_ANGLE2: f64 = 1e-4;

/// Quaternion of the rotation vector `phi_rad` (docs/physics.md §1). Unit length to rounding.
///
/// Small angles use the series `cos(x/2) = 1 − x²/8 + x⁴/384 − x⁶/46080` and
/// `sin(x/2)/x = 1/2 − x²/48 + x⁴/3840 − x⁶/645120`, which is also the fast path of the
/// navigation update.
#[inline]
pub fn quat_from_rotvec(phi_rad: &Vec3) -> Quat {
    let x2 = phi_rad.norm_squared();
    let (c, s_over_x) = if x2 < SERIES_MAX_ANGLE2 {
        half_angle_series(x2)
    } else {
        half_angle_closed_form(x2)
    };
    Quat::new(
        c,
        s_over_x * phi_rad.x,
        s_over_x * phi_rad.y,
        s_over_x * phi_rad.z,
    )
}

/// `(cos(x/2), sin(x/2)/x)` from `x2 = x²` by the series (the branch below
/// [`SERIES_MAX_ANGLE2`]).
#[inline(always)]
fn half_angle_series(x2: f64) -> (f64, f64) {
    (
        1.0 - x2 * (1.0 / 8.0 - x2 * (1.0 / 384.0 - x2 * (1.0 / 46080.0))),
        0.5 - x2 * (1.0 / 48.0 - x2 * (1.0 / 3840.0 - x2 * (1.0 / 645_120.0))),
    )
}

/// `(cos(x/2), sin(x/2)/x)` from `x2 = x²` in closed form (the branch from
/// [`SERIES_MAX_ANGLE2`] on; 0/0 at x = 0).
#[inline(always)]
fn half_angle_closed_form(x2: f64) -> (f64, f64) {
    let x = libm::sqrt(x2);
    (libm::cos(0.5 * x), libm::sin(0.5 * x) / x)
}

/// [`quat_from_rotvec`] for the tiny n-frame rotation of one update (|φ| ~ 1e-6 rad):
/// `[1 − |φ|²/8, φ/2·(1 − |φ|²/24)]`, whose first dropped term |φ|⁴/384 is 2.6e-19 at the
/// switch-over |φ| = 1e-4 and 2.6e-27 at an update's 1e-6 rad. Larger angles take the
/// general path.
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
        // Both branches at the same |φ|² over 0.25…4 × the switch-over |φ|² = 1e-4
        // (|φ| = 0.005…0.02 rad), and through the switch itself: they agree to 1 ulp of
        // cos(x/2) ≈ 1 and sin(x/2)/x ≈ 1/2 (measured: within 1 ulp, and half an ulp fails;
        // the series' first dropped terms are below 1e-21 here, libm's sin and cos are
        // within an ulp, the division rounds once).
        let ulp = |v: f64| f64::EPSILON * libm::fabs(v);
        let check = |x2: f64| {
            let (c_s, r_s) = half_angle_series(x2);
            let (c_c, r_c) = half_angle_closed_form(x2);
            assert!(
                libm::fabs(c_s - c_c) <= 1.0 * ulp(c_c),
                "cos: |φ|² {x2:e}: series {c_s:e}, closed form {c_c:e}"
            );
            assert!(
                libm::fabs(r_s - r_c) <= 1.0 * ulp(r_c),
                "sin/x: |φ|² {x2:e}: series {r_s:e}, closed form {r_c:e}"
            );
        };
        for k in 0..=1000 {
            check(SERIES_MAX_ANGLE2 * libm::pow(16.0, f64::from(k) / 1000.0) / 4.0);
        }
        // The ulps either side of the switch, and the switch.
        let mut below = SERIES_MAX_ANGLE2;
        let mut above = SERIES_MAX_ANGLE2;
        for _ in 0..64 {
            below = f64::from_bits(below.to_bits() - 1);
            above = f64::from_bits(above.to_bits() + 1);
            check(below);
            check(above);
        }
        check(SERIES_MAX_ANGLE2);
        // quat_from_rotvec takes the series just below the switch and the closed form from
        // it on: each side is the branch's value, bit for bit.
        let along = |x2: f64| Vec3::new(libm::sqrt(x2), 0.0, 0.0);
        for (x2, series) in [(0.999_999e-4, true), (1e-4, false), (1.000_001e-4, false)] {
            let phi = along(x2);
            let n2 = phi.norm_squared();
            assert_eq!(n2 < SERIES_MAX_ANGLE2, series, "{x2:e}");
            let (c, r) = if series {
                half_angle_series(n2)
            } else {
                half_angle_closed_form(n2)
            };
            let q = quat_from_rotvec(&phi);
            assert_eq!((q.w, q.i), (c, r * phi.x), "{x2:e}");
        }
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
