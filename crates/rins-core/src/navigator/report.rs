//! What the [`super::Navigator`] reports: its mode, each step's outcome, the alignment
//! quality from P and the sensor estimates.

use crate::align::AlignError;
use crate::attitude::Euler;
use crate::filter::FilterError;
use crate::ins::InsError;

/// The navigator's mode (CoarseAlign → FineAlign → Navigate).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Mode {
    /// Collecting data for the coarse solution (docs/physics.md §9); the `Ins` state is
    /// ignored (its position and velocity are held at the known values).
    CoarseAlign,
    /// The filter runs with zero-velocity or known-position updates (§10).
    FineAlign,
    /// Free navigation; the filter keeps propagating and takes optional position fixes.
    Navigate,
}

/// The outcome of one [`super::Navigator::feed`] (or of a [`super::Front::feed`] and
/// [`super::Front::apply`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavigatorStep {
    /// The mode after this sample.
    pub mode: Mode,
    /// A navigation update ran.
    pub nav_updated: bool,
    /// A filter step (propagation, measurement, feedback) ran.
    pub filter_stepped: bool,
    /// The mode changed on this sample (to `mode`).
    pub transition: bool,
}

/// Measurement counters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Counters {
    /// Zero-velocity updates applied.
    pub zero_velocity_accepted: u32,
    /// Zero-velocity updates refused by the χ² gate.
    pub zero_velocity_rejected: u32,
    /// Position updates (quay position or fixes) applied.
    pub position_accepted: u32,
    /// Position updates refused by the χ² gate.
    pub position_rejected: u32,
    /// Filter propagation steps.
    pub filter_steps: u32,
    /// Coarse solutions refused (the span restarts).
    pub coarse_refused: u32,
    /// Filter epochs that found the previous job still outstanding (the step was
    /// lengthened until the filter was free).
    pub filter_lagged: u32,
}

/// A snapshot of the navigator.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NavigatorReport {
    /// Mode.
    pub mode: Mode,
    /// Time since power-on (s).
    pub time_s: f64,
    /// Body attitude (docs/physics.md §1).
    pub attitude_b: Euler,
    /// σ of the level misalignments φ_E, φ_N from P (rad); `None` before the filter runs.
    pub sigma_level_rad: Option<[f64; 2]>,
    /// σ of the heading misalignment φ_U from P (rad).
    pub sigma_heading_rad: Option<f64>,
    /// The gyro drift estimate ε̂ in s (rad/s), as applied to the samples.
    pub drift_s_rad_per_s: [f64; 3],
    /// The accelerometer bias estimate ∇̂ in s (m/s²), as applied.
    pub bias_s_m_per_s2: [f64; 3],
    /// σ of the remaining drift per axis of s (rad/s).
    pub sigma_drift_s_rad_per_s: Option<[f64; 3]>,
    /// σ of the remaining bias per axis of s (m/s²).
    pub sigma_bias_s_m_per_s2: Option<[f64; 3]>,
    /// Measurement counters.
    pub counters: Counters,
}

/// Why a navigator call was refused.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NavigatorError {
    /// The loop refused the sample (nothing was used).
    Ins(InsError),
    /// The coarse solution was refused; the coarse span restarts from this sample.
    Align(AlignError),
    /// The filter refused a step or a measurement.
    Filter(FilterError),
    /// A position fix before the filter runs (coarse alignment).
    FilterNotRunning,
    /// A position fix while the filter is busy with a job: offer it again after the
    /// outcome is applied.
    FilterBusy,
    /// A filter outcome that answers no outstanding job (e.g. applied twice).
    UnexpectedOutcome,
}

impl NavigatorError {
    /// The variant's name; a refused sample's is the loop's own ([`InsError::kind`]).
    pub const fn kind(&self) -> &'static str {
        match self {
            Self::Ins(e) => e.kind(),
            Self::Align(_) => "Align",
            Self::Filter(_) => "Filter",
            Self::FilterNotRunning => "FilterNotRunning",
            Self::FilterBusy => "FilterBusy",
            Self::UnexpectedOutcome => "UnexpectedOutcome",
        }
    }
}
