//! The truth: where the body is, how it is oriented, and what ideal sensors on it feel
//! (docs/physics.md §3 run backwards).
//!
//! - [`ship`]: a static body or a ship moored / under way with sinusoidal roll, pitch, yaw,
//!   heave, sway and surge;
//! - [`phases`]: the motions' phases carried from step to step;
//! - [`follow`]: the truth along the loop's updates;
//! - [`BodyTruth`]: position, velocity, attitude, `ω_ib^b` and `f^b` at one instant.

pub mod follow;
pub mod phases;
pub mod ship;

pub use ship::{Motion, ShipMotion, Trajectory};

use nalgebra::{Matrix3, Vector3};
use rins_core::attitude::Euler;

type Vec3 = Vector3<f64>;

/// The true state of the body at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyTruth {
    /// Latitude (rad).
    pub lat_rad: f64,
    /// Longitude (rad).
    pub lon_rad: f64,
    /// Height (m).
    pub height_m: f64,
    /// Velocity in n, ENU (m/s).
    pub v_enu_m_per_s: Vec3,
    /// Body attitude.
    pub attitude: Euler,
    /// `C_b^n`.
    pub c_bn: Matrix3<f64>,
    /// Angular rate of b relative to i, in b (rad/s).
    pub omega_ib_b: Vec3,
    /// Specific force in b (m/s²).
    pub f_b: Vec3,
}
