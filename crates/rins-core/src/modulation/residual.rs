//! The constant (unmodulated) residual of each sensor error for an axis and a schedule
//! (issue 3 §4): the numbers `rins-sim design-axis` tabulates.

use super::average::CycleAverage;
use crate::turntable::{Profile, Schedule};
use crate::{Mat3, Vec3};

/// Constant sensor errors, all in s (rad/s, m/s², dimensionless).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorErrors {
    /// Gyro drift ε (rad/s).
    pub drift_s: Vec3,
    /// Accelerometer bias ∇ (m/s²).
    pub bias_s: Vec3,
    /// Gyro error matrix M = δK + E: scale factor on the diagonal, misalignment off it.
    pub gyro_matrix_s: Mat3,
}

/// The cycle-averaged residuals in b.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residuals {
    /// `⟨C_s^b⟩·ε` (rad/s).
    pub drift_b: Vec3,
    /// `⟨C_s^b⟩·∇` (m/s²).
    pub bias_b: Vec3,
    /// `⟨θ̇ C_s^b⟩·M·U` (rad/s): the rate-driven drift of scale factor and misalignment.
    pub rate_drift_b: Vec3,
    /// The averages they come from.
    pub average: CycleAverage,
}

impl Residuals {
    /// Residuals of `errors` under `schedule` (one cycle of its profile).
    pub fn of(schedule: &Schedule, errors: &SensorErrors) -> Self {
        let axis = schedule.axis_b();
        let average = CycleAverage::of(&Profile::new(schedule));
        let c = average.c_sb_mean(&axis);
        Self {
            drift_b: c * errors.drift_s,
            bias_b: c * errors.bias_s,
            rate_drift_b: average.rate_c_sb_mean(&axis) * (errors.gyro_matrix_s * axis),
            average,
        }
    }
}
