//! Earth and transport rates in n (ENU), physics.md §2:
//! `ω_ie^n = [0, ω_ie cosL, ω_ie sinL]`,
//! `ω_en^n = [−v_N/(R_M+h), v_E/(R_N+h), v_E tanL/(R_N+h)]`.

use super::WGS84_OMEGA_IE_RAD_PER_S;
use crate::Vec3;

/// Earth rate in n (rad/s).
#[inline]
pub fn omega_ie_n(sin_lat: f64, cos_lat: f64) -> Vec3 {
    Vec3::new(
        0.0,
        WGS84_OMEGA_IE_RAD_PER_S * cos_lat,
        WGS84_OMEGA_IE_RAD_PER_S * sin_lat,
    )
}

/// Transport rate in n (rad/s) for velocity `v_n` (ENU, m/s).
///
/// `v_E tanL/(R_N+h)` is written `v_E sinL/((R_N+h) cosL)`; the caller keeps |L| below 90°.
#[inline]
pub fn omega_en_n(sin_lat: f64, cos_lat: f64, rm_h_m: f64, rn_h_m: f64, v_n: &Vec3) -> Vec3 {
    let ve_rn = v_n.x / rn_h_m;
    Vec3::new(-v_n.y / rm_h_m, ve_rn, ve_rn * sin_lat / cos_lat)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn earth_rate_has_the_right_size_and_direction() {
        let (s, c) = (libm::sin(0.7), libm::cos(0.7));
        let w = omega_ie_n(s, c);
        assert!((w.norm() - WGS84_OMEGA_IE_RAD_PER_S).abs() < 1e-20);
        assert!(w.x == 0.0 && w.y > 0.0 && w.z > 0.0);
    }

    #[test]
    fn transport_rate_of_an_eastward_and_northward_motion() {
        // Moving north at v turns n about −east at v/(R_M+h); east about north and up.
        let w = omega_en_n(
            0.5,
            libm::sqrt(0.75),
            6.4e6,
            6.5e6,
            &Vec3::new(0.0, 10.0, 0.0),
        );
        assert!((w - Vec3::new(-10.0 / 6.4e6, 0.0, 0.0)).norm() < 1e-20);
        let w = omega_en_n(
            0.5,
            libm::sqrt(0.75),
            6.4e6,
            6.5e6,
            &Vec3::new(10.0, 0.0, 0.0),
        );
        let tan = 0.5 / libm::sqrt(0.75);
        assert!((w - Vec3::new(0.0, 10.0 / 6.5e6, 10.0 * tan / 6.5e6)).norm() < 1e-20);
    }
}
