//! Earth model, WGS-84, docs/physics.md §2.
//!
//! [`Earth`] gathers everything the mechanisation needs at one point (radii, rates, gravity),
//! so the update evaluates it once, at the mid-interval.

mod gravity;
mod radii;
mod rates;
mod sincos;
mod wgs84;

pub use gravity::{gravity_with_inv_w, normal_gravity_m_per_s2, FREE_AIR_GRADIENT_PER_S2};
pub use radii::{radii_m, Radii};
pub use rates::{omega_en_n, omega_en_n_with_inv, omega_ie_n};
pub use sincos::{rotate_sin_cos, SinCos};
pub use wgs84::{WGS84_A_M, WGS84_E2, WGS84_F, WGS84_OMEGA_IE_RAD_PER_S};

use crate::Vec3;

/// Earth quantities at one position and velocity (docs/physics.md §2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Earth {
    /// sin L.
    pub sin_lat: f64,
    /// cos L.
    pub cos_lat: f64,
    /// Meridian radius of curvature plus height, `R_M + h` (m).
    pub rm_h_m: f64,
    /// Prime-vertical radius of curvature plus height, `R_N + h` (m).
    pub rn_h_m: f64,
    /// `1/(R_M + h)` (1/m): the update multiplies by it (three divisions serve six uses).
    pub inv_rm_h_per_m: f64,
    /// `1/((R_N + h)·cos L)` (1/m), the longitude rate per east metre.
    pub inv_rn_h_cos_per_m: f64,
    /// Earth rate in n, `ω_ie^n` (rad/s).
    pub omega_ie_n: Vec3,
    /// Transport rate in n, `ω_en^n` (rad/s).
    pub omega_en_n: Vec3,
    /// Gravity vector in n, `g^n = [0, 0, −g]` (m/s²).
    pub g_n: Vec3,
}

impl Earth {
    /// Evaluates the model at latitude (from its sine and cosine), height and velocity (ENU).
    #[inline]
    pub fn at(sin_lat: f64, cos_lat: f64, height_m: f64, v_n: &Vec3) -> Self {
        let inv_w = 1.0 / libm::sqrt(1.0 - WGS84_E2 * sin_lat * sin_lat);
        let radii = radii::radii_with_inv_w(inv_w);
        let rm_h_m = radii.meridian_m + height_m;
        let rn_h_m = radii.prime_vertical_m + height_m;
        let inv_rm_h_per_m = 1.0 / rm_h_m;
        let inv_rn_h_per_m = 1.0 / rn_h_m;
        let sec_lat = 1.0 / cos_lat;
        Self {
            sin_lat,
            cos_lat,
            rm_h_m,
            rn_h_m,
            inv_rm_h_per_m,
            inv_rn_h_cos_per_m: inv_rn_h_per_m * sec_lat,
            omega_ie_n: omega_ie_n(sin_lat, cos_lat),
            // ω_en^n (rates.rs), by multiplication with the reciprocals above.
            omega_en_n: omega_en_n_with_inv(sin_lat, sec_lat, inv_rm_h_per_m, inv_rn_h_per_m, v_n),
            g_n: Vec3::new(
                0.0,
                0.0,
                -gravity::gravity_with_inv_w(sin_lat, inv_w, height_m),
            ),
        }
    }

    /// `ω_in^n = ω_ie^n + ω_en^n`.
    #[inline]
    pub fn omega_in_n(&self) -> Vec3 {
        self.omega_ie_n + self.omega_en_n
    }
}
