//! Radii of curvature, docs/physics.md §2:
//! `R_M = a(1 − e²)/(1 − e² sin²L)^{3/2}`, `R_N = a/(1 − e² sin²L)^{1/2}`.

use super::{WGS84_A_M, WGS84_E2};

/// Meridian and prime-vertical radii of curvature (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radii {
    /// R_M, north–south.
    pub meridian_m: f64,
    /// R_N, east–west.
    pub prime_vertical_m: f64,
}

/// Radii of curvature at the latitude whose sine is `sin_lat`.
#[inline]
pub fn radii_m(sin_lat: f64) -> Radii {
    radii_with_inv_w(1.0 / libm::sqrt(1.0 - WGS84_E2 * sin_lat * sin_lat))
}

/// The radii from `inv_w = 1/sqrt(1 − e² sin²L)`: `R_N = a·inv_w`, `R_M = R_N(1 − e²)·inv_w²`.
#[inline]
pub(crate) fn radii_with_inv_w(inv_w: f64) -> Radii {
    let rn = WGS84_A_M * inv_w;
    Radii {
        meridian_m: rn * (1.0 - WGS84_E2) * inv_w * inv_w,
        prime_vertical_m: rn,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_values() {
        // Equator: R_N = a, R_M = a(1 − e²) = 6 335 439.327 293 m; pole: both a/sqrt(1 − e²)
        // = 6 399 593.625 759 m (NIMA TR8350.2 Table 3.1, polar radius of curvature).
        let eq = radii_m(0.0);
        assert!((eq.prime_vertical_m / WGS84_A_M - 1.0).abs() < 1e-15);
        assert!((eq.meridian_m / 6_335_439.327_292_82 - 1.0).abs() < 1e-9);
        let pole = radii_m(1.0);
        assert!((pole.meridian_m / 6_399_593.625_758_49 - 1.0).abs() < 1e-9);
        assert!((pole.prime_vertical_m / 6_399_593.625_758_49 - 1.0).abs() < 1e-9);
        // 45°: R_M = 6 367 381.816 m, R_N = 6 388 838.290 m (computed independently in
        // 50-digit arithmetic from a and f).
        let r45 = radii_m(core::f64::consts::FRAC_1_SQRT_2);
        assert!((r45.meridian_m / 6_367_381.815_619_8 - 1.0).abs() < 1e-9);
        assert!((r45.prime_vertical_m / 6_388_838.290_121_1 - 1.0).abs() < 1e-9);
    }
}
