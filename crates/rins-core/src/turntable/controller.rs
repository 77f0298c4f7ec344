//! The turntable controller (issue 3 §3): ticks the profile at a fixed rate, commands the
//! motor, reads the encoder and watches for faults.
//!
//! | fault | detected when | within | safe state |
//! |---|---|---|---|
//! | [`TableFault::Driver`] | status reports a driver fault, or a bus call fails | 1 tick | stop |
//! | [`TableFault::EncoderDead`] | encoder read fails, is non-finite, or status flags it | 1 tick | stop |
//! | [`TableFault::EncoderJump`] | one-tick encoder step differs from the commanded motion by more than `max_encoder_step_rad` | 1 tick | hold |
//! | [`TableFault::Overspeed`] | measured rate above `overspeed_factor`·(schedule rate) + `overspeed_margin_rad_per_s` | `overspeed_ticks` | stop |
//! | [`TableFault::Stall`] | commanded rate ≥ `stall_min_rate_rad_per_s` but the measured rate below 10 % of it | `stall_ticks` | hold |
//! | [`TableFault::Tracking`] | \|encoder − previous command\| above `max_tracking_error_rad` | `tracking_ticks` | hold |
//! | [`TableFault::Partner`] | the other axis of a two-axis table latched a fault ([`super::dual_controller`]) | the same tick | hold |
//!
//! A fault is latched: the profile stops, the safe command (hold or stop) is re-sent every
//! tick, and [`TickReport`] keeps giving the last valid encoder angle, so the navigation loop
//! carries on with a correct body attitude (the IMU is simply no longer modulated).
//! [`TableController::clear_fault`] re-arms it; the profile restarts from the angle the
//! table is at.

use serde::{Deserialize, Serialize};

use super::angle::{wrap_pi, wrap_two_pi};
use super::profile::{Profile, ProfileGenerator, Setpoint};
use super::schedule::Schedule;
use crate::ins::ConfigProblem;
use crate::motor::{MotorDriver, MotorFault, TableCommand};

/// Fault thresholds and the control rate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ControllerConfig {
    /// Tick rate (Hz), in (0, 100 kHz].
    pub control_rate_hz: f64,
    /// Largest allowed |encoder − previous command| (rad).
    pub max_tracking_error_rad: f64,
    /// Consecutive ticks over the tracking bound that make a fault (≥ 1).
    pub tracking_ticks: u16,
    /// Largest allowed one-tick encoder step beyond the commanded motion (rad).
    pub max_encoder_step_rad: f64,
    /// Over-speed limit as a multiple of the schedule's largest rate (≥ 1).
    pub overspeed_factor: f64,
    /// Added to the over-speed limit (rad/s), > 0, so a held table has one too.
    pub overspeed_margin_rad_per_s: f64,
    /// Consecutive over-speed ticks that make a fault (≥ 1).
    pub overspeed_ticks: u16,
    /// Commanded rates below this (rad/s) are not checked for stall.
    pub stall_min_rate_rad_per_s: f64,
    /// Consecutive stalled ticks that make a fault (≥ 1).
    pub stall_ticks: u16,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        Self {
            control_rate_hz: 100.0,
            max_tracking_error_rad: 0.02,
            tracking_ticks: 3,
            max_encoder_step_rad: 0.05,
            overspeed_factor: 1.5,
            overspeed_margin_rad_per_s: 0.02,
            overspeed_ticks: 3,
            stall_min_rate_rad_per_s: 0.005,
            stall_ticks: 10,
        }
    }
}

/// Which controller setting is wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[allow(missing_docs)]
pub enum ControllerField {
    ControlRateHz,
    MaxTrackingError,
    TrackingTicks,
    MaxEncoderStep,
    OverspeedFactor,
    OverspeedMargin,
    OverspeedTicks,
    StallMinRate,
    StallTicks,
}

/// A refused controller configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ControllerConfigError {
    /// The field.
    pub field: ControllerField,
    /// The problem (non-finite or out of range).
    pub problem: ConfigProblem,
}

impl ControllerConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ControllerConfigError> {
        use ControllerField as F;
        let real = |field, v: f64, ok: bool| {
            let problem = if !v.is_finite() {
                ConfigProblem::NonFinite
            } else if !ok {
                ConfigProblem::OutOfRange
            } else {
                return Ok(());
            };
            Err(ControllerConfigError { field, problem })
        };
        let count = |field, n: u16| real(field, f64::from(n), n >= 1);
        let hz = self.control_rate_hz;
        real(F::ControlRateHz, hz, hz > 0.0 && hz <= 1e5)?;
        real(
            F::MaxTrackingError,
            self.max_tracking_error_rad,
            self.max_tracking_error_rad > 0.0,
        )?;
        count(F::TrackingTicks, self.tracking_ticks)?;
        real(
            F::MaxEncoderStep,
            self.max_encoder_step_rad,
            self.max_encoder_step_rad > 0.0,
        )?;
        real(
            F::OverspeedFactor,
            self.overspeed_factor,
            self.overspeed_factor >= 1.0,
        )?;
        let m = self.overspeed_margin_rad_per_s;
        real(F::OverspeedMargin, m, m > 0.0)?;
        count(F::OverspeedTicks, self.overspeed_ticks)?;
        let s = self.stall_min_rate_rad_per_s;
        real(F::StallMinRate, s, s > 0.0)?;
        count(F::StallTicks, self.stall_ticks)
    }
}

/// A detected turntable fault.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum TableFault {
    /// The driver stage reports a fault, or a motor bus call failed.
    Driver,
    /// No valid encoder reading.
    EncoderDead,
    /// The encoder jumped in one tick.
    EncoderJump,
    /// The table turns faster than allowed.
    Overspeed,
    /// The table does not move although commanded to.
    Stall,
    /// The table does not follow the command.
    Tracking,
    /// The other axis of a two-axis table faulted: this one holds where it is
    /// ([`super::dual_controller`]).
    Partner,
}

impl TableFault {
    /// The safe command for this fault: stop (drive off) when the drive or its feedback
    /// cannot be trusted, hold (servo at the present angle) otherwise.
    pub fn safe_command(self) -> TableCommand {
        match self {
            Self::Driver | Self::EncoderDead | Self::Overspeed => TableCommand::Stop,
            Self::EncoderJump | Self::Stall | Self::Tracking | Self::Partner => TableCommand::Hold,
        }
    }
}

/// What the controller is doing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum TableMode {
    /// Following the schedule.
    Running,
    /// Latched in the safe state after this fault.
    Safe(TableFault),
}

/// The result of one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TickReport {
    /// Mode after this tick.
    pub mode: TableMode,
    /// A fault detected on this tick (the first tick of the safe state).
    pub new_fault: Option<TableFault>,
    /// The encoder angle for navigation: this tick's reading, or the last valid one (rad).
    pub angle_rad: f64,
    /// This tick's encoder reading was valid.
    pub angle_valid: bool,
    /// Measured rate from the last two readings (rad/s).
    pub rate_rad_per_s: f64,
    /// The profile setpoint sent (relative to the origin; zero in the safe state).
    pub setpoint: Setpoint,
    /// The command sent.
    pub command: TableCommand,
}

/// The fixed-rate turntable controller. It borrows the motor on each tick, so the same
/// driver can be shared with other tasks between ticks.
#[derive(Clone, Debug)]
pub struct TableController {
    cfg: ControllerConfig,
    gen: ProfileGenerator,
    dt_s: f64,
    overspeed_limit_rad_per_s: f64,
    mode: TableMode,
    origin_rad: Option<f64>,
    last_angle_rad: f64,
    last_sent: Option<Setpoint>,
    tracking_count: u16,
    overspeed_count: u16,
    stall_count: u16,
    faults: u32,
}

impl TableController {
    /// A controller that will run `schedule`; the first tick takes the table's present
    /// angle as the profile origin (so an unknown power-on angle needs no homing).
    pub fn new(schedule: &Schedule, cfg: ControllerConfig) -> Result<Self, ControllerConfigError> {
        cfg.validate()?;
        let dt_s = 1.0 / cfg.control_rate_hz;
        Ok(Self {
            gen: ProfileGenerator::new(Profile::new(schedule), dt_s),
            dt_s,
            overspeed_limit_rad_per_s: cfg.overspeed_factor * schedule.max_rate_rad_per_s()
                + cfg.overspeed_margin_rad_per_s,
            cfg,
            mode: TableMode::Running,
            origin_rad: None,
            last_angle_rad: 0.0,
            last_sent: None,
            tracking_count: 0,
            overspeed_count: 0,
            stall_count: 0,
            faults: 0,
        })
    }

    /// One control tick: check the motor and encoder, then command the next setpoint (or the
    /// safe state).
    #[inline(always)]
    pub fn tick<M: MotorDriver>(&mut self, motor: &mut M) -> TickReport {
        let mut fault = match motor.status() {
            Ok(s) => match s.fault {
                Some(MotorFault::Driver) => Some(TableFault::Driver),
                Some(MotorFault::Encoder) => Some(TableFault::EncoderDead),
                None => None,
            },
            Err(_) => Some(TableFault::Driver),
        };
        let reading = match motor.encoder_angle_rad() {
            Ok(a) if a.is_finite() => Some(wrap_two_pi(a)),
            _ => None,
        };
        if reading.is_none() && fault.is_none() {
            fault = Some(TableFault::EncoderDead);
        }
        let mut rate = 0.0;
        if let Some(angle) = reading {
            if self.origin_rad.is_some() {
                let step = wrap_pi(angle - self.last_angle_rad);
                rate = step * self.cfg.control_rate_hz;
                if fault.is_none() && self.mode == TableMode::Running {
                    fault = self.check_motion(angle, step, rate);
                }
            } else {
                self.origin_rad = Some(angle);
            }
            self.last_angle_rad = angle;
        }
        let mut new_fault = None;
        if let (Some(f), true) = (fault, self.latches_own_faults()) {
            self.mode = TableMode::Safe(f);
            self.faults = self.faults.saturating_add(1);
            new_fault = Some(f);
        }
        let (setpoint, command) = match (self.mode, self.origin_rad) {
            (TableMode::Running, Some(origin)) => {
                let sp = self.gen.next_setpoint();
                let cmd = TableCommand::Position {
                    angle_rad: wrap_two_pi(origin + sp.angle_rad),
                    rate_rad_per_s: sp.rate_rad_per_s,
                };
                (sp, cmd)
            }
            (TableMode::Safe(f), _) => (Setpoint::default(), f.safe_command()),
            (TableMode::Running, None) => (Setpoint::default(), TableCommand::Hold),
        };
        if motor.command(command).is_err() && self.latches_own_faults() {
            self.mode = TableMode::Safe(TableFault::Driver);
            self.faults = self.faults.saturating_add(1);
            new_fault = Some(TableFault::Driver);
            // Best effort: the bus just failed once.
            let _ = motor.command(TableCommand::Stop);
        }
        self.last_sent = match self.mode {
            TableMode::Running => Some(setpoint),
            TableMode::Safe(_) => None,
        };
        TickReport {
            mode: self.mode,
            new_fault,
            angle_rad: self.last_angle_rad,
            angle_valid: reading.is_some(),
            rate_rad_per_s: rate,
            setpoint,
            command,
        }
    }

    /// Jump, over-speed, stall and tracking checks against the previous command.
    fn check_motion(&mut self, angle: f64, step: f64, rate: f64) -> Option<TableFault> {
        let (Some(prev), Some(origin)) = (self.last_sent, self.origin_rad) else {
            return None;
        };
        let c = &self.cfg;
        if libm::fabs(step - prev.rate_rad_per_s * self.dt_s) > c.max_encoder_step_rad {
            return Some(TableFault::EncoderJump);
        }
        let bump = |n: &mut u16, on: bool| {
            *n = if on { n.saturating_add(1) } else { 0 };
            *n
        };
        if bump(
            &mut self.overspeed_count,
            libm::fabs(rate) > self.overspeed_limit_rad_per_s,
        ) >= c.overspeed_ticks
        {
            return Some(TableFault::Overspeed);
        }
        let cmd_rate = libm::fabs(prev.rate_rad_per_s);
        let stalled = cmd_rate >= c.stall_min_rate_rad_per_s && libm::fabs(rate) < 0.1 * cmd_rate;
        if bump(&mut self.stall_count, stalled) >= c.stall_ticks {
            return Some(TableFault::Stall);
        }
        let err = wrap_pi(angle - (origin + prev.angle_rad));
        if bump(
            &mut self.tracking_count,
            libm::fabs(err) > c.max_tracking_error_rad,
        ) >= c.tracking_ticks
        {
            return Some(TableFault::Tracking);
        }
        None
    }

    /// Running, or held for the other axis of a two-axis table ([`TableFault::Partner`]): a
    /// fault of its own still latches (a dead drive or encoder then gets its stop, not the
    /// partner's hold).
    #[inline(always)]
    fn latches_own_faults(&self) -> bool {
        matches!(
            self.mode,
            TableMode::Running | TableMode::Safe(TableFault::Partner)
        )
    }

    /// Enters the safe state for `fault` now, without a tick (a two-axis controller latching
    /// this axis when the other faults); the caller sends [`TableFault::safe_command`].
    /// Returns false, and changes nothing, when already in a safe state.
    pub fn enter_safe(&mut self, fault: TableFault) -> bool {
        if self.mode != TableMode::Running {
            return false;
        }
        self.mode = TableMode::Safe(fault);
        self.faults = self.faults.saturating_add(1);
        self.last_sent = None;
        true
    }

    /// Leaves the safe state: counters reset, and the profile restarts with the table's angle
    /// at the next tick as its origin.
    pub fn clear_fault(&mut self) {
        self.mode = TableMode::Running;
        self.origin_rad = None;
        self.last_sent = None;
        self.tracking_count = 0;
        self.overspeed_count = 0;
        self.stall_count = 0;
        self.gen = ProfileGenerator::new(self.gen.profile().clone(), self.dt_s);
    }

    /// Present mode.
    pub fn mode(&self) -> TableMode {
        self.mode
    }

    /// Faults detected since start.
    pub fn faults(&self) -> u32 {
        self.faults
    }

    /// The profile origin (encoder angle at the first tick), once known.
    pub fn origin_rad(&self) -> Option<f64> {
        self.origin_rad
    }

    /// The configuration.
    pub fn config(&self) -> &ControllerConfig {
        &self.cfg
    }

    /// Ticks of the profile run so far.
    pub fn profile_ticks(&self) -> u64 {
        self.gen.ticks()
    }
}
