//! The two-axis table controller (issue 15 §3): two [`TableController`]s, one per gimbal,
//! ticking together on the two gimbals' schedules ([`DualSchedule::gimbal_schedule`]).
//!
//! Each axis checks its own drive and encoder as a single-axis table does. A fault on
//! either latches both: the faulty axis takes its fault's safe command, and in the same
//! tick the other is put in the safe state as [`TableFault::Partner`] and told to hold (its
//! position command of that tick has already gone out; the hold follows it). A partner that
//! then faults itself takes its own fault and safe command (a dead drive is stopped, not
//! held). When both fault in the same tick, each keeps its own fault and `latched_by` names
//! the inner one. A
//! two-axis pattern with one gimbal stopped no longer cancels what it was built to cancel,
//! and a gimbal still turning beside a stalled one can drive into it. Both encoders are read
//! on every tick whatever the mode, so navigation goes on with the angles the gimbals
//! really have.

use super::controller::{ControllerConfig, ControllerConfigError, TableController};
use super::dual::{DualSchedule, Gimbal};
use super::{ScheduleError, Setpoint, TableFault, TableMode, TickReport};
use crate::motor::MotorDriver;

/// Why a two-axis controller cannot be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum DualControllerError {
    /// The controller configuration is refused.
    Config(ControllerConfigError),
    /// A gimbal's own schedule does not fit (more than `MAX_SEGMENTS` once dwells merge).
    Schedule(Gimbal, ScheduleError),
}

/// One tick of both axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DualTickReport {
    /// The inner axis (β).
    pub inner: TickReport,
    /// The outer axis (α).
    pub outer: TickReport,
    /// The axis whose fault latched both on this tick, if one did.
    pub latched_by: Option<(Gimbal, TableFault)>,
}

impl DualTickReport {
    /// Both axes' modes: `Running` only when both run.
    pub fn running(&self) -> bool {
        self.inner.mode == TableMode::Running && self.outer.mode == TableMode::Running
    }
}

/// Two axes, latched together.
#[derive(Clone, Debug)]
pub struct DualTableController {
    inner: TableController,
    outer: TableController,
}

impl DualTableController {
    /// The controller for `schedule`, both axes with `cfg`.
    pub fn new(
        schedule: &DualSchedule,
        cfg: ControllerConfig,
    ) -> Result<Self, DualControllerError> {
        let one = |g| {
            let s = schedule
                .gimbal_schedule(g)
                .map_err(|e| DualControllerError::Schedule(g, e))?;
            TableController::new(&s, cfg).map_err(DualControllerError::Config)
        };
        Ok(Self {
            inner: one(Gimbal::Inner)?,
            outer: one(Gimbal::Outer)?,
        })
    }

    /// One tick: both axes, then the latch. The latched axis's hold goes out in this tick.
    pub fn tick<I: MotorDriver, O: MotorDriver>(
        &mut self,
        inner_motor: &mut I,
        outer_motor: &mut O,
    ) -> DualTickReport {
        let mut inner = self.inner.tick(inner_motor);
        let mut outer = self.outer.tick(outer_motor);
        let mut latched_by = None;
        let partner = TableFault::Partner;
        if let Some(f) = inner.new_fault.filter(|f| *f != partner) {
            if self.outer.enter_safe(partner) {
                // A failed bus here is seen by the outer axis's own status read next tick.
                let _ = outer_motor.command(partner.safe_command());
                outer.mode = self.outer.mode();
                outer.new_fault = Some(partner);
                outer.command = partner.safe_command();
                outer.setpoint = Setpoint::default();
            }
            latched_by = Some((Gimbal::Inner, f));
        } else if let Some(f) = outer.new_fault.filter(|f| *f != partner) {
            if self.inner.enter_safe(partner) {
                let _ = inner_motor.command(partner.safe_command());
                inner.mode = self.inner.mode();
                inner.new_fault = Some(partner);
                inner.command = partner.safe_command();
                inner.setpoint = Setpoint::default();
            }
            latched_by = Some((Gimbal::Outer, f));
        }
        DualTickReport {
            inner,
            outer,
            latched_by,
        }
    }

    /// The inner axis's controller.
    pub fn inner(&self) -> &TableController {
        &self.inner
    }

    /// The outer axis's controller.
    pub fn outer(&self) -> &TableController {
        &self.outer
    }

    /// Leaves the safe state on both axes (each restarts its profile from its angle at the
    /// next tick, so the two start the sequence again together).
    pub fn clear_faults(&mut self) {
        self.inner.clear_fault();
        self.outer.clear_fault();
    }
}
