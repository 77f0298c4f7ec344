//! Typed errors of the filter. On `Err` neither the state nor the covariance changed.

use serde::{Deserialize, Serialize};

/// Which filter input a problem is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[allow(missing_docs)]
pub enum FilterField {
    /// The propagation step length.
    StepLength,
    /// The mean `C_s^n` over the step.
    MeanCsn,
    /// The mean specific force in n over the step.
    SpecificForce,
    Velocity,
    Latitude,
    Longitude,
    Height,
    /// The measurement's σ.
    Sigma,
    /// The measured or reference quantity.
    Measurement,
    /// A covariance given to [`super::Eskf::set_covariance`].
    Covariance,
    /// The attitude variance of an IMU gap ([`super::Eskf::add_attitude_variance`]).
    GapVariance,
}

/// Why a filter operation was refused.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum FilterError {
    /// A NaN or an infinity in an input.
    NonFinite {
        /// Where.
        field: FilterField,
    },
    /// An input out of its documented range (σ ≤ 0, step ≤ 0 or > 10 s, |L| > 89.9°,
    /// an asymmetric covariance …).
    OutOfRange {
        /// Where.
        field: FilterField,
    },
    /// The innovation covariance could not be inverted.
    SingularInnovation,
    /// The new state or covariance would not be finite.
    Diverged,
}
