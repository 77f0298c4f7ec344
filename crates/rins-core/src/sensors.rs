//! The IMU seam: incremental samples and the [`ImuSensor`] trait.
//!
//! **Blocking, not `nb`.** The firmware reads the IMU from its data-ready (or sample-timer)
//! interrupt, so a sample is always there when `read_sample` is called and the SPI burst
//! takes microseconds; a `WouldBlock` path would never be taken. embedded-hal 1.0 made the
//! same choice for its bus traits. A simulator simply returns the next sample.

use serde::{Deserialize, Serialize};

/// Status word of one IMU sample. Bits set mean trouble; [`ImuStatus::OK`] is all clear.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ImuStatus(pub u16);

impl ImuStatus {
    /// No fault.
    pub const OK: Self = Self(0);
    /// A gyro channel reports a fault (built-in test, loop lock lost …).
    pub const GYRO_FAULT: u16 = 1 << 0;
    /// An accelerometer channel reports a fault.
    pub const ACCEL_FAULT: u16 = 1 << 1;
    /// A channel saturated during the sample.
    pub const SATURATED: u16 = 1 << 2;
    /// The frame failed its CRC.
    pub const CRC_ERROR: u16 = 1 << 3;
    /// The sensor's own data is stale (repeated frame).
    pub const STALE: u16 = 1 << 4;

    /// True when no fault bit is set.
    pub fn is_ok(self) -> bool {
        self.0 == 0
    }
}

/// One incremental IMU sample in the sensor frame s.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ImuSample {
    /// Gyro increments `Δθ_i = ∫ ω_is^s dt` over the sample (rad).
    pub dtheta_rad: [f64; 3],
    /// Accelerometer increments `Δv_i = ∫ f^s dt` over the sample (m/s).
    pub dvel_m_per_s: [f64; 3],
    /// Sample period t_s (s).
    pub dt_s: f64,
    /// Sample counter, incremented by one per sample, wrapping.
    pub seq: u32,
    /// Status word.
    pub status: ImuStatus,
}

/// A source of incremental IMU samples: a driver over `SpiDevice`, or a simulator.
pub trait ImuSensor {
    /// Bus or device error.
    type Error;
    /// Reads the next sample. Called once per data-ready event.
    fn read_sample(&mut self) -> Result<ImuSample, Self::Error>;
}
