//! Shared helpers of the rins host-in-the-loop and long physics campaigns.
//!
//! The campaigns live in `tests/tests/`; they run optimised (`[profile.test] opt-level = 3`).
#![forbid(unsafe_code)]

use rins_sim::run::Row;

/// Largest body attitude error (pitch, roll or yaw, arcsec) over the rows of a run.
pub fn max_body_attitude_arcsec(rows: &[Row]) -> f64 {
    rows.iter()
        .map(|r| {
            r.dpitch_arcsec
                .abs()
                .max(r.droll_arcsec.abs())
                .max(r.dyaw_arcsec.abs())
        })
        .fold(0.0, f64::max)
}
