//! Earth and transport rates in n (ENU), docs/physics.md §2:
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
/// Delegates to [`omega_en_n_with_inv`], the one definition, with the three reciprocals.
#[inline]
pub fn omega_en_n(sin_lat: f64, cos_lat: f64, rm_h_m: f64, rn_h_m: f64, v_n: &Vec3) -> Vec3 {
    omega_en_n_with_inv(sin_lat, 1.0 / cos_lat, 1.0 / rm_h_m, 1.0 / rn_h_m, v_n)
}

/// Transport rate in n (rad/s) from reciprocals the caller already holds: `sec_lat = 1/cosL`,
/// `inv_rm_h_per_m = 1/(R_M+h)`, `inv_rn_h_per_m = 1/(R_N+h)`. Multiplications only:
/// [`super::Earth::at`] calls it with the reciprocals it computes once for every use.
#[inline]
pub fn omega_en_n_with_inv(
    sin_lat: f64,
    sec_lat: f64,
    inv_rm_h_per_m: f64,
    inv_rn_h_per_m: f64,
    v_n: &Vec3,
) -> Vec3 {
    let ve_rn = v_n.x * inv_rn_h_per_m;
    Vec3::new(-v_n.y * inv_rm_h_per_m, ve_rn, ve_rn * sin_lat * sec_lat)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `|a − b| ≤ k·ε·|b|` per component.
    fn within_ulps(a: &Vec3, b: &Vec3, k: f64) -> bool {
        (0..3).all(|i| libm::fabs(a[i] - b[i]) <= k * f64::EPSILON * libm::fabs(b[i]))
    }

    #[test]
    fn earth_at_carries_omega_en_n() {
        // `Earth::at` (what the update uses) against `omega_en_n` and against the textbook
        // `[−v_N/(R_M+h), v_E/(R_N+h), v_E tanL/(R_N+h)]` with divisions and tan, from the
        // pole region to the equator, below and above sea level, every velocity sign.
        let mut n = 0;
        for i in 0..=60 {
            let lat = -1.5 + 3.0 * f64::from(i) / 60.0;
            let (s, c) = (libm::sin(lat), libm::cos(lat));
            for h in [-400.0, 0.0, 37.5, 8848.0, 2.0e4] {
                for v in [
                    Vec3::new(0.0, 0.0, 0.0),
                    Vec3::new(10.0, 0.0, 0.0),
                    Vec3::new(0.0, -7.5, 0.0),
                    Vec3::new(-3.3, 250.0, 1.0),
                    Vec3::new(1.2e-9, -4.0e-8, 0.0),
                ] {
                    let e = crate::earth::Earth::at(s, c, h, &v);
                    let w = omega_en_n(s, c, e.rm_h_m, e.rn_h_m, &v);
                    // The same definition: the same bits (1 ulp allowed, measured 0).
                    assert!(within_ulps(&e.omega_en_n, &w, 1.0), "{lat} {h} {v:?}");
                    let tan = libm::tan(lat);
                    let textbook = Vec3::new(-v.y / e.rm_h_m, v.x / e.rn_h_m, v.x * tan / e.rn_h_m);
                    // Reciprocals, sin·sec for tan: a few roundings.
                    assert!(
                        within_ulps(&e.omega_en_n, &textbook, 8.0),
                        "{lat} {h} {v:?}: {:?} vs {textbook:?}",
                        e.omega_en_n
                    );
                    n += 1;
                }
            }
        }
        assert_eq!(n, 61 * 5 * 5);
    }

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
