//! The absolute table encoder on an `SpiDevice` (hypothetical RN-ENC-24, 24 bit single-turn).
//!
//! One read is a 5-byte transaction with no command: position u24 big-endian (2²⁴ counts per
//! turn), a status byte (bit 7 error: signal lost; bit 6 warning: low signal margin), and a
//! CRC-8/AUTOSAR over the first four bytes.
//!
//! A *glitch* is a reading with a valid CRC and status that jumps further than the table can
//! turn between two reads. It is refused; a second reading that agrees with the refused one
//! (within the same bound) is taken as real, so a genuine jump re-locks after one read.

use core::f64::consts::TAU;
use embedded_hal::spi::SpiDevice;

use super::CRC8;

/// Counts per turn.
pub const COUNTS_PER_TURN: u32 = 1 << 24;
/// Bytes per read.
pub const FRAME_LEN: usize = 5;
/// Status bit: the reading is invalid.
pub const STATUS_ERROR: u8 = 1 << 7;
/// Status bit: low signal margin (reading still valid).
pub const STATUS_WARNING: u8 = 1 << 6;

/// Settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EncoderConfig {
    /// Encoder reading at table angle 0 (rad): the mounting offset.
    pub zero_rad: f64,
    /// Largest plausible change between two reads (rad).
    pub max_step_rad: f64,
}

impl Default for EncoderConfig {
    fn default() -> Self {
        Self {
            zero_rad: 0.0,
            max_step_rad: 0.05,
        }
    }
}

/// What went wrong with a reading. Each failure has its own variant.
#[derive(Clone, Copy, Debug, PartialEq, defmt::Format)]
pub enum EncoderError<E> {
    /// The SPI transaction failed.
    Spi(E),
    /// The CRC does not match.
    Crc {
        /// CRC in the frame.
        received: u8,
        /// CRC computed over the frame.
        computed: u8,
    },
    /// The encoder flags the reading invalid (status byte).
    Status(u8),
    /// A jump larger than `max_step_rad` since the last accepted reading (rad).
    Glitch {
        /// The refused step (rad, wrapped to ±π).
        step_rad: f64,
    },
}

/// The encoder driver.
#[derive(Debug)]
pub struct Encoder<SPI> {
    spi: SPI,
    cfg: EncoderConfig,
    last_rad: Option<f64>,
    suspect_rad: Option<f64>,
    warnings: u32,
}

use rins_core::turntable::angle::wrap_pi;

impl<SPI: SpiDevice> Encoder<SPI> {
    /// Takes the bus.
    pub fn new(spi: SPI, cfg: EncoderConfig) -> Self {
        Self {
            spi,
            cfg,
            last_rad: None,
            suspect_rad: None,
            warnings: 0,
        }
    }

    /// Reads the table angle (rad, in [0, 2π)).
    pub fn read_angle_rad(&mut self) -> Result<f64, EncoderError<SPI::Error>> {
        let mut f = [0u8; FRAME_LEN];
        self.spi.read(&mut f).map_err(EncoderError::Spi)?;
        let [p2, p1, p0, status, crc] = f;
        let computed = CRC8.checksum(&[p2, p1, p0, status]);
        if computed != crc {
            return Err(EncoderError::Crc {
                received: crc,
                computed,
            });
        }
        if status & STATUS_ERROR != 0 {
            return Err(EncoderError::Status(status));
        }
        if status & STATUS_WARNING != 0 {
            self.warnings = self.warnings.saturating_add(1);
        }
        let counts = u32::from_be_bytes([0, p2, p1, p0]);
        let angle = rins_core::turntable::angle::wrap_two_pi(
            f64::from(counts) * (TAU / f64::from(COUNTS_PER_TURN)) - self.cfg.zero_rad,
        );
        if let Some(last) = self.last_rad {
            let step_rad = wrap_pi(angle - last);
            if libm::fabs(step_rad) > self.cfg.max_step_rad {
                let confirmed = self
                    .suspect_rad
                    .is_some_and(|s| libm::fabs(wrap_pi(angle - s)) <= self.cfg.max_step_rad);
                if !confirmed {
                    self.suspect_rad = Some(angle);
                    return Err(EncoderError::Glitch { step_rad });
                }
            }
        }
        self.suspect_rad = None;
        self.last_rad = Some(angle);
        Ok(angle)
    }

    /// The last accepted angle (rad).
    pub fn last_angle_rad(&self) -> Option<f64> {
        self.last_rad
    }

    /// Readings accepted with the low-margin warning.
    pub fn warnings(&self) -> u32 {
        self.warnings
    }

    /// Hands the bus back.
    pub fn release(self) -> SPI {
        self.spi
    }
}

/// Builds a reading (the encoder's side): used by the simulated encoder and the tests.
pub fn encode_reading(counts: u32, status: u8) -> [u8; FRAME_LEN] {
    let [_, p2, p1, p0] = (counts % COUNTS_PER_TURN).to_be_bytes();
    let crc = CRC8.checksum(&[p2, p1, p0, status]);
    [p2, p1, p0, status, crc]
}

/// Counts for an angle (rad), rounded to the nearest count.
pub fn counts_for_angle(angle_rad: f64) -> u32 {
    let turns = angle_rad / TAU;
    let frac = turns - libm::floor(turns);
    let c = libm::round(frac * f64::from(COUNTS_PER_TURN));
    // `frac` < 1, so `c` ≤ 2²⁴ and fits; 2²⁴ itself wraps to 0.
    (c as u32) % COUNTS_PER_TURN
}
