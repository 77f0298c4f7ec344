//! Scale-factor and misalignment terms driven by the table rate (docs/physics.md §6).
//!
//! The table rate θ̇U reaches the gyros, so a scale-factor error δK (diagonal) or a
//! misalignment E (together M = δK + E, in s) adds `M·U·θ̇` in s, `C_s^b·M·U·θ̇` in b.

use crate::{Mat3, Vec3};

/// Continuous rotation at `rate_rad_per_s`: the constant b-frame drift `U(UᵀMU)·θ̇` (rad/s)
/// left by the gyro error matrix `m_s` (docs/physics.md §6).
pub fn scale_factor_drift_b(axis: &Vec3, m_s: &Mat3, rate_rad_per_s: f64) -> Vec3 {
    axis * (axis.dot(&(m_s * axis)) * rate_rad_per_s)
}

/// First-order b-frame attitude error from `M·U·θ̇` after the table has turned from 0 to
/// `theta_rad` along any path: `∫₀^θ R(U, θ') dθ' · M U`, with
/// `∫₀^θ R dθ' = sin θ·I + (θ − sin θ)·UUᵀ + (1 − cos θ)·[U×]`.
///
/// It depends on the present angle only. Reversing between 0 and 2π keeps it bounded
/// (for δK = k·I it is exactly k·θ·U, so |δφ| ≤ 2πk); continuous rotation makes it grow
/// as k·θ̇·t along U.
pub fn scale_factor_attitude_b(axis: &Vec3, m_s: &Mat3, theta_rad: f64) -> Vec3 {
    let (s, c) = (libm::sin(theta_rad), libm::cos(theta_rad));
    let uut = axis * axis.transpose();
    let integral =
        Mat3::identity() * s + uut * (theta_rad - s) + crate::attitude::skew(axis) * (1.0 - c);
    integral * (m_s * axis)
}
