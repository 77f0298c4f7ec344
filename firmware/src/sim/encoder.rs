//! The RN-ENC-24 as an `SpiDevice`: the true table angle at the end of the last IMU sample.

use core::convert::Infallible;
use embedded_hal::spi::{ErrorType, Operation, SpiDevice};

use super::truth::StaticSpin;
use super::SimClock;
use crate::drivers::encoder::{counts_for_angle, encode_reading};

/// The simulated encoder.
#[derive(Debug)]
pub struct SimEncoder<'c> {
    truth: StaticSpin,
    clock: &'c SimClock,
}

impl<'c> SimEncoder<'c> {
    /// An encoder on `truth`'s table, read at `clock`.
    pub fn new(truth: StaticSpin, clock: &'c SimClock) -> Self {
        Self { truth, clock }
    }
}

impl ErrorType for SimEncoder<'_> {
    type Error = Infallible;
}

impl SpiDevice for SimEncoder<'_> {
    fn transaction(&mut self, ops: &mut [Operation<'_, u8>]) -> Result<(), Infallible> {
        let t = self.truth.time_s(self.clock.samples());
        let frame = encode_reading(counts_for_angle(self.truth.angle_rad(t)), 0);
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
