//! The fixed-rate navigation loop.
//!
//! [`Ins`] is fed every IMU sample with the table angle. It validates the sample
//! ([`guard`]), collects N of them, runs the mechanisation (docs/physics.md §4) and returns the
//! [`Solution`]. Bad input gives a typed [`InsError`] and leaves the navigation state as it
//! was; the loop never panics.
//!
//! Recovery of the sample counter (documented behaviour, [`guard::SequenceTracker`]): after
//! a gap of up to `max_gap_fill` samples the first sample is held; when the next confirms the
//! stream, the missing samples are rebuilt from both sides of the gap, the table separated by
//! the encoder (the `bridge` module, docs/physics.md §4.10), and all are integrated, counted in
//! [`SolutionStatus::filled_samples`] and reported in [`GapReport`]. A sample then numbered
//! inside the held one's gap shows that the held one's place in time is unknown: it is
//! withdrawn ([`SolutionStatus::withdrawn_samples`]) and its slot bridged. A number outside
//! that window is refused ([`InsError::SequenceGap`] ahead, [`InsError::OutOfOrder`] behind)
//! and kept as a candidate: a single corrupt number costs that one sample, bridged by the next
//! genuine one, and moves neither the counter nor the clock. When the next sample follows the
//! candidate, the counter really moved: a gap ahead puts its periods on the clock
//! ([`SolutionStatus::lost_samples`]), the body's motion held and the table's rotation over
//! them taken from the encoder (docs/physics.md (4.18a)); a jump behind is a counter reset,
//! with no time lost and the candidate's period bridged. A sample refused for any other reason
//! is simply not integrated, so the one after it arrives one step ahead and is bridged the same
//! way. At the end of the data, [`Ins::flush`] bridges a held sample from the history alone.
//!
//! On any `Err` the loop is as it was (state, clock, buffer, bridge memory), but for the
//! refusal counters and the tracker's candidate.

mod bridge;
mod clock;
mod config;
mod error;
pub mod guard;
mod history;
mod lever_arm;
mod polyfit;
mod solution;

pub(crate) use config::unit_axis;
pub use config::{ConfigError, ConfigField, ConfigProblem, InitialState, InsConfig};
pub use error::{InsError, SampleField};
pub use solution::{GapReport, Solution, SolutionStatus};

use crate::attitude::{dcm_from_euler, quat_from_dcm, rodrigues};
use crate::sensors::ImuSample;
use crate::strapdown::{Mechanisation, NavState, Subsamples};
use crate::Vec3;
use bridge::{After, Bridge};
use guard::{SeqVerdict, SequenceTracker};
use history::History;

/// The first sample after a gap, held until the next confirms the stream (or breaks again):
/// the gap's bridge is fitted through it and its successor.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct Held {
    after: After,
    /// Samples missing before it.
    missing: u32,
    dt_s: f64,
    /// The input bookkeeping from before it was accepted, to withdraw it.
    before: Before,
}

/// A sample accepted off the hot path: after a gap, or after a held one.
#[derive(Clone, Copy)]
struct Arrival {
    /// Periods to put on the clock unintegrated, and to bridge, before it.
    lost: u32,
    missing: u32,
    next: After,
    /// Its outer gimbal angle (two axes; 0 for one).
    next_outer_rad: f64,
    dt_s: f64,
    before: Before,
}

/// What accepting a sample changes besides the state: kept with a held sample so that it can
/// be withdrawn.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct Before {
    seq: SequenceTracker,
    table_angle_rad: f64,
    outer_angle_rad: f64,
    table_rate_rad_per_s: f64,
    prev_sample: Option<(Vec3, Vec3)>,
    prev_raw_dvel: [f64; 3],
}

/// What one accepted sample did.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
// No heap in the core: the solution (224 bytes with a two-axis table's angle and axis) is
// returned by value, as it was at 184.
#[allow(clippy::large_enum_variant)]
pub enum Step {
    /// Collected; the update runs when N samples are in.
    Pending,
    /// The update ran; here is the solution at its end.
    Updated(Solution),
}

/// The navigation loop object: configuration, mechanisation, sub-sample buffer and
/// input bookkeeping. No heap; `size_of::<Ins>()` is reported in the README.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Ins {
    cfg: InsConfig,
    nominal_dt_s: f64,
    mech: Mechanisation,
    subs: Subsamples,
    seq: SequenceTracker,
    clock: clock::Clock,
    updates: u64,
    /// The last encoder angles fed: the table's (the inner gimbal's on two axes) and the
    /// outer gimbal's (0 for one axis).
    table_angle_rad: f64,
    outer_angle_rad: f64,
    /// Clock and table angles at the last update: the instant the state is of (a sample may
    /// be pending after it).
    update_clock: clock::Clock,
    update_table_angle_rad: f64,
    update_outer_angle_rad: f64,
    /// Mean table rate over the last sample (rad/s), for the lever-arm compensation.
    table_rate_rad_per_s: f64,
    /// The last accepted sample (Δθ, Δv after compensation; held or integrated), for the
    /// frozen-data check and the lost periods' table turn.
    prev_sample: Option<(Vec3, Vec3)>,
    /// The last integrated samples, the before side of a bridged gap.
    history: History,
    /// The first sample after a bridged gap, not yet integrated.
    held: Option<Held>,
    /// Δv of the last accepted sample as received (before the lever-arm compensation), for
    /// the frozen-data check; its Δθ (after the sensor compensation, which is the same for
    /// the same raw Δθ and period) is `prev_sample.0`.
    prev_raw_dvel: [f64; 3],
    /// Estimated gyro drift ε̂ (rad/s) and accelerometer bias ∇̂ (m/s²) in s, removed from
    /// every accepted sample (the filter's feedback, docs/physics.md §10).
    sensor_comp: Option<(Vec3, Vec3)>,
    status: SolutionStatus,
    gap: GapReport,
}

impl Ins {
    /// Builds the loop from a configuration and an initial state, both validated.
    pub fn new(mut cfg: InsConfig, init: InitialState) -> Result<Self, ConfigError> {
        let axis_b = cfg.validate()?;
        cfg.table_axis_b = [axis_b.x, axis_b.y, axis_b.z];
        cfg.outer_axis_b = cfg.validate_outer(&axis_b)?.map(|a| [a.x, a.y, a.z]);
        init.validate()?;
        let outer0 = if cfg.outer_axis_b.is_some() {
            init.outer_angle_rad
        } else {
            0.0
        };
        // C_s^n = C_b^n · C_s^b, with C_s^b = R(U, θ0) (docs/physics.md §1), or (6.14) for two
        // axes.
        let c_sn = dcm_from_euler(&init.attitude_b) * cfg.c_sb(init.table_angle_rad, outer0);
        let q = quat_from_dcm(&c_sn);
        let state = NavState {
            q_sn: [q.w, q.i, q.j, q.k],
            v_n_m_per_s: init.v_enu_m_per_s,
            lat_rad: init.lat_rad,
            lon_rad: init.lon_rad,
            height_m: init.height_m,
        };
        Ok(Self {
            nominal_dt_s: 1.0 / cfg.imu_rate_hz,
            mech: Mechanisation::new(state, cfg.vertical),
            cfg,
            subs: Subsamples::default(),
            seq: SequenceTracker::default(),
            clock: clock::Clock::default(),
            updates: 0,
            table_angle_rad: init.table_angle_rad,
            outer_angle_rad: outer0,
            update_clock: clock::Clock::default(),
            update_table_angle_rad: init.table_angle_rad,
            update_outer_angle_rad: outer0,
            table_rate_rad_per_s: init.table_rate_rad_per_s,
            prev_sample: None,
            history: History::starting_at(init.table_angle_rad),
            held: None,
            prev_raw_dvel: [0.0; 3],
            sensor_comp: None,
            status: SolutionStatus::default(),
            gap: GapReport::default(),
        })
    }

    /// Feeds one IMU sample and the table (encoder) angle at its end.
    ///
    /// On `Err` nothing of the navigation state changed (see the module doc for how the
    /// sample counter recovers).
    pub fn feed(&mut self, sample: &ImuSample, table_angle_rad: f64) -> Result<Step, InsError> {
        let updated = self.feed_sample(sample, table_angle_rad)?;
        Ok(self.step(updated))
    }

    /// What a sample did: the solution when the update ran.
    fn step(&self, updated: bool) -> Step {
        if updated {
            Step::Updated(self.solution())
        } else {
            Step::Pending
        }
    }

    /// [`Self::feed`] on a two-axis table (`InsConfig::outer_axis_b`): the inner and outer
    /// gimbals' encoder angles β and α at the sample's end (docs/physics.md (6.14)). Refused
    /// with [`InsError::TableAxes`] on a single-axis loop, as [`Self::feed`] is on a two-axis
    /// one.
    pub fn feed_dual(
        &mut self,
        sample: &ImuSample,
        inner_angle_rad: f64,
        outer_angle_rad: f64,
    ) -> Result<Step, InsError> {
        let updated = self.feed_sample_dual(sample, inner_angle_rad, outer_angle_rad)?;
        Ok(self.step(updated))
    }

    /// [`Self::feed_sample`] with both gimbals' angles ([`Self::feed_dual`]).
    pub fn feed_sample_dual(
        &mut self,
        sample: &ImuSample,
        inner_angle_rad: f64,
        outer_angle_rad: f64,
    ) -> Result<bool, InsError> {
        self.take_counted(sample, inner_angle_rad, outer_angle_rad, 2)
    }

    /// [`Self::take_sample`] of a sample fed with `fed` table angles (refused when the loop is
    /// configured for the other number), a refusal counted.
    #[inline(always)]
    fn take_counted(
        &mut self,
        sample: &ImuSample,
        table_angle_rad: f64,
        outer_angle_rad: f64,
        fed: u8,
    ) -> Result<bool, InsError> {
        let configured = if self.cfg.outer_axis_b.is_some() {
            2
        } else {
            1
        };
        let result = if configured == fed {
            self.take_sample(sample, table_angle_rad, outer_angle_rad)
        } else {
            Err(InsError::TableAxes { configured, fed })
        };
        if result.is_err() {
            self.status.rejected_samples = self.status.rejected_samples.saturating_add(1);
        }
        result
    }

    /// [`Self::feed`] without building the [`Solution`]: true when the update ran. A loop that
    /// needs only part of the solution reads it from [`Self::nav`] and [`Self::time_s`].
    ///
    /// On `Err` the whole loop is as it was (state, clock, sub-sample buffer, bridge memory),
    /// except the refusal counters and the sequence tracker's candidate (module doc).
    pub fn feed_sample(
        &mut self,
        sample: &ImuSample,
        table_angle_rad: f64,
    ) -> Result<bool, InsError> {
        self.take_counted(sample, table_angle_rad, 0.0, 1)
    }

    /// One sample with the table angle (the inner gimbal's on two axes) and the outer
    /// gimbal's (0 for one axis).
    #[inline(always)]
    fn take_sample(
        &mut self,
        sample: &ImuSample,
        table_angle_rad: f64,
        outer_angle_rad: f64,
    ) -> Result<bool, InsError> {
        guard::check_sample(
            sample,
            table_angle_rad,
            outer_angle_rad,
            &self.cfg,
            self.nominal_dt_s,
        )?;
        // The sequence before the frozen-data check: a repeated or stray number is that,
        // whatever its data.
        let (verdict, seq_next) = self.seq.judge(sample.seq, self.cfg.max_gap_fill);
        let (lost, missing) = match verdict {
            SeqVerdict::Next => (0, 0),
            SeqVerdict::Bridge { missing } => (0, missing),
            SeqVerdict::Rejoin { lost, missing } => (lost, missing),
            SeqVerdict::Refuse(e) => {
                if self.withdraw_held(sample) {
                    return self.retake(sample, table_angle_rad, outer_angle_rad);
                }
                self.seq = seq_next;
                return Err(e);
            }
        };
        let mut dtheta = Vec3::from(sample.dtheta_rad);
        let mut dvel = Vec3::from(sample.dvel_m_per_s);
        if let Some((drift, bias)) = &self.sensor_comp {
            dtheta -= drift * sample.dt_s;
            dvel -= bias * sample.dt_s;
        }
        if self.cfg.detect_frozen {
            self.check_frozen(&dtheta, sample, table_angle_rad, outer_angle_rad)?;
        }
        // The encoder's turn since the last integrated sample spans every period since it,
        // the lost ones included.
        let periods = missing.saturating_add(lost).saturating_add(1);
        let mut rate = self.table_rate_rad_per_s;
        let r_s = Vec3::from(self.cfg.lever_arm_s_m);
        if r_s != Vec3::zeros() {
            if lost > 0 {
                // No rate change is read across time that was not integrated: the tangential
                // term over a lost span would be a guess.
                rate = crate::turntable::angle::wrap_pi(table_angle_rad - self.table_angle_rad)
                    / (sample.dt_s * f64::from(periods));
            }
            dvel -= lever_arm::size_effect_dv(
                &Vec3::from(self.cfg.table_axis_b),
                &r_s,
                self.table_angle_rad,
                table_angle_rad,
                sample.dt_s,
                periods,
                &mut rate,
            );
        }
        let updated = if missing == 0 && lost == 0 && self.held.is_none() {
            // The rule: one sample, one push; on a refused update nothing was committed.
            let updated = self.integrate(dtheta, dvel, sample.dt_s)?;
            if updated {
                self.update_table_angle_rad = table_angle_rad;
                self.update_outer_angle_rad = outer_angle_rad;
            }
            self.history.push(dtheta, dvel, table_angle_rad);
            updated
        } else {
            let x = After {
                dtheta,
                dvel,
                angle_rad: table_angle_rad,
            };
            let before = Before {
                seq: self.seq,
                table_angle_rad: self.table_angle_rad,
                outer_angle_rad: self.outer_angle_rad,
                table_rate_rad_per_s: self.table_rate_rad_per_s,
                prev_sample: self.prev_sample,
                prev_raw_dvel: self.prev_raw_dvel,
            };
            self.recover(Arrival {
                lost,
                missing,
                next: x,
                next_outer_rad: outer_angle_rad,
                dt_s: sample.dt_s,
                before,
            })?
        };
        self.seq = seq_next;
        self.table_rate_rad_per_s = rate;
        self.table_angle_rad = table_angle_rad;
        self.outer_angle_rad = outer_angle_rad;
        self.prev_sample = Some((dtheta, dvel));
        self.prev_raw_dvel = sample.dvel_m_per_s;
        Ok(updated)
    }

    /// `sample` judged again after [`Self::withdraw_held`] (nothing is held then, so this
    /// happens once).
    #[cold]
    #[inline(never)]
    fn retake(
        &mut self,
        sample: &ImuSample,
        table_angle_rad: f64,
        outer_angle_rad: f64,
    ) -> Result<bool, InsError> {
        self.take_sample(sample, table_angle_rad, outer_angle_rad)
    }

    /// A sample numbered inside the held sample's gap, or as it but with other data, shows
    /// that the held one's number was wrong (a stray value) or that it came early (out of
    /// order): its place in time is unknown. It is withdrawn (counted as rejected, its slot
    /// then bridged like any missing sample) and the loop is put back to before it; true when
    /// that was done, and `sample` is then judged again.
    #[cold]
    #[inline(never)]
    fn withdraw_held(&mut self, sample: &ImuSample) -> bool {
        let (Some(h), Some(last)) = (self.held, self.seq.last()) else {
            return false;
        };
        let behind = last.wrapping_sub(sample.seq);
        let repeat = behind == 0 && sample.dvel_m_per_s == self.prev_raw_dvel;
        if behind > h.missing || repeat {
            return false;
        }
        let b = h.before;
        self.held = None;
        self.seq = b.seq;
        self.table_angle_rad = b.table_angle_rad;
        self.outer_angle_rad = b.outer_angle_rad;
        self.table_rate_rad_per_s = b.table_rate_rad_per_s;
        self.prev_sample = b.prev_sample;
        self.prev_raw_dvel = b.prev_raw_dvel;
        self.status.rejected_samples = self.status.rejected_samples.saturating_add(1);
        self.status.withdrawn_samples = self.status.withdrawn_samples.saturating_add(1);
        true
    }

    /// [`InsError::FrozenData`] when `sample` repeats the last accepted one bit for bit
    /// although the table turned, either gimbal of two (the larger turn is reported; `dtheta`
    /// is its Δθ after the sensor compensation, compared
    /// with the last one's: the same raw Δθ over the same period gives the same bits; in the
    /// one sample after the compensation changes a repeat goes unseen, the next is caught).
    fn check_frozen(
        &self,
        dtheta: &Vec3,
        sample: &ImuSample,
        table_angle_rad: f64,
        outer_angle_rad: f64,
    ) -> Result<(), InsError> {
        let same = self
            .prev_sample
            .is_some_and(|(th, _)| th == *dtheta && self.prev_raw_dvel == sample.dvel_m_per_s);
        if !same {
            // The common case: the table's turn is needed only for a repeated sample.
            return Ok(());
        }
        let inner = crate::turntable::angle::wrap_pi(table_angle_rad - self.table_angle_rad);
        let outer = crate::turntable::angle::wrap_pi(outer_angle_rad - self.outer_angle_rad);
        let turn = if libm::fabs(outer) > libm::fabs(inner) {
            outer
        } else {
            inner
        };
        if libm::fabs(turn) > 1e-7 {
            return Err(InsError::FrozenData {
                table_turn_rad: turn,
            });
        }
        Ok(())
    }

    /// A rejoined or bridged sequence, or the sample after a held one (off the hot path). The
    /// first sample after a bridged gap is held; the next one, if it follows, completes the
    /// bridge (both sides fitted, docs/physics.md §4.10), and if the stream breaks again the
    /// held sample is bridged from the history and itself alone. `lost` periods go on the
    /// clock with the body held (docs/physics.md (4.18a)). On a refused update the whole loop
    /// is put back as it was.
    #[cold]
    #[inline(never)]
    fn recover(&mut self, a: Arrival) -> Result<bool, InsError> {
        let saved = self.clone();
        let result = self.resume(a);
        if result.is_err() {
            let status = self.status;
            *self = saved;
            self.status.refused_updates = status.refused_updates;
        }
        result
    }

    fn resume(&mut self, a: Arrival) -> Result<bool, InsError> {
        let Arrival {
            lost,
            missing,
            next,
            next_outer_rad,
            dt_s,
            before,
        } = a;
        let mut updated = false;
        if let Some(held) = self.held.take() {
            if lost == 0 && missing == 0 {
                return self.bridge_fitted(&held, Some((&next, dt_s)));
            }
            updated |= self.bridge_fitted(&held, None)?;
        }
        if lost == 0 && missing == 0 {
            // Unreachable with nothing held (the hot path takes it); integrated all the same.
            updated |= self.integrate_pushed(next.dtheta, next.dvel, next.angle_rad, dt_s)?;
        } else if lost == 0 {
            self.held = Some(Held {
                after: next,
                missing,
                dt_s,
                before,
            });
        } else {
            updated |= self.hold_and_integrate(lost, missing, next, next_outer_rad, dt_s)?;
        }
        Ok(updated)
    }

    /// Integrates one sample and keeps it in the history; true when the update ran. The outer
    /// gimbal's angle at the update is the last one fed (`hold_and_integrate` sets it before
    /// the sample after a lost span; a bridge is of one axis only).
    fn integrate_pushed(
        &mut self,
        dtheta: Vec3,
        dvel: Vec3,
        angle_rad: f64,
        dt_s: f64,
    ) -> Result<bool, InsError> {
        let updated = self.integrate(dtheta, dvel, dt_s)?;
        if updated {
            self.update_table_angle_rad = angle_rad;
            self.update_outer_angle_rad = self.outer_angle_rad;
        }
        self.history.push(dtheta, dvel, angle_rad);
        Ok(updated)
    }

    /// Bridges the gap before `held` (docs/physics.md §4.10) and integrates the rebuilt
    /// samples, `held` and `second` (its successor, when it came).
    fn bridge_fitted(
        &mut self,
        held: &Held,
        second: Option<(&After, f64)>,
    ) -> Result<bool, InsError> {
        let axis = Vec3::from(self.cfg.table_axis_b);
        let m = held.missing;
        // The last sample before the gap: its rate along U resolves the turn's 2π.
        let newest = self.history.newest_first().next().map(|(_, s, ..)| *s);
        let rate = newest.map_or(0.0, |s| s.0.dot(&axis) / self.nominal_dt_s);
        let turn = turn_over(
            rate,
            self.history.last_angle_rad(),
            held.after.angle_rad,
            (f64::from(m) + 1.0) * held.dt_s,
        );
        let hist = self.history;
        let fit = {
            let noise = bridge::Noise::per_sample(&self.cfg, held.dt_s);
            let w_in_b = self.nav_rate_b(&axis) * held.dt_s;
            let after = &held.after;
            Bridge::fit(
                &axis,
                &hist,
                m,
                after,
                second.map(|s| s.0),
                turn,
                &w_in_b,
                noise,
            )
        };
        let mut updated = false;
        for j in 1..=m {
            let (th, dv, angle) = match &fit {
                Some(b) => b.sample(j),
                None => {
                    // Not reached for distinct periods; the zeroth-order bridge all the same.
                    let prev = newest.unwrap_or((held.after.dtheta, held.after.dvel));
                    let a0 = hist.last_angle_rad();
                    let (th, dv) = bridge::bridged(&axis, &prev, a0, held.after.angle_rad, j, m);
                    (th, dv, a0 + turn * f64::from(j) / (f64::from(m) + 1.0))
                }
            };
            updated |= self.integrate_pushed(th, dv, angle, held.dt_s)?;
        }
        let a = &held.after;
        updated |= self.integrate_pushed(a.dtheta, a.dvel, a.angle_rad, held.dt_s)?;
        if let Some((s, dt_s)) = second {
            updated |= self.integrate_pushed(s.dtheta, s.dvel, s.angle_rad, dt_s)?;
        }
        self.status.filled_samples = self.status.filled_samples.saturating_add(m);
        let sigma = fit.map_or(0.0, |b| b.sigma_rad);
        self.gap.note(m, true, self.time_s(), sigma);
        Ok(updated)
    }

    /// The navigation frame's rate in b at the last update, `C_n^b·(ω_ie^n + ω_en^n)` (rad/s),
    /// with `C_b^n = C_s^n·R(U, −θ)` at that update's table angle (docs/physics.md §1–§2).
    fn nav_rate_b(&self, axis: &Vec3) -> Vec3 {
        let s = self.mech.state;
        let (sin_l, cos_l) = (libm::sin(s.lat_rad), libm::cos(s.lat_rad));
        let w_in = crate::earth::Earth::at(sin_l, cos_l, s.height_m, &s.v_n()).omega_in_n();
        let c_bn = crate::attitude::dcm_from_quat(&s.quat())
            * rodrigues(axis, -self.update_table_angle_rad);
        c_bn.transpose() * w_in
    }

    /// Integrates a sample held after a bridged gap as if the stream had ended there: the gap
    /// is bridged from the history and that one sample (docs/physics.md §4.10). Call it at the
    /// end of the data; nothing happens when no sample is held. On `Err` nothing changed.
    pub fn flush(&mut self) -> Result<bool, InsError> {
        let Some(held) = self.held else {
            return Ok(false);
        };
        let saved = self.clone();
        self.held = None;
        let result = self.bridge_fitted(&held, None);
        if result.is_err() {
            let status = self.status;
            *self = saved;
            self.status.refused_updates = status.refused_updates;
        }
        result
    }

    /// True while the first sample after a bridged gap waits for its successor.
    pub fn holds_a_sample(&self) -> bool {
        self.held.is_some()
    }

    /// `lost` periods on the clock with the body held, then `missing` bridged from the last
    /// sample (zeroth order: the history before the lost span is not adjacent), then `next`
    /// (with its outer gimbal angle `next_outer_rad` on two axes, where `missing` is 0: two
    /// axes bridge nothing).
    fn hold_and_integrate(
        &mut self,
        lost: u32,
        missing: u32,
        next: After,
        next_outer_rad: f64,
        dt_s: f64,
    ) -> Result<bool, InsError> {
        let axis = Vec3::from(self.cfg.table_axis_b);
        let angle_next_rad = next.angle_rad;
        let periods = f64::from(lost) + f64::from(missing) + 1.0;
        let turns = self.gap_turns(&axis, angle_next_rad, next_outer_rad, periods * dt_s);
        let (turn, _) = turns;
        let lost_s = f64::from(lost) * dt_s;
        let sigma = self.hold_sigma_rad(&axis, &next, turns, periods, lost_s);
        let share = f64::from(lost) / periods;
        let (alpha, alpha_outer) = (turns.0 * share, turns.1 * share);
        self.hold_through_lost(lost, &axis, alpha, alpha_outer)?;
        self.clock.skip(lost);
        // The held state is of the end of the lost span, turned by its share of the table.
        self.update_clock.skip(lost);
        self.update_table_angle_rad += alpha;
        self.update_outer_angle_rad += alpha_outer;
        self.history.clear();
        let mut updated = false;
        for j in 1..=missing {
            let (th, dv) = match &self.prev_sample {
                Some(prev) => bridge::bridged(
                    &axis,
                    prev,
                    self.table_angle_rad,
                    angle_next_rad,
                    j,
                    missing,
                ),
                None => (next.dtheta, next.dvel),
            };
            let angle = self.table_angle_rad + turn * (f64::from(lost) + f64::from(j)) / periods;
            updated |= self.integrate_pushed(th, dv, angle, dt_s)?;
        }
        // `next`'s outer angle is the one at its update (on `Err` the whole loop is put back).
        self.outer_angle_rad = next_outer_rad;
        updated |= self.integrate_pushed(next.dtheta, next.dvel, angle_next_rad, dt_s)?;
        self.status.lost_samples = self.status.lost_samples.saturating_add(lost);
        self.status.filled_samples = self.status.filled_samples.saturating_add(missing);
        self.gap.note(lost + missing, false, self.time_s(), sigma);
        Ok(updated)
    }

    /// The attitude uncertainty of holding the body still for `span_s` (docs/physics.md
    /// §4.9): the trapezoid estimate `½·T·(|ω_nb| before + |ω_nb| after)` of the rotation the
    /// hold left out, from the body rates of the last sample and of `next` (the table's part
    /// removed at `turns / periods` per period, the Earth's rate at the last attitude, turned
    /// by the table's `turns` for `next`). Zero for a static body; for motion faster than the
    /// gap it says only that the gap was not quiet.
    fn hold_sigma_rad(
        &self,
        axis: &Vec3,
        next: &After,
        turns: (f64, f64),
        periods: f64,
        span_s: f64,
    ) -> f64 {
        let s = self.mech.state;
        let (sin_l, cos_l) = (libm::sin(s.lat_rad), libm::cos(s.lat_rad));
        let c_ns = crate::attitude::dcm_from_quat(&s.quat()).transpose();
        let w_ie_s = c_ns * crate::earth::omega_ie_n(sin_l, cos_l);
        let (tau, tau_outer) = (turns.0 / periods, turns.1 / periods);
        // The table's part of a sample at inner angle β: `τ_i·U_i + τ_o·R(U_i, −β)U_o`.
        let table = |beta: f64| {
            let outer = self
                .outer_axis_s(beta)
                .map_or(Vec3::zeros(), |v| v * tau_outer);
            axis * tau + outer
        };
        let body =
            |th: &Vec3, w: &Vec3, beta: f64| ((th - table(beta)) / self.nominal_dt_s - w).norm();
        let before = self
            .prev_sample
            .map_or(0.0, |(th, _)| body(&th, &w_ie_s, self.table_angle_rad));
        // After the gap the sensor frame has turned by the table's `turns`.
        let w_ie_next = self.table_turn(axis, turns.0, turns.1).transpose() * w_ie_s;
        0.5 * span_s * (before + body(&next.dtheta, &w_ie_next, self.table_angle_rad + turns.0))
    }

    /// The outer axis in s at inner angle `inner_rad`, `C_b^s·U_o = R(U_i, −β)·U_o` (two axes;
    /// `None` for one).
    fn outer_axis_s(&self, inner_rad: f64) -> Option<Vec3> {
        let u = Vec3::from(self.cfg.table_axis_b);
        self.cfg
            .outer_axis_b
            .map(|a| rodrigues(&u, -inner_rad) * Vec3::from(a))
    }

    /// The sensor frame's turn in itself when the gimbals turn by `d_inner` and `d_outer` from
    /// the last angles fed: `K = C_s^b(A)ᵀ·C_s^b(A + d)`, so that `C_s^n ← C_s^n·K` with the
    /// body held (docs/physics.md (6.14)); `R(U, d_inner)` for one axis.
    fn table_turn(&self, axis: &Vec3, d_inner: f64, d_outer: f64) -> crate::Mat3 {
        if self.cfg.outer_axis_b.is_none() {
            return rodrigues(axis, d_inner);
        }
        let (b, a) = (self.table_angle_rad, self.outer_angle_rad);
        self.cfg.c_sb(b, a).transpose() * self.cfg.c_sb(b + d_inner, a + d_outer)
    }

    /// The encoders' turns from the last accepted sample to one ending at `angle_next_rad`
    /// (and `outer_next_rad` on two axes), `span_s` later: Θ of docs/physics.md (4.18a) per
    /// gimbal, each 2π resolved by its rate in the last sample. On two axes the gimbals'
    /// rates are that sample's Δθ split between `U_i` and the outer axis in s (through their
    /// Gram matrix; exact for a static body, the Earth's rate aside).
    fn gap_turns(
        &self,
        axis: &Vec3,
        angle_next_rad: f64,
        outer_next_rad: f64,
        span_s: f64,
    ) -> (f64, f64) {
        let prev = self.prev_sample.as_ref().map(|s| &s.0);
        let dt = self.nominal_dt_s;
        let Some(v) = self.outer_axis_s(self.table_angle_rad) else {
            let rate = prev.map_or(0.0, |th| th.dot(axis) / dt);
            return (
                turn_over(rate, self.table_angle_rad, angle_next_rad, span_s),
                0.0,
            );
        };
        let (rate, rate_outer) = prev.map_or((0.0, 0.0), |th| {
            // [1, c; c, 1]·(β̇, α̇) = (U_i·ω, v·ω), c = U_i·v, |c| < 1 for axes not parallel.
            let c = axis.dot(&v);
            let (p, q) = (th.dot(axis) / dt, th.dot(&v) / dt);
            let det = 1.0 - c * c;
            ((p - c * q) / det, (q - c * p) / det)
        });
        (
            turn_over(rate, self.table_angle_rad, angle_next_rad, span_s),
            turn_over(rate_outer, self.outer_angle_rad, outer_next_rad, span_s),
        )
    }

    /// `lost` periods put on the clock unintegrated (docs/physics.md §4.9): the body's motion
    /// over them is unknown and held (`C_b^n` and v^n constant, the position dead-reckoned
    /// with v^n), but the table's is known from the encoders, so the sensor attitude is turned
    /// by `alpha` (and `alpha_outer`), their share of [`Self::gap_turns`] (the bridged and the
    /// next samples carry theirs): `C_s^n ← C_s^n·K` ([`Self::table_turn`]; `R(U, α)` for one
    /// axis), and a pending sub-sample re-expressed in the turned frame. Exact for a static
    /// body on a table at constant rate, however long the gap.
    fn hold_through_lost(
        &mut self,
        lost: u32,
        axis: &Vec3,
        alpha: f64,
        alpha_outer: f64,
    ) -> Result<(), InsError> {
        // A sample pending in the buffer was measured before the turn: re-expressed in the
        // turned frame, `C·R(Δθ)·K = C·K·R(KᵀΔθ)`, so the update still composes the rotations
        // in their true order (the body part of Δθ does not commute with the turn: 8e-8 rad
        // after 1.5 s at 5 °/s otherwise).
        // For one axis `Kᵀ = R(U, α)ᵀ` is `R(U, −α)` bit for bit (libm's sine is odd, the
        // skew part antisymmetric).
        let k = self.table_turn(axis, alpha, alpha_outer);
        self.subs.rotate(&k.transpose());
        let s = self.mech.state;
        let c_sn = crate::attitude::dcm_from_quat(&s.quat()) * k;
        let q = quat_from_dcm(&c_sn);
        let lost_s = f64::from(lost) * self.nominal_dt_s;
        let r = crate::earth::radii_m(libm::sin(s.lat_rad));
        let v = s.v_n();
        let state = NavState {
            q_sn: [q.w, q.i, q.j, q.k],
            lat_rad: s.lat_rad + v.y * lost_s / (r.meridian_m + s.height_m),
            lon_rad: s.lon_rad
                + v.x * lost_s / ((r.prime_vertical_m + s.height_m) * libm::cos(s.lat_rad)),
            height_m: s.height_m + v.z * lost_s,
            ..s
        };
        self.reset_nav(state)
    }

    /// Buffers one sample and runs the update when N are in; true when it ran. On a refused
    /// update the buffer and the clock are as they were.
    #[inline(always)]
    fn integrate(&mut self, dtheta: Vec3, dvel: Vec3, dt_s: f64) -> Result<bool, InsError> {
        let mark = self.subs.mark();
        self.subs.push(dtheta, dvel, dt_s);
        if self.subs.len() >= usize::from(self.cfg.samples_per_update) {
            if let Err(d) = self.mech.step(&self.subs.interval()) {
                self.subs.restore(mark);
                self.status.refused_updates = self.status.refused_updates.saturating_add(1);
                return Err(InsError::Diverged(d));
            }
            self.subs.clear();
            self.updates += 1;
            self.clock.tick(dt_s, self.nominal_dt_s);
            self.update_clock = self.clock;
            return Ok(true);
        }
        self.clock.tick(dt_s, self.nominal_dt_s);
        Ok(false)
    }

    /// Sets the sensor compensation: the gyro drift ε̂ (rad/s) and accelerometer bias ∇̂
    /// (m/s²), both in s, removed from every sample accepted from now on (docs/physics.md §10's
    /// feedback). Refused, with nothing changed, when not finite.
    pub fn set_sensor_compensation(
        &mut self,
        drift_s_rad_per_s: [f64; 3],
        bias_s_m_per_s2: [f64; 3],
    ) -> Result<(), InsError> {
        let all = drift_s_rad_per_s.iter().chain(bias_s_m_per_s2.iter());
        if !all.clone().all(|x| x.is_finite()) {
            return Err(InsError::NonFinite {
                field: SampleField::Compensation,
            });
        }
        self.sensor_comp = if all.clone().all(|x| *x == 0.0) {
            None
        } else {
            Some((Vec3::from(drift_s_rad_per_s), Vec3::from(bias_s_m_per_s2)))
        };
        Ok(())
    }

    /// The sensor compensation in force: (ε̂ rad/s, ∇̂ m/s²) in s.
    pub fn sensor_compensation(&self) -> ([f64; 3], [f64; 3]) {
        self.sensor_comp
            .map_or(([0.0; 3], [0.0; 3]), |(d, b)| (d.into(), b.into()))
    }

    /// Replaces the navigation state (an alignment result): nothing else changes. Refused,
    /// with nothing changed, when not finite or beyond ±89.9° latitude.
    pub fn reset_nav(&mut self, state: NavState) -> Result<(), InsError> {
        self.mech.reset_state(state).map_err(InsError::Diverged)
    }

    /// Sets the body attitude `C_b^n` (an alignment result), keeping position and velocity:
    /// `C_s^n = C_b^n · R(U, θ)` at the last encoder angle (docs/physics.md §1), or
    /// `C_b^n·C_s^b` with (6.14) at the last two on a two-axis table.
    pub fn set_attitude_b(&mut self, c_bn: &crate::Mat3) -> Result<(), InsError> {
        let c_sb = self.cfg.c_sb(self.table_angle_rad, self.outer_angle_rad);
        let q = quat_from_dcm(&(c_bn * c_sb));
        let state = NavState {
            q_sn: [q.w, q.i, q.j, q.k],
            ..self.mech.state
        };
        self.reset_nav(state)
    }

    /// Removes an estimated error (computed − true, docs/physics.md §10) from the state:
    /// attitude `q_s^n ← q(φ) ⊗ q_s^n` (φ in n; `C̃ = (I − [φ×])C`), `v ← v − δv`,
    /// `L ← L − δL`, `λ ← λ − δλ`, `h ← h − δh`. Refused, with nothing changed, when the
    /// result is not finite or beyond ±89.9°.
    pub fn apply_correction(
        &mut self,
        phi_n_rad: &Vec3,
        dv_n_m_per_s: &Vec3,
        dpos_rad_rad_m: &Vec3,
    ) -> Result<(), InsError> {
        let s = self.mech.state;
        let q = crate::attitude::quat_from_rotvec(phi_n_rad) * s.quat();
        let q = q * (1.0 / q.norm());
        let v = s.v_n() - dv_n_m_per_s;
        let state = NavState {
            q_sn: [q.w, q.i, q.j, q.k],
            v_n_m_per_s: [v.x, v.y, v.z],
            lat_rad: s.lat_rad - dpos_rad_rad_m.x,
            lon_rad: s.lon_rad - dpos_rad_rad_m.y,
            height_m: s.height_m - dpos_rad_rad_m.z,
        };
        self.reset_nav(state)
    }

    /// The recovery counters ([`SolutionStatus`]) without building a [`Solution`].
    pub fn status(&self) -> SolutionStatus {
        self.status
    }

    /// Clears the recovery counters ([`SolutionStatus`]), e.g. once an operator has seen them.
    pub fn reset_counters(&mut self) {
        self.status = SolutionStatus::default();
        self.gap = GapReport::default();
    }

    /// The last encoder angle fed (rad): the table's, or the inner gimbal's on two axes.
    pub fn table_angle_rad(&self) -> f64 {
        self.table_angle_rad
    }

    /// The last outer gimbal angle fed (rad; 0 on a single-axis table).
    pub fn outer_angle_rad(&self) -> f64 {
        self.outer_angle_rad
    }

    /// External height (m) for the held and damped vertical channels.
    pub fn set_height_reference(&mut self, height_m: f64) -> Result<(), InsError> {
        if !height_m.is_finite() {
            return Err(InsError::NonFinite {
                field: SampleField::HeightReference,
            });
        }
        self.mech.set_height_reference(height_m);
        Ok(())
    }

    /// The navigation state at the last update (or the initial state).
    pub fn nav(&self) -> &NavState {
        &self.mech.state
    }

    /// Time of the last sample integrated (s since start).
    pub fn time_s(&self) -> f64 {
        self.clock.seconds(self.nominal_dt_s)
    }

    /// Navigation updates run since start.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// The solution at the last update (or the initial state).
    pub fn solution(&self) -> Solution {
        Solution {
            time_s: self.update_clock.seconds(self.nominal_dt_s),
            updates: self.updates,
            nav: self.mech.state,
            table_angle_rad: self.update_table_angle_rad,
            table_axis_b: self.cfg.table_axis_b,
            outer_angle_rad: self.update_outer_angle_rad,
            outer_axis_b: self.cfg.outer_axis_b,
            status: self.status,
            gap: self.gap,
        }
    }

    /// The validated configuration.
    pub fn config(&self) -> &InsConfig {
        &self.cfg
    }
}

/// The encoder's turn from `angle_from_rad` to `angle_next_rad`, `span_s` later: Θ of
/// docs/physics.md (4.18a), its 2π ambiguity resolved by the table rate of the sample before
/// (`rate_rad_per_s`).
fn turn_over(rate: f64, angle_from_rad: f64, angle_next_rad: f64, span_s: f64) -> f64 {
    let predicted = rate * span_s;
    predicted + crate::turntable::angle::wrap_pi(angle_next_rad - angle_from_rad - predicted)
}
