//! The uplink's receive side: bytes from the UART through the COBS splitter into commands
//! for [`NavLoop::on_uplink`], with what was lost on the way counted. The RX interrupt task
//! (and the boot window in `init`) call [`UplinkRx::push`] for every byte.

use rins_telemetry::{Uplink, UplinkSplitter};

use super::nav::{NavLoop, UplinkOutcome};
use rins_core::navigator::FilterJob;

/// What the receiver has seen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct UplinkRxCounters {
    /// Frames decoded (CRC and layout good).
    pub frames: u32,
    /// Frames refused by the decoder (bad COBS, CRC, length or layout): dropped.
    pub decode_errors: u32,
    /// Bytes the UART lost (receive overrun).
    pub overruns: u32,
}

/// The splitter and its counters.
#[derive(Clone, Debug, Default)]
pub struct UplinkRx {
    split: UplinkSplitter,
    counters: UplinkRxCounters,
}

impl UplinkRx {
    /// One byte; a command when it completes a good frame.
    pub fn push(&mut self, byte: u8) -> Option<Uplink> {
        match self.split.push(byte)? {
            Ok(f) => {
                self.counters.frames = self.counters.frames.saturating_add(1);
                Some(f.msg)
            }
            Err(_) => {
                self.counters.decode_errors = self.counters.decode_errors.saturating_add(1);
                None
            }
        }
    }

    /// Counts a byte lost by the UART (the frame it was in fails its CRC).
    pub fn overrun(&mut self) {
        self.counters.overruns = self.counters.overruns.saturating_add(1);
    }

    /// A receiver that goes on counting from `counters` (a warm restart).
    pub fn resumed(counters: UplinkRxCounters) -> Self {
        Self {
            split: UplinkSplitter::default(),
            counters,
        }
    }

    /// The counters.
    pub fn counters(&self) -> UplinkRxCounters {
        self.counters
    }
}

/// Hands a command to the navigation side; the filter job of a fix, if it goes out now
/// (refusals are counted by the [`NavLoop`]).
pub fn apply(nav: &mut NavLoop, msg: &Uplink) -> Option<FilterJob> {
    match nav.on_uplink(msg) {
        Ok(UplinkOutcome::Fix(job)) => job,
        _ => None,
    }
}
