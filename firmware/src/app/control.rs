//! One controller tick over the servoed drive and the shared encoder: what the control task
//! runs.

use embedded_hal::spi::SpiDevice;
use rins_core::turntable::{TableController, TickReport};
use rins_telemetry::StatusReport;

use crate::drivers::encoder::Encoder;
use crate::drivers::motor::{Servo, Table, TableDrive};

/// Runs one tick.
pub fn tick<D: TableDrive, S: SpiDevice>(
    ctl: &mut TableController,
    servo: &mut Servo<D>,
    encoder: &mut Encoder<S>,
) -> TickReport {
    ctl.tick(&mut Table::new(servo, encoder))
}

/// Records one tick in the health counters (both boards' control task).
pub fn record(health: &mut StatusReport, report: &TickReport, faults: u32, overrun: bool) {
    health.control_ticks = health.control_ticks.saturating_add(1);
    health.table_mode = Some(report.mode);
    health.table_faults = faults;
    if overrun {
        health.control_overruns = health.control_overruns.saturating_add(1);
    }
}
