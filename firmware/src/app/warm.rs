//! Warm restart: a reset in mid-navigation does not send the controller back to alignment.
//!
//! Every second (at [`CHECKPOINT_PHASE`] samples past the second, between filter epochs) the
//! navigation side ([`NavLoop`]: loop, mode machine, calibration, table angle, counters) and
//! the filter ([`FilterStage`]: x, P) are encoded with postcard into the two-slot store of
//! [`super::checkpoint`], in RAM that startup leaves alone. At boot the newest valid copy is
//! decoded and navigation goes on: the IMU's counter continues from the checkpoint's last
//! sample ([`crate::drivers::imu::Imu::resume_sequence`]), so the first sample after the
//! reset shows the gap (the checkpoint's age and the reboot), which the loop puts on its
//! clock with the table's rotation from the encoder (docs/physics.md (4.18a)). A store with
//! no valid copy (power-on, a corrupt or foreign one) and a stale copy (the gap longer than
//! [`super::nav::MAX_RESUME_GAP_SAMPLES`]) are refused with the reason, and the controller
//! aligns again.

use rins_core::navigator::{FilterStage, NavigatorConfig};
use rins_telemetry::StatusReport;
use serde::{Deserialize, Serialize};

use super::checkpoint::{fingerprint_of, CheckpointError, Refusal, Slots};
use super::config::IMU_RATE_HZ;
use super::nav::NavLoop;
use super::uplink::UplinkRxCounters;

/// Samples between checkpoints: one second.
pub const CHECKPOINT_EVERY_SAMPLES: u32 = IMU_RATE_HZ;
/// Samples past each whole second at which the checkpoint is taken: half-way between two
/// filter epochs (every half second), so no filter job is in flight.
pub const CHECKPOINT_PHASE: u32 = IMU_RATE_HZ / 4;

/// True after the `n`-th sample read when a checkpoint is due.
pub fn due(n: u32) -> bool {
    n % CHECKPOINT_EVERY_SAMPLES == CHECKPOINT_PHASE
}

/// What a checkpoint holds.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Snapshot {
    /// The navigation side.
    pub nav: NavLoop,
    /// The filter.
    pub stage: FilterStage,
    /// The rest of what the controller counts: its health (status frames), the uplink
    /// receiver's counters, the IMU task's longest runs.
    pub health: Health,
}

/// The controller's counters outside the navigation side.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Health {
    /// The status frames' counters (overruns, ticks, table faults …).
    pub status: StatusReport,
    /// The uplink receiver's counters.
    pub uplink: UplinkRxCounters,
    /// The IMU task's longest runs (25 MHz ticks: plain, outcome applied, transition).
    pub worst_ticks: [u32; 3],
}

/// The same, borrowed (what is encoded).
#[derive(Serialize)]
struct SnapshotRef<'a> {
    nav: &'a NavLoop,
    stage: &'a FilterStage,
    health: &'a Health,
}

/// Why a checkpoint was not written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SaveError {
    /// A filter job is in flight, or the stage has run a job the snapshot of the navigation
    /// side does not know: the two halves are not of the same instant.
    Inconsistent,
    /// The encoding does not fit the buffer.
    Encode,
    /// The store refused the payload.
    Store(CheckpointError),
}

/// Why a checkpoint was not resumed from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ResumeRefusal {
    /// The store has no valid copy ([`Refusal`]: empty, corrupt, another version or
    /// configuration).
    Store(Refusal),
    /// The payload passed its CRC but does not decode as a [`Snapshot`] (a different
    /// layout under the same format version: a build error).
    Decode,
}

/// The store's fingerprint for `cfg`: CRC-32 of its postcard encoding, so a checkpoint
/// written under another configuration (another site, filter, table axis) is refused.
pub fn fingerprint(cfg: &NavigatorConfig) -> u32 {
    let mut buf = [0u8; 512];
    match postcard::to_slice(cfg, &mut buf) {
        Ok(bytes) => fingerprint_of(bytes),
        // Never (the configuration is a few hundred bytes); a constant then still works.
        Err(_) => 0,
    }
}

/// Encodes both halves into `buf` and writes them to the store under `fingerprint` (of the
/// boot configuration, [`fingerprint`]); the sequence number written.
pub fn save<const N: usize>(
    slots: &mut Slots<N>,
    buf: &mut [u8],
    fingerprint: u32,
    nav: &NavLoop,
    stage: &FilterStage,
    health: &Health,
) -> Result<u32, SaveError> {
    let front = nav.front();
    if front.awaiting_outcome() || front.last_issued() != stage.last_job() {
        return Err(SaveError::Inconsistent);
    }
    let snap = SnapshotRef { nav, stage, health };
    let bytes = postcard::to_slice(&snap, buf).map_err(|_| SaveError::Encode)?;
    slots.write(fingerprint, bytes).map_err(SaveError::Store)
}

/// The newest valid checkpoint under `fingerprint` and its sequence number, the navigation
/// side marked as resumed (its first sample is checked for staleness).
pub fn resume<const N: usize>(
    slots: &Slots<N>,
    fingerprint: u32,
) -> Result<(Snapshot, u32), ResumeRefusal> {
    let latest = slots.latest(fingerprint).map_err(ResumeRefusal::Store)?;
    let mut snap: Snapshot =
        postcard::from_bytes(latest.payload).map_err(|_| ResumeRefusal::Decode)?;
    snap.nav.mark_resumed();
    Ok((snap, latest.seq))
}

/// How this boot started (reported and checked at the end of the QEMU run).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct BootReport {
    /// The boot followed a reset (the plant's record was there).
    pub warm: bool,
    /// The checkpoint sequence number resumed from.
    pub resumed_seq: Option<u32>,
    /// Why no checkpoint was resumed from.
    pub refused: Option<ResumeRefusal>,
    /// Samples between the checkpoint resumed from and the plant's clock at the warm boot.
    pub gap_samples: Option<u32>,
}

/// Checkpoints written and skipped (the checkpoint task).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct SaveCounters {
    /// Written.
    pub written: u32,
    /// Not written ([`SaveError`]). (A checkpoint not taken because the task was still busy
    /// with the last one is logged by the IMU task, not counted here.)
    pub skipped: u32,
    /// The sequence number of the last one written.
    pub last_seq: Option<u32>,
}
