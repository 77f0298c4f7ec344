//! Normal gravity, docs/physics.md §2: Somigliana's closed form on the ellipsoid,
//! `g0(L) = 9.7803253359·(1 + 0.00193185265241 sin²L)/sqrt(1 − e² sin²L)`, with the
//! free-air height correction.

use super::WGS84_E2;

/// Normal gravity at the equator γ_e (m/s², WGS-84).
const GAMMA_E_M_PER_S2: f64 = 9.780_325_335_9;
/// Somigliana's constant k = (b·γ_p)/(a·γ_e) − 1.
const SOMIGLIANA_K: f64 = 0.001_931_852_652_41;
/// Free-air gradient of gravity with height, dg/dh (1/s², i.e. m/s² per m).
pub const FREE_AIR_GRADIENT_PER_S2: f64 = -3.086e-6;

/// Magnitude of normal gravity (m/s²) at the latitude whose sine is `sin_lat` and
/// ellipsoidal height `height_m`. The free-air term is the first-order height series,
/// good to 1e-7 relative below 10 km.
#[inline]
pub fn normal_gravity_m_per_s2(sin_lat: f64, height_m: f64) -> f64 {
    let inv_w = 1.0 / libm::sqrt(1.0 - WGS84_E2 * sin_lat * sin_lat);
    gravity_with_inv_w(sin_lat, inv_w, height_m)
}

/// Somigliana with `inv_w = 1/sqrt(1 − e² sin²L)` already known (it is shared with the
/// radii of curvature, so the update takes one square root for both).
#[inline]
pub fn gravity_with_inv_w(sin_lat: f64, inv_w: f64, height_m: f64) -> f64 {
    GAMMA_E_M_PER_S2 * (1.0 + SOMIGLIANA_K * sin_lat * sin_lat) * inv_w
        + FREE_AIR_GRADIENT_PER_S2 * height_m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_values_at_equator_and_pole() {
        // NIMA TR8350.2 Table 3.4: γ_e = 9.7803253359, γ_p = 9.8321849378 m/s².
        assert!((normal_gravity_m_per_s2(0.0, 0.0) / 9.780_325_335_9 - 1.0).abs() < 1e-9);
        assert!((normal_gravity_m_per_s2(1.0, 0.0) / 9.832_184_937_8 - 1.0).abs() < 1e-9);
        // 45°: 9.806 197 769 m/s² (Somigliana in 50-digit arithmetic).
        let g45 = normal_gravity_m_per_s2(core::f64::consts::FRAC_1_SQRT_2, 0.0);
        assert!((g45 / 9.806_197_769_37 - 1.0).abs() < 1e-9);
    }

    #[test]
    fn gravity_decreases_with_height() {
        let d = normal_gravity_m_per_s2(0.5, 1000.0) - normal_gravity_m_per_s2(0.5, 0.0);
        assert!((d - (-3.086e-3)).abs() < 1e-12);
    }
}
