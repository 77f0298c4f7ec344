//! Direction cosine matrices and their link to quaternions, docs/physics.md §1.

use crate::{Mat3, Quat, Vec3};

/// Skew-symmetric matrix `[v×]`, so that `[v×]·w = v × w`.
#[inline]
pub fn skew(v: &Vec3) -> Mat3 {
    Mat3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// DCM `C_a^b` of the unit quaternion `q_a^b`.
#[inline]
pub fn dcm_from_quat(q: &Quat) -> Mat3 {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let (xx, yy, zz) = (x * x, y * y, z * z);
    let (xy, xz, yz) = (x * y, x * z, y * z);
    let (wx, wy, wz) = (w * x, w * y, w * z);
    Mat3::new(
        1.0 - 2.0 * (yy + zz),
        2.0 * (xy - wz),
        2.0 * (xz + wy),
        2.0 * (xy + wz),
        1.0 - 2.0 * (xx + zz),
        2.0 * (yz - wx),
        2.0 * (xz - wy),
        2.0 * (yz + wx),
        1.0 - 2.0 * (xx + yy),
    )
}

/// Unit quaternion (w ≥ 0) of an orthonormal DCM, by Shepperd's method: the largest of the
/// four diagonal combinations is used as pivot, so no branch divides by a small number.
pub fn quat_from_dcm(c: &Mat3) -> Quat {
    let (m00, m11, m22) = (c.m11, c.m22, c.m33);
    let tr = m00 + m11 + m22;
    let q = if tr >= m00 && tr >= m11 && tr >= m22 {
        let s = 2.0 * libm::sqrt(1.0 + tr);
        Quat::new(
            0.25 * s,
            (c.m32 - c.m23) / s,
            (c.m13 - c.m31) / s,
            (c.m21 - c.m12) / s,
        )
    } else if m00 >= m11 && m00 >= m22 {
        let s = 2.0 * libm::sqrt(1.0 + m00 - m11 - m22);
        Quat::new(
            (c.m32 - c.m23) / s,
            0.25 * s,
            (c.m12 + c.m21) / s,
            (c.m13 + c.m31) / s,
        )
    } else if m11 >= m22 {
        let s = 2.0 * libm::sqrt(1.0 + m11 - m00 - m22);
        Quat::new(
            (c.m13 - c.m31) / s,
            (c.m12 + c.m21) / s,
            0.25 * s,
            (c.m23 + c.m32) / s,
        )
    } else {
        let s = 2.0 * libm::sqrt(1.0 + m22 - m00 - m11);
        Quat::new(
            (c.m21 - c.m12) / s,
            (c.m13 + c.m31) / s,
            (c.m23 + c.m32) / s,
            0.25 * s,
        )
    };
    let q = if q.w < 0.0 { -q } else { q };
    q / q.norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::quat_from_rotvec;

    #[test]
    fn skew_is_the_cross_product() {
        let (a, b) = (Vec3::new(1.0, -2.0, 0.5), Vec3::new(0.3, 0.7, -4.0));
        assert!((skew(&a) * b - a.cross(&b)).norm() < 1e-15);
    }

    #[test]
    fn quat_dcm_round_trip_through_every_shepperd_branch() {
        // Rotations near 0 and by ~π about each axis hit each of the four pivots.
        let axes = [
            Vec3::new(0.1, 0.2, 0.3),
            Vec3::new(3.1, 0.1, 0.0),
            Vec3::new(0.05, 3.1, 0.1),
            Vec3::new(0.0, 0.1, 3.12),
            Vec3::new(-1.0, 2.0, -0.5),
        ];
        for phi in axes {
            let q = quat_from_rotvec(&phi);
            let q = if q.w < 0.0 { -q } else { q };
            let back = quat_from_dcm(&dcm_from_quat(&q));
            // 1e-15: a few rounding steps in the products and one square root.
            assert!((back - q).norm() < 1e-15, "{phi:?}");
            let c = dcm_from_quat(&q);
            // Orthonormal to a few ulps (Frobenius norm of 9 entries).
            assert!((c * c.transpose() - Mat3::identity()).norm() < 1e-14);
        }
    }

    #[test]
    fn dcm_matches_quaternion_rotation() {
        let q = quat_from_rotvec(&Vec3::new(0.4, -0.2, 1.1));
        let v = Vec3::new(1.0, 2.0, 3.0);
        let rotated = (q * Quat::from_imag(v) * q.conjugate()).imag();
        assert!((dcm_from_quat(&q) * v - rotated).norm() < 1e-14);
    }
}
