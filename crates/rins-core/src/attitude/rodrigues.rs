//! Rodrigues' formula, docs/physics.md §1: `R(U, θ) = cosθ·I + (1 − cosθ)·U·Uᵀ + sinθ·[U×]`.

use crate::attitude::skew;
use crate::{Mat3, Vec3};

/// Rotation by `angle_rad` about the unit vector `axis` (active, right-handed).
///
/// With the table axis U and the encoder angle θ this is `C_s^b` (docs/physics.md §1).
#[inline]
pub fn rodrigues(axis: &Vec3, angle_rad: f64) -> Mat3 {
    let (s, c) = (libm::sin(angle_rad), libm::cos(angle_rad));
    Mat3::identity() * c + axis * axis.transpose() * (1.0 - c) + skew(axis) * s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::{dcm_from_quat, quat_from_rotvec};
    use core::f64::consts::FRAC_PI_2;

    #[test]
    fn quarter_turns_about_each_axis() {
        // +90° about z takes x to y; about x takes y to z; about y takes z to x.
        let cases = [
            (Vec3::z(), Vec3::x(), Vec3::y()),
            (Vec3::x(), Vec3::y(), Vec3::z()),
            (Vec3::y(), Vec3::z(), Vec3::x()),
        ];
        for (axis, from, to) in cases {
            assert!((rodrigues(&axis, FRAC_PI_2) * from - to).norm() < 1e-15);
        }
    }

    #[test]
    fn agrees_with_the_rotation_vector_quaternion() {
        let u = Vec3::new(-1.0, 0.0, 1.0).normalize();
        for k in 0..50 {
            let a = -6.0 + 0.25 * f64::from(k);
            let diff = rodrigues(&u, a) - dcm_from_quat(&quat_from_rotvec(&(u * a)));
            assert!(diff.norm() < 1e-14, "{a}");
        }
    }
}
