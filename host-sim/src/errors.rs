//! Navigation errors, computed − true (docs/physics.md §1).

use rins_core::attitude::{dcm_from_euler, quat_from_dcm, Euler};
use rins_core::earth::radii_m;
use rins_core::ins::Solution;

/// Radians to arc minutes.
pub const RAD_TO_ARCMIN: f64 = 180.0 * 60.0 / core::f64::consts::PI;
/// Radians to arc seconds.
pub const RAD_TO_ARCSEC: f64 = RAD_TO_ARCMIN * 60.0;

/// Errors of one solution against the truth.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct NavError {
    /// Time (s).
    pub t_s: f64,
    /// δL (arcmin).
    pub dlat_arcmin: f64,
    /// δλ (arcmin).
    pub dlon_arcmin: f64,
    /// Horizontal position error `sqrt((δL·R_M)² + (δλ·R_N·cosL)²)` (m).
    pub dpos_m: f64,
    /// Velocity error, ENU (m/s).
    pub dv_enu_m_per_s: [f64; 3],
    /// Body attitude error angle, `|rotvec(q_true* ⊗ q_nav)|` (arcsec).
    pub attitude_arcsec: f64,
}

/// A static truth: position and body attitude, with what the error needs precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticTruth {
    lat_rad: f64,
    lon_rad: f64,
    q_bn: rins_core::Quat,
    rm_m: f64,
    rn_cos_m: f64,
}

impl StaticTruth {
    /// The truth at `lat_rad`, `lon_rad` with body attitude `att`.
    pub fn new(lat_rad: f64, lon_rad: f64, att: &Euler) -> Self {
        let r = radii_m(lat_rad.sin());
        Self {
            lat_rad,
            lon_rad,
            q_bn: quat_from_dcm(&dcm_from_euler(att)),
            rm_m: r.meridian_m,
            rn_cos_m: r.prime_vertical_m * lat_rad.cos(),
        }
    }

    /// Errors of `sol` against this truth (computed − true).
    pub fn error(&self, sol: &Solution) -> NavError {
        let dlat = sol.nav.lat_rad - self.lat_rad;
        let dlon = rem_pi(sol.nav.lon_rad - self.lon_rad);
        let dq = self.q_bn.conjugate() * sol.q_bn();
        let angle = 2.0 * dq.imag().norm().atan2(dq.w.abs());
        NavError {
            t_s: sol.time_s,
            dlat_arcmin: dlat * RAD_TO_ARCMIN,
            dlon_arcmin: dlon * RAD_TO_ARCMIN,
            dpos_m: (dlat * self.rm_m).hypot(dlon * self.rn_cos_m),
            dv_enu_m_per_s: sol.nav.v_n_m_per_s,
            attitude_arcsec: angle * RAD_TO_ARCSEC,
        }
    }
}

fn rem_pi(x: f64) -> f64 {
    let two_pi = 2.0 * core::f64::consts::PI;
    x - two_pi * (x / two_pi).round()
}
