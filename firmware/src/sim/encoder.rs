//! The RN-ENC-24 as an `SpiDevice`: the true table angle at the end of the last IMU sample.

use core::convert::Infallible;
use embedded_hal::spi::{ErrorType, Operation, SpiDevice};

use super::log::LogAngle;
use super::truth::StaticSpin;
use super::SimClock;
use crate::drivers::encoder::{counts_for_angle, encode_reading};

/// The simulated encoder.
#[derive(Debug)]
pub struct SimEncoder<'c> {
    truth: StaticSpin,
    clock: &'c SimClock,
    log: Option<&'static LogAngle>,
}

impl<'c> SimEncoder<'c> {
    /// An encoder on `truth`'s table, read at `clock`.
    pub fn new(truth: StaticSpin, clock: &'c SimClock) -> Self {
        Self {
            truth,
            clock,
            log: None,
        }
    }

    /// The encoder of a log-fed plant: it reads the angle of the last sample served.
    pub fn from_log(truth: StaticSpin, clock: &'c SimClock, angle: &'static LogAngle) -> Self {
        Self {
            log: Some(angle),
            ..Self::new(truth, clock)
        }
    }
}

impl ErrorType for SimEncoder<'_> {
    type Error = Infallible;
}

impl SpiDevice for SimEncoder<'_> {
    fn transaction(&mut self, ops: &mut [Operation<'_, u8>]) -> Result<(), Infallible> {
        let angle = match self.log {
            Some(a) => a.get(),
            None => self
                .truth
                .angle_rad(self.truth.time_s(self.clock.samples())),
        };
        let frame = encode_reading(counts_for_angle(angle), 0);
        for op in ops.iter_mut() {
            if let Operation::Read(buf) = op {
                for (d, s) in buf.iter_mut().zip(frame.iter()) {
                    *d = *s;
                }
            }
        }
        Ok(())
    }
}
