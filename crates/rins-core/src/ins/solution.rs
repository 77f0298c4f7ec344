//! The navigation solution the loop returns.

use crate::attitude::{dcm_from_quat, euler_from_dcm, quat_from_rotvec, Euler};
use crate::strapdown::NavState;
use crate::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// Counters of the loop's recoveries since start.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SolutionStatus {
    /// Samples bridged over short sequence gaps (rebuilt from both sides, docs/physics.md
    /// §4.10).
    pub filled_samples: u32,
    /// Samples lost in gaps too long to bridge.
    pub lost_samples: u32,
    /// Samples refused (bad data, bad status, bad sequence), and those withdrawn.
    pub rejected_samples: u32,
    /// Samples accepted after a gap and then withdrawn, because a later one was numbered
    /// inside that gap or as it with other data (a stray number, an early delivery): their
    /// place in time was unknown, so their slots were bridged instead. Counted in
    /// `rejected_samples` too.
    pub withdrawn_samples: u32,
    /// Updates refused because they would have diverged.
    pub refused_updates: u32,
}

impl SolutionStatus {
    /// True when the loop has had to recover from anything.
    pub fn is_degraded(&self) -> bool {
        *self != Self::default()
    }
}

/// The last gap in the IMU stream and the attitude uncertainty the gaps added.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct GapReport {
    /// Sample periods of the last gap, bridged or lost (0: none yet).
    pub periods: u32,
    /// True when it was bridged (rebuilt from both sides), false when its periods were lost
    /// (the body held, the table turned by the encoder).
    pub bridged: bool,
    /// The loop's clock once the samples after it were integrated (s).
    pub end_s: f64,
    /// The attitude uncertainty it added (rad): for a bridge the difference between the fit
    /// and the fit without its oldest sample, for a lost span the trapezoid estimate of the
    /// body's rotation that the hold left out (docs/physics.md §4.9–§4.10).
    pub attitude_sigma_rad: f64,
    /// The sum of the squares of those estimates since start (rad²): what a filter adds to
    /// each axis of its attitude covariance.
    pub attitude_var_rad2: f64,
}

impl GapReport {
    /// Records a gap of `periods`.
    pub(crate) fn note(&mut self, periods: u32, bridged: bool, end_s: f64, sigma_rad: f64) {
        *self = Self {
            periods,
            bridged,
            end_s,
            attitude_sigma_rad: sigma_rad,
            attitude_var_rad2: self.attitude_var_rad2 + sigma_rad * sigma_rad,
        };
    }
}

/// State at the end of an update. Attitudes in Euler form are computed on demand, keeping
/// the trigonometry off the update's hot path.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Solution {
    /// Time since start at the last update (s): the instant `nav` is of.
    pub time_s: f64,
    /// Updates run.
    pub updates: u64,
    /// Sensor-frame navigation state.
    pub nav: NavState,
    /// Table angle θ at the update (rad).
    pub table_angle_rad: f64,
    /// Table axis U in b (the inner axis, in the outer gimbal frame, on two axes).
    pub table_axis_b: [f64; 3],
    /// Outer gimbal angle α at the update (rad; 0 for one axis).
    #[serde(default)]
    pub outer_angle_rad: f64,
    /// Outer axis `U_o` in b of a two-axis table (`None` for one axis).
    #[serde(default)]
    pub outer_axis_b: Option<[f64; 3]>,
    /// Recovery counters.
    pub status: SolutionStatus,
    /// The last gap and the attitude uncertainty added by gaps.
    pub gap: GapReport,
}

impl Solution {
    /// `q_b^n = q_s^n ⊗ q_b^s`, with `C_b^s = R(U, −θ)` (docs/physics.md §1), or `R(U_i,
    /// −β)·R(U_o, −α)` on two axes ((6.14)).
    pub fn q_bn(&self) -> Quat {
        let u = Vec3::from(self.table_axis_b);
        let q = self.nav.quat() * quat_from_rotvec(&(u * -self.table_angle_rad));
        match self.outer_axis_b {
            None => q,
            Some(a) => q * quat_from_rotvec(&(Vec3::from(a) * -self.outer_angle_rad)),
        }
    }

    /// Body attitude (pitch, roll, yaw of `C_b^n`).
    pub fn attitude_b(&self) -> Euler {
        euler_from_dcm(&dcm_from_quat(&self.q_bn()))
    }

    /// Sensor-frame attitude (Euler angles of `C_s^n`).
    pub fn attitude_s(&self) -> Euler {
        euler_from_dcm(&dcm_from_quat(&self.nav.quat()))
    }
}
