//! Who may feed the watchdog (issue 17, item 2): it is fed only when every task has made
//! progress since the last feed. Each task marks itself each time it runs; the feeder (the
//! control tick) feeds when all marks are in, and clears them. A task that hangs, or a
//! higher-priority one that starves the others, leaves its mark out: the feeds stop and the
//! watchdog resets the board, which then resumes from the warm-restart checkpoint (or
//! aligns again when that is too old, `app::warm`).

use core::sync::atomic::{AtomicU8, Ordering};

/// The tasks that must each run between two feeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum Task {
    /// The IMU task (every sample).
    Imu = 1,
    /// The control tick (100 Hz; also the feeder).
    Control = 2,
    /// The telemetry task (1 Hz: it sets the feed interval).
    Telemetry = 4,
}

/// Every task's mark.
const ALL: u8 = Task::Imu as u8 | Task::Control as u8 | Task::Telemetry as u8;

/// The marks since the last feed. Shared by all priorities without a lock (one atomic byte).
#[derive(Debug, Default)]
pub struct Liveness {
    seen: AtomicU8,
}

impl Liveness {
    /// No task seen yet.
    pub const fn new() -> Self {
        Self {
            seen: AtomicU8::new(0),
        }
    }

    /// `task` ran.
    pub fn mark(&self, task: Task) {
        self.seen.fetch_or(task as u8, Ordering::AcqRel);
    }

    /// Whether every task ran since the last time this answered `true`; `true` clears the
    /// marks (the caller then feeds the watchdog).
    pub fn take_all(&self) -> bool {
        self.seen
            .compare_exchange(ALL, 0, Ordering::AcqRel, Ordering::Acquire)
            .is_ok()
    }

    /// The tasks not seen since the last feed (bits of [`Task`]), for diagnostics.
    pub fn missing(&self) -> u8 {
        ALL & !self.seen.load(Ordering::Acquire)
    }
}
