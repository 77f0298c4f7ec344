//! The alignment and navigation mode machine: CoarseAlign → FineAlign → Navigate
//! (docs/physics.md §9, §10).
//!
//! [`Navigator`] owns an [`Ins`], the coarse aligner, the filter and its accumulators.
//! Every sample goes to [`Ins::feed_sample`], or [`Ins::feed_sample_dual`] on a two-axis
//! table (the loop's validation); a sample the loop refuses is used nowhere.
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
//!
//! The navigator is two halves that an RTOS may run in two tasks (§10.6): [`Front`] (the
//! loop, the coarse aligner, the mode machine, the accumulators; every sample) and
//! [`FilterStage`] (the filter; every filter period), talking through [`FilterJob`] and
//! [`FilterOutcome`]. [`Navigator`] runs both inline: each job is done and applied within
//! the sample that issued it.

mod config;
mod front;
mod job;
mod report;
mod stage;

pub use config::{Base, NavigatorConfig, NavigatorConfigError, NavigatorField};
pub use front::{Front, FrontStep};
pub use job::{
    Feedback, FilterJob, FilterOutcome, FilterSummary, JobKind, Measurement, StepResult,
};
pub use report::{Counters, Mode, NavigatorError, NavigatorReport, NavigatorStep};
pub use stage::FilterStage;

use crate::filter::{Eskf, Update};
use crate::ins::Ins;
use crate::sensors::ImuSample;
use crate::Mat3;

/// The mode machine with its filter inline (module doc).
#[derive(Clone, Debug)]
pub struct Navigator {
    front: Front,
    stage: FilterStage,
}

impl Navigator {
    /// Builds the navigator (every configuration field validated).
    pub fn new(cfg: NavigatorConfig) -> Result<Self, NavigatorConfigError> {
        Ok(Self {
            front: Front::new(cfg)?,
            stage: FilterStage::new(&cfg)?,
        })
    }

    /// The two halves, to run in separate tasks.
    pub fn into_parts(self) -> (Front, FilterStage) {
        (self.front, self.stage)
    }

    /// Feeds one IMU sample and the encoder angle at its end (rad); a filter epoch's job is
    /// done and applied at once.
    pub fn feed(
        &mut self,
        sample: &ImuSample,
        table_angle_rad: f64,
    ) -> Result<NavigatorStep, NavigatorError> {
        let taken = self.front.feed(sample, table_angle_rad)?;
        self.finish(taken)
    }

    /// [`Self::feed`] on a two-axis table: both encoder angles at the sample's end, inner
    /// β and outer α (rad; [`Front::feed_dual`]).
    pub fn feed_dual(
        &mut self,
        sample: &ImuSample,
        inner_angle_rad: f64,
        outer_angle_rad: f64,
    ) -> Result<NavigatorStep, NavigatorError> {
        let taken = self
            .front
            .feed_dual(sample, inner_angle_rad, outer_angle_rad)?;
        self.finish(taken)
    }

    /// A sample the front took: its epoch's job, if any, done and applied.
    fn finish(&mut self, taken: FrontStep) -> Result<NavigatorStep, NavigatorError> {
        let FrontStep { mut step, job } = taken;
        if let Some(job) = job {
            let done = self.run(&job)?;
            step.filter_stepped = done.filter_stepped;
            step.transition |= done.transition;
            step.mode = done.mode;
        }
        Ok(step)
    }

    fn run(&mut self, job: &FilterJob) -> Result<NavigatorStep, NavigatorError> {
        let outcome = self.stage.run(job);
        let step = self.front.apply(&outcome)?;
        self.stage.confirm_applied();
        Ok(step)
    }

    /// A position fix (lat, lon rad; h m; horizontal σ m, also used for the height when the
    /// vertical channel is not held), at the time of the last navigation update: the
    /// filter is first propagated over the part of the step already accumulated, the fix is
    /// gated and counted, and an accepted one is fed back ([`Front::fix_job`]).
    /// [`NavigatorError::FilterNotRunning`] during coarse alignment.
    pub fn position_fix(
        &mut self,
        lat_rad: f64,
        lon_rad: f64,
        height_m: f64,
        sigma_m: f64,
    ) -> Result<Update, NavigatorError> {
        let job = self.front.fix_job(lat_rad, lon_rad, height_m, sigma_m)?;
        let outcome = self.stage.run(&job);
        let update = outcome.result.ok().and_then(|r| r.update);
        self.front.apply(&outcome)?;
        self.stage.confirm_applied();
        // An Ok outcome of a position job always carries its verdict.
        update.ok_or(NavigatorError::UnexpectedOutcome)
    }

    /// External height (m) for the loop's held and damped vertical channels
    /// ([`Ins::set_height_reference`]).
    pub fn set_height_reference(&mut self, height_m: f64) -> Result<(), NavigatorError> {
        self.front.set_height_reference(height_m)
    }

    /// The mode.
    pub fn mode(&self) -> Mode {
        self.front.mode()
    }

    /// The loop (its state is meaningless during coarse alignment).
    pub fn ins(&self) -> &Ins {
        self.front.ins()
    }

    /// The filter, once it runs.
    pub fn filter(&self) -> Option<&Eskf> {
        self.stage.filter()
    }

    /// The navigation half.
    pub fn front(&self) -> &Front {
        &self.front
    }

    /// The coarse solution `C_b^n`, once solved.
    pub fn coarse_attitude_b(&self) -> Option<Mat3> {
        self.front.coarse_attitude_b()
    }

    /// The body attitude `C_b^n = C_s^n·(C_s^b)ᵀ` of the loop at its last update
    /// ([`Front::c_bn`]).
    pub fn c_bn(&self) -> Mat3 {
        self.front.c_bn()
    }

    /// The counters.
    pub fn counters(&self) -> Counters {
        self.front.counters()
    }

    /// A snapshot: mode, attitude, σ's from P, sensor estimates, counters.
    pub fn report(&self) -> NavigatorReport {
        self.front.report()
    }
}
