//! The turntable: rotation schedules, the profile they command, and the controller that
//! drives a [`crate::motor::MotorDriver`] along it (docs/physics.md §5–§6, issue 3).
//!
//! - [`schedule`]: what to do, as validated data (presets and user sequences);
//! - [`dual`]: two-axis schedules (an outer axis carrying an inner one), §6.7;
//! - [`dual_controller`]: two controllers ticking together, latched together;
//! - [`profile`]: the trapezoidal angle/rate/acceleration profile, exactly periodic;
//! - [`controller`]: the fixed-rate loop over the motor, with fault detection and a safe state;
//! - [`angle`]: wrapping helpers.

pub mod angle;
pub mod controller;
pub mod dual;
pub mod dual_controller;
pub mod profile;
pub mod schedule;

pub use controller::{
    ControllerConfig, ControllerConfigError, ControllerField, TableController, TableFault,
    TableMode, TickReport,
};
pub use profile::{Piece, Profile, ProfileGenerator, Setpoint};
pub use schedule::{
    Schedule, ScheduleError, ScheduleField, ScheduleProblem, Segment, MAX_SEGMENTS,
};
