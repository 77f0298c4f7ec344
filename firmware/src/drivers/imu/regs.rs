//! Register map of the hypothetical RN-IMU navigation IMU (documented in firmware/README.md).
//!
//! SPI mode 3, MSB first, up to 10 MHz. A transaction is one command byte
//! `R/W̄ (bit 7) | address (bits 6..0)` followed by data. Multi-byte fields are big-endian.

/// Read flag in the command byte.
pub const READ: u8 = 0x80;
/// WHO_AM_I (read-only): [`WHO_AM_I_VALUE`].
pub const WHO_AM_I: u8 = 0x00;
/// Expected WHO_AM_I.
pub const WHO_AM_I_VALUE: u8 = 0xA7;
/// Output data rate divider (R/W): rate = [`BASE_RATE_HZ`] / (ODR_DIV + 1).
pub const ODR_DIV: u8 = 0x02;
/// Internal sample clock of the part (Hz).
pub const BASE_RATE_HZ: u32 = 2000;
/// Control (R/W): bit 0 data-ready output enable, bit 7 software reset (self-clearing).
pub const CTRL: u8 = 0x03;
/// CTRL bit: drive the data-ready line.
pub const CTRL_DRDY_EN: u8 = 1 << 0;
/// Burst register (read-only): one whole sample, [`BURST_LEN`] bytes.
pub const BURST: u8 = 0x10;

/// Length of a burst frame.
pub const BURST_LEN: usize = 30;
/// Offsets in the burst frame.
pub mod burst {
    /// Sample counter, u16, +1 per sample, wrapping.
    pub const SEQ: usize = 0;
    /// Status word, u16 (bits: [`super::status`]).
    pub const STATUS: usize = 2;
    /// Δθ x, y, z: i32 each, LSB [`super::DTHETA_LSB_RAD`].
    pub const DTHETA: usize = 4;
    /// Δv x, y, z: i32 each, LSB [`super::DVEL_LSB_M_PER_S`].
    pub const DVEL: usize = 16;
    /// CRC-16/IBM-3740 over bytes 0..28, u16.
    pub const CRC: usize = 28;
}

/// Status word bits. Bits 0–4 coincide with `rins_core::sensors::ImuStatus`.
pub mod status {
    /// A gyro channel failed its monitor.
    pub const GYRO_FAULT: u16 = 1 << 0;
    /// An accelerometer channel failed its monitor.
    pub const ACCEL_FAULT: u16 = 1 << 1;
    /// A channel saturated during the sample.
    pub const SATURATED: u16 = 1 << 2;
    /// No new sample since the last burst read (stale repeat).
    pub const STALE: u16 = 1 << 4;
    /// Built-in test failed at power-up.
    pub const BIST_FAILED: u16 = 1 << 15;
    /// Every bit that makes a sample unusable.
    pub const FAULT_MASK: u16 = GYRO_FAULT | ACCEL_FAULT | SATURATED | STALE | BIST_FAILED;
}

/// Δθ LSB: 2⁻³³ rad (≈ 1.16e-10 rad), range ±0.25 rad per sample.
pub const DTHETA_LSB_RAD: f64 = 1.0 / 8_589_934_592.0;
/// Δv LSB: 2⁻²⁷ m/s (≈ 7.45e-9 m/s), range ±16 m/s per sample.
pub const DVEL_LSB_M_PER_S: f64 = 1.0 / 134_217_728.0;
