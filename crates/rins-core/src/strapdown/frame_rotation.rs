//! Rotation of the navigation frame during an update, to second order (docs/physics.md §4).
//!
//! docs/physics.md writes `Δv_sf^n = [I − ½ζ×]·C_s^n(k−1)·Δv_sf^s` with ζ = ω_in^n·T. Expanding
//! `∫ C_{n(k−1)}^{n(t)} C_s^n(k−1) X(τ) dτ` (X the specific force in the interval-start s
//! frame) one order further adds
//! - `(1/6)·ζ × (ζ × Δv^n)`, and
//! - `−ω_in^n × C·∫(τ − T/2)·X dτ = −ζ × C·(T²/12)·Ẋ`, with Ẋ the slope of X, estimated from
//!   the first and the last sub-sample (the last rotated into the interval-start frame by the
//!   gyro increments before it; for N = 1, from the previous interval).
//!
//! Without them a static IMU sees a constant `T³ω_ie×(ω_ie×f)/12` bias (1.7e-12 m/s² at
//! 50 Hz), a 1.4e-9 m/s Schuler oscillation; with them the static run is exact to rounding.

use crate::{Mat3, Vec3};

/// `T²/12·Ẋ·T` (m/s): the slope term's velocity, in the interval-start s frame.
#[inline]
pub(crate) fn slope_term_s(
    dtheta_rad: &[Vec3],
    dvel_m_per_s: &[Vec3],
    dtheta_total: &Vec3,
    prev_dtheta_rad: &Vec3,
    prev_dvel_m_per_s: &Vec3,
) -> Vec3 {
    match (
        dvel_m_per_s.first(),
        dvel_m_per_s.split_last(),
        dtheta_rad.last(),
    ) {
        (Some(first), Some((last, head)), Some(theta_last)) if !head.is_empty() => {
            let theta_before_last = dtheta_total - theta_last;
            let last_in_start = last + theta_before_last.cross(last);
            // N²/(12(N − 1)) for N = 2 … 5, folded at compile time (no division per update).
            let scale = match dvel_m_per_s.len() {
                2 => 4.0 / 12.0,
                3 => 9.0 / 24.0,
                4 => 16.0 / 36.0,
                5 => 25.0 / 48.0,
                n => {
                    let n = n as f64;
                    n * n / (12.0 * (n - 1.0))
                }
            };
            (last_in_start - first) * scale
        }
        (Some(only), _, _) => {
            // N = 1: the previous sample, taken into this interval's start frame.
            let prev_in_start = prev_dvel_m_per_s - prev_dtheta_rad.cross(prev_dvel_m_per_s);
            (only - prev_in_start) * (1.0 / 12.0)
        }
        _ => Vec3::zeros(),
    }
}

/// `Δv_sf^n` from `Δv_sf^s` with the n-frame rotation to second order (module doc).
#[inline]
pub(crate) fn to_nav_frame(c_sn: &Mat3, dv_sf_s: &Vec3, slope_s: &Vec3, zeta_rad: &Vec3) -> Vec3 {
    let dv_n = c_sn * dv_sf_s;
    let zeta_x_dv = zeta_rad.cross(&dv_n);
    dv_n - zeta_x_dv * 0.5 + zeta_rad.cross(&zeta_x_dv) * (1.0 / 6.0)
        - zeta_rad.cross(&(c_sn * slope_s))
}
