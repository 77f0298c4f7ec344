//! The turntable seam: the [`MotorDriver`] trait.
//!
//! Blocking, like [`crate::sensors::ImuSensor`]: the controller calls it from its fixed-rate
//! task, and each call is one short bus or timer transaction.

use serde::{Deserialize, Serialize};

/// What the table is told to do.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum TableCommand {
    /// Turn at a rate (rad/s), with feed-forward acceleration (rad/s²).
    Rate {
        /// Commanded rate θ̇.
        rate_rad_per_s: f64,
        /// Commanded acceleration θ̈ (feed-forward).
        accel_rad_per_s2: f64,
    },
    /// Go to and servo at an angle (rad) with the rate as feed-forward (rad/s).
    Position {
        /// Commanded angle θ.
        angle_rad: f64,
        /// Commanded rate θ̇ at that angle.
        rate_rad_per_s: f64,
    },
    /// Hold the present angle (servo on).
    Hold,
    /// Remove drive (servo off, brake if fitted).
    Stop,
}

/// A fault the motor or its encoder reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum MotorFault {
    /// The driver stage reports a fault (over-current, over-temperature, under-voltage).
    Driver,
    /// The encoder reports an invalid reading.
    Encoder,
}

/// Driver status.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MotorStatus {
    /// Present fault, if any.
    pub fault: Option<MotorFault>,
    /// The drive is energised.
    pub enabled: bool,
}

/// A turntable: commands in, encoder angle and status out.
pub trait MotorDriver {
    /// Bus or device error.
    type Error;
    /// Sends one command.
    fn command(&mut self, cmd: TableCommand) -> Result<(), Self::Error>;
    /// Reads the absolute encoder angle θ of s relative to b about U (rad).
    fn encoder_angle_rad(&mut self) -> Result<f64, Self::Error>;
    /// Reads the driver status.
    fn status(&mut self) -> Result<MotorStatus, Self::Error>;
}
