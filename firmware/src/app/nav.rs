//! One IMU sample through the drivers and the navigator: what the IMU task runs.
//!
//! The [`Navigator`] (CoarseAlign → FineAlign → Navigate) takes every sample; its filter step
//! (propagation, zero-velocity update, feedback; every 100 samples at 200 Hz) runs inside
//! the same call, so in the IMU task (module `rt_qemu`).

use embedded_hal::spi::SpiDevice;
use rins_core::filter::Update;
use rins_core::ins::Solution;
use rins_core::navigator::{
    Mode, Navigator, NavigatorConfig, NavigatorConfigError, NavigatorError, NavigatorReport,
    NavigatorStep,
};
use rins_telemetry::{Uplink, UplinkError};

use crate::drivers::encoder::EncoderError;
use crate::drivers::imu::{Imu, ImuError};

/// Counters of the navigation path (a part of the telemetry status).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NavCounters {
    /// Samples read and accepted by the driver.
    pub imu_samples: u32,
    /// Bus errors.
    pub imu_spi_errors: u32,
    /// CRC errors.
    pub imu_crc_errors: u32,
    /// Status-word faults.
    pub imu_faults: u32,
    /// Samples the loop refused.
    pub ins_rejected: u32,
    /// Encoder readings refused; the last good angle was used instead.
    pub encoder_errors: u32,
    /// Navigator steps refused after the loop took the sample: a coarse solution refused
    /// (the span restarts) or a filter step refused.
    pub navigator_refused: u32,
    /// Uplink commands applied (a boot position set, a fix taken by the filter's gate).
    pub uplink_applied: u32,
    /// Uplink commands refused ([`UplinkRefused`]) or gated out by the filter.
    pub uplink_refused: u32,
}

impl NavCounters {
    /// The status report with these counters in place of `base`'s.
    pub fn into_report(self, base: rins_telemetry::StatusReport) -> rins_telemetry::StatusReport {
        rins_telemetry::StatusReport {
            imu_samples: self.imu_samples,
            imu_spi_errors: self.imu_spi_errors,
            imu_crc_errors: self.imu_crc_errors,
            imu_faults: self.imu_faults,
            ins_rejected: self.ins_rejected,
            encoder_errors: self.encoder_errors,
            ..base
        }
    }
}

/// What one sample did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SampleOutcome {
    /// The navigator took the sample (whether an update, a filter step or a mode change
    /// ran is in the step).
    Fed(NavigatorStep),
    /// The IMU read failed (counted); the loop bridges the gap at the next sample.
    ImuFailed,
    /// The navigator refused the sample or its step (counted).
    Rejected(NavigatorError),
}

/// What an uplink command did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum UplinkOutcome {
    /// The boot position was replaced (the navigator rebuilt at it).
    BootPosition,
    /// The fix went to the filter: accepted or refused by its χ² gate (counted there).
    Fix(Update),
}

/// Why an uplink command was refused (nothing changed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum UplinkRefused {
    /// The numbers are not a position ([`Uplink::validate`]).
    Invalid(UplinkError),
    /// A boot position after the first sample reached the navigator: the coarse alignment
    /// has started at the configured position.
    AlignmentStarted,
    /// The navigator refused the configuration with the new position.
    Config(NavigatorConfigError),
    /// The navigator refused the fix (e.g. before the filter runs, during coarse alignment).
    Fix(NavigatorError),
}

/// The navigator with its input bookkeeping.
#[derive(Clone, Debug)]
pub struct NavLoop {
    cfg: NavigatorConfig,
    nav: Navigator,
    counters: NavCounters,
    last_angle_rad: f64,
    fine_end: Option<NavigatorReport>,
}

fn bump(n: &mut u32) {
    *n = n.saturating_add(1);
}

impl NavLoop {
    /// The navigator of `cfg` (the boot position is the configuration's until an uplink
    /// [`Uplink::SetPosition`] replaces it); its `table_angle_rad` is used until the encoder
    /// gives a reading.
    pub fn new(cfg: NavigatorConfig) -> Result<Self, NavigatorConfigError> {
        Ok(Self {
            nav: Navigator::new(cfg)?,
            cfg,
            counters: NavCounters::default(),
            last_angle_rad: cfg.table_angle_rad,
            fine_end: None,
        })
    }

    /// Applies one uplink command (counted): a boot position before the first sample, or a
    /// position fix once the filter runs.
    pub fn on_uplink(&mut self, msg: &Uplink) -> Result<UplinkOutcome, UplinkRefused> {
        let r = self.uplink(msg);
        let applied = match &r {
            Ok(UplinkOutcome::Fix(u)) => u.is_accepted(),
            Ok(UplinkOutcome::BootPosition) => true,
            Err(_) => false,
        };
        bump(if applied {
            &mut self.counters.uplink_applied
        } else {
            &mut self.counters.uplink_refused
        });
        r
    }

    fn uplink(&mut self, msg: &Uplink) -> Result<UplinkOutcome, UplinkRefused> {
        msg.validate().map_err(UplinkRefused::Invalid)?;
        match *msg {
            Uplink::SetPosition {
                lat_rad,
                lon_rad,
                height_m,
            } => {
                if self.counters.imu_samples != 0 || self.nav.ins().time_s() != 0.0 {
                    return Err(UplinkRefused::AlignmentStarted);
                }
                let cfg = NavigatorConfig {
                    lat_rad,
                    lon_rad,
                    height_m,
                    ..self.cfg
                };
                self.nav = Navigator::new(cfg).map_err(UplinkRefused::Config)?;
                self.cfg = cfg;
                Ok(UplinkOutcome::BootPosition)
            }
            Uplink::PositionFix {
                lat_rad,
                lon_rad,
                height_m,
                sigma_m,
            } => self
                .nav
                .position_fix(lat_rad, lon_rad, height_m, sigma_m)
                .map(UplinkOutcome::Fix)
                .map_err(UplinkRefused::Fix),
        }
    }

    /// Reads one sample, then the encoder (through `read_angle`, which the caller may run
    /// under a lock), and feeds the loop.
    pub fn on_sample<S, E>(
        &mut self,
        imu: &mut Imu<S>,
        read_angle: impl FnOnce() -> Result<f64, EncoderError<E>>,
    ) -> SampleOutcome
    where
        S: SpiDevice,
    {
        let sample = match imu.read_burst() {
            Ok(s) => s,
            Err(e) => {
                let c = &mut self.counters;
                bump(match e {
                    ImuError::Spi(_) => &mut c.imu_spi_errors,
                    ImuError::Crc { .. } => &mut c.imu_crc_errors,
                    _ => &mut c.imu_faults,
                });
                return SampleOutcome::ImuFailed;
            }
        };
        bump(&mut self.counters.imu_samples);
        match read_angle() {
            Ok(a) => self.last_angle_rad = a,
            Err(_) => bump(&mut self.counters.encoder_errors),
        }
        match self.nav.feed(&sample, self.last_angle_rad) {
            Ok(step) => {
                if step.transition && step.mode == Mode::Navigate && self.fine_end.is_none() {
                    self.fine_end = Some(self.nav.report());
                }
                SampleOutcome::Fed(step)
            }
            Err(e) => {
                bump(match e {
                    NavigatorError::Ins(_) => &mut self.counters.ins_rejected,
                    _ => &mut self.counters.navigator_refused,
                });
                SampleOutcome::Rejected(e)
            }
        }
    }

    /// The counters.
    pub fn counters(&self) -> NavCounters {
        self.counters
    }

    /// The solution at the last update (meaningless before the coarse solution).
    pub fn solution(&self) -> Solution {
        self.nav.ins().solution()
    }

    /// The navigator's snapshot now: mode, attitude, σ's, estimates, counters.
    pub fn report(&self) -> NavigatorReport {
        self.nav.report()
    }

    /// The snapshot at the end of fine alignment, once it has ended.
    pub fn fine_end(&self) -> Option<NavigatorReport> {
        self.fine_end
    }

    /// The alignment telemetry now.
    pub fn alignment_report(&self) -> rins_telemetry::AlignmentReport {
        rins_telemetry::AlignmentReport::from_navigator(
            &self.nav.report(),
            self.counters.navigator_refused,
        )
    }

    /// The navigator.
    pub fn navigator(&self) -> &Navigator {
        &self.nav
    }
}
