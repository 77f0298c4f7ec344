//! The turntable as rins-core sees it: the servoed drive and the encoder, borrowed for one
//! controller tick (the encoder is shared with the IMU task between ticks).

use embedded_hal::spi::SpiDevice;
use rins_core::motor::{MotorDriver, MotorFault, MotorStatus, TableCommand};

use super::{Servo, TableDrive};
use crate::drivers::encoder::{Encoder, EncoderError};

/// A table call that failed.
#[derive(Clone, Copy, Debug, PartialEq, defmt::Format)]
pub enum TableError<D, S> {
    /// The drive stage.
    Drive(D),
    /// The encoder.
    Encoder(EncoderError<S>),
}

/// The drive and the encoder for one tick.
#[derive(Debug)]
pub struct Table<'a, D, SPI> {
    servo: &'a mut Servo<D>,
    encoder: &'a mut Encoder<SPI>,
    measured_rad: Option<f64>,
}

impl<'a, D: TableDrive, SPI: SpiDevice> Table<'a, D, SPI> {
    /// Borrows both.
    pub fn new(servo: &'a mut Servo<D>, encoder: &'a mut Encoder<SPI>) -> Self {
        Self {
            servo,
            encoder,
            measured_rad: None,
        }
    }
}

impl<D: TableDrive, SPI: SpiDevice> MotorDriver for Table<'_, D, SPI> {
    type Error = TableError<D::Error, SPI::Error>;

    fn command(&mut self, cmd: TableCommand) -> Result<(), Self::Error> {
        self.servo
            .apply(cmd, self.measured_rad)
            .map_err(TableError::Drive)
    }

    fn encoder_angle_rad(&mut self) -> Result<f64, Self::Error> {
        let r = self.encoder.read_angle_rad();
        self.measured_rad = r.as_ref().ok().copied();
        r.map_err(TableError::Encoder)
    }

    fn status(&mut self) -> Result<MotorStatus, Self::Error> {
        let drive = self.servo.drive();
        let fault = drive.fault().map_err(TableError::Drive)?;
        Ok(MotorStatus {
            fault: fault.then_some(MotorFault::Driver),
            enabled: drive.is_enabled(),
        })
    }
}
