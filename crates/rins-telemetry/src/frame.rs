//! What the firmware sends: the frame and its messages.

use rins_core::attitude::Euler;
use rins_core::ins::Solution;
use rins_core::navigator::{Mode, NavigatorReport};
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
    /// The navigator's mode, alignment quality (σ's from the filter's P) and sensor
    /// estimates.
    Alignment(AlignmentReport),
}

/// The navigator's mode on the wire (rins-core's [`Mode`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum AlignMode {
    /// Coarse alignment (no filter yet).
    CoarseAlign,
    /// Fine alignment: the filter with the base's measurements.
    FineAlign,
    /// Free navigation.
    Navigate,
}

impl From<Mode> for AlignMode {
    fn from(m: Mode) -> Self {
        match m {
            Mode::CoarseAlign => Self::CoarseAlign,
            Mode::FineAlign => Self::FineAlign,
            Mode::Navigate => Self::Navigate,
        }
    }
}

/// The navigator's measurement counters (rins-core's `Counters`) and the refusals the
/// firmware counted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct AlignmentCounters {
    /// Zero-velocity updates applied.
    pub zero_velocity_accepted: u32,
    /// Zero-velocity updates refused by the χ² gate.
    pub zero_velocity_rejected: u32,
    /// Position updates applied.
    pub position_accepted: u32,
    /// Position updates refused by the χ² gate.
    pub position_rejected: u32,
    /// Filter propagation steps.
    pub filter_steps: u32,
    /// Coarse solutions refused.
    pub coarse_refused: u32,
    /// Navigator steps the firmware saw refused (coarse or filter).
    pub navigator_refused: u32,
    /// Filter epochs that found the filter task still busy with the previous job.
    pub filter_lagged: u32,
}

/// A snapshot of the navigator (rins-core's [`NavigatorReport`]), every f64 as computed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AlignmentReport {
    /// Mode.
    pub mode: AlignMode,
    /// Navigator time (s since power-on).
    pub time_s: f64,
    /// Body attitude (meaningless during coarse alignment).
    pub attitude_b: Euler,
    /// σ of the level misalignments φ_E, φ_N (rad); `None` before the filter runs.
    pub sigma_level_rad: Option<[f64; 2]>,
    /// σ of the heading misalignment φ_U (rad).
    pub sigma_heading_rad: Option<f64>,
    /// Gyro drift estimate ε̂ in s (rad/s), as applied.
    pub drift_s_rad_per_s: [f64; 3],
    /// Accelerometer bias estimate ∇̂ in s (m/s²), as applied.
    pub bias_s_m_per_s2: [f64; 3],
    /// σ of the remaining drift per axis of s (rad/s).
    pub sigma_drift_s_rad_per_s: Option<[f64; 3]>,
    /// σ of the remaining bias per axis of s (m/s²).
    pub sigma_bias_s_m_per_s2: Option<[f64; 3]>,
    /// Counters.
    pub counters: AlignmentCounters,
}

impl AlignmentReport {
    /// The report of `r`, with the firmware's count of refused navigator steps.
    pub fn from_navigator(r: &NavigatorReport, navigator_refused: u32) -> Self {
        let c = r.counters;
        Self {
            mode: r.mode.into(),
            time_s: r.time_s,
            attitude_b: r.attitude_b,
            sigma_level_rad: r.sigma_level_rad,
            sigma_heading_rad: r.sigma_heading_rad,
            drift_s_rad_per_s: r.drift_s_rad_per_s,
            bias_s_m_per_s2: r.bias_s_m_per_s2,
            sigma_drift_s_rad_per_s: r.sigma_drift_s_rad_per_s,
            sigma_bias_s_m_per_s2: r.sigma_bias_s_m_per_s2,
            counters: AlignmentCounters {
                zero_velocity_accepted: c.zero_velocity_accepted,
                zero_velocity_rejected: c.zero_velocity_rejected,
                position_accepted: c.position_accepted,
                position_rejected: c.position_rejected,
                filter_steps: c.filter_steps,
                coarse_refused: c.coarse_refused,
                filter_lagged: c.filter_lagged,
                navigator_refused,
            },
        }
    }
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
