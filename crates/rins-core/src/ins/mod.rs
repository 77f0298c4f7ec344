//! The fixed-rate navigation loop.
//!
//! [`Ins`] is fed every IMU sample with the table angle. It validates the sample
//! ([`guard`]), collects N of them, runs the mechanisation (physics.md §4) and returns the
//! [`Solution`]. Bad input gives a typed [`InsError`] and leaves the navigation state as it
//! was; the loop never panics.
//!
//! Recovery from a skipped sequence number (documented behaviour): a gap of up to
//! `max_gap_fill` samples is bridged by the last integrated sample turned by the table's
//! rotation over the gap (the `bridge` module; exact for a static body at constant table rate),
//! counted in [`SolutionStatus::filled_samples`]. A longer
//! gap is refused with [`InsError::SequenceGap`]; the sample counter resynchronises to it
//! and the lost time is added to the clock, so the next sample is accepted. A sample refused
//! for any other reason is simply not integrated, so the one after it arrives one step
//! ahead and is bridged the same way.

mod bridge;
mod config;
mod error;
pub mod guard;
mod lever_arm;
mod solution;

pub(crate) use config::unit_axis;
pub use config::{ConfigError, ConfigField, ConfigProblem, InitialState, InsConfig};
pub use error::{InsError, SampleField};
pub use solution::{Solution, SolutionStatus};

use crate::attitude::{dcm_from_euler, quat_from_dcm, rodrigues};
use crate::sensors::ImuSample;
use crate::strapdown::{Mechanisation, NavState, Subsamples};
use crate::Vec3;
use guard::{SeqVerdict, SequenceTracker};

/// What one accepted sample did.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Step {
    /// Collected; the update runs when N samples are in.
    Pending,
    /// The update ran; here is the solution at its end.
    Updated(Solution),
}

/// The navigation loop object: configuration, mechanisation, sub-sample buffer and
/// input bookkeeping. No heap; `size_of::<Ins>()` is reported in the README.
#[derive(Clone, Debug)]
pub struct Ins {
    cfg: InsConfig,
    nominal_dt_s: f64,
    mech: Mechanisation,
    subs: Subsamples,
    seq: SequenceTracker,
    time_s: f64,
    updates: u64,
    table_angle_rad: f64,
    /// Mean table rate over the last sample (rad/s), for the lever-arm compensation.
    table_rate_rad_per_s: f64,
    /// The last integrated sample (Δθ, Δv after compensation), for bridging gaps.
    prev_sample: Option<(Vec3, Vec3)>,
    /// Δv of the last accepted sample as received (before the lever-arm compensation), for
    /// the frozen-data check; its Δθ is `prev_sample.0`.
    prev_raw_dvel: [f64; 3],
    status: SolutionStatus,
}

impl Ins {
    /// Builds the loop from a configuration and an initial state, both validated.
    pub fn new(mut cfg: InsConfig, init: InitialState) -> Result<Self, ConfigError> {
        let axis_b = cfg.validate()?;
        cfg.table_axis_b = [axis_b.x, axis_b.y, axis_b.z];
        init.validate()?;
        // C_s^n = C_b^n · C_s^b, with C_s^b = R(U, θ0) (physics.md §1).
        let c_sn = dcm_from_euler(&init.attitude_b) * rodrigues(&axis_b, init.table_angle_rad);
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
            time_s: 0.0,
            updates: 0,
            table_angle_rad: init.table_angle_rad,
            table_rate_rad_per_s: init.table_rate_rad_per_s,
            prev_sample: None,
            prev_raw_dvel: [0.0; 3],
            status: SolutionStatus::default(),
        })
    }

    /// Feeds one IMU sample and the table (encoder) angle at its end.
    ///
    /// On `Err` nothing of the navigation state changed (see the module doc for how the
    /// sample counter recovers).
    pub fn feed(&mut self, sample: &ImuSample, table_angle_rad: f64) -> Result<Step, InsError> {
        Ok(if self.feed_sample(sample, table_angle_rad)? {
            Step::Updated(self.solution())
        } else {
            Step::Pending
        })
    }

    /// [`Self::feed`] without building the [`Solution`]: true when the update ran. A loop that
    /// needs only part of the solution reads it from [`Self::nav`] and [`Self::time_s`].
    pub fn feed_sample(
        &mut self,
        sample: &ImuSample,
        table_angle_rad: f64,
    ) -> Result<bool, InsError> {
        let mut checked =
            guard::check_sample(sample, table_angle_rad, &self.cfg, self.nominal_dt_s);
        if checked.is_ok() && self.cfg.detect_frozen {
            checked = self.check_frozen(sample, table_angle_rad);
        }
        if let Err(e) = checked {
            self.status.rejected_samples = self.status.rejected_samples.saturating_add(1);
            return Err(e);
        }
        let copies = match self.seq.verdict(sample.seq, self.cfg.max_gap_fill) {
            SeqVerdict::Next => 1,
            SeqVerdict::Bridge { missing } => {
                self.status.filled_samples = self.status.filled_samples.saturating_add(missing);
                missing.saturating_add(1)
            }
            SeqVerdict::Refuse(e) => {
                if let InsError::SequenceGap { lost, .. } = e {
                    self.status.lost_samples = self.status.lost_samples.saturating_add(lost);
                    self.time_s += f64::from(lost) * self.nominal_dt_s;
                }
                self.status.rejected_samples = self.status.rejected_samples.saturating_add(1);
                return Err(e);
            }
        };
        let dtheta = Vec3::from(sample.dtheta_rad);
        let mut dvel = Vec3::from(sample.dvel_m_per_s);
        let r_s = Vec3::from(self.cfg.lever_arm_s_m);
        if r_s != Vec3::zeros() {
            dvel -= lever_arm::size_effect_dv(
                &Vec3::from(self.cfg.table_axis_b),
                &r_s,
                self.table_angle_rad,
                table_angle_rad,
                sample.dt_s,
                copies,
                &mut self.table_rate_rad_per_s,
            );
        }
        let angle_prev = self.table_angle_rad;
        self.table_angle_rad = table_angle_rad;
        let missing = copies.saturating_sub(1);
        let mut updated = false;
        if missing > 0 {
            updated = self.bridge_gap(missing, (dtheta, dvel), angle_prev, sample.dt_s)?;
        }
        updated |= self.integrate(dtheta, dvel, sample.dt_s)?;
        self.prev_sample = Some((dtheta, dvel));
        self.prev_raw_dvel = sample.dvel_m_per_s;
        Ok(updated)
    }

    /// [`InsError::FrozenData`] when `sample` repeats the last accepted one bit for bit
    /// although the table turned.
    fn check_frozen(&self, sample: &ImuSample, table_angle_rad: f64) -> Result<(), InsError> {
        let same = self.prev_sample.is_some_and(|(th, _)| {
            th == Vec3::from(sample.dtheta_rad) && self.prev_raw_dvel == sample.dvel_m_per_s
        });
        let turn = crate::turntable::angle::wrap_pi(table_angle_rad - self.table_angle_rad);
        if same && libm::fabs(turn) > 1e-7 {
            return Err(InsError::FrozenData {
                table_turn_rad: turn,
            });
        }
        Ok(())
    }

    /// Integrates `missing` rebuilt samples before `next` (see the `bridge` module): off the
    /// hot path, so the common one-sample case stays tight.
    #[cold]
    #[inline(never)]
    fn bridge_gap(
        &mut self,
        missing: u32,
        next: (Vec3, Vec3),
        angle_prev_rad: f64,
        dt_s: f64,
    ) -> Result<bool, InsError> {
        let axis = Vec3::from(self.cfg.table_axis_b);
        let mut updated = false;
        for j in 1..=missing {
            let (th, dv) = match &self.prev_sample {
                Some(prev) => bridge::bridged(
                    &axis,
                    prev,
                    angle_prev_rad,
                    self.table_angle_rad,
                    j,
                    missing,
                ),
                None => next,
            };
            updated |= self.integrate(th, dv, dt_s)?;
        }
        Ok(updated)
    }

    /// Buffers one sample and runs the update when N are in; true when it ran.
    #[inline(always)]
    fn integrate(&mut self, dtheta: Vec3, dvel: Vec3, dt_s: f64) -> Result<bool, InsError> {
        self.subs.push(dtheta, dvel, dt_s);
        self.time_s += dt_s;
        if self.subs.len() >= usize::from(self.cfg.samples_per_update) {
            let result = self.mech.step(&self.subs.interval());
            self.subs.clear();
            match result {
                Ok(()) => {
                    self.updates += 1;
                    return Ok(true);
                }
                Err(d) => {
                    self.status.refused_updates = self.status.refused_updates.saturating_add(1);
                    return Err(InsError::Diverged(d));
                }
            }
        }
        Ok(false)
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
        self.time_s
    }

    /// Navigation updates run since start.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// The solution at the last update (or the initial state).
    pub fn solution(&self) -> Solution {
        Solution {
            time_s: self.time_s,
            updates: self.updates,
            nav: self.mech.state,
            table_angle_rad: self.table_angle_rad,
            table_axis_b: self.cfg.table_axis_b,
            status: self.status,
        }
    }

    /// The validated configuration.
    pub fn config(&self) -> &InsConfig {
        &self.cfg
    }
}
