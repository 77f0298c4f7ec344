//! The alignment and navigation mode machine: CoarseAlign → FineAlign → Navigate
//! (docs/physics.md §9, §10).
//!
//! [`Navigator`] owns an [`Ins`], the coarse aligner, the filter and its accumulators.
//! Every sample goes to [`Ins::feed_sample`] (the one validation path); a sample the loop
//! refuses is used nowhere.
//!
//! - **CoarseAlign**: the sample also goes to the coarse aligner ([`StaticAlign`] on a
//!   static base, [`InertialAlign`] on a moored one) with the encoder angles at its start
//!   and end. The `Ins` state is ignored (its velocity and position are reset to the known
//!   ones at each update so it stays bounded). At the first navigation update after
//!   `coarse_s` (so no sub-sample is pending) the aligner solves `C_b^n`, the loop gets it
//!   ([`Ins::set_attitude_b`]) with the known velocity and position ([`Ins::reset_nav`]),
//!   and the filter starts from its priors. A refused solution (e.g. the base was not
//!   static) is returned as [`NavigatorError::Align`] and the coarse span restarts.
//! - **FineAlign**: after each navigation update the mean `C_s^n` (trapezoid between
//!   updates) and `∫f^n dt = C̄·ΣΔv_s` (compensated as the loop does) are accumulated; every
//!   filter period the filter propagates, takes a zero-velocity (static) or known-position
//!   (moored) update, and its correction is fed back: `Ins::apply_correction(φ, δv, δp)` and
//!   `ε̂ += δε`, `∇̂ += δ∇` in the loop's sensor compensation. After `fine_s` (or once the
//!   heading σ is below `heading_sigma_done_rad`) the mode becomes Navigate.
//! - **Navigate**: the filter keeps propagating; [`Navigator::position_fix`] applies gated
//!   fixes (counted).
//!
//! The true attitude is never used: the loop starts from `attitude_guess`.

mod config;
mod report;

pub use config::{Base, NavigatorConfig, NavigatorConfigError, NavigatorField};
pub use report::{Counters, Mode, NavigatorError, NavigatorReport, NavigatorStep};

use crate::align::{InertialAlign, StaticAlign};
use crate::attitude::{dcm_from_quat, euler_from_dcm, rodrigues};
use crate::filter::{Eskf, GeoPosition, StepMeans, Update};
use crate::ins::{InitialState, Ins};
use crate::sensors::ImuSample;
use crate::strapdown::NavState;
use crate::{Mat3, Vec3};

/// The coarse aligner in use.
#[derive(Clone, Debug, PartialEq)]
enum Coarse {
    Static(StaticAlign),
    Inertial(InertialAlign),
}

/// The mode machine (module doc).
#[derive(Clone, Debug)]
pub struct Navigator {
    cfg: NavigatorConfig,
    ins: Ins,
    mode: Mode,
    coarse: Coarse,
    coarse_start_s: f64,
    coarse_solution_b: Option<Mat3>,
    filter: Option<Eskf>,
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
}

impl Navigator {
    /// Builds the navigator (every configuration field validated).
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
            filter: None,
            means: StepMeans::default(),
            pending_dvel_s_m_per_s: Vec3::zeros(),
            pending_dt_s: 0.0,
            t_prev_update_s: 0.0,
            updates_in_step: 0,
            // At most 1 s / (1/1e5 s) updates: fits in u32.
            updates_per_step: per_step.min(1e6) as u32,
            fine_start_s: 0.0,
            counters: Counters::default(),
        })
    }

    /// Feeds one IMU sample and the encoder angle at its end (rad).
    pub fn feed(
        &mut self,
        sample: &ImuSample,
        table_angle_rad: f64,
    ) -> Result<NavigatorStep, NavigatorError> {
        let angle_start = self.ins.table_angle_rad();
        let (_, bias_comp) = self.ins.sensor_compensation();
        let before = self.ins.status();
        let updated = self
            .ins
            .feed_sample(sample, table_angle_rad)
            .map_err(NavigatorError::Ins)?;
        // Did the loop bridge or lose periods before this sample? Then the encoder's turn
        // since `angle_start` spans more than this one sample.
        let after = self.ins.status();
        let gap = after.filled_samples != before.filled_samples
            || after.lost_samples != before.lost_samples;
        let mut step = NavigatorStep {
            mode: self.mode,
            nav_updated: updated,
            filter_stepped: false,
            transition: false,
        };
        match self.mode {
            Mode::CoarseAlign => {
                let added = match (&mut self.coarse, gap) {
                    (Coarse::Static(a), false) => a.add(sample, angle_start, table_angle_rad),
                    // The static means need no continuity: the sample after a gap is left
                    // out (its start angle is not known).
                    (Coarse::Static(_), true) => Ok(()),
                    (Coarse::Inertial(a), false) => a.add(sample, angle_start, table_angle_rad),
                    // The inertial frame integrates the attitude: a gap breaks it, and the
                    // span restarts from here.
                    (Coarse::Inertial(_), true) => {
                        self.coarse =
                            new_coarse(&self.cfg, &self.ins).map_err(NavigatorError::Align)?;
                        self.coarse_start_s = self.ins.time_s();
                        Ok(())
                    }
                };
                added.map_err(NavigatorError::Align)?;
                if updated {
                    self.hold_known_state()?;
                    if self.ins.time_s() - self.coarse_start_s >= self.cfg.coarse_s - 1e-9 {
                        self.finish_coarse()?;
                        step.transition = true;
                    }
                }
            }
            Mode::FineAlign | Mode::Navigate => {
                self.pending_dvel_s_m_per_s +=
                    Vec3::from(sample.dvel_m_per_s) - Vec3::from(bias_comp) * sample.dt_s;
                self.pending_dt_s += sample.dt_s;
                if updated {
                    let (stepped, switched) = self.on_nav_update()?;
                    step.filter_stepped = stepped;
                    step.transition = switched;
                }
            }
        }
        step.mode = self.mode;
        Ok(step)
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

    /// Solves the coarse attitude and starts the filter; on refusal restarts the span.
    fn finish_coarse(&mut self) -> Result<(), NavigatorError> {
        let solved = match &self.coarse {
            Coarse::Static(a) => a.solve(),
            Coarse::Inertial(a) => a.solve(),
        };
        let c_bn = match solved {
            Ok(c) => c,
            Err(e) => {
                self.counters.coarse_refused = self.counters.coarse_refused.saturating_add(1);
                self.coarse = new_coarse(&self.cfg, &self.ins).map_err(NavigatorError::Align)?;
                self.coarse_start_s = self.ins.time_s();
                return Err(NavigatorError::Align(e));
            }
        };
        let filter = Eskf::new(&self.cfg.filter, self.cfg.lat_rad, self.cfg.height_m)
            .map_err(|_| NavigatorError::Filter(crate::filter::FilterError::Diverged))?;
        self.ins
            .set_attitude_b(&c_bn)
            .map_err(NavigatorError::Ins)?;
        self.hold_known_state()?;
        self.coarse_solution_b = Some(c_bn);
        self.filter = Some(filter);
        self.means.clear();
        self.pending_dvel_s_m_per_s = Vec3::zeros();
        self.pending_dt_s = 0.0;
        self.c_sn_prev = dcm_from_quat(&self.ins.nav().quat());
        self.t_prev_update_s = self.ins.time_s();
        self.updates_in_step = 0;
        self.fine_start_s = self.ins.time_s();
        self.mode = Mode::FineAlign;
        Ok(())
    }

    /// Accumulates one navigation update; runs a filter step every period.
    /// Returns (filter stepped, mode changed).
    fn on_nav_update(&mut self) -> Result<(bool, bool), NavigatorError> {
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
            return Ok((false, false));
        }
        self.updates_in_step = 0;
        self.propagate_filter()?;
        if self.mode == Mode::FineAlign {
            self.fine_measurement()?;
            self.feed_back()?;
            let elapsed = now - self.fine_start_s >= self.cfg.fine_s - 1e-9;
            let confident = match (self.cfg.heading_sigma_done_rad, &self.filter) {
                (Some(lim), Some(f)) => f.sigma_heading_rad() < lim,
                _ => false,
            };
            if elapsed || confident {
                self.mode = Mode::Navigate;
                return Ok((true, true));
            }
        }
        Ok((true, false))
    }

    /// Propagates the filter over what [`StepMeans`] holds (nothing when empty).
    fn propagate_filter(&mut self) -> Result<(), NavigatorError> {
        let nav = *self.ins.nav();
        let Some(filter) = self.filter.as_mut() else {
            return Err(NavigatorError::FilterNotRunning);
        };
        if let Some(p) = self
            .means
            .propagation(&nav.v_n(), nav.lat_rad, nav.height_m)
        {
            filter.propagate(&p).map_err(NavigatorError::Filter)?;
            self.counters.filter_steps = self.counters.filter_steps.saturating_add(1);
        }
        self.means.clear();
        Ok(())
    }

    /// The fine-alignment measurement of the base.
    fn fine_measurement(&mut self) -> Result<(), NavigatorError> {
        let nav = *self.ins.nav();
        let known = GeoPosition {
            lat_rad: self.cfg.lat_rad,
            lon_rad: self.cfg.lon_rad,
            height_m: self.cfg.height_m,
        };
        let Some(filter) = self.filter.as_mut() else {
            return Err(NavigatorError::FilterNotRunning);
        };
        match self.cfg.base {
            Base::Static {
                zero_velocity_sigma_m_per_s,
            } => {
                let v_ref = Vec3::from(self.cfg.v_enu_m_per_s);
                let u = filter
                    .velocity(&nav.v_n(), &v_ref, zero_velocity_sigma_m_per_s)
                    .map_err(NavigatorError::Filter)?;
                count(
                    &u,
                    &mut self.counters.zero_velocity_accepted,
                    &mut self.counters.zero_velocity_rejected,
                );
            }
            Base::Moored { position_sigma_m } => {
                let u = filter
                    .position(&geo(&nav), &known, position_sigma_m, Some(position_sigma_m))
                    .map_err(NavigatorError::Filter)?;
                count(
                    &u,
                    &mut self.counters.position_accepted,
                    &mut self.counters.position_rejected,
                );
            }
        }
        Ok(())
    }

    /// Feeds the filter's correction back into the loop (module doc).
    fn feed_back(&mut self) -> Result<(), NavigatorError> {
        let Some(filter) = self.filter.as_mut() else {
            return Err(NavigatorError::FilterNotRunning);
        };
        // All or nothing: read the correction, check the new compensation, apply the state
        // correction (itself refused whole, e.g. past ±89.9°), and only then take it from
        // the filter; on a refusal the filter keeps its estimate and the loop is unchanged.
        let c = filter.correction();
        let (d, b) = self.ins.sensor_compensation();
        let d = Vec3::from(d) + c.d_drift_s_rad_per_s;
        let b = Vec3::from(b) + c.d_bias_s_m_per_s2;
        if !(d.iter().chain(b.iter()).all(|x| x.is_finite())) {
            return Err(NavigatorError::Filter(crate::filter::FilterError::Diverged));
        }
        self.ins
            .apply_correction(&c.phi_n_rad, &c.dv_n_m_per_s, &c.dpos_rad_rad_m)
            .map_err(NavigatorError::Ins)?;
        self.ins
            .set_sensor_compensation(d.into(), b.into())
            .map_err(NavigatorError::Ins)?;
        filter.take_correction();
        self.c_sn_prev = dcm_from_quat(&self.ins.nav().quat());
        Ok(())
    }

    /// A position fix (lat, lon rad; h m; horizontal σ m, also used for the height when the
    /// vertical channel is not held), at the time of the last navigation update: the
    /// filter is first propagated over the part of the step already accumulated, the fix is
    /// gated and counted, and an accepted one is fed back. [`NavigatorError::FilterNotRunning`]
    /// during coarse alignment.
    pub fn position_fix(
        &mut self,
        lat_rad: f64,
        lon_rad: f64,
        height_m: f64,
        sigma_m: f64,
    ) -> Result<Update, NavigatorError> {
        if self.filter.is_none() {
            return Err(NavigatorError::FilterNotRunning);
        }
        let fix = GeoPosition {
            lat_rad,
            lon_rad,
            height_m,
        };
        // Refuse a malformed fix before touching the filter.
        if ![lat_rad, lon_rad, height_m, sigma_m]
            .iter()
            .all(|x| x.is_finite())
        {
            return Err(NavigatorError::Filter(
                crate::filter::FilterError::NonFinite {
                    field: crate::filter::FilterField::Measurement,
                },
            ));
        }
        self.propagate_filter()?;
        self.updates_in_step = 0;
        let nav = *self.ins.nav();
        let Some(filter) = self.filter.as_mut() else {
            return Err(NavigatorError::FilterNotRunning);
        };
        let u = filter
            .position(&geo(&nav), &fix, sigma_m, Some(sigma_m))
            .map_err(NavigatorError::Filter)?;
        count(
            &u,
            &mut self.counters.position_accepted,
            &mut self.counters.position_rejected,
        );
        if u.is_accepted() {
            self.feed_back()?;
        }
        Ok(u)
    }

    /// External height (m) for the loop's held and damped vertical channels
    /// ([`Ins::set_height_reference`]).
    pub fn set_height_reference(&mut self, height_m: f64) -> Result<(), NavigatorError> {
        self.ins
            .set_height_reference(height_m)
            .map_err(NavigatorError::Ins)
    }

    /// The mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The loop (its state is meaningless during coarse alignment).
    pub fn ins(&self) -> &Ins {
        &self.ins
    }

    /// The filter, once it runs.
    pub fn filter(&self) -> Option<&Eskf> {
        self.filter.as_ref()
    }

    /// The coarse solution `C_b^n`, once solved.
    pub fn coarse_attitude_b(&self) -> Option<Mat3> {
        self.coarse_solution_b
    }

    /// The body attitude `C_b^n = C_s^n·R(U, θ)ᵀ` of the loop now.
    pub fn c_bn(&self) -> Mat3 {
        let axis = Vec3::from(self.ins.config().table_axis_b);
        dcm_from_quat(&self.ins.nav().quat())
            * rodrigues(&axis, self.ins.table_angle_rad()).transpose()
    }

    /// The counters.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// A snapshot: mode, attitude, σ's from P, sensor estimates, counters.
    pub fn report(&self) -> NavigatorReport {
        let (drift, bias) = self.ins.sensor_compensation();
        let f = self.filter.as_ref();
        let sa = f.map(|f| f.sigma_attitude_rad());
        NavigatorReport {
            mode: self.mode,
            time_s: self.ins.time_s(),
            attitude_b: euler_from_dcm(&self.c_bn()),
            sigma_level_rad: sa.map(|s| [s.x, s.y]),
            sigma_heading_rad: sa.map(|s| s.z),
            drift_s_rad_per_s: drift,
            bias_s_m_per_s2: bias,
            sigma_drift_s_rad_per_s: f.map(|f| f.sigma_drift_s_rad_per_s().into()),
            sigma_bias_s_m_per_s2: f.map(|f| f.sigma_bias_s_m_per_s2().into()),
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

fn new_coarse(cfg: &NavigatorConfig, ins: &Ins) -> Result<Coarse, crate::align::AlignError> {
    let axis = Vec3::from(ins.config().table_axis_b);
    Ok(match cfg.base {
        Base::Static { .. } => Coarse::Static(StaticAlign::with_limits(
            cfg.lat_rad,
            cfg.height_m,
            &axis,
            cfg.align_limits,
        )?),
        Base::Moored { .. } => Coarse::Inertial(InertialAlign::with_limits(
            cfg.lat_rad,
            cfg.height_m,
            &axis,
            0.5 * cfg.coarse_s,
            cfg.align_limits,
        )?),
    })
}
