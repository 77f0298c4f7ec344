//! The table drive: a rate-controlled actuator ([`TableDrive`]), the position loop around it
//! ([`Servo`]) and the [`Table`] that joins it to the encoder as rins-core's `MotorDriver`.
//!
//! The board fits a step/direction stepper ([`StepDir`]); [`PwmServo`] is the other
//! implementation of the same trait, for a brushless servo amplifier with a velocity PWM
//! input, so a board can swap drive stages without touching the controller.

mod pwm_servo;
mod servo;
mod stepdir;
mod table;

pub use pwm_servo::{PwmServo, PwmServoConfig, PwmServoError};
pub use servo::{Servo, ServoConfig};
pub use stepdir::{StepClock, StepDir, StepDirConfig};
pub use table::{Table, TableError};

/// A rate-controlled table actuator.
pub trait TableDrive {
    /// Pin, timer or bus error.
    type Error;
    /// Turns at `rate_rad_per_s` (signed about +U); 0 stops the motion, drive still on.
    fn set_rate(&mut self, rate_rad_per_s: f64) -> Result<(), Self::Error>;
    /// Energises (`true`) or removes (`false`) the drive.
    fn set_enabled(&mut self, on: bool) -> Result<(), Self::Error>;
    /// Whether the drive is energised.
    fn is_enabled(&self) -> bool;
    /// True when the drive stage reports a fault.
    fn fault(&mut self) -> Result<bool, Self::Error>;
}
