//! One IMU sample through the drivers and the navigation loop: what the IMU task runs.

use embedded_hal::spi::SpiDevice;
use rins_core::ins::{Ins, InsError, Solution, Step};

use crate::drivers::encoder::EncoderError;
use crate::drivers::imu::{Imu, ImuError};

/// Counters of the navigation path (a part of the telemetry status).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NavCounters {
    /// Samples read and accepted by the driver.
    pub imu_samples: u32,
    /// Bus errors.
    pub imu_spi_errors: u32,
    /// CRC errors.
    pub imu_crc_errors: u32,
    /// Status-word faults.
    pub imu_faults: u32,
    /// Samples the loop refused.
    pub ins_rejected: u32,
    /// Encoder readings refused; the last good angle was used instead.
    pub encoder_errors: u32,
}

impl NavCounters {
    /// The status report with these counters in place of `base`'s.
    pub fn into_report(self, base: rins_telemetry::StatusReport) -> rins_telemetry::StatusReport {
        rins_telemetry::StatusReport {
            imu_samples: self.imu_samples,
            imu_spi_errors: self.imu_spi_errors,
            imu_crc_errors: self.imu_crc_errors,
            imu_faults: self.imu_faults,
            ins_rejected: self.ins_rejected,
            encoder_errors: self.encoder_errors,
            ..base
        }
    }
}

/// What one sample did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SampleOutcome {
    /// Collected; the update runs when N samples are in.
    Pending,
    /// An update ran.
    Updated(Solution),
    /// The IMU read failed (counted); the loop bridges the gap at the next sample.
    ImuFailed,
    /// The loop refused the sample (counted).
    Rejected(InsError),
}

/// The navigation loop with its input bookkeeping.
#[derive(Clone, Debug)]
pub struct NavLoop {
    ins: Ins,
    counters: NavCounters,
    last_angle_rad: f64,
}

fn bump(n: &mut u32) {
    *n = n.saturating_add(1);
}

impl NavLoop {
    /// Wraps a loop; `table_angle_rad` is used until the encoder gives a reading.
    pub fn new(ins: Ins, table_angle_rad: f64) -> Self {
        Self {
            ins,
            counters: NavCounters::default(),
            last_angle_rad: table_angle_rad,
        }
    }

    /// Reads one sample, then the encoder (through `read_angle`, which the caller may run
    /// under a lock), and feeds the loop.
    pub fn on_sample<S, E>(
        &mut self,
        imu: &mut Imu<S>,
        read_angle: impl FnOnce() -> Result<f64, EncoderError<E>>,
    ) -> SampleOutcome
    where
        S: SpiDevice,
    {
        let sample = match imu.read_burst() {
            Ok(s) => s,
            Err(e) => {
                let c = &mut self.counters;
                bump(match e {
                    ImuError::Spi(_) => &mut c.imu_spi_errors,
                    ImuError::Crc { .. } => &mut c.imu_crc_errors,
                    _ => &mut c.imu_faults,
                });
                return SampleOutcome::ImuFailed;
            }
        };
        bump(&mut self.counters.imu_samples);
        match read_angle() {
            Ok(a) => self.last_angle_rad = a,
            Err(_) => bump(&mut self.counters.encoder_errors),
        }
        match self.ins.feed(&sample, self.last_angle_rad) {
            Ok(Step::Pending) => SampleOutcome::Pending,
            Ok(Step::Updated(sol)) => SampleOutcome::Updated(sol),
            Err(e) => {
                bump(&mut self.counters.ins_rejected);
                SampleOutcome::Rejected(e)
            }
        }
    }

    /// The counters.
    pub fn counters(&self) -> NavCounters {
        self.counters
    }

    /// The solution at the last update.
    pub fn solution(&self) -> Solution {
        self.ins.solution()
    }
}
