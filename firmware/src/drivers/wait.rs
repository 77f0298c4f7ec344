//! Bounded waits on hardware flags (issue 17, item 2). A stuck bus or peripheral returns a
//! typed [`Timeout`] after a fixed number of polls instead of hanging its task for good; the
//! caller treats it like any other failed transfer (the IMU task counts a missed sample and
//! the loop bridges or counts it, as it does every bus error).

/// A flag that did not come within its bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub struct Timeout {
    /// Which flag (the reference manual's name, e.g. `"SPI1 TXP"`).
    pub flag: &'static str,
}

impl core::fmt::Display for Timeout {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "timed out waiting for {}", self.flag)
    }
}

impl core::error::Error for Timeout {}

impl embedded_hal::spi::Error for Timeout {
    fn kind(&self) -> embedded_hal::spi::ErrorKind {
        embedded_hal::spi::ErrorKind::Other
    }
}

impl embedded_io::Error for Timeout {
    fn kind(&self) -> embedded_io::ErrorKind {
        embedded_io::ErrorKind::TimedOut
    }
}

/// Polls `ready` up to `polls` times: `Ok` at the first `true`, [`Timeout`] naming `flag`
/// after the last `false`. A bound of 0 polls never waits and always times out.
pub fn until(
    polls: u32,
    flag: &'static str,
    mut ready: impl FnMut() -> bool,
) -> Result<(), Timeout> {
    for _ in 0..polls {
        if ready() {
            return Ok(());
        }
    }
    Err(Timeout { flag })
}
