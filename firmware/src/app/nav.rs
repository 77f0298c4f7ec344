//! One IMU sample through the drivers and the navigation side, and the filter's answers:
//! what the IMU task runs.
//!
//! The navigator is split in two (docs/physics.md §10.6): [`NavLoop`] holds its
//! [`Front`] (the loop, the coarse aligner, the mode machine; every sample, in the IMU
//! task) and hands each filter epoch's [`FilterJob`] out; the [`FilterStage`] runs it in
//! the filter task, at a lower priority; the [`FilterOutcome`] comes back through
//! [`NavLoop::on_outcome`] before the next sample. [`settle`] does the same inline (host
//! runs, a single-task build).

use embedded_hal::spi::SpiDevice;
use rins_core::filter::Update;
use rins_core::ins::Solution;
use rins_core::navigator::{
    FilterJob, FilterOutcome, FilterStage, Front, Mode, NavigatorConfig, NavigatorConfigError,
    NavigatorError, NavigatorReport, NavigatorStep,
};
use rins_telemetry::{Uplink, UplinkError};

use crate::drivers::encoder::EncoderError;
use crate::drivers::imu::{Imu, ImuError};

/// Counters of the navigation path (a part of the telemetry status).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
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
// Returned by value once per sample, never stored in bulk: boxing the job would need an
// allocator for nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SampleOutcome {
    /// The navigation side took the sample (whether an update or a mode change ran is in
    /// the step); at a filter epoch, `job` is the filter's work, to hand to the stage.
    Fed {
        /// What the sample did.
        step: NavigatorStep,
        /// The filter's work for this epoch.
        job: Option<FilterJob>,
    },
    /// The IMU read failed (counted); the loop bridges the gap at the next sample.
    ImuFailed,
    /// The first sample after a warm restart is `gap` ahead of the checkpoint's last (0:
    /// not ahead): the checkpoint was stale; the navigation side restarted the alignment
    /// and took the sample there.
    StaleCheckpoint {
        /// Samples ahead of the checkpoint's last (wrapping).
        gap: u32,
    },
    /// The navigator refused the sample or its step (counted).
    Rejected(NavigatorError),
}

impl SampleOutcome {
    /// The filter job this sample issued.
    pub fn job(&self) -> Option<FilterJob> {
        match self {
            Self::Fed { job, .. } => *job,
            _ => None,
        }
    }
}

/// What an uplink command did.
#[allow(clippy::large_enum_variant)] // as `SampleOutcome`
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum UplinkOutcome {
    /// The boot position was replaced (the navigation side rebuilt at it).
    BootPosition,
    /// The fix is on its way to the filter: `Some(job)` to hand to the stage now, `None`
    /// when the filter is busy ([`NavLoop::next_fix_job`] issues it once the outcome is
    /// in). Its gate's verdict comes back with the outcome (counted then).
    Fix(Option<FilterJob>),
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
    /// A fix is already waiting for the filter.
    FixPending,
}

/// A position fix waiting for the filter (lat, lon rad; h m; σ m).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct Fix {
    lat_rad: f64,
    lon_rad: f64,
    height_m: f64,
    sigma_m: f64,
}

/// The navigation side with its input bookkeeping (serialisable whole: the warm-restart
/// checkpoint, [`super::warm`]).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct NavLoop {
    cfg: NavigatorConfig,
    front: Front,
    counters: NavCounters,
    last_angle_rad: f64,
    fine_end: Option<NavigatorReport>,
    /// A fix waiting for the filter to be free.
    waiting_fix: Option<Fix>,
    /// The id of the fix job whose outcome is still to come.
    fix_in_flight: Option<u32>,
    /// The last fix's verdict from the filter's gate.
    last_fix: Option<Update>,
    /// The sequence number of the last sample read (a warm restart continues from it).
    last_imu_seq: Option<u32>,
    /// Resumed from a checkpoint whose last sample was this: the first sample read must be
    /// ahead of it by at most [`MAX_RESUME_GAP_SAMPLES`].
    resumed_from: Option<u32>,
}

/// The longest gap a warm restart resumes across (10 s at 200 Hz): the checkpoint's age
/// (≤ 1 s) and the reboot. A longer one (or none, or a count behind) means the checkpoint
/// is stale: the navigation side restarts the alignment.
pub const MAX_RESUME_GAP_SAMPLES: u32 = 2_000;

fn bump(n: &mut u32) {
    *n = n.saturating_add(1);
}

impl NavLoop {
    /// The navigation side of `cfg` and the filter stage it talks to (the boot position is
    /// the configuration's until an uplink [`Uplink::SetPosition`] replaces it); its
    /// `table_angle_rad` is used until the encoder gives a reading.
    pub fn new(cfg: NavigatorConfig) -> Result<(Self, FilterStage), NavigatorConfigError> {
        let stage = FilterStage::new(&cfg)?;
        Ok((
            Self {
                front: Front::new(cfg)?,
                cfg,
                counters: NavCounters::default(),
                last_angle_rad: cfg.table_angle_rad,
                fine_end: None,
                waiting_fix: None,
                fix_in_flight: None,
                last_fix: None,
                last_imu_seq: None,
                resumed_from: None,
            },
            stage,
        ))
    }

    /// Applies one uplink command (a refusal is counted now; a fix's verdict when its
    /// outcome is in): a boot position before the first sample, or a position fix once the
    /// filter runs.
    pub fn on_uplink(&mut self, msg: &Uplink) -> Result<UplinkOutcome, UplinkRefused> {
        let r = self.uplink(msg);
        match &r {
            Ok(UplinkOutcome::BootPosition) => bump(&mut self.counters.uplink_applied),
            Ok(UplinkOutcome::Fix(_)) => {}
            Err(_) => bump(&mut self.counters.uplink_refused),
        }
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
                if self.counters.imu_samples != 0 || self.front.ins().time_s() != 0.0 {
                    return Err(UplinkRefused::AlignmentStarted);
                }
                let cfg = NavigatorConfig {
                    lat_rad,
                    lon_rad,
                    height_m,
                    ..self.cfg
                };
                self.front = Front::new(cfg).map_err(UplinkRefused::Config)?;
                self.cfg = cfg;
                Ok(UplinkOutcome::BootPosition)
            }
            Uplink::PositionFix {
                lat_rad,
                lon_rad,
                height_m,
                sigma_m,
            } => {
                if self.waiting_fix.is_some() || self.fix_in_flight.is_some() {
                    return Err(UplinkRefused::FixPending);
                }
                let fix = Fix {
                    lat_rad,
                    lon_rad,
                    height_m,
                    sigma_m,
                };
                match self.fix_job(fix) {
                    Ok(job) => Ok(UplinkOutcome::Fix(Some(job))),
                    Err(NavigatorError::FilterBusy) => {
                        self.waiting_fix = Some(fix);
                        Ok(UplinkOutcome::Fix(None))
                    }
                    Err(e) => Err(UplinkRefused::Fix(e)),
                }
            }
        }
    }

    fn fix_job(&mut self, f: Fix) -> Result<FilterJob, NavigatorError> {
        let job = self
            .front
            .fix_job(f.lat_rad, f.lon_rad, f.height_m, f.sigma_m)?;
        self.fix_in_flight = Some(job.id);
        Ok(job)
    }

    /// The fix that waited for the filter, as a job, once the filter is free (call after
    /// [`NavLoop::on_outcome`]). A fix the navigator now refuses is counted and dropped.
    pub fn next_fix_job(&mut self) -> Option<FilterJob> {
        let f = self.waiting_fix?;
        match self.fix_job(f) {
            Ok(job) => {
                self.waiting_fix = None;
                Some(job)
            }
            Err(NavigatorError::FilterBusy) => None,
            Err(_) => {
                self.waiting_fix = None;
                bump(&mut self.counters.uplink_refused);
                None
            }
        }
    }

    /// Reads one sample, then the encoder (through `read_angle`, which the caller may run
    /// under a lock), and feeds the navigation side.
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
        self.last_imu_seq = Some(sample.seq);
        let stale = self.resumed_from.take().and_then(|from| {
            let gap = sample.seq.wrapping_sub(from);
            (gap == 0 || gap > MAX_RESUME_GAP_SAMPLES).then_some(gap)
        });
        if let Some(gap) = stale {
            self.restart_alignment();
            let _ = self.front.feed(&sample, self.last_angle_rad);
            return SampleOutcome::StaleCheckpoint { gap };
        }
        match self.front.feed(&sample, self.last_angle_rad) {
            Ok(s) => SampleOutcome::Fed {
                step: s.step,
                job: s.job,
            },
            Err(e) => {
                self.refused(&e);
                SampleOutcome::Rejected(e)
            }
        }
    }

    /// Back to coarse alignment from the configured position, at the encoder's angle now
    /// (the counters kept).
    pub fn restart_alignment(&mut self) {
        let cfg = NavigatorConfig {
            table_angle_rad: self.last_angle_rad,
            ..self.cfg
        };
        if let Ok(front) = Front::new(cfg) {
            self.front = front;
            self.fine_end = None;
            self.waiting_fix = None;
            self.fix_in_flight = None;
        }
    }

    /// Marks the navigation side as resumed from a checkpoint (module [`super::warm`]): the
    /// first sample is checked against its age.
    pub fn mark_resumed(&mut self) {
        self.resumed_from = self.last_imu_seq;
    }

    /// The sequence number of the last sample read.
    pub fn last_imu_seq(&self) -> Option<u32> {
        self.last_imu_seq
    }

    /// The table angle the navigation side last used (rad).
    pub fn last_angle_rad(&self) -> f64 {
        self.last_angle_rad
    }

    fn refused(&mut self, e: &NavigatorError) {
        bump(match e {
            NavigatorError::Ins(_) => &mut self.counters.ins_rejected,
            _ => &mut self.counters.navigator_refused,
        });
    }

    /// Takes the filter's answer (module doc): feeds the correction back, counts a fix's
    /// verdict, and keeps the report at the end of fine alignment. A refusal is counted.
    pub fn on_outcome(&mut self, outcome: &FilterOutcome) -> Result<NavigatorStep, NavigatorError> {
        if self.fix_in_flight == Some(outcome.id) {
            self.fix_in_flight = None;
            let verdict = outcome.result.ok().and_then(|r| r.update);
            self.last_fix = verdict;
            bump(if verdict.is_some_and(|u| u.is_accepted()) {
                &mut self.counters.uplink_applied
            } else {
                &mut self.counters.uplink_refused
            });
        }
        match self.front.apply(outcome) {
            Ok(step) => {
                if step.transition && step.mode == Mode::Navigate && self.fine_end.is_none() {
                    self.fine_end = Some(self.front.report());
                }
                Ok(step)
            }
            Err(e) => {
                self.refused(&e);
                Err(e)
            }
        }
    }

    /// The gate's verdict on the last fix whose outcome is in.
    pub fn last_fix(&self) -> Option<Update> {
        self.last_fix
    }

    /// The counters.
    pub fn counters(&self) -> NavCounters {
        self.counters
    }

    /// The solution at the last update (meaningless before the coarse solution).
    pub fn solution(&self) -> Solution {
        self.front.ins().solution()
    }

    /// The navigator's snapshot now: mode, attitude, σ's, estimates, counters.
    pub fn report(&self) -> NavigatorReport {
        self.front.report()
    }

    /// The snapshot at the end of fine alignment, once it has ended.
    pub fn fine_end(&self) -> Option<NavigatorReport> {
        self.fine_end
    }

    /// The alignment telemetry now.
    pub fn alignment_report(&self) -> rins_telemetry::AlignmentReport {
        rins_telemetry::AlignmentReport::from_navigator(
            &self.front.report(),
            self.counters.navigator_refused,
        )
    }

    /// The navigation side.
    pub fn front(&self) -> &Front {
        &self.front
    }
}

/// Runs a job on the stage and applies its outcome at once: what the filter task and the
/// next IMU sample do, inline. Then issues a fix that waited, and settles it too.
pub fn settle(nav: &mut NavLoop, stage: &mut FilterStage, job: Option<FilterJob>) {
    let mut job = job;
    while let Some(j) = job {
        let outcome = stage.run(&j);
        let _ = nav.on_outcome(&outcome);
        job = nav.next_fix_job();
    }
}
