//! The simulated plant for the QEMU board: a static body on the rotating Earth, the IMU
//! spinning about a tilted table axis at a constant rate (docs/physics.md §5), seen through the
//! same SPI frames as the real parts, so the real drivers decode them on the target.
//!
//! - [`truth`]: the exact closed-form increments and the true table angle;
//! - [`imu`]: the RN-IMU as an `SpiDevice` (quantised to its LSBs with carried remainders,
//!   as an integrating IMU does), with fault injection;
//! - [`encoder`]: the RN-ENC-24 as an `SpiDevice`, reading the truth at the sample clock;
//! - [`drive`]: an ideal table drive that records what it is told;
//! - [`log`]: a recorded IMU log in place of the closed form (`RINS_REPLAY_LOG`).
//!
//! The simulation clock is the IMU's sample counter ([`SimClock`]): the encoder reads the
//! table angle at the end of the last sample read, so the navigation input is a function of
//! the sample count alone — the same on the target and on the host.

pub mod drive;
pub mod encoder;
pub mod imu;
pub mod log;
pub mod truth;

use core::sync::atomic::{AtomicU32, Ordering};

/// Samples produced so far, shared by the simulated IMU (which advances it) and encoder.
#[derive(Debug, Default)]
pub struct SimClock(AtomicU32);

impl SimClock {
    /// A clock at sample 0.
    pub const fn new() -> Self {
        Self(AtomicU32::new(0))
    }

    /// Samples produced.
    pub fn samples(&self) -> u32 {
        self.0.load(Ordering::Relaxed)
    }

    /// Sets the count (the plant's record restored after a controller reset).
    pub fn set(&self, samples: u32) {
        self.0.store(samples, Ordering::Relaxed);
    }

    fn advance(&self) {
        // Single writer (the IMU task): load + store needs no atomic read-modify-write.
        self.0
            .store(self.samples().wrapping_add(1), Ordering::Relaxed);
    }
}
