//! Two-axis rotation schedules (issue 15 §3; docs/physics.md §6.7).
//!
//! An outer axis `U_o`, fixed in b, carries an inner axis `U_i`, fixed in the outer gimbal
//! frame g (which is b at outer angle 0). The IMU rides the inner gimbal:
//!
//! ```text
//! C_s^b = R(U_o, α) · R(U_i, β)                                                      (6.14)
//! ```
//!
//! A [`DualSchedule`] is the two axes and a repeating sequence of [`DualStep`]s, each a
//! rest-to-rest rotation or a dwell of one gimbal while the other holds. Everything is
//! checked when it is built: unit axes that are not parallel, valid segments, and moves that
//! close (each gimbal back at its start angle, mod 2π, after one cycle), so that one cycle
//! is the true period.

use core::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};

use super::schedule::{Schedule, ScheduleError, ScheduleProblem, Segment};
use crate::ins::{unit_axis, ConfigField};
use crate::Vec3;

/// Most steps a two-axis sequence may hold (the 16-position preset uses 32).
pub const MAX_DUAL_STEPS: usize = 48;

/// Smallest angle between the two axes (sin 1°): closer, the two are one axis for any
/// purpose a second gimbal serves. (A sequence's residual depends on the angle between them;
/// see [`DualSchedule::sixteen_position`].)
const MIN_AXIS_SINE: f64 = 0.017_452_406_437_283_51;

/// Largest closure error accepted (rad): the moves' sum must be a whole number of turns.
const CLOSURE_RAD: f64 = 1e-9;

/// Which gimbal a step turns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Gimbal {
    /// The inner axis `U_i` (angle β).
    Inner,
    /// The outer axis `U_o` (angle α).
    Outer,
}

/// One step: a gimbal and what it does (a [`Segment::Rotate`] or [`Segment::Dwell`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DualStep {
    /// The gimbal that turns (for a dwell: either; both hold).
    pub gimbal: Gimbal,
    /// The motion.
    pub segment: Segment,
}

/// Why a two-axis schedule is refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum DualScheduleError {
    /// The inner or outer axis is not finite or not of unit length within 1e-6.
    Axis {
        /// Which.
        gimbal: Gimbal,
        /// `NonFinite` or `NotUnit`.
        problem: ScheduleProblem,
    },
    /// The axes are parallel (within 1°): the outer turn adds nothing.
    ParallelAxes,
    /// No steps, or more than [`MAX_DUAL_STEPS`].
    Steps(ScheduleProblem),
    /// A step's segment is invalid (its index in `segment`), or continuous (not a step).
    Step(ScheduleError),
    /// A gimbal's moves do not sum to whole turns: the sequence does not close.
    NotClosed(Gimbal),
    /// A gimbal's own schedule (its moves, the other's as dwells, merged) is refused: more
    /// than `MAX_SEGMENTS` segments, or a merged dwell over its limit.
    GimbalSchedule(Gimbal, ScheduleError),
    /// The cycle lasts no time.
    ZeroCycle,
}

/// One step of a cycle, timed ([`DualSchedule::timed_steps`]).
#[derive(Clone, Debug, PartialEq)]
pub struct TimedStep {
    /// The step.
    pub step: DualStep,
    /// Its single-axis profile (from angle 0 of its gimbal).
    pub profile: super::Profile,
    /// Its start on the cycle's clock (s).
    pub start_s: f64,
    /// The outer angle α at its start (rad, unwrapped).
    pub alpha0_rad: f64,
    /// The inner angle β at its start (rad, unwrapped).
    pub beta0_rad: f64,
}

/// A validated two-axis schedule.
#[derive(Clone, Debug, PartialEq)]
pub struct DualSchedule {
    inner_axis_g: Vec3,
    outer_axis_b: Vec3,
    steps: heapless::Vec<DualStep, MAX_DUAL_STEPS>,
}

impl DualSchedule {
    /// Validates and builds a schedule: the inner axis in g, the outer in b (each normalised
    /// when within 1e-6 of unit length), and the steps.
    pub fn new(
        inner_axis_g: [f64; 3],
        outer_axis_b: [f64; 3],
        steps: &[DualStep],
    ) -> Result<Self, DualScheduleError> {
        let axis = |v, gimbal| {
            unit_axis(v, ConfigField::TableAxis).map_err(|e| DualScheduleError::Axis {
                gimbal,
                problem: match e.problem {
                    crate::ins::ConfigProblem::NonFinite => ScheduleProblem::NonFinite,
                    _ => ScheduleProblem::NotUnit,
                },
            })
        };
        let inner = axis(inner_axis_g, Gimbal::Inner)?;
        let outer = axis(outer_axis_b, Gimbal::Outer)?;
        if inner.cross(&outer).norm() < MIN_AXIS_SINE {
            return Err(DualScheduleError::ParallelAxes);
        }
        if steps.is_empty() {
            return Err(DualScheduleError::Steps(ScheduleProblem::Empty));
        }
        let list = heapless::Vec::from_slice(steps)
            .map_err(|_| DualScheduleError::Steps(ScheduleProblem::OverCapacity))?;
        let (mut net_inner, mut net_outer, mut cycle_s) = (0.0, 0.0, 0.0);
        for (i, st) in steps.iter().enumerate() {
            let one = Self::step_schedule(&inner, &outer, st).map_err(|mut e| {
                e.segment = u8::try_from(i).ok();
                DualScheduleError::Step(e)
            })?;
            let Some(one) = one else { continue };
            if let Segment::Rotate { angle_rad, .. } = st.segment {
                match st.gimbal {
                    Gimbal::Inner => net_inner += angle_rad,
                    Gimbal::Outer => net_outer += angle_rad,
                }
            }
            cycle_s += super::Profile::new(&one).cycle_s();
        }
        let closes = |net: f64| {
            let turns = net / TAU;
            libm::fabs(turns - libm::round(turns)) * TAU <= CLOSURE_RAD
        };
        if !closes(net_inner) {
            return Err(DualScheduleError::NotClosed(Gimbal::Inner));
        }
        if !closes(net_outer) {
            return Err(DualScheduleError::NotClosed(Gimbal::Outer));
        }
        if cycle_s.is_nan() || cycle_s <= 0.0 {
            return Err(DualScheduleError::ZeroCycle);
        }
        let s = Self {
            inner_axis_g: inner,
            outer_axis_b: outer,
            steps: list,
        };
        // Each gimbal's controller runs its own schedule: refuse here what it would refuse.
        for g in [Gimbal::Inner, Gimbal::Outer] {
            s.gimbal_schedule(g)
                .map_err(|e| DualScheduleError::GimbalSchedule(g, e))?;
        }
        Ok(s)
    }

    /// The single-axis schedule of one step (its gimbal's axis, its one segment), `None`
    /// for a zero dwell (valid, and no time). A continuous segment is refused: a two-axis
    /// step starts and ends at rest.
    fn step_schedule(
        inner: &Vec3,
        outer: &Vec3,
        st: &DualStep,
    ) -> Result<Option<Schedule>, ScheduleError> {
        let u = match st.gimbal {
            Gimbal::Inner => inner,
            Gimbal::Outer => outer,
        };
        match st.segment {
            Segment::Continuous { .. } => Err(ScheduleError {
                segment: None,
                field: super::ScheduleField::Segments,
                problem: ScheduleProblem::ContinuousNotLast,
            }),
            Segment::Dwell { time_s: 0.0 } => Ok(None),
            seg => Schedule::new([u.x, u.y, u.z], &[seg]).map(Some),
        }
    }

    /// The published-style 16-position sequence: each gimbal turns ±180° eight times, in the
    /// order A+ B+ A− B− B− A+ B+ A− A− B− A+ B+ B+ A− B− A+ (A inner, B outer), a dwell of
    /// `dwell_s` after every move. The second half mirrors the first with the directions
    /// reversed, so every one of the four attitudes the two half-turns reach is held four
    /// times, every arc is crossed as often each way, and both nets are zero
    /// (docs/physics.md §6.7):
    /// - the rate-driven terms vanish for any scale factor and misalignment, whatever the
    ///   axes;
    /// - `⟨C_s^b⟩ = (U_o·U_i)·U_o U_iᵀ`, which vanishes, with every constant drift and bias,
    ///   when the axes are perpendicular; otherwise `(U_o·U_i)(U_i·x)U_o` of an error x is
    ///   left.
    ///
    /// Period: 16 dwells and 16 moves of 180°, `16(T + π/θ̇ + θ̇/a)` when the moves reach θ̇
    /// (θ̇² ≤ π·a; shorter triangles otherwise).
    pub fn sixteen_position(
        inner_axis_g: [f64; 3],
        outer_axis_b: [f64; 3],
        rate_rad_per_s: f64,
        accel_rad_per_s2: f64,
        dwell_s: f64,
    ) -> Result<Self, DualScheduleError> {
        use Gimbal::{Inner as A, Outer as B};
        const ORDER: [(Gimbal, f64); 16] = [
            (A, 1.0),
            (B, 1.0),
            (A, -1.0),
            (B, -1.0),
            (B, -1.0),
            (A, 1.0),
            (B, 1.0),
            (A, -1.0),
            (A, -1.0),
            (B, -1.0),
            (A, 1.0),
            (B, 1.0),
            (B, 1.0),
            (A, -1.0),
            (B, -1.0),
            (A, 1.0),
        ];
        let mut steps: heapless::Vec<DualStep, MAX_DUAL_STEPS> = heapless::Vec::new();
        for (gimbal, sign) in ORDER {
            let mv = DualStep {
                gimbal,
                segment: Segment::Rotate {
                    angle_rad: sign * PI,
                    rate_rad_per_s,
                    accel_rad_per_s2,
                },
            };
            let dwell = DualStep {
                gimbal,
                segment: Segment::Dwell { time_s: dwell_s },
            };
            // 32 steps always fit MAX_DUAL_STEPS.
            let _ = steps.push(mv);
            let _ = steps.push(dwell);
        }
        Self::new(inner_axis_g, outer_axis_b, &steps)
    }

    /// The inner axis `U_i` in g.
    pub fn inner_axis_g(&self) -> Vec3 {
        self.inner_axis_g
    }

    /// The outer axis `U_o` in b.
    pub fn outer_axis_b(&self) -> Vec3 {
        self.outer_axis_b
    }

    /// The steps.
    pub fn steps(&self) -> &[DualStep] {
        &self.steps
    }

    /// Each step that takes time, with its single-axis schedule (checked when built, so
    /// none is left out but the zero dwells).
    pub fn step_schedules(&self) -> impl Iterator<Item = (DualStep, Schedule)> + '_ {
        self.steps.iter().filter_map(|st| {
            Self::step_schedule(&self.inner_axis_g, &self.outer_axis_b, st)
                .ok()
                .flatten()
                .map(|s| (*st, s))
        })
    }

    /// The single-axis schedule one gimbal follows: its own moves and dwells, and a dwell as
    /// long as each of the other gimbal's moves (consecutive dwells merged). Both gimbals'
    /// schedules last one cycle, so two [`super::TableController`]s ticking together follow
    /// the two-axis sequence ([`super::dual_controller`]).
    pub fn gimbal_schedule(&self, gimbal: Gimbal) -> Result<Schedule, ScheduleError> {
        let axis = match gimbal {
            Gimbal::Inner => self.inner_axis_g,
            Gimbal::Outer => self.outer_axis_b,
        };
        let mut segs: heapless::Vec<Segment, MAX_DUAL_STEPS> = heapless::Vec::new();
        for (st, single) in self.step_schedules() {
            let seg = match st.segment {
                Segment::Rotate { .. } if st.gimbal == gimbal => st.segment,
                _ => Segment::Dwell {
                    time_s: super::Profile::new(&single).cycle_s(),
                },
            };
            match (segs.last_mut(), seg) {
                (Some(Segment::Dwell { time_s: t }), Segment::Dwell { time_s }) => *t += time_s,
                _ => {
                    // At most one segment per step: the steps fit.
                    let _ = segs.push(seg);
                }
            }
        }
        Schedule::new([axis.x, axis.y, axis.z], &segs)
    }

    /// Each step that takes time with its own profile, its start on the cycle's clock and
    /// the gimbal angles it starts from: the walk through a cycle that the averages, the
    /// angles and the simulated IMU all take.
    pub fn timed_steps(&self) -> impl Iterator<Item = TimedStep> + '_ {
        let (mut start_s, mut alpha, mut beta) = (0.0, 0.0, 0.0);
        self.step_schedules().map(move |(step, single)| {
            let ts = TimedStep {
                step,
                profile: super::Profile::new(&single),
                start_s,
                alpha0_rad: alpha,
                beta0_rad: beta,
            };
            start_s += ts.profile.cycle_s();
            match step.gimbal {
                Gimbal::Inner => beta += ts.profile.cycle_net_rad(),
                Gimbal::Outer => alpha += ts.profile.cycle_net_rad(),
            }
            ts
        })
    }

    /// The gimbal angles (α outer, β inner), in [0, 2π), at `t_s` (wrapped into one cycle).
    pub fn angles_at(&self, t_s: f64) -> (f64, f64) {
        let cycle = self.cycle_s();
        let mut t = if cycle > 0.0 {
            t_s - libm::floor(t_s / cycle) * cycle
        } else {
            0.0
        };
        let (mut alpha, mut beta) = (0.0, 0.0);
        for ts in self.timed_steps() {
            let d = ts.profile.cycle_s();
            let (turned, done) = if t < d {
                (ts.profile.at(t).angle_rad, true)
            } else {
                (ts.profile.cycle_net_rad(), false)
            };
            (alpha, beta) = match ts.step.gimbal {
                Gimbal::Inner => (ts.alpha0_rad, ts.beta0_rad + turned),
                Gimbal::Outer => (ts.alpha0_rad + turned, ts.beta0_rad),
            };
            if done {
                break;
            }
            t -= d;
        }
        (
            super::angle::wrap_two_pi(alpha),
            super::angle::wrap_two_pi(beta),
        )
    }

    /// One cycle (s).
    pub fn cycle_s(&self) -> f64 {
        self.timed_steps().map(|ts| ts.profile.cycle_s()).sum()
    }
}
