//! `rins-sim replay`: a recorded IMU log through the same loop as `run` (docs/physics.md
//! §12), optionally aligned from the log's position first, optionally compensated with a
//! calibration, optionally against a truth (a scenario: then `errors.csv` and the summary's
//! errors are those `run` writes).
//!
//! The log is read one record ahead of the loop and never held: memory does not grow with
//! its length. A refused record (its line or offset named) is a lost sample: the loop sees
//! the sequence gap and bridges or counts it, as for a dropped sample.

use std::path::Path;
use std::time::Instant;

use nalgebra::Vector3;
use rins_core::attitude::Euler;
use rins_core::filter::{BiasModel, FilterConfig};
use rins_core::ins::{Ins, InsConfig};
use rins_core::navigator::{Base, Mode, Navigator, NavigatorConfig};
use rins_core::strapdown::Vertical;
use serde::Serialize;

use crate::alignment::{self, AlignRow, AlignmentSummary};
use crate::calibration::Calibration;
use crate::errors::{RAD_TO_ARCMIN, RAD_TO_ARCSEC};
use crate::log::{self, LogError, LogFormat, LogHeader, LogReader, LogRecord};
use crate::run::{Counters, PositionErrors, Recorder, RecorderOutputs, Row};
use crate::scenario::Scenario;

use crate::units::{DEG_PER_H, UG};
/// At most this many refused records are listed in the summary (all are counted).
const ERRORS_LISTED: usize = 20;

/// Alignment before navigation (docs/physics.md §9–§10).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlignOptions {
    /// Moored (swaying) base: inertial-frame coarse alignment and known-position updates;
    /// else a static base with zero-velocity updates.
    pub moored: bool,
    /// Coarse alignment (s).
    pub coarse_s: f64,
    /// Fine alignment (s).
    pub fine_s: f64,
}

/// How to replay.
#[derive(Clone, Debug, Default)]
pub struct ReplayOptions {
    /// N, instead of the log's (or the default 2).
    pub samples_per_update: Option<u8>,
    /// Start of the window (s, log time): earlier samples are skipped.
    pub from_s: Option<f64>,
    /// End of the window (s, log time): later samples are not read.
    pub to_s: Option<f64>,
    /// The truth.
    pub truth: Option<Scenario>,
    /// Sensor error compensation.
    pub calibration: Option<Calibration>,
    /// Align first.
    pub align: Option<AlignOptions>,
    /// Interval of the CSV rows (s); default the truth's, else 60 s.
    pub csv_interval_s: Option<f64>,
}

/// One row of `solution.csv`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SolutionRow {
    /// Time (s, log time).
    pub t_s: f64,
    /// Latitude (deg).
    pub lat_deg: f64,
    /// Longitude (deg).
    pub lon_deg: f64,
    /// Height (m).
    pub height_m: f64,
    /// Velocity ENU (m/s).
    pub v_enu_m_per_s: [f64; 3],
    /// Body pitch, roll, yaw (deg).
    pub attitude_deg: [f64; 3],
    /// Encoder angle (deg).
    pub table_angle_deg: f64,
}

/// What the log held.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LogCounters {
    /// The format.
    pub format: Option<LogFormat>,
    /// Records read (good or refused).
    pub records: u64,
    /// Records refused by the reader (malformed, non-finite, time going back, truncated).
    pub refused_records: u64,
    /// Records outside the window.
    pub outside_window: u64,
    /// The first refused records, with their line or byte offset.
    pub errors: Vec<LogError>,
}

/// The alignment's result without a truth: what the filter believes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AlignmentEstimate {
    /// Time the fine alignment ended (s, log time).
    pub end_s: f64,
    /// Attitude of b: pitch, roll, yaw (deg).
    pub attitude_deg: [f64; 3],
    /// σ of the heading (arcmin).
    pub heading_sigma_arcmin: f64,
    /// σ of φ_E, φ_N (arcsec).
    pub level_sigma_arcsec: [f64; 2],
    /// ε̂ in s (°/h).
    pub drift_estimate_deg_per_h: [f64; 3],
    /// ∇̂ in s (µg).
    pub bias_estimate_ug: [f64; 3],
}

/// `summary.json` of a replay: `run`'s fields where they mean the same, and the log's.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReplaySummary {
    /// The log's file name.
    pub name: String,
    /// The log's header `source`.
    pub description: String,
    /// The log's path.
    pub source: String,
    /// Navigated time (s).
    pub duration_s: f64,
    /// IMU rate (Hz).
    pub imu_rate_hz: f64,
    /// N.
    pub samples_per_update: u8,
    /// Navigation updates run.
    pub steps: u64,
    /// Updates the records fed make (fed / N).
    pub steps_expected: u64,
    /// Records fed to the loop.
    pub samples: u64,
    /// Wall time (s).
    pub wall_s: f64,
    /// Errors at the end (with a truth).
    #[serde(rename = "final", skip_serializing_if = "Option::is_none")]
    pub final_: Option<PositionErrors>,
    /// Largest absolute errors (with a truth).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_abs: Option<PositionErrors>,
    /// The solution at the end.
    pub final_solution: Option<SolutionRow>,
    /// Loop events.
    pub counters: Counters,
    /// The log.
    pub log: LogCounters,
    /// The header.
    pub header: LogHeader,
    /// The process's peak resident memory at the end (kB, Linux `VmHWM`): a replay's
    /// memory does not grow with the log.
    pub peak_rss_kb: Option<u64>,
    /// The alignment against the truth (with `--align` and a truth).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alignment: Option<AlignmentSummary>,
    /// The alignment's own estimate (with `--align`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alignment_estimate: Option<AlignmentEstimate>,
}

/// A finished replay.
#[derive(Clone, Debug)]
pub struct ReplayOutput {
    /// The summary.
    pub summary: ReplaySummary,
    /// `solution.csv`.
    pub solution: Vec<SolutionRow>,
    /// `errors.csv` (with a truth).
    pub rows: Vec<Row>,
    /// `alignment.csv` (with `--align` and a truth).
    pub align_rows: Vec<AlignRow>,
}

/// Why a replay could not run.
#[derive(Clone, Debug, PartialEq)]
pub enum ReplayError {
    /// The log cannot be read (header, format, I/O).
    Log(LogError),
    /// The loop refused its configuration.
    Config(String),
}

impl std::fmt::Display for ReplayError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Log(e) => write!(f, "{e}"),
            Self::Config(s) => write!(f, "configuration refused: {s}"),
        }
    }
}

fn solution_row(ins: &Ins, time_offset_s: f64) -> SolutionRow {
    let s = ins.solution();
    let a: Euler = s.attitude_b();
    SolutionRow {
        t_s: s.time_s + time_offset_s,
        lat_deg: s.nav.lat_rad.to_degrees(),
        lon_deg: s.nav.lon_rad.to_degrees(),
        height_m: s.nav.height_m,
        v_enu_m_per_s: s.nav.v_n_m_per_s,
        attitude_deg: [a.pitch_rad, a.roll_rad, a.yaw_rad].map(f64::to_degrees),
        table_angle_deg: s.table_angle_rad.to_degrees(),
    }
}

/// The navigator's configuration for a log: the header's (or the truth's) position, Q from
/// the loop's noise figures, constant drift and bias with the simulator's default priors.
fn navigator_config(
    a: &AlignOptions,
    cfg: InsConfig,
    lat_rad: f64,
    lon_rad: f64,
    height_m: f64,
    yaw_guess_rad: f64,
    angle_rad: f64,
) -> NavigatorConfig {
    let (level0, heading0) = if a.moored {
        (1e-2, 5f64.to_radians())
    } else {
        (1e-3, 1f64.to_radians())
    };
    let constant = BiasModel::Constant {
        random_walk_per_sqrt_s: 0.0,
    };
    let mut n = NavigatorConfig::at(lat_rad, lon_rad, height_m);
    n.ins = cfg;
    n.attitude_guess = Euler {
        yaw_rad: yaw_guess_rad,
        ..Euler::default()
    };
    n.table_angle_rad = angle_rad;
    n.base = if a.moored {
        Base::Moored {
            position_sigma_m: 1.0,
        }
    } else {
        Base::Static {
            zero_velocity_sigma_m_per_s: 1e-3,
        }
    };
    n.coarse_s = a.coarse_s;
    n.fine_s = a.fine_s;
    n.filter = FilterConfig {
        sigma0_level_rad: level0,
        sigma0_heading_rad: heading0,
        sigma0_horizontal_m: 1.0,
        sigma0_drift_rad_per_s: 0.01 * DEG_PER_H,
        sigma0_bias_m_per_s2: 100.0 * UG,
        arw_rad_per_sqrt_s: [cfg.gyro_arw_rad_per_sqrt_s; 3],
        vrw_m_per_s_per_sqrt_s: [cfg.accel_vrw_m_per_s_per_sqrt_s; 3],
        drift_model: constant,
        bias_model: constant,
        vertical_hold: matches!(cfg.vertical, Vertical::Hold),
        ..FilterConfig::default()
    };
    n
}

/// The loop: plain, or aligning first.
enum Core {
    Plain(Box<Ins>),
    Aligning(Box<Navigator>),
}

/// Where updates go: against a truth (the run's recorder), or nowhere but the solution.
enum Sink<'a> {
    Truth(Box<Recorder<'a>>),
    Bare(&'a mut Counters),
}

impl Sink<'_> {
    fn refused(&mut self, e: &dyn crate::run::Refusal) {
        match self {
            Self::Truth(r) => r.refused(e),
            Self::Bare(c) => c.refused(e),
        }
    }
}

struct Engine<'a> {
    core: Core,
    sink: Sink<'a>,
    time_offset_s: f64,
    csv_interval_s: f64,
    next_row_s: f64,
    dt_s: f64,
    solution: Vec<SolutionRow>,
    align_rows: Vec<AlignRow>,
    next_trace_s: f64,
    started: bool,
    alignment: Option<AlignmentSummary>,
    estimate: Option<AlignmentEstimate>,
    fed: u64,
    true_drift_bias: (Vector3<f64>, Vector3<f64>),
}

impl Engine<'_> {
    fn ins(&self) -> &Ins {
        match &self.core {
            Core::Plain(i) => i,
            Core::Aligning(n) => n.ins(),
        }
    }

    /// The solution row, at the CSV interval and at the end.
    fn record_solution(&mut self, is_last: bool) {
        let t = self.ins().time_s();
        if t >= self.next_row_s - 0.5 * self.dt_s || is_last {
            self.solution
                .push(solution_row(self.ins(), self.time_offset_s));
            self.next_row_s += self.csv_interval_s;
        }
    }

    fn feed(&mut self, r: &LogRecord, is_last: bool) {
        self.fed += 1;
        let (s, angle) = (&r.sample, r.table_angle_rad);
        match &mut self.core {
            Core::Plain(ins) => {
                let before = ins.updates();
                match &mut self.sink {
                    Sink::Truth(rec) => rec.feed(ins, s, angle, is_last),
                    Sink::Bare(c) => {
                        if let Err(e) = ins.feed_sample(s, angle) {
                            c.refused(&e);
                        }
                    }
                }
                if ins.updates() != before {
                    self.record_solution(is_last);
                }
            }
            Core::Aligning(nav) => {
                let step = match nav.feed(s, angle) {
                    Ok(step) => step,
                    Err(e) => return self.sink.refused(&e),
                };
                self.aligning(step, is_last);
            }
        }
    }

    fn aligning(&mut self, step: rins_core::navigator::NavigatorStep, is_last: bool) {
        let Core::Aligning(nav) = &mut self.core else {
            return;
        };
        if !self.started {
            self.started = true;
            if let Sink::Truth(rec) = &mut self.sink {
                rec.first_row(nav.ins());
            }
        }
        let t = nav.ins().time_s();
        if let Sink::Truth(rec) = &mut self.sink {
            if step.nav_updated && step.mode != Mode::Navigate && t >= self.next_trace_s {
                let truth = rec.truth_at(t);
                self.align_rows.push(alignment::trace_row(nav, &truth));
                self.next_trace_s += 1.0;
            }
        }
        if step.transition && step.mode == Mode::Navigate {
            let rep = nav.report();
            let a = rep.attitude_b;
            let sl = rep.sigma_level_rad.unwrap_or([0.0; 2]);
            self.estimate = Some(AlignmentEstimate {
                end_s: t + self.time_offset_s,
                attitude_deg: [a.pitch_rad, a.roll_rad, a.yaw_rad].map(f64::to_degrees),
                heading_sigma_arcmin: rep.sigma_heading_rad.unwrap_or(0.0) * RAD_TO_ARCMIN,
                level_sigma_arcsec: sl.map(|x| x * RAD_TO_ARCSEC),
                drift_estimate_deg_per_h: rep.drift_s_rad_per_s.map(|x| x / DEG_PER_H),
                bias_estimate_ug: rep.bias_s_m_per_s2.map(|x| x / UG),
            });
            if let Sink::Truth(rec) = &mut self.sink {
                let truth = rec.truth_at(t);
                self.align_rows.push(alignment::trace_row(nav, &truth));
                let (d, b) = &self.true_drift_bias;
                self.alignment = Some(alignment::summary(nav, &truth, d, b));
                rec.track_max = true;
            }
        }
        if !step.nav_updated {
            return;
        }
        if let Sink::Truth(rec) = &mut self.sink {
            if let Some(h) = rec.updated(nav.ins(), is_last) {
                let _ = nav.set_height_reference(h);
            }
        }
        if step.mode == Mode::Navigate || is_last {
            self.record_solution(is_last);
        }
    }
}

/// The records of `reader` in the window, one ahead, into `feed(record, is_last)`; the first
/// in-window record is preceded by `start(t_start_s, angle_rad)` with the time and encoder
/// angle just before it.
fn drive<S>(
    reader: &mut dyn LogReader,
    opts: &ReplayOptions,
    counters: &mut LogCounters,
    progress: &mut dyn FnMut(u64, u64),
    state: &mut S,
    mut start: impl FnMut(&mut S, f64, f64) -> Result<(), ReplayError>,
    mut feed: impl FnMut(&mut S, &LogRecord, bool),
) -> Result<(), ReplayError> {
    let h = reader.header().clone();
    let eps = 1e-6 * h.dt_s();
    let (mut t_start, mut angle0) = (h.t0_s, h.table_angle_rad);
    let mut pending: Option<LogRecord> = None;
    let mut started = false;
    while let Some(next) = reader.next_record() {
        counters.records += 1;
        if counters.records & 0xffff == 0 {
            progress(reader.position(), 0);
        }
        let mut r = match next {
            Ok(r) => r,
            Err(e) if e.is_fatal() => return Err(ReplayError::Log(e)),
            Err(e) => {
                counters.refused_records += 1;
                if counters.errors.len() < ERRORS_LISTED {
                    counters.errors.push(e);
                }
                continue;
            }
        };
        if opts.from_s.is_some_and(|f| r.t_s - r.sample.dt_s < f - eps) {
            counters.outside_window += 1;
            (t_start, angle0) = (r.t_s, r.table_angle_rad);
            continue;
        }
        if opts.to_s.is_some_and(|t| r.t_s > t + eps) {
            counters.outside_window += 1;
            break;
        }
        if let Some(c) = &opts.calibration {
            c.apply(&mut r.sample);
        }
        if !started {
            started = true;
            start(state, t_start, angle0)?;
        }
        if let Some(p) = pending.replace(r) {
            feed(state, &p, false);
        }
    }
    if let Some(p) = pending {
        feed(state, &p, true);
    }
    progress(reader.position(), 0);
    Ok(())
}

/// Replays the log at `path` (`-`: standard input); `progress(bytes read, 0)` now and then.
pub fn replay(
    path: &Path,
    opts: &ReplayOptions,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<ReplayOutput, ReplayError> {
    let reader = log::open(path).map_err(ReplayError::Log)?;
    let name = path
        .file_name()
        .map_or_else(|| "stdin".to_string(), |n| n.to_string_lossy().into_owned());
    replay_reader(reader, &name, &path.display().to_string(), opts, progress)
}

/// Replays from an open `reader`; `name` and `source` go into the summary.
pub fn replay_reader(
    mut reader: Box<dyn LogReader>,
    name: &str,
    source: &str,
    opts: &ReplayOptions,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<ReplayOutput, ReplayError> {
    let start_wall = Instant::now();
    let format = Some(reader.format());
    let h = reader.header().clone();
    let mut cfg = h.ins_config();
    if let Some(n) = opts.samples_per_update {
        cfg.samples_per_update = n;
    }
    let dt = h.dt_s();
    let csv_interval_s = opts
        .csv_interval_s
        .or(opts.truth.as_ref().map(|t| t.file.csv_interval_s))
        .unwrap_or(60.0);
    let mut log_counters = LogCounters {
        format,
        records: 0,
        refused_records: 0,
        outside_window: 0,
        errors: Vec::new(),
    };
    let mut counters = Counters::default();
    let mut rows = Vec::new();
    let mut max_abs = PositionErrors::default();
    let mut last: Option<(u64, PositionErrors)> = None;
    let mut engine: Option<Engine<'_>> = None;
    let mut outputs = Some(RecorderOutputs {
        max_abs: &mut max_abs,
        rows: &mut rows,
        counters: &mut counters,
        last: &mut last,
    });
    let mut bare_counters = Counters::default();
    let mut bare = Some(&mut bare_counters);
    let truth = opts.truth.as_ref();
    drive(
        reader.as_mut(),
        opts,
        &mut log_counters,
        progress,
        &mut engine,
        |engine, t_start, angle0| {
            let mut init = h.initial_state(angle0);
            let sink = match (truth, outputs.take()) {
                (Some(sc), Some(out)) => {
                    let rec = Recorder::new(sc, t_start, dt, csv_interval_s, out);
                    let t0 = rec.truth0();
                    init.lat_rad = t0.lat_rad;
                    init.lon_rad = t0.lon_rad;
                    init.height_m = t0.height_m;
                    init.v_enu_m_per_s = t0.v_enu_m_per_s.into();
                    init.attitude_b = t0.attitude;
                    Sink::Truth(Box::new(rec))
                }
                _ => Sink::Bare(
                    bare.take()
                        .ok_or(ReplayError::Config("started twice".into()))?,
                ),
            };
            let core = match &opts.align {
                None => Core::Plain(Box::new(
                    Ins::new(cfg, init).map_err(|e| ReplayError::Config(format!("{e:?}")))?,
                )),
                Some(a) => Core::Aligning(Box::new(
                    Navigator::new(navigator_config(
                        a,
                        cfg,
                        init.lat_rad,
                        init.lon_rad,
                        init.height_m,
                        init.attitude_b.yaw_rad,
                        angle0,
                    ))
                    .map_err(|e| ReplayError::Config(format!("{e:?}")))?,
                )),
            };
            let true_drift_bias = truth.map_or((Vector3::zeros(), Vector3::zeros()), |sc| {
                (sc.errors.gyro.bias, sc.errors.accel.bias)
            });
            let mut e = Engine {
                core,
                sink,
                time_offset_s: t_start,
                csv_interval_s,
                next_row_s: csv_interval_s,
                dt_s: dt,
                solution: Vec::new(),
                align_rows: Vec::new(),
                next_trace_s: 0.0,
                started: false,
                alignment: None,
                estimate: None,
                fed: 0,
                true_drift_bias,
            };
            if let Core::Plain(ins) = &e.core {
                e.solution.push(solution_row(ins, t_start));
                if let Sink::Truth(rec) = &mut e.sink {
                    rec.first_row(ins);
                }
            } else if let Sink::Truth(rec) = &mut e.sink {
                rec.track_max = false;
            }
            *engine = Some(e);
            Ok(())
        },
        |engine, r, is_last| {
            if let Some(e) = engine.as_mut() {
                e.feed(r, is_last);
            }
        },
    )?;
    let engine = engine;
    let mut summary_parts = None;
    if let Some(mut e) = engine {
        if let Core::Plain(ins) = &mut e.core {
            let before = ins.updates();
            let _ = ins.flush();
            if ins.updates() != before {
                e.solution.push(solution_row(ins, e.time_offset_s));
            }
        }
        let status = e.ins().solution().status;
        let time_s = e.ins().time_s();
        let updates = e.ins().updates();
        let final_solution = e.solution.last().copied();
        summary_parts = Some((
            status,
            time_s,
            updates,
            e.fed,
            final_solution,
            e.solution,
            e.align_rows,
            e.alignment,
            e.estimate,
            matches!(e.sink, Sink::Truth(_)),
            e.time_offset_s,
        ));
    }
    let with_truth = summary_parts.as_ref().is_some_and(|p| p.9);
    let mut counters = if with_truth { counters } else { bare_counters };
    let (status, time_s, updates, fed, final_solution, solution, align_rows, alignment, estimate) =
        match summary_parts {
            Some((s, t, u, f, fs, sol, mut ar, al, est, _, offset)) => {
                // errors.csv and alignment.csv in log time, as solution.csv.
                for r in &mut rows {
                    r.t_s += offset;
                }
                for r in &mut ar {
                    r.t_s += offset;
                }
                (Some(s), t, u, f, fs, sol, ar, al, est)
            }
            None => (None, 0.0, 0, 0, None, Vec::new(), Vec::new(), None, None),
        };
    if let Some(s) = status {
        counters.filled_samples = s.filled_samples;
        counters.lost_samples = s.lost_samples;
        counters.withdrawn_samples = s.withdrawn_samples;
    }
    counters.clock_error_s = 0.0;
    let fin = last.map(|(_, e)| e);
    let n = u64::from(cfg.samples_per_update.max(1));
    Ok(ReplayOutput {
        summary: ReplaySummary {
            name: name.to_string(),
            description: h.source.clone(),
            source: source.to_string(),
            duration_s: time_s,
            imu_rate_hz: h.imu_rate_hz,
            samples_per_update: cfg.samples_per_update,
            steps: updates,
            steps_expected: fed / n,
            samples: fed,
            wall_s: start_wall.elapsed().as_secs_f64(),
            final_: if with_truth { fin } else { None },
            max_abs: with_truth.then_some(max_abs),
            final_solution,
            counters,
            log: log_counters,
            header: h,
            peak_rss_kb: peak_rss_kb(),
            alignment,
            alignment_estimate: estimate,
        },
        solution,
        rows: if with_truth { rows } else { Vec::new() },
        align_rows,
    })
}

/// The process's peak resident set (kB) from `/proc/self/status`, where there is one.
fn peak_rss_kb() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let l = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    l.split_whitespace().nth(1)?.parse().ok()
}
