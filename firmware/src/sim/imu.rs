//! The RN-IMU as an `SpiDevice`, fed by [`super::truth::StaticSpin`].

use embedded_hal::spi::{ErrorType, Operation, SpiDevice};

use super::log::{LogFeed, LogFile};
use super::truth::StaticSpin;
use super::SimClock;
use crate::drivers::imu::{encode_burst, regs};
use crate::drivers::wait::{self, Timeout};

/// Polls of the simulated bus's receive flag before a hung transfer times out (as many as
/// the H743's SPI bound, `board::stm32h743::SPI_POLLS`).
pub const SIM_SPI_POLLS: u32 = 10_000;

/// A fault to put into one sample's frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImuFault {
    /// One bit of the frame flipped on the wire (the CRC catches it).
    BitFlip,
    /// The part reports a gyro fault in the status word.
    GyroFault,
    /// The bus hangs during the burst read: the receive flag never comes, and the bounded
    /// wait ends the transfer with a [`Timeout`] (the sample is lost; the part's clock
    /// goes on).
    BusHang,
}

/// The simulated part.
#[derive(Debug)]
pub struct SimImu<'c> {
    truth: StaticSpin,
    clock: &'c SimClock,
    rem_dtheta: [f64; 3],
    rem_dvel: [f64; 3],
    faults: &'c [(u32, ImuFault)],
    odr_div: u8,
    /// A recorded log instead of the closed form (`super::log`).
    log: Option<LogFeed<LogFile>>,
}

fn quantise(x: f64, lsb: f64, rem: &mut f64) -> i32 {
    let total = x + *rem;
    let q = libm::round(total / lsb);
    *rem = total - q * lsb;
    // |Δθ|, |Δv| per sample are far inside the i32 range of their LSBs.
    q as i32
}

impl<'c> SimImu<'c> {
    /// A part that reads `truth`, counts on `clock` and injects `faults` at the given samples.
    pub fn new(truth: StaticSpin, clock: &'c SimClock, faults: &'c [(u32, ImuFault)]) -> Self {
        Self {
            truth,
            clock,
            rem_dtheta: [0.0; 3],
            rem_dvel: [0.0; 3],
            faults,
            odr_div: 0,
            log: None,
        }
    }

    /// The same part fed by a recorded log: sample k is the log's record k (the truth kept
    /// for nothing but the type; faults still injected at their samples).
    pub fn from_log(
        truth: StaticSpin,
        feed: LogFeed<LogFile>,
        clock: &'c SimClock,
        faults: &'c [(u32, ImuFault)],
    ) -> Self {
        Self {
            log: Some(feed),
            ..Self::new(truth, clock, faults)
        }
    }

    /// The next burst frame; advances the clock.
    pub fn next_frame(&mut self) -> [u8; regs::BURST_LEN] {
        let k = self.clock.samples();
        // Past the end of a log the part reports a fault with zero increments.
        let (dtheta, dvel, flagged) = match &mut self.log {
            Some(f) => {
                f.sample(k)
                    .unwrap_or((rins_core::Vec3::zeros(), rins_core::Vec3::zeros(), true))
            }
            None => {
                let (t, v) = self.truth.increments(k);
                (t, v, false)
            }
        };
        let exact_t = [dtheta.x, dtheta.y, dtheta.z];
        let exact_v = [dvel.x, dvel.y, dvel.z];
        let mut t = [0i32; 3];
        let mut v = [0i32; 3];
        for (q, (x, r)) in t
            .iter_mut()
            .zip(exact_t.iter().zip(self.rem_dtheta.iter_mut()))
        {
            *q = quantise(*x, regs::DTHETA_LSB_RAD, r);
        }
        for (q, (x, r)) in v
            .iter_mut()
            .zip(exact_v.iter().zip(self.rem_dvel.iter_mut()))
        {
            *q = quantise(*x, regs::DVEL_LSB_M_PER_S, r);
        }
        let fault = self.faults.iter().find(|(at, _)| *at == k).map(|(_, f)| *f);
        let status = match fault {
            Some(ImuFault::GyroFault) => regs::status::GYRO_FAULT,
            _ if flagged => regs::status::GYRO_FAULT,
            _ => 0,
        };
        let mut frame = encode_burst(k as u16, status, t, v);
        if fault == Some(ImuFault::BitFlip) {
            if let Some(b) = frame.get_mut(regs::burst::DVEL + 1) {
                *b ^= 0x04;
            }
        }
        self.clock.advance();
        frame
    }

    /// The quantisation remainders carried to the next sample (Δθ x y z, Δv x y z): the
    /// part's state, which a controller reset does not touch.
    pub fn remainders(&self) -> [f64; 6] {
        let (t, v) = (self.rem_dtheta, self.rem_dvel);
        [t[0], t[1], t[2], v[0], v[1], v[2]]
    }

    /// Restores [`Self::remainders`].
    pub fn restore_remainders(&mut self, r: [f64; 6]) {
        self.rem_dtheta = [r[0], r[1], r[2]];
        self.rem_dvel = [r[3], r[4], r[5]];
    }

    /// The ODR divider last written.
    pub fn odr_div(&self) -> u8 {
        self.odr_div
    }
}

impl ErrorType for SimImu<'_> {
    type Error = Timeout;
}

impl SpiDevice for SimImu<'_> {
    fn transaction(&mut self, ops: &mut [Operation<'_, u8>]) -> Result<(), Timeout> {
        let mut cmd = None;
        for op in ops.iter_mut() {
            match op {
                Operation::Write(w) => match (cmd, *w) {
                    (None, [c]) => cmd = Some(*c),
                    (None, [regs::ODR_DIV, d]) => self.odr_div = *d,
                    _ => {}
                },
                Operation::Read(buf) => {
                    if cmd == Some(regs::READ | regs::BURST) {
                        let k = self.clock.samples();
                        let hung = self
                            .faults
                            .iter()
                            .any(|(at, f)| *at == k && *f == ImuFault::BusHang);
                        let f = self.next_frame();
                        if hung {
                            // The receive flag of a hung bus: it never comes.
                            // black_box: the polls run as they would on a real flag.
                            wait::until(SIM_SPI_POLLS, "SIM SPI RXP", || {
                                core::hint::black_box(false)
                            })?;
                        }
                        for (d, s) in buf.iter_mut().zip(f.iter()) {
                            *d = *s;
                        }
                    } else if cmd == Some(regs::READ | regs::WHO_AM_I) {
                        buf.fill(regs::WHO_AM_I_VALUE);
                    } else {
                        buf.fill(0);
                    }
                }
                _ => {}
            }
        }
        Ok(())
    }
}
