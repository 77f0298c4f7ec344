//! What the firmware sends: the frame and its messages.

use rins_core::ins::Solution;
use rins_core::turntable::TableMode;
use serde::{Deserialize, Serialize};

use crate::cobs::max_encoded_len;

/// Largest postcard payload of a [`Frame`] (bytes); [`crate::encode`] refuses more.
pub const MAX_PAYLOAD_LEN: usize = 248;
/// Largest frame on the wire: COBS of payload and CRC, plus the 0x00 delimiter.
pub const MAX_WIRE_LEN: usize = max_encoded_len(MAX_PAYLOAD_LEN + 4) + 1;

/// One telemetry frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Frame counter, +1 per frame sent (wrapping): a gap is a frame lost on the link.
    pub seq: u32,
    /// IMU sample count at which the frame was produced: frames are due at fixed sample
    /// counts, so a late frame shows here.
    pub sample: u32,
    /// The content.
    pub msg: Message,
}

/// The content of a frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Message {
    /// The navigation solution at the end of the last update.
    Solution(Solution),
    /// The real-time loop's health.
    Status(StatusReport),
}

/// Health of the real-time loop since start: every counter saturates, never wraps.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct StatusReport {
    /// IMU samples read successfully.
    pub imu_samples: u32,
    /// IMU reads that failed on the bus.
    pub imu_spi_errors: u32,
    /// IMU frames with a bad CRC.
    pub imu_crc_errors: u32,
    /// IMU frames whose status word reported a fault.
    pub imu_faults: u32,
    /// Samples the navigation loop refused.
    pub ins_rejected: u32,
    /// Encoder readings refused (bus, CRC, status, glitch) in the IMU task.
    pub encoder_errors: u32,
    /// IMU task overruns: the next data-ready came before the task had finished.
    pub imu_overruns: u32,
    /// Control task overruns.
    pub control_overruns: u32,
    /// Telemetry frames dropped because the previous one was still being sent.
    pub telemetry_dropped: u32,
    /// Longest IMU task run, as a fraction of its period (‰).
    pub imu_max_load_permille: u16,
    /// Controller ticks run.
    pub control_ticks: u32,
    /// Table controller mode.
    pub table_mode: Option<TableMode>,
    /// Faults the table controller latched since start.
    pub table_faults: u32,
}
