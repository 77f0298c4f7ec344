//! The navigation solution the loop returns.

use crate::attitude::{dcm_from_quat, euler_from_dcm, quat_from_rotvec, Euler};
use crate::strapdown::NavState;
use crate::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// Counters of the loop's recoveries since start.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SolutionStatus {
    /// Samples bridged by repetition over short sequence gaps.
    pub filled_samples: u32,
    /// Samples lost in gaps too long to bridge.
    pub lost_samples: u32,
    /// Samples refused (bad data, bad status, bad sequence).
    pub rejected_samples: u32,
    /// Updates refused because they would have diverged.
    pub refused_updates: u32,
}

impl SolutionStatus {
    /// True when the loop has had to recover from anything.
    pub fn is_degraded(&self) -> bool {
        *self != Self::default()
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
    /// Table axis U in b.
    pub table_axis_b: [f64; 3],
    /// Recovery counters.
    pub status: SolutionStatus,
}

impl Solution {
    /// `q_b^n = q_s^n ⊗ q_b^s`, with `C_b^s = R(U, −θ)` (docs/physics.md §1).
    pub fn q_bn(&self) -> Quat {
        let u = Vec3::from(self.table_axis_b);
        self.nav.quat() * quat_from_rotvec(&(u * -self.table_angle_rad))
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
