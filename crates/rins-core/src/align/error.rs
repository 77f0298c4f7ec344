//! Typed refusals of the coarse aligners (docs/physics.md §9).

use serde::{Deserialize, Serialize};

/// Which input of an aligner a problem is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum AlignField {
    /// The latitude given to the constructor.
    Latitude,
    /// The height given to the constructor.
    Height,
    /// The table axis U (must be a unit vector within 1e-6).
    TableAxis,
    /// A gyro increment Δθ_s.
    Dtheta,
    /// An accelerometer increment Δv_s.
    Dvel,
    /// The sample period.
    Period,
    /// An encoder angle (of the inner gimbal on a two-axis table).
    TableAngle,
    /// The outer axis of a two-axis table (a unit vector within 1e-6, at least 1e-3 rad
    /// from the inner one).
    OuterAxis,
    /// An outer encoder angle.
    OuterAngle,
    /// The first integration instant t1 of the inertial-frame method.
    FirstInstant,
    /// A threshold of [`super::AlignLimits`].
    Limits,
}

/// Why an aligner refused a sample or a solution. On `Err` nothing changed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum AlignError {
    /// A NaN or an infinity.
    NonFinite {
        /// Where.
        field: AlignField,
    },
    /// |latitude| beyond 89.9° (the ENU frame and the double vector are singular at the pole).
    Latitude {
        /// The latitude given (rad).
        lat_rad: f64,
    },
    /// Another constructor argument out of its documented range.
    OutOfRange {
        /// Which.
        field: AlignField,
    },
    /// A sample period that is zero, negative or longer than 1 s.
    BadPeriod {
        /// The period given (s).
        dt_s: f64,
    },
    /// The base moves too much for the static double vector: the RMS of the per-sample
    /// body rate about its mean exceeds the limit (default 20·ω_ie ≈ 1.46e-3 rad/s).
    NotStatic {
        /// RMS of |ω_k − ω̄| over the samples (rad/s).
        rate_rms_rad_per_s: f64,
        /// The limit (rad/s).
        limit_rad_per_s: f64,
    },
    /// The mean specific force is not gravity: `| |f̄| − g | / g` beyond the limit (default 1 %).
    SpecificForce {
        /// |f̄| (m/s²).
        magnitude_m_per_s2: f64,
        /// Normal gravity at the given position (m/s²).
        gravity_m_per_s2: f64,
    },
    /// Less data than the minimum time or number of samples.
    TooLittleData {
        /// Time collected (s).
        time_s: f64,
        /// Minimum time (s).
        min_time_s: f64,
        /// Samples collected.
        samples: u32,
        /// Minimum number of samples.
        min_samples: u32,
    },
    /// The two reference vectors are (nearly) parallel: no heading (e.g. ω̄ ∥ f̄, or
    /// the inertial-frame instants too close together).
    Degenerate,
    /// One encoder angle fed to an aligner built for two gimbals (`with_outer_axis`), or two
    /// to a single-axis one (`add` against `add_dual`).
    TableAxes {
        /// The gimbals the aligner is built for.
        configured: u8,
        /// The angles fed.
        fed: u8,
    },
}
