//! Euler angles (output only), docs/physics.md §1: `C_b^n = Rz(ψ)·Rx(θp)·Ry(γ)` with n = ENU,
//! b = RFU; pitch θp about x, roll γ about y, yaw ψ about z (counter-clockwise from above).

use crate::Mat3;
use serde::{Deserialize, Serialize};

/// Pitch, roll and yaw of `C_b^n` in radians (docs/physics.md §1).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Euler {
    /// θp about x (right), in [−π/2, π/2].
    pub pitch_rad: f64,
    /// γ about y (forward), in (−π, π].
    pub roll_rad: f64,
    /// ψ about z (up), counter-clockwise seen from above, in (−π, π].
    pub yaw_rad: f64,
}

/// `C_b^n = Rz(ψ)·Rx(θp)·Ry(γ)`, written out.
pub fn dcm_from_euler(e: &Euler) -> Mat3 {
    let (sp, cp) = (libm::sin(e.pitch_rad), libm::cos(e.pitch_rad));
    let (sr, cr) = (libm::sin(e.roll_rad), libm::cos(e.roll_rad));
    let (sy, cy) = (libm::sin(e.yaw_rad), libm::cos(e.yaw_rad));
    dcm_from_sines([sp, cp], [sr, cr], [sy, cy])
}

/// [`dcm_from_euler`] from the angles' `[sin, cos]` (pitch, roll, yaw), for a caller that
/// has them already.
pub fn dcm_from_sines([sp, cp]: [f64; 2], [sr, cr]: [f64; 2], [sy, cy]: [f64; 2]) -> Mat3 {
    Mat3::new(
        cy * cr - sy * sp * sr,
        -sy * cp,
        cy * sr + sy * sp * cr,
        sy * cr + cy * sp * sr,
        cy * cp,
        sy * sr - cy * sp * cr,
        -cp * sr,
        sp,
        cp * cr,
    )
}

/// Euler angles of `C_b^n`, the inverse of [`dcm_from_euler`] away from pitch = ±90°.
///
/// At the pitch singularity roll is set to 0 and yaw carries the whole rotation about z.
pub fn euler_from_dcm(c: &Mat3) -> Euler {
    let pitch_rad = libm::asin(c.m32.clamp(-1.0, 1.0));
    if libm::fabs(c.m32) <= 0.999_999_999_999 {
        Euler {
            pitch_rad,
            roll_rad: libm::atan2(-c.m31, c.m33),
            yaw_rad: libm::atan2(-c.m12, c.m22),
        }
    } else {
        Euler {
            pitch_rad,
            roll_rad: 0.0,
            yaw_rad: libm::atan2(c.m21, c.m11),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::rodrigues;
    use crate::Vec3;
    use core::f64::consts::FRAC_PI_2;

    fn deg(e: [f64; 3]) -> Euler {
        let r = core::f64::consts::PI / 180.0;
        Euler {
            pitch_rad: e[0] * r,
            roll_rad: e[1] * r,
            yaw_rad: e[2] * r,
        }
    }

    #[test]
    fn ninety_degrees_about_each_axis() {
        // Yaw +90°: forward (y_b) points west (−x_n), counter-clockwise from above.
        let c = dcm_from_euler(&deg([0.0, 0.0, 90.0]));
        assert!((c * Vec3::y() - (-Vec3::x())).norm() < 1e-15);
        // Pitch +90°: nose up, forward points up.
        let c = dcm_from_euler(&deg([90.0, 0.0, 0.0]));
        assert!((c * Vec3::y() - Vec3::z()).norm() < 1e-15);
        // Roll +90° about forward: the right wing (x_b) points down.
        let c = dcm_from_euler(&deg([0.0, 90.0, 0.0]));
        assert!((c * Vec3::x() - (-Vec3::z())).norm() < 1e-15);
        // Each single angle is Rodrigues about its own axis.
        for (e, axis) in [
            (deg([90.0, 0.0, 0.0]), Vec3::x()),
            (deg([0.0, 90.0, 0.0]), Vec3::y()),
            (deg([0.0, 0.0, 90.0]), Vec3::z()),
        ] {
            assert!((dcm_from_euler(&e) - rodrigues(&axis, FRAC_PI_2)).norm() < 1e-15);
        }
    }

    #[test]
    fn round_trip_over_a_grid() {
        for p in [-80.0, -30.0, 0.0, 10.0, 89.0] {
            for r in [-179.0, -90.0, 0.0, 45.0, 179.0] {
                for y in [-179.0, -45.0, 0.0, 120.0, 180.0] {
                    let e = deg([p, r, y]);
                    let b = euler_from_dcm(&dcm_from_euler(&e));
                    let d = |a: f64, b: f64| {
                        libm::fabs(libm::remainder(a - b, 2.0 * core::f64::consts::PI))
                    };
                    // 1e-12 rad: asin loses digits as pitch nears 90° (≈ ε/cos θp).
                    assert!(d(b.pitch_rad, e.pitch_rad) < 1e-12, "{p} {r} {y}");
                    assert!(d(b.roll_rad, e.roll_rad) < 1e-12, "{p} {r} {y}");
                    assert!(d(b.yaw_rad, e.yaw_rad) < 1e-12, "{p} {r} {y}");
                }
            }
        }
    }

    #[test]
    fn gimbal_lock_keeps_the_rotation() {
        let e = deg([90.0, 30.0, 20.0]);
        let c = dcm_from_euler(&e);
        let back = dcm_from_euler(&euler_from_dcm(&c));
        assert!((back - c).norm() < 1e-7);
    }
}
