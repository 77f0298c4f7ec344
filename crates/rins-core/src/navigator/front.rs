//! The navigation side of the navigator: the loop, the coarse aligner, the mode machine and
//! the filter's accumulators, without the filter itself (docs/physics.md §9, §10.6).
//!
//! [`Front::feed`] takes every sample at the IMU rate. At each filter epoch it hands out a
//! [`FilterJob`] (the step's [`crate::filter::Propagation`], the loop's velocity and
//! position, the measurement); [`Front::apply`] takes the [`FilterOutcome`] back, feeds the
//! correction into the loop and decides the mode. Apply it before the next sample: then
//! the result is bit for bit that of the inline [`super::Navigator`] (at an epoch no
//! sub-sample is pending, so nothing the correction touches has moved). While a job is
//! outstanding no new one is issued: the step's accumulators keep growing, and the first
//! update after the outcome is in issues the step over the longer interval (each epoch
//! that found the filter busy is counted once, as `filter_lagged`).

use crate::align::{InertialAlign, StaticAlign};
use crate::attitude::{dcm_from_quat, euler_from_dcm};
use crate::filter::{FilterError, FilterField, GeoPosition, StepMeans, Update};
use crate::ins::{InitialState, Ins};
use crate::sensors::ImuSample;
use crate::strapdown::NavState;
use crate::{Mat3, Vec3};

use super::job::{
    Feedback, FilterJob, FilterOutcome, FilterSummary, JobKind, Measurement, StepResult,
};
use super::{Base, Counters, Mode, NavigatorConfig, NavigatorConfigError, NavigatorError};
use super::{NavigatorReport, NavigatorStep};

/// The coarse aligner in use.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
enum Coarse {
    Static(StaticAlign),
    Inertial(InertialAlign),
}

/// What the outstanding job was for.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct Outstanding {
    id: u32,
    /// Which counters its measurement goes to.
    measurement: MeasurementKind,
    /// Fine alignment's time was up when the job was issued.
    fine_elapsed: bool,
    /// A fine-alignment step (may end fine alignment).
    fine_step: bool,
    /// The filter's start (after the coarse solution).
    start: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
enum MeasurementKind {
    None,
    Velocity,
    Position,
}

/// A sample taken: the step, and the job to hand to the filter, if an epoch came.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrontStep {
    /// What the sample did (`filter_stepped` is set by [`Front::apply`]).
    pub step: NavigatorStep,
    /// The filter's work for this epoch.
    pub job: Option<FilterJob>,
}

/// The navigation side (module doc).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Front {
    cfg: NavigatorConfig,
    ins: Ins,
    mode: Mode,
    coarse: Coarse,
    coarse_start_s: f64,
    coarse_solution_b: Option<Mat3>,
    summary: Option<FilterSummary>,
    means: StepMeans,
    /// Compensated Δv_s (m/s) and their time (s) since the last navigation update.
    pending_dvel_s_m_per_s: Vec3,
    pending_dt_s: f64,
    /// `C_s^n` and time at the last navigation update.
    c_sn_prev: Mat3,
    t_prev_update_s: f64,
    updates_in_step: u32,
    updates_per_step: u32,
    fine_start_s: f64,
    counters: Counters,
    next_job_id: u32,
    last_issued: Option<u32>,
    outstanding: Option<Outstanding>,
    /// The last outcome's correction is in the loop: the next job tells the filter.
    applied_last: bool,
    /// This epoch's lag is counted (it is retried at every update until the filter is free).
    lag_counted: bool,
    /// The loop's gap variance ([`crate::ins::GapReport::attitude_var_rad2`]) already handed
    /// to the filter.
    gap_var_given_rad2: f64,
    /// A sample has been taken: the loop's last angles are readings (false: the
    /// configuration's power-on angles).
    angles_read: bool,
}

impl Front {
    /// Builds the front (every configuration field validated).
    pub fn new(cfg: NavigatorConfig) -> Result<Self, NavigatorConfigError> {
        cfg.validate()?;
        let init = InitialState {
            lat_rad: cfg.lat_rad,
            lon_rad: cfg.lon_rad,
            height_m: cfg.height_m,
            v_enu_m_per_s: cfg.v_enu_m_per_s,
            attitude_b: cfg.attitude_guess,
            table_angle_rad: cfg.table_angle_rad,
            table_rate_rad_per_s: 0.0,
            outer_angle_rad: if cfg.ins.outer_axis_b.is_some() {
                cfg.outer_angle_rad
            } else {
                0.0
            },
        };
        let ins = Ins::new(cfg.ins, init).map_err(NavigatorConfigError::Ins)?;
        let coarse = new_coarse(&cfg, &ins).map_err(NavigatorConfigError::Align)?;
        let update_s = f64::from(cfg.ins.samples_per_update) / cfg.ins.imu_rate_hz;
        let per_step = libm::round(cfg.filter_period_s / update_s).max(1.0);
        Ok(Self {
            c_sn_prev: dcm_from_quat(&ins.nav().quat()),
            cfg,
            ins,
            mode: Mode::CoarseAlign,
            coarse,
            coarse_start_s: 0.0,
            coarse_solution_b: None,
            summary: None,
            means: StepMeans::default(),
            pending_dvel_s_m_per_s: Vec3::zeros(),
            pending_dt_s: 0.0,
            t_prev_update_s: 0.0,
            updates_in_step: 0,
            // At most 1 s / (1/1e5 s) updates: fits in u32.
            updates_per_step: per_step.min(1e6) as u32,
            fine_start_s: 0.0,
            counters: Counters::default(),
            next_job_id: 0,
            last_issued: None,
            outstanding: None,
            applied_last: false,
            lag_counted: false,
            gap_var_given_rad2: 0.0,
            angles_read: false,
        })
    }

    /// Feeds one IMU sample and the encoder angle at its end (rad).
    pub fn feed(
        &mut self,
        sample: &ImuSample,
        table_angle_rad: f64,
    ) -> Result<FrontStep, NavigatorError> {
        self.feed_angles(sample, table_angle_rad, None)
    }

    /// Feeds one IMU sample on a two-axis table and both encoder angles at its end, inner
    /// β and outer α (rad; docs/physics.md (6.14)). The loop refuses it on a single-axis
    /// configuration, as it refuses [`Self::feed`] on a two-axis one
    /// ([`crate::ins::InsError::TableAxes`]).
    pub fn feed_dual(
        &mut self,
        sample: &ImuSample,
        inner_angle_rad: f64,
        outer_angle_rad: f64,
    ) -> Result<FrontStep, NavigatorError> {
        self.feed_angles(sample, inner_angle_rad, Some(outer_angle_rad))
    }

    fn feed_angles(
        &mut self,
        sample: &ImuSample,
        table_angle_rad: f64,
        outer_angle_rad: Option<f64>,
    ) -> Result<FrontStep, NavigatorError> {
        let angle_start = self.ins.table_angle_rad();
        let outer_start = self.ins.outer_angle_rad();
        let (_, bias_comp) = self.ins.sensor_compensation();
        let before = self.ins.status();
        let held_before = self.ins.holds_a_sample();
        let updated = match outer_angle_rad {
            None => self.ins.feed_sample(sample, table_angle_rad),
            Some(outer) => self.ins.feed_sample_dual(sample, table_angle_rad, outer),
        }
        .map_err(NavigatorError::Ins)?;
        // The loop took the sample, so the angles fed match the gimbals configured.
        let add = |coarse: &mut Coarse| match (coarse, outer_angle_rad) {
            (Coarse::Static(a), None) => a.add(sample, angle_start, table_angle_rad),
            (Coarse::Inertial(a), None) => a.add(sample, angle_start, table_angle_rad),
            (Coarse::Static(a), Some(outer)) => {
                a.add_dual(sample, [angle_start, outer_start], [table_angle_rad, outer])
            }
            (Coarse::Inertial(a), Some(outer)) => {
                a.add_dual(sample, [angle_start, outer_start], [table_angle_rad, outer])
            }
        };
        // Did the loop bridge or lose periods before this sample? Then the encoder's turn
        // since `angle_start` spans more than this one sample. The first sample after a
        // bridged gap is held (it is that sample); the one completing its bridge follows it.
        let after = self.ins.status();
        let gap = self.ins.holds_a_sample()
            || after.lost_samples != before.lost_samples
            || (after.filled_samples != before.filled_samples && !held_before);
        // The first sample's start angles are the configured power-on angles, not a reading:
        // an error δ in them would bias the static heading by δ/(T·ω_ie·cosL), 0.85° for
        // 1e-4 rad over 120 s. It is left out of the coarse aligner, which holds nothing yet
        // (no restart: the span still counts from 0).
        let first = !core::mem::replace(&mut self.angles_read, true);
        let mut step = NavigatorStep {
            mode: self.mode,
            nav_updated: updated,
            filter_stepped: false,
            transition: false,
        };
        let mut job = None;
        match self.mode {
            Mode::CoarseAlign => {
                let added = match (&mut self.coarse, gap) {
                    _ if first => Ok(()),
                    (c, false) => add(c),
                    // The static means need no continuity: the sample after a gap is left
                    // out (its start angle is not known).
                    (Coarse::Static(_), true) => Ok(()),
                    // The inertial frame integrates the attitude: a gap breaks it, and the
                    // span restarts from here.
                    (Coarse::Inertial(_), true) => {
                        self.restart_coarse()?;
                        Ok(())
                    }
                };
                added.map_err(NavigatorError::Align)?;
                if updated {
                    self.hold_known_state()?;
                    if self.ins.time_s() - self.coarse_start_s >= self.cfg.coarse_s - 1e-9 {
                        job = Some(self.finish_coarse()?);
                        step.transition = true;
                    }
                }
            }
            Mode::FineAlign | Mode::Navigate => {
                self.pending_dvel_s_m_per_s +=
                    Vec3::from(sample.dvel_m_per_s) - Vec3::from(bias_comp) * sample.dt_s;
                self.pending_dt_s += sample.dt_s;
                if updated {
                    job = self.on_nav_update();
                }
            }
        }
        step.mode = self.mode;
        Ok(FrontStep { step, job })
    }

    fn restart_coarse(&mut self) -> Result<(), NavigatorError> {
        self.coarse = new_coarse(&self.cfg, &self.ins).map_err(NavigatorError::Align)?;
        self.coarse_start_s = self.ins.time_s();
        Ok(())
    }

    /// Keeps the loop's velocity and position at the known values during coarse alignment.
    fn hold_known_state(&mut self) -> Result<(), NavigatorError> {
        let state = NavState {
            q_sn: self.ins.nav().q_sn,
            v_n_m_per_s: self.cfg.v_enu_m_per_s,
            lat_rad: self.cfg.lat_rad,
            lon_rad: self.cfg.lon_rad,
            height_m: self.cfg.height_m,
        };
        self.ins.reset_nav(state).map_err(NavigatorError::Ins)
    }

    /// Solves the coarse attitude, sets it in the loop and asks for the filter's start;
    /// on refusal restarts the span.
    fn finish_coarse(&mut self) -> Result<FilterJob, NavigatorError> {
        let solved = match &self.coarse {
            Coarse::Static(a) => a.solve(),
            Coarse::Inertial(a) => a.solve(),
        };
        let c_bn = match solved {
            Ok(c) => c,
            Err(e) => {
                self.counters.coarse_refused = self.counters.coarse_refused.saturating_add(1);
                self.restart_coarse()?;
                return Err(NavigatorError::Align(e));
            }
        };
        self.ins
            .set_attitude_b(&c_bn)
            .map_err(NavigatorError::Ins)?;
        self.hold_known_state()?;
        self.coarse_solution_b = Some(c_bn);
        self.summary = None;
        self.means.clear();
        self.pending_dvel_s_m_per_s = Vec3::zeros();
        self.pending_dt_s = 0.0;
        self.c_sn_prev = dcm_from_quat(&self.ins.nav().quat());
        self.t_prev_update_s = self.ins.time_s();
        self.updates_in_step = 0;
        self.fine_start_s = self.ins.time_s();
        self.mode = Mode::FineAlign;
        let start = JobKind::Start {
            lat_rad: self.cfg.lat_rad,
            height_m: self.cfg.height_m,
        };
        let job = self.issue(start, MeasurementKind::None, false, false);
        if let Some(o) = self.outstanding.as_mut() {
            o.start = true;
        }
        Ok(job)
    }

    fn issue(
        &mut self,
        kind: JobKind,
        measurement: MeasurementKind,
        fine_elapsed: bool,
        fine_step: bool,
    ) -> FilterJob {
        let id = self.next_job_id;
        self.next_job_id = id.wrapping_add(1);
        self.last_issued = Some(id);
        self.lag_counted = false;
        self.outstanding = Some(Outstanding {
            id,
            measurement,
            fine_elapsed,
            fine_step,
            start: false,
        });
        let take_previous = core::mem::take(&mut self.applied_last);
        FilterJob {
            id,
            take_previous,
            kind,
        }
    }

    /// Accumulates one navigation update; issues a filter step every period.
    fn on_nav_update(&mut self) -> Option<FilterJob> {
        let c_now = dcm_from_quat(&self.ins.nav().quat());
        let now = self.ins.time_s();
        let dt = now - self.t_prev_update_s;
        if dt > 0.0 && self.pending_dt_s > 0.0 {
            let c_mean = (self.c_sn_prev + c_now) * 0.5;
            let dv_n = c_mean * self.pending_dvel_s_m_per_s * (dt / self.pending_dt_s);
            self.means.add(&c_mean, &dv_n, dt);
        }
        self.pending_dvel_s_m_per_s = Vec3::zeros();
        self.pending_dt_s = 0.0;
        self.c_sn_prev = c_now;
        self.t_prev_update_s = now;
        self.updates_in_step = self.updates_in_step.saturating_add(1);
        if self.updates_in_step < self.updates_per_step {
            return None;
        }
        if self.outstanding.is_some() {
            if !self.lag_counted {
                self.counters.filter_lagged = self.counters.filter_lagged.saturating_add(1);
                self.lag_counted = true;
            }
            return None;
        }
        self.updates_in_step = 0;
        let (measurement, kind, feedback) = match (self.mode, self.cfg.base) {
            (
                Mode::FineAlign,
                Base::Static {
                    zero_velocity_sigma_m_per_s,
                },
            ) => (
                Measurement::Velocity {
                    v_ref_n_m_per_s: Vec3::from(self.cfg.v_enu_m_per_s),
                    sigma_m_per_s: zero_velocity_sigma_m_per_s,
                },
                MeasurementKind::Velocity,
                Feedback::Always,
            ),
            (Mode::FineAlign, Base::Moored { position_sigma_m }) => (
                Measurement::Position {
                    fix: self.known_position(),
                    sigma_m: position_sigma_m,
                },
                MeasurementKind::Position,
                Feedback::Always,
            ),
            _ => (Measurement::None, MeasurementKind::None, Feedback::Never),
        };
        let fine = self.mode == Mode::FineAlign;
        let elapsed = fine && now - self.fine_start_s >= self.cfg.fine_s - 1e-9;
        let step = self.step_kind(measurement, feedback);
        Some(self.issue(step, kind, elapsed, fine))
    }

    /// A step job over what [`StepMeans`] holds, which it empties.
    fn step_kind(&mut self, measurement: Measurement, feedback: Feedback) -> JobKind {
        let nav = *self.ins.nav();
        let propagation = self
            .means
            .propagation(&nav.v_n(), nav.lat_rad, nav.height_m);
        self.means.clear();
        // What the gaps added since the last step (the loop's sum restarts when its counters
        // are reset).
        let var = self.ins.solution().gap.attitude_var_rad2;
        let given = if var < self.gap_var_given_rad2 {
            0.0
        } else {
            self.gap_var_given_rad2
        };
        self.gap_var_given_rad2 = var;
        JobKind::Step {
            propagation,
            v_n_m_per_s: nav.v_n(),
            position: geo(&nav),
            measurement,
            feedback,
            gap_attitude_var_rad2: var - given,
        }
    }

    fn known_position(&self) -> GeoPosition {
        GeoPosition {
            lat_rad: self.cfg.lat_rad,
            lon_rad: self.cfg.lon_rad,
            height_m: self.cfg.height_m,
        }
    }

    /// A position fix (lat, lon rad; h m; horizontal σ m, also used for the height when the
    /// vertical channel is not held) at the time of the last navigation update, as a job:
    /// the filter propagates over the part of the step already accumulated, gates the fix,
    /// and an accepted one is fed back. [`NavigatorError::FilterNotRunning`] during coarse
    /// alignment, [`NavigatorError::FilterBusy`] while a job is outstanding; a malformed
    /// fix is refused here, with nothing changed.
    pub fn fix_job(
        &mut self,
        lat_rad: f64,
        lon_rad: f64,
        height_m: f64,
        sigma_m: f64,
    ) -> Result<FilterJob, NavigatorError> {
        if self.mode == Mode::CoarseAlign {
            return Err(NavigatorError::FilterNotRunning);
        }
        if self.outstanding.is_some() {
            return Err(NavigatorError::FilterBusy);
        }
        if ![lat_rad, lon_rad, height_m, sigma_m]
            .iter()
            .all(|x| x.is_finite())
        {
            return Err(NavigatorError::Filter(FilterError::NonFinite {
                field: FilterField::Measurement,
            }));
        }
        self.updates_in_step = 0;
        let fix = GeoPosition {
            lat_rad,
            lon_rad,
            height_m,
        };
        let step = self.step_kind(Measurement::Position { fix, sigma_m }, Feedback::IfAccepted);
        Ok(self.issue(step, MeasurementKind::Position, false, false))
    }

    /// Takes the filter's answer to the outstanding job (module doc): counts it, feeds the
    /// correction back (all or nothing), and ends fine alignment when its time is up or the
    /// heading σ is below the configured limit. An answer to no outstanding job is refused
    /// ([`NavigatorError::UnexpectedOutcome`]) and changes nothing.
    pub fn apply(&mut self, outcome: &FilterOutcome) -> Result<NavigatorStep, NavigatorError> {
        let job = match self.outstanding {
            Some(o) if o.id == outcome.id => o,
            _ => return Err(NavigatorError::UnexpectedOutcome),
        };
        self.outstanding = None;
        let r: StepResult = match outcome.result {
            Ok(r) => r,
            Err(e) => {
                if job.start {
                    // No filter to align with: back to coarse alignment, a new span.
                    self.mode = Mode::CoarseAlign;
                    self.restart_coarse()?;
                }
                return Err(e);
            }
        };
        if r.propagated {
            self.counters.filter_steps = self.counters.filter_steps.saturating_add(1);
        }
        if let Some(u) = &r.update {
            let c = &mut self.counters;
            match job.measurement {
                MeasurementKind::Velocity => count(
                    u,
                    &mut c.zero_velocity_accepted,
                    &mut c.zero_velocity_rejected,
                ),
                MeasurementKind::Position => {
                    count(u, &mut c.position_accepted, &mut c.position_rejected)
                }
                MeasurementKind::None => {}
            }
        }
        self.summary = Some(r.summary);
        if let Some(c) = &r.correction {
            self.feed_back(c)?;
        }
        let mut step = NavigatorStep {
            mode: self.mode,
            nav_updated: false,
            filter_stepped: r.propagated || r.update.is_some(),
            transition: false,
        };
        if job.fine_step && self.mode == Mode::FineAlign {
            let confident = self
                .cfg
                .heading_sigma_done_rad
                .is_some_and(|lim| r.summary.sigma_attitude_rad[2] < lim);
            if job.fine_elapsed || confident {
                self.mode = Mode::Navigate;
                step.mode = Mode::Navigate;
                step.transition = true;
            }
        }
        Ok(step)
    }

    /// Feeds a correction back into the loop: all or nothing (the new compensation is
    /// checked, the state correction itself is refused whole, e.g. past ±89.9°); on a
    /// refusal the loop is unchanged and the filter keeps its estimate.
    fn feed_back(&mut self, c: &crate::filter::Correction) -> Result<(), NavigatorError> {
        let (d, b) = self.ins.sensor_compensation();
        let d = Vec3::from(d) + c.d_drift_s_rad_per_s;
        let b = Vec3::from(b) + c.d_bias_s_m_per_s2;
        if !(d.iter().chain(b.iter()).all(|x| x.is_finite())) {
            return Err(NavigatorError::Filter(FilterError::Diverged));
        }
        self.ins
            .apply_correction(&c.phi_n_rad, &c.dv_n_m_per_s, &c.dpos_rad_rad_m)
            .map_err(NavigatorError::Ins)?;
        self.ins
            .set_sensor_compensation(d.into(), b.into())
            .map_err(NavigatorError::Ins)?;
        self.applied_last = true;
        self.c_sn_prev = dcm_from_quat(&self.ins.nav().quat());
        Ok(())
    }

    /// External height (m) for the loop's held and damped vertical channels
    /// ([`Ins::set_height_reference`]).
    pub fn set_height_reference(&mut self, height_m: f64) -> Result<(), NavigatorError> {
        self.ins
            .set_height_reference(height_m)
            .map_err(NavigatorError::Ins)
    }

    /// The id of the last job issued.
    pub fn last_issued(&self) -> Option<u32> {
        self.last_issued
    }

    /// A job is outstanding (issued, its outcome not applied yet).
    pub fn awaiting_outcome(&self) -> bool {
        self.outstanding.is_some()
    }

    /// The configuration.
    pub fn config(&self) -> &NavigatorConfig {
        &self.cfg
    }

    /// The mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The loop (its state is meaningless during coarse alignment).
    pub fn ins(&self) -> &Ins {
        &self.ins
    }

    /// The coarse solution `C_b^n`, once solved.
    pub fn coarse_attitude_b(&self) -> Option<Mat3> {
        self.coarse_solution_b
    }

    /// The body attitude `C_b^n = C_s^n·(C_s^b)ᵀ` of the loop at its last update: `C_s^b =
    /// R(U, θ)`, or (6.14) on a two-axis table, at the encoder angles of that update (not
    /// those of a sample fed since, which would add up to one sample's turn of the table).
    pub fn c_bn(&self) -> Mat3 {
        dcm_from_quat(&self.ins.solution().q_bn())
    }

    /// The counters.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// The filter's σ's at its last outcome.
    pub fn summary(&self) -> Option<FilterSummary> {
        self.summary
    }

    /// A snapshot: mode, attitude, σ's from P (as of the last outcome), sensor estimates,
    /// counters.
    pub fn report(&self) -> NavigatorReport {
        let (drift, bias) = self.ins.sensor_compensation();
        let s = self.summary.as_ref();
        NavigatorReport {
            mode: self.mode,
            time_s: self.ins.time_s(),
            attitude_b: euler_from_dcm(&self.c_bn()),
            sigma_level_rad: s.map(|s| [s.sigma_attitude_rad[0], s.sigma_attitude_rad[1]]),
            sigma_heading_rad: s.map(|s| s.sigma_attitude_rad[2]),
            drift_s_rad_per_s: drift,
            bias_s_m_per_s2: bias,
            sigma_drift_s_rad_per_s: s.map(|s| s.sigma_drift_s_rad_per_s),
            sigma_bias_s_m_per_s2: s.map(|s| s.sigma_bias_s_m_per_s2),
            counters: self.counters,
        }
    }
}

fn geo(nav: &NavState) -> GeoPosition {
    GeoPosition {
        lat_rad: nav.lat_rad,
        lon_rad: nav.lon_rad,
        height_m: nav.height_m,
    }
}

fn count(u: &Update, accepted: &mut u32, rejected: &mut u32) {
    if u.is_accepted() {
        *accepted = accepted.saturating_add(1);
    } else {
        *rejected = rejected.saturating_add(1);
    }
}

/// The coarse aligner of the base, with the loop's gimbals.
fn new_coarse(cfg: &NavigatorConfig, ins: &Ins) -> Result<Coarse, crate::align::AlignError> {
    let axis = Vec3::from(ins.config().table_axis_b);
    let outer = ins.config().outer_axis_b.map(Vec3::from);
    Ok(match cfg.base {
        Base::Static { .. } => {
            let a = StaticAlign::with_limits(cfg.lat_rad, cfg.height_m, &axis, cfg.align_limits)?;
            Coarse::Static(match outer {
                None => a,
                Some(o) => a.with_outer_axis(&o)?,
            })
        }
        Base::Moored { .. } => {
            let a = InertialAlign::with_limits(
                cfg.lat_rad,
                cfg.height_m,
                &axis,
                0.5 * cfg.coarse_s,
                cfg.align_limits,
            )?;
            Coarse::Inertial(match outer {
                None => a,
                Some(o) => a.with_outer_axis(&o)?,
            })
        }
    })
}
