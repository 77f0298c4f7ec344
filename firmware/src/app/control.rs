//! One controller tick over the servoed drive and the shared encoder: what the control task
//! runs.

use embedded_hal::spi::SpiDevice;
use rins_core::turntable::{TableController, TickReport};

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
