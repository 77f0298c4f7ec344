//! The position loop around a rate drive: rate = feed-forward + gain·(angle error).

use rins_core::motor::TableCommand;
use rins_core::turntable::angle::wrap_pi;

use super::TableDrive;

/// Loop settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoConfig {
    /// Proportional gain on the angle error (1/s).
    pub gain_per_s: f64,
    /// Largest rate commanded (rad/s).
    pub max_rate_rad_per_s: f64,
}

impl Default for ServoConfig {
    fn default() -> Self {
        Self {
            gain_per_s: 20.0,
            max_rate_rad_per_s: 1.0,
        }
    }
}

/// A drive under position control.
#[derive(Debug)]
pub struct Servo<D> {
    drive: D,
    cfg: ServoConfig,
    held_rad: Option<f64>,
}

impl<D: TableDrive> Servo<D> {
    /// Wraps a drive.
    pub fn new(drive: D, cfg: ServoConfig) -> Self {
        Self {
            drive,
            cfg,
            held_rad: None,
        }
    }

    /// Applies one controller command, given this tick's encoder reading (if valid).
    pub fn apply(&mut self, cmd: TableCommand, measured_rad: Option<f64>) -> Result<(), D::Error> {
        let correction = |target: f64| match measured_rad {
            Some(m) => self.cfg.gain_per_s * wrap_pi(target - m),
            None => 0.0,
        };
        let rate = match cmd {
            TableCommand::Stop => {
                self.held_rad = None;
                self.drive.set_rate(0.0)?;
                return self.drive.set_enabled(false);
            }
            TableCommand::Rate { rate_rad_per_s, .. } => {
                self.held_rad = None;
                rate_rad_per_s
            }
            TableCommand::Position {
                angle_rad,
                rate_rad_per_s,
            } => {
                self.held_rad = None;
                rate_rad_per_s + correction(angle_rad)
            }
            TableCommand::Hold => {
                if self.held_rad.is_none() {
                    self.held_rad = measured_rad;
                }
                self.held_rad.map_or(0.0, correction)
            }
        };
        let m = self.cfg.max_rate_rad_per_s;
        if !self.drive.is_enabled() {
            self.drive.set_enabled(true)?;
        }
        self.drive.set_rate(libm::fmax(-m, libm::fmin(m, rate)))
    }

    /// The drive.
    pub fn drive(&mut self) -> &mut D {
        &mut self.drive
    }
}
