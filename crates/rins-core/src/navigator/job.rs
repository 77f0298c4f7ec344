//! What passes between the navigation side ([`super::Front`]) and the filter side
//! ([`super::FilterStage`]) at each filter epoch (docs/physics.md §10.6): a [`FilterJob`]
//! one way, a [`FilterOutcome`] back. Both are plain `Copy` data, so an RTOS can hand them
//! between tasks by value; the front keeps at most one job outstanding.

use crate::filter::{Correction, GeoPosition, Propagation, Update};
use crate::Vec3;

use super::NavigatorError;

/// One request to the filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterJob {
    /// Issued by the front in order; the outcome carries it back.
    pub id: u32,
    /// The correction of the previous outcome was applied to the loop: the filter takes it
    /// out of its error state before this job (`x ← 0` for the fed-back part).
    pub take_previous: bool,
    /// What to do.
    pub kind: JobKind,
}

/// The work of one [`FilterJob`].
// No allocator to box the step into, and the job is copied once per filter period: the
// size difference costs nothing that matters.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JobKind {
    /// (Re)start the filter from its priors (after the coarse solution) at the site.
    Start {
        /// Latitude (rad).
        lat_rad: f64,
        /// Height (m).
        height_m: f64,
    },
    /// Propagate over the step, then measure, then hand back the correction.
    Step {
        /// The step's input; `None` when no navigation update was accumulated.
        propagation: Option<Propagation>,
        /// The loop's velocity v^n (m/s) at the epoch.
        v_n_m_per_s: Vec3,
        /// The loop's position at the epoch.
        position: GeoPosition,
        /// The measurement at the epoch.
        measurement: Measurement,
        /// When the correction is to be fed back.
        feedback: Feedback,
        /// Attitude variance (rad², each axis) added by IMU gaps since the last step
        /// ([`crate::ins::GapReport`]); the filter adds it to its P after propagating.
        gap_attitude_var_rad2: f64,
    },
}

/// The measurement of a [`JobKind::Step`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Measurement {
    /// Propagation only (free navigation).
    None,
    /// The velocity is known (zero on a static base): `z = v̂ − v_ref`, σ per axis (m/s).
    Velocity {
        /// The reference velocity (m/s).
        v_ref_n_m_per_s: Vec3,
        /// σ per axis (m/s).
        sigma_m_per_s: f64,
    },
    /// The position is known (a quay, a fix): horizontal σ (m), also used for the height.
    Position {
        /// The reference position.
        fix: GeoPosition,
        /// σ (m).
        sigma_m: f64,
    },
}

/// When a step's correction goes back to the loop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Feedback {
    /// Every step (fine alignment).
    Always,
    /// When the measurement was accepted (a fix).
    IfAccepted,
    /// Never (free navigation: the error state stays zero).
    Never,
}

/// The filter's σ's from P after a job (for the report and the convergence test).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FilterSummary {
    /// σ of φ_E, φ_N, φ_U (rad).
    pub sigma_attitude_rad: [f64; 3],
    /// σ of the remaining drift per axis of s (rad/s).
    pub sigma_drift_s_rad_per_s: [f64; 3],
    /// σ of the remaining bias per axis of s (m/s²).
    pub sigma_bias_s_m_per_s2: [f64; 3],
}

/// What the filter did with one job.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterOutcome {
    /// The job's [`FilterJob::id`].
    pub id: u32,
    /// The result; on `Err` the filter is as the job found it, except that a propagation
    /// before a refused measurement stands (as in the inline [`super::Navigator`]).
    pub result: Result<StepResult, NavigatorError>,
}

/// A job done.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepResult {
    /// The filter propagated (a step with a non-empty interval).
    pub propagated: bool,
    /// The measurement's verdict, if there was one.
    pub update: Option<Update>,
    /// The estimated errors to feed back, when the job's [`Feedback`] asks for them.
    pub correction: Option<Correction>,
    /// σ's after the job.
    pub summary: FilterSummary,
}
