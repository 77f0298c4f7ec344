//! An ideal table drive: the simulated table turns at the scenario's constant rate whatever
//! it is told, so the controller's fault checks see whether it commands that motion.

use core::convert::Infallible;

use crate::drivers::motor::TableDrive;

/// Records the last command.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SimDrive {
    /// Last rate commanded (rad/s).
    pub rate_rad_per_s: f64,
    /// Energised.
    pub enabled: bool,
    /// Commands received.
    pub commands: u32,
}

impl TableDrive for SimDrive {
    type Error = Infallible;

    fn set_rate(&mut self, rate_rad_per_s: f64) -> Result<(), Infallible> {
        self.rate_rad_per_s = rate_rad_per_s;
        self.commands = self.commands.saturating_add(1);
        Ok(())
    }

    fn set_enabled(&mut self, on: bool) -> Result<(), Infallible> {
        self.enabled = on;
        Ok(())
    }

    fn is_enabled(&self) -> bool {
        self.enabled
    }

    fn fault(&mut self) -> Result<bool, Infallible> {
        Ok(false)
    }
}
