//! Error-state Kalman filter for fine alignment, calibration and aiding,
//! docs/physics.md §10.
//!
//! Fifteen states, computed − true, n = ENU:
//! `x = [φ (0..3), δv^n (3..6), δL δλ δh (6..9), ε^s (9..12), ∇^s (12..15)]` — attitude
//! misalignment (`C̃ = (I − [φ×])C`, rad), velocity error (m/s), position error (rad, rad,
//! m), gyro drift (rad/s) and accelerometer bias (m/s²) in the sensor frame s.
//!
//! - [`config`]: priors, noise (ARW, VRW, bias models), held vertical channel, χ² gates;
//! - [`model`]: F, Φ = I + FT + (FT)²/2 in blocks, Q; [`StepMeans`] accumulates the
//!   mean `C_s^n` and specific force over a filter step (C turns with the table, which is
//!   what makes ε and ∇ observable);
//! - [`eskf`]: the filter, block propagation, feedback ([`Eskf::take_correction`]) and
//!   accessors;
//! - [`measurement`]: zero-velocity, velocity and position updates, χ²-gated, Joseph form.
//!
//! The filter runs at its own rate (1–10 Hz, the caller decides): the caller accumulates
//! [`StepMeans`] from the navigation updates, calls [`Eskf::propagate`], then any
//! measurement, then [`Eskf::take_correction`] and applies it to the `Ins`.

pub mod config;
mod error;
pub mod eskf;
pub mod measurement;
pub mod model;

pub use config::{BiasModel, FilterConfig, FilterConfigError, FilterConfigField};
pub use error::{FilterError, FilterField};
pub use eskf::{Correction, Eskf, BIAS, DRIFT, PHI, POS, VEL};
pub use measurement::{GeoPosition, Update};
pub use model::{Mat15, Propagation, StepMeans, Transition, Vec15};
