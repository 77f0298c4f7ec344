//! One scenario, the whole loop: controller → table → IMU → `Ins`, with the errors of every
//! update against the truth.

use std::time::Instant;

use rins_core::ins::{InitialState, Ins, InsConfig, Solution};
use rins_core::motor::MotorDriver;
use rins_core::sensors::ImuSample;
use rins_core::strapdown::NavState;
use rins_core::strapdown::Vertical;
use rins_core::turntable::{ControllerConfig, TableController, TableFault, TableMode};

use crate::truth::follow::Follower;
use serde::Serialize;

use crate::alignment::{AlignRow, Aligned, AlignmentSummary};
use crate::delivery::Delivery;
use crate::errors::{RAD_TO_ARCMIN, RAD_TO_ARCSEC};
use crate::imu::{ErrorModel, Synth};
use crate::rig::Rig;
use crate::scenario::Scenario;
use crate::table::SimTable;
use crate::truth::BodyTruth;

/// One row of `errors.csv`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Row {
    /// Time (s).
    pub t_s: f64,
    /// δL (arcmin).
    pub dlat_arcmin: f64,
    /// δλ (arcmin).
    pub dlon_arcmin: f64,
    /// Horizontal position error (m).
    pub dpos_m: f64,
    /// Velocity error east (m/s).
    pub dve_m_per_s: f64,
    /// Velocity error north (m/s).
    pub dvn_m_per_s: f64,
    /// Velocity error up (m/s).
    pub dvu_m_per_s: f64,
    /// Body pitch error (arcsec).
    pub dpitch_arcsec: f64,
    /// Body roll error (arcsec).
    pub droll_arcsec: f64,
    /// Body yaw error (arcsec).
    pub dyaw_arcsec: f64,
    /// Encoder angle (deg).
    pub table_angle_deg: f64,
}

impl Row {
    /// Time and the nine errors, in the order of `errors.csv` (the table angle left out).
    pub fn errors(&self) -> [f64; 10] {
        [
            self.t_s,
            self.dlat_arcmin,
            self.dlon_arcmin,
            self.dpos_m,
            self.dve_m_per_s,
            self.dvn_m_per_s,
            self.dvu_m_per_s,
            self.dpitch_arcsec,
            self.droll_arcsec,
            self.dyaw_arcsec,
        ]
    }
}

/// Position errors (the `final` and `max_abs` of the summary).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize)]
pub struct PositionErrors {
    /// δL (arcmin).
    pub dlat_arcmin: f64,
    /// δλ (arcmin).
    pub dlon_arcmin: f64,
    /// Horizontal position error (m).
    pub dpos_m: f64,
}

/// What the loop counted.
#[derive(Clone, Debug, PartialEq, Default, Serialize)]
pub struct Counters {
    /// IMU samples refused by the loop, by error kind.
    pub refused_samples: u64,
    /// Refusals by `InsError` kind.
    pub refused_by_kind: Vec<(String, u64)>,
    /// Samples bridged over short gaps.
    pub filled_samples: u32,
    /// Samples lost in gaps too long to bridge.
    pub lost_samples: u32,
    /// Samples accepted after a gap and withdrawn when a later one was numbered inside it
    /// (an early or stray-numbered sample; its slot bridged instead).
    pub withdrawn_samples: u32,
    /// IMU delivery faults injected.
    pub imu_faults_injected: u64,
    /// The table controller's mode at the end.
    pub final_table_mode: Option<TableMode>,
    /// Table faults detected (time s, fault).
    pub table_faults: Vec<(f64, TableFault)>,
    /// Last loop error, if any.
    pub last_error: Option<String>,
    /// The loop's clock minus true time at the end of the run (s): zero for a clean run (to
    /// the rounding of summing the periods), off by whatever a fault put on or kept off it.
    pub clock_error_s: f64,
}

/// `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub name: String,
    /// Its description.
    pub description: String,
    /// Where it came from.
    pub source: String,
    /// Simulated time (s).
    pub duration_s: f64,
    /// IMU rate (Hz).
    pub imu_rate_hz: f64,
    /// N.
    pub samples_per_update: u8,
    /// Seed.
    pub seed: u64,
    /// Navigation updates run.
    pub steps: u64,
    /// Updates a run without lost samples makes (samples / N); fewer means samples were
    /// refused and not bridged.
    pub steps_expected: u64,
    /// IMU samples simulated.
    pub samples: u64,
    /// Wall time of the run (s); the only field that differs between identical runs.
    pub wall_s: f64,
    /// Errors at the end.
    #[serde(rename = "final")]
    pub final_: PositionErrors,
    /// Largest absolute errors over every update.
    pub max_abs: PositionErrors,
    /// Loop and table events.
    pub counters: Counters,
    /// The alignment at the end of fine alignment (scenarios with `[align]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alignment: Option<AlignmentSummary>,
}

/// A finished run.
#[derive(Clone, Debug)]
pub struct RunOutput {
    /// The summary.
    pub summary: Summary,
    /// One row per `csv_interval_s`, first and last update included.
    pub rows: Vec<Row>,
    /// The alignment trace (every second until navigation starts); empty without `[align]`.
    pub align_rows: Vec<AlignRow>,
    /// The table's scheduled angle over its first two cycles ([`crate::table_trace`]):
    /// `(t_s, angle_deg)`; empty for a table that never turns.
    pub table_trace: Vec<(f64, f64)>,
}

/// Why a run could not start.
#[derive(Clone, Debug, PartialEq)]
pub enum RunError {
    /// The loop refused its configuration.
    Config(String),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Config(s) => write!(f, "configuration refused: {s}"),
        }
    }
}

pub(crate) fn position_errors(
    nav: &NavState,
    t: &BodyTruth,
    rm: f64,
    rn_cos: f64,
) -> PositionErrors {
    position_errors_at(nav, t.lat_rad, t.lon_rad, rm, rn_cos)
}

/// [`position_errors`] against a true latitude and longitude (rad).
#[inline]
fn position_errors_at(
    nav: &NavState,
    lat_rad: f64,
    lon_rad: f64,
    rm: f64,
    rn_cos: f64,
) -> PositionErrors {
    let dlat = nav.lat_rad - lat_rad;
    let tau = core::f64::consts::TAU;
    let mut dlon = nav.lon_rad - lon_rad;
    if dlon.abs() > core::f64::consts::PI {
        dlon -= tau * (dlon / tau).round();
    }
    PositionErrors {
        dlat_arcmin: dlat * RAD_TO_ARCMIN,
        dlon_arcmin: dlon * RAD_TO_ARCMIN,
        dpos_m: ((dlat * rm).powi(2) + (dlon * rn_cos).powi(2)).sqrt(),
    }
}

fn wrap_deg_arcsec(d_rad: f64) -> f64 {
    rins_core::turntable::angle::wrap_pi(d_rad) * RAD_TO_ARCSEC
}

/// The row of `sol` against the truth `t`, with the body attitude the loop reports (through
/// both gimbals on a two-axis table).
pub(crate) fn row(sol: &Solution, t: &BodyTruth, e: &PositionErrors) -> Row {
    let att = &sol.attitude_b();
    let v = sol.nav.v_n_m_per_s;
    Row {
        t_s: sol.time_s,
        dlat_arcmin: e.dlat_arcmin,
        dlon_arcmin: e.dlon_arcmin,
        dpos_m: e.dpos_m,
        dve_m_per_s: v[0] - t.v_enu_m_per_s.x,
        dvn_m_per_s: v[1] - t.v_enu_m_per_s.y,
        dvu_m_per_s: v[2] - t.v_enu_m_per_s.z,
        dpitch_arcsec: wrap_deg_arcsec(att.pitch_rad - t.attitude.pitch_rad),
        droll_arcsec: wrap_deg_arcsec(att.roll_rad - t.attitude.roll_rad),
        dyaw_arcsec: wrap_deg_arcsec(att.yaw_rad - t.attitude.yaw_rad),
        table_angle_deg: sol.table_angle_rad.to_degrees(),
    }
}

/// Runs `sc`; `progress(done, total)` is called every 65 536 samples.
pub fn run(sc: &Scenario, progress: &mut dyn FnMut(u64, u64)) -> Result<RunOutput, RunError> {
    if let Some(dual) = &sc.table.dual {
        return crate::dual_run::run_scenario(sc, dual, progress);
    }
    let start = Instant::now();
    let Setup {
        dt,
        total,
        truth0,
        angle,
        init,
        cfg,
        mut ctl,
        mut rig,
        mut delivery,
    } = setup(sc)?;
    let mut tally = Tally::default();
    let mut rec = tally.recorder(sc, dt);
    let mut parts = Parts {
        rig: &mut rig,
        ctl: &mut ctl,
        delivery: &mut delivery,
        total,
        progress,
    };
    let (status, time_s, align_rows, alignment) = match &sc.align {
        None => {
            let mut ins = Ins::new(cfg, init).map_err(|e| RunError::Config(format!("{e:?}")))?;
            rec.first_row(&ins);
            parts.drive(&mut rec, |rec, s, a, _, last| {
                rec.feed(&mut ins, s, a, last)
            });
            // A sample held after a gap at the very end: bridged from the history alone.
            let _ = ins.flush();
            (ins.solution().status, ins.time_s(), Vec::new(), None)
        }
        Some(a) => {
            let ncfg = crate::alignment::navigator_config(sc, a, cfg, &truth0, angle);
            let mut al = Aligned::new(sc, a, ncfg).map_err(RunError::Config)?;
            rec.track_max = false;
            parts.drive(&mut rec, |rec, s, ang, _, last| al.feed(rec, s, ang, last));
            let (status, time_s) = (al.nav.ins().solution().status, al.nav.ins().time_s());
            (status, time_s, al.rows, al.summary)
        }
    };
    tally.counters.imu_faults_injected = delivery.injected;
    tally.counters.final_table_mode = Some(ctl.mode());
    let done = Done {
        start,
        status,
        time_s,
        total,
        dt,
        alignment,
    };
    let trace =
        crate::table_trace::scheduled(&sc.table.schedule, sc.table.start_angle_rad, sc.duration_s);
    Ok(done.output(sc, tally, align_rows, trace))
}

/// What a run's [`Recorder`] writes into.
#[derive(Default)]
pub(crate) struct Tally {
    pub(crate) counters: Counters,
    pub(crate) rows: Vec<Row>,
    pub(crate) max_abs: PositionErrors,
    /// The update count and the position errors at the last update the loop saw.
    pub(crate) last: Option<(u64, PositionErrors)>,
}

impl Tally {
    /// A recorder into this tally against `sc`'s truth from its time 0, rows every
    /// `csv_interval_s`, the loop's period `dt_s`.
    pub(crate) fn recorder<'a>(&'a mut self, sc: &'a Scenario, dt_s: f64) -> Recorder<'a> {
        Recorder::new(
            sc,
            0.0,
            dt_s,
            sc.file.csv_interval_s,
            RecorderOutputs {
                max_abs: &mut self.max_abs,
                rows: &mut self.rows,
                counters: &mut self.counters,
                last: &mut self.last,
            },
        )
    }
}

/// How a run ended: what [`RunOutput`] is made of besides its [`Tally`].
pub(crate) struct Done {
    pub(crate) start: Instant,
    pub(crate) status: rins_core::ins::SolutionStatus,
    pub(crate) time_s: f64,
    pub(crate) total: u64,
    pub(crate) dt: f64,
    pub(crate) alignment: Option<AlignmentSummary>,
}

impl Done {
    /// The run's output: its summary, rows, alignment trace and table trace.
    pub(crate) fn output(
        self,
        sc: &Scenario,
        tally: Tally,
        align_rows: Vec<AlignRow>,
        table_trace: Vec<(f64, f64)>,
    ) -> RunOutput {
        let f = &sc.file;
        let Self {
            start,
            status,
            time_s,
            total,
            dt,
            alignment,
        } = self;
        let Tally {
            mut counters,
            rows,
            max_abs,
            last,
        } = tally;
        let fin = last.map_or(PositionErrors::default(), |(_, e)| e);
        let steps = last.map_or(0, |(n, _)| n);
        counters.filled_samples = status.filled_samples;
        counters.lost_samples = status.lost_samples;
        counters.withdrawn_samples = status.withdrawn_samples;
        counters.clock_error_s = time_s - total as f64 * dt;
        RunOutput {
            summary: Summary {
                name: f.name.clone(),
                description: f.description.clone(),
                source: sc.source.clone(),
                duration_s: sc.duration_s,
                imu_rate_hz: f.imu_rate_hz,
                samples_per_update: f.samples_per_update,
                seed: f.seed,
                steps,
                steps_expected: total / u64::from(f.samples_per_update),
                samples: total,
                wall_s: start.elapsed().as_secs_f64(),
                final_: fin,
                max_abs,
                counters,
                alignment,
            },
            rows,
            align_rows,
            table_trace,
        }
    }
}

/// The plant, the loop's configuration and its initial state for `sc`: what `run` and
/// `export` share.
pub(crate) struct Setup {
    /// IMU period (s).
    pub(crate) dt: f64,
    /// Samples to simulate.
    pub(crate) total: u64,
    /// The truth at t = 0.
    pub(crate) truth0: BodyTruth,
    /// The encoder's angle at t = 0 (rad).
    pub(crate) angle: f64,
    /// The loop's initial state (the truth's).
    pub(crate) init: InitialState,
    /// The loop's configuration.
    pub(crate) cfg: InsConfig,
    /// The table controller.
    pub(crate) ctl: TableController,
    /// Table, IMU and truth.
    pub(crate) rig: Rig,
    /// The delivery faults.
    pub(crate) delivery: Delivery,
}

/// Builds the [`Setup`] of `sc`.
pub(crate) fn setup(sc: &Scenario) -> Result<Setup, RunError> {
    let f = &sc.file;
    let dt = 1.0 / f.imu_rate_hz;
    let total = (sc.duration_s * f.imu_rate_hz).round() as u64;
    let ts = &sc.table;
    let mut table = SimTable::new(ts.params(ts.start_angle_rad), ts.faults.clone());
    let axis = ts.schedule.axis_b();
    let truth0 = sc.trajectory.at(0.0);
    let angle = table.encoder_angle_rad().unwrap_or(0.0);
    let init = InitialState {
        lat_rad: truth0.lat_rad,
        lon_rad: truth0.lon_rad,
        height_m: truth0.height_m,
        v_enu_m_per_s: truth0.v_enu_m_per_s.into(),
        attitude_b: truth0.attitude,
        table_angle_rad: angle,
        table_rate_rad_per_s: 0.0,
        outer_angle_rad: 0.0,
    };
    let cfg = InsConfig {
        imu_rate_hz: f.imu_rate_hz,
        samples_per_update: f.samples_per_update,
        table_axis_b: axis.into(),
        vertical: sc.vertical,
        lever_arm_s_m: if f.nav.compensate_lever_arm {
            sc.lever_arm_s_m
        } else {
            [0.0; 3]
        },
        max_gap_fill: f
            .nav
            .max_gap_fill
            .unwrap_or(default_gap_fill(f.imu_rate_hz)),
        gyro_arw_rad_per_sqrt_s: white_noise(&sc.errors.gyro, dt),
        accel_vrw_m_per_s_per_sqrt_s: white_noise(&sc.errors.accel, dt),
        encoder_resolution_rad: if ts.encoder_bits == 0 {
            0.0
        } else {
            std::f64::consts::TAU / f64::from(1u32 << ts.encoder_bits.min(31))
        },
        ..InsConfig::default()
    };
    let ctl = TableController::new(
        &ts.schedule,
        ControllerConfig {
            control_rate_hz: ts.control_rate_hz,
            ..ControllerConfig::default()
        },
    )
    .map_err(|e| RunError::Config(format!("{e:?}")))?;
    let synth = Synth::new(axis, sc.lever_arm_s_m.into(), &sc.trajectory);
    let errors = ErrorModel::new(sc.errors, f.seed);
    let rig = Rig::new(sc.trajectory, table, synth, errors, dt, ts.samples_per_tick);
    let delivery = Delivery::new(&f.imu.faults, f.imu.first_sequence);
    Ok(Setup {
        dt,
        total,
        truth0,
        angle,
        init,
        cfg,
        ctl,
        rig,
        delivery,
    })
}

/// The simulated plant and the sample stream, driven sample by sample.
pub(crate) struct Parts<'a> {
    pub(crate) rig: &'a mut Rig,
    pub(crate) ctl: &'a mut TableController,
    pub(crate) delivery: &'a mut Delivery,
    pub(crate) total: u64,
    pub(crate) progress: &'a mut dyn FnMut(u64, u64),
}

/// What [`Parts::drive`] tells its consumer besides the samples.
pub(crate) trait Sink {
    /// The table controller latched `fault` at `t_s`.
    fn table_fault(&mut self, t_s: f64, fault: TableFault);
}

impl Sink for Recorder<'_> {
    fn table_fault(&mut self, t_s: f64, fault: TableFault) {
        self.counters.table_faults.push((t_s, fault));
    }
}

impl Parts<'_> {
    /// Runs every sample through `feed(sink, sample, encoder angle, arrival time, is_last)`
    /// (the arrival time is the plant's clock when the sample is delivered). One copy
    /// per consumer, each its own function: inlined into `run`, the two copies made it too
    /// big for the controller tick and the rig's sample to be inlined into the loop (+6 %
    /// instructions per sample, measured with callgrind).
    #[inline(never)]
    pub(crate) fn drive<R: Sink>(
        &mut self,
        rec: &mut R,
        mut feed: impl FnMut(&mut R, &ImuSample, f64, f64, bool),
    ) {
        let transparent = self.delivery.is_transparent();
        let mut arrived = Vec::with_capacity(2);
        let mut angle = self.rig.table_mut().encoder_angle_rad().unwrap_or(0.0);
        let rig = &mut *self.rig;
        for k in 0..self.total {
            if rig.at_tick_start() {
                let rep = self.ctl.tick(rig.table_mut());
                if let Some(fault) = rep.new_fault {
                    rec.table_fault(rig.time_s(), fault);
                }
            }
            let t0 = rig.time_s();
            rig.next_sample();
            if let Ok(a) = rig.table_mut().encoder_angle_rad() {
                angle = a;
            }
            let is_last = k + 1 == self.total;
            if transparent {
                feed(rec, rig.sample(), angle, rig.time_s(), is_last);
            } else {
                self.delivery
                    .deliver(*rig.sample(), angle, t0, &mut arrived);
                for (sample, sample_angle) in &arrived {
                    feed(rec, sample, *sample_angle, rig.time_s(), is_last);
                }
            }
            if k & 0xffff == 0 {
                (self.progress)(k, self.total);
            }
        }
        (self.progress)(self.total, self.total);
    }
}

/// What the loop does with each sample it hands to `Ins`: the error of every update against
/// the truth, the CSV rows, the refusals.
pub(crate) struct Recorder<'a> {
    needs_height: bool,
    /// The truth at each update.
    truth: Follower,
    dt: f64,
    csv_interval_s: f64,
    next_row_s: f64,
    /// Keep the largest errors (off during alignment: they count from navigation on).
    pub(crate) track_max: bool,
    max_abs: &'a mut PositionErrors,
    rows: &'a mut Vec<Row>,
    counters: &'a mut Counters,
    last: &'a mut Option<(u64, PositionErrors)>,
}

impl Recorder<'_> {
    /// Feeds `sample` to `ins` and records the update it completes.
    #[inline]
    pub(crate) fn feed(&mut self, ins: &mut Ins, sample: &ImuSample, angle: f64, is_last: bool) {
        let result = ins.feed_sample(sample, angle);
        self.record(ins, result, is_last);
    }

    /// [`Self::feed`] on a two-axis table: the inner and outer gimbals' encoder angles.
    pub(crate) fn feed_dual(
        &mut self,
        ins: &mut Ins,
        sample: &ImuSample,
        (inner_rad, outer_rad): (f64, f64),
        is_last: bool,
    ) {
        let result = ins.feed_sample_dual(sample, inner_rad, outer_rad);
        self.record(ins, result, is_last);
    }

    #[inline(always)]
    fn record(
        &mut self,
        ins: &mut Ins,
        result: Result<bool, rins_core::ins::InsError>,
        is_last: bool,
    ) {
        match result {
            Ok(true) => {
                if let Some(h) = self.updated(ins, is_last) {
                    let _ = ins.set_height_reference(h);
                }
            }
            Ok(false) => {}
            Err(e) => self.refused(&e),
        }
    }

    /// The truth at `time_s` (the radii follow a moving body).
    #[inline]
    pub(crate) fn truth_at(&mut self, time_s: f64) -> BodyTruth {
        self.truth.move_to(time_s);
        *self.truth.truth()
    }

    /// Records the update `ins` just ran; returns the height reference to give the loop
    /// (a moving body with a held or damped vertical channel).
    #[inline]
    pub(crate) fn updated(&mut self, ins: &Ins, is_last: bool) -> Option<f64> {
        let time_s = ins.time_s();
        // The place alone: the whole truth waits for a row.
        self.truth.move_to(time_s);
        let (p, (rm, rn_cos)) = (*self.truth.place(), self.truth.radii_m());
        let e = position_errors_at(ins.nav(), p.lat_rad, p.lon_rad, rm, rn_cos);
        if self.track_max {
            let m = &mut *self.max_abs;
            m.dlat_arcmin = m.dlat_arcmin.max(e.dlat_arcmin.abs());
            m.dlon_arcmin = m.dlon_arcmin.max(e.dlon_arcmin.abs());
            m.dpos_m = m.dpos_m.max(e.dpos_m);
        }
        if time_s >= self.next_row_s - 0.5 * self.dt || is_last {
            let truth = *self.truth.truth();
            let r = row(&ins.solution(), &truth, &e);
            self.rows.push(r);
            self.next_row_s += self.csv_interval_s;
        }
        *self.last = Some((ins.updates(), e));
        (self.truth.moving() && self.needs_height).then_some(p.height_m)
    }

    /// The first row (the state the loop starts from).
    pub(crate) fn first_row(&mut self, ins: &Ins) {
        let r = row(
            &ins.solution(),
            self.truth.truth0(),
            &PositionErrors::default(),
        );
        self.rows.push(r);
    }

    #[cold]
    pub(crate) fn refused(&mut self, e: &dyn Refusal) {
        self.counters.refused(e);
    }
}

/// A refusal as [`Counters`] tally it: its kind (the error variant's name) and, for
/// `last_error`, its whole description.
pub(crate) trait Refusal: std::fmt::Debug {
    /// The variant's name.
    fn kind(&self) -> &'static str;
}

impl Refusal for rins_core::ins::InsError {
    fn kind(&self) -> &'static str {
        rins_core::ins::InsError::kind(self)
    }
}

impl Refusal for rins_core::navigator::NavigatorError {
    fn kind(&self) -> &'static str {
        rins_core::navigator::NavigatorError::kind(self)
    }
}

impl Counters {
    /// Counts a sample the loop refused, by the kind of its error.
    #[cold]
    pub(crate) fn refused(&mut self, e: &dyn Refusal) {
        self.refused_samples += 1;
        let kind = e.kind();
        match self.refused_by_kind.iter_mut().find(|(n, _)| n == kind) {
            Some((_, n)) => *n += 1,
            None => self.refused_by_kind.push((kind.to_string(), 1)),
        }
        self.last_error = Some(format!("{e:?}"));
    }
}

/// What a [`Recorder`] writes into.
pub(crate) struct RecorderOutputs<'a> {
    pub(crate) max_abs: &'a mut PositionErrors,
    pub(crate) rows: &'a mut Vec<Row>,
    pub(crate) counters: &'a mut Counters,
    pub(crate) last: &'a mut Option<(u64, PositionErrors)>,
}

impl<'a> Recorder<'a> {
    /// A recorder against `sc`'s truth whose time 0 is the truth's `time_offset_s`, rows every
    /// `csv_interval_s`, the loop's period `dt_s`.
    pub(crate) fn new(
        sc: &'a Scenario,
        time_offset_s: f64,
        dt_s: f64,
        csv_interval_s: f64,
        out: RecorderOutputs<'a>,
    ) -> Self {
        let update_s = f64::from(sc.file.samples_per_update) / sc.file.imu_rate_hz;
        Self {
            needs_height: !matches!(sc.vertical, Vertical::Free),
            truth: Follower::new(&sc.trajectory, time_offset_s, update_s),
            dt: dt_s,
            csv_interval_s,
            next_row_s: csv_interval_s,
            track_max: true,
            max_abs: out.max_abs,
            rows: out.rows,
            counters: out.counters,
            last: out.last,
        }
    }

    /// The truth at the loop's time 0.
    pub(crate) fn truth0(&self) -> BodyTruth {
        *self.truth.truth0()
    }
}

/// The bridge limit when the scenario gives none: 0.5 s of samples, at most 100.
pub fn default_gap_fill(imu_rate_hz: f64) -> u8 {
    (0.5 * imu_rate_hz).round().clamp(0.0, 100.0) as u8
}

/// The white noise of a triad as the loop is told it (per √s, the worst axis): the random
/// walk and the quantisation (σ = LSB/√12 per sample of `dt_s`).
fn white_noise(t: &crate::imu::errors::TriadErrors, dt_s: f64) -> f64 {
    let rw = t.random_walk.amax();
    (rw * rw + t.lsb * t.lsb / (12.0 * dt_s)).sqrt()
}
