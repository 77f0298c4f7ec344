//! Rotation schedules as data (issue 3 §1).
//!
//! A [`Schedule`] is a table axis U (unit, in b) and a repeating sequence of [`Segment`]s:
//! rotate by an angle (rest to rest, trapezoidal), dwell, or turn continuously (only as the
//! last segment; it never ends). Everything is validated when the schedule is built, and a
//! refusal names the segment, the field and the problem.

use core::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};

use crate::ins::ConfigField;
use crate::Vec3;

/// Most segments a user sequence may hold (the eight-position preset uses 16).
pub const MAX_SEGMENTS: usize = 32;

/// One step of a schedule. Angles and rates are signed about +U.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Segment {
    /// Turn by `angle_rad` from rest to rest, at most `rate_rad_per_s` and
    /// `accel_rad_per_s2` (both > 0): a trapezoid, or a triangle when the angle is short.
    Rotate {
        /// Signed angle (rad), non-zero.
        angle_rad: f64,
        /// Rate limit (rad/s), > 0.
        rate_rad_per_s: f64,
        /// Acceleration limit (rad/s²), > 0.
        accel_rad_per_s2: f64,
    },
    /// Accelerate from rest to `rate_rad_per_s` (signed, non-zero) and keep turning.
    /// Only the last segment may be continuous.
    Continuous {
        /// Signed rate (rad/s).
        rate_rad_per_s: f64,
        /// Acceleration limit of the spin-up (rad/s²), > 0.
        accel_rad_per_s2: f64,
    },
    /// Stand still for `time_s` ≥ 0.
    Dwell {
        /// Dwell time (s).
        time_s: f64,
    },
}

impl Segment {
    /// The (rate, acceleration) limits of the segment, magnitudes; (0, 0) for a dwell.
    pub fn limits(&self) -> (f64, f64) {
        match *self {
            Self::Rotate {
                rate_rad_per_s,
                accel_rad_per_s2,
                ..
            }
            | Self::Continuous {
                rate_rad_per_s,
                accel_rad_per_s2,
            } => (libm::fabs(rate_rad_per_s), accel_rad_per_s2),
            Self::Dwell { .. } => (0.0, 0.0),
        }
    }
}

/// Which part of a schedule is wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ScheduleField {
    /// The table axis U.
    Axis,
    /// The segment list itself.
    Segments,
    /// `angle_rad` of a segment.
    Angle,
    /// `rate_rad_per_s` of a segment.
    Rate,
    /// `accel_rad_per_s2` of a segment.
    Accel,
    /// `time_s` of a dwell.
    DwellTime,
}

/// What is wrong with it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ScheduleProblem {
    /// NaN or infinite.
    NonFinite,
    /// Must be > 0 (a rate or acceleration limit, a continuous rate's magnitude, an angle).
    NotPositive,
    /// Must be ≥ 0 (a dwell time).
    Negative,
    /// Above the largest accepted value (|angle| ≤ 1000·2π, rate ≤ 100 rad/s,
    /// acceleration ≤ 1000 rad/s², dwell ≤ 1e6 s).
    TooLarge,
    /// A rate or acceleration below 1e-6 (rad/s, rad/s²) in magnitude: its cycle would last
    /// longer than any run (at 1e-6 rad/s one turn takes 73 days) or overflow.
    TooSmall,
    /// The axis is zero or not of unit length within 1e-6.
    NotUnit,
    /// No segments.
    Empty,
    /// More than [`MAX_SEGMENTS`].
    OverCapacity,
    /// A continuous segment that is not the last.
    ContinuousNotLast,
    /// The cycle lasts no time (only zero dwells).
    ZeroCycle,
}

/// A refused schedule.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ScheduleError {
    /// Index of the offending segment, if the problem is in one.
    pub segment: Option<u8>,
    /// The field.
    pub field: ScheduleField,
    /// The problem.
    pub problem: ScheduleProblem,
}

/// A validated rotation schedule: an axis and a repeating segment sequence.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    axis_b: Vec3,
    segments: heapless::Vec<Segment, MAX_SEGMENTS>,
}

const MAX_ANGLE_RAD: f64 = 1000.0 * TAU;
const MAX_RATE_RAD_PER_S: f64 = 100.0;
const MAX_ACCEL_RAD_PER_S2: f64 = 1000.0;
const MAX_DWELL_S: f64 = 1e6;
/// Smallest rate (rad/s) and acceleration (rad/s²) magnitude accepted.
const MIN_RATE_OR_ACCEL: f64 = 1e-6;

fn check(
    segment: usize,
    field: ScheduleField,
    value: f64,
    min_ok: bool,
    low: ScheduleProblem,
    max: f64,
) -> Result<(), ScheduleError> {
    let problem = if !value.is_finite() {
        ScheduleProblem::NonFinite
    } else if !min_ok {
        low
    } else if libm::fabs(value) > max {
        ScheduleProblem::TooLarge
    } else if matches!(field, ScheduleField::Rate | ScheduleField::Accel)
        && libm::fabs(value) < MIN_RATE_OR_ACCEL
    {
        ScheduleProblem::TooSmall
    } else {
        return Ok(());
    };
    Err(ScheduleError {
        segment: u8::try_from(segment).ok(),
        field,
        problem,
    })
}

fn check_segment(i: usize, seg: &Segment) -> Result<(), ScheduleError> {
    use ScheduleField as F;
    use ScheduleProblem::{Negative, NotPositive};
    match *seg {
        Segment::Rotate {
            angle_rad,
            rate_rad_per_s,
            accel_rad_per_s2,
        } => {
            let a = angle_rad;
            check(i, F::Angle, a, a != 0.0, NotPositive, MAX_ANGLE_RAD)?;
            let r = rate_rad_per_s;
            check(i, F::Rate, r, r > 0.0, NotPositive, MAX_RATE_RAD_PER_S)?;
            let c = accel_rad_per_s2;
            check(i, F::Accel, c, c > 0.0, NotPositive, MAX_ACCEL_RAD_PER_S2)
        }
        Segment::Continuous {
            rate_rad_per_s,
            accel_rad_per_s2,
        } => {
            let r = rate_rad_per_s;
            check(i, F::Rate, r, r != 0.0, NotPositive, MAX_RATE_RAD_PER_S)?;
            let c = accel_rad_per_s2;
            check(i, F::Accel, c, c > 0.0, NotPositive, MAX_ACCEL_RAD_PER_S2)
        }
        Segment::Dwell { time_s } => check(
            i,
            F::DwellTime,
            time_s,
            time_s >= 0.0,
            Negative,
            MAX_DWELL_S,
        ),
    }
}

impl Schedule {
    /// Validates and builds a schedule from an axis (normalised if within 1e-6 of unit length)
    /// and a segment sequence.
    pub fn new(axis_b: [f64; 3], segments: &[Segment]) -> Result<Self, ScheduleError> {
        let whole = |field, problem| ScheduleError {
            segment: None,
            field,
            problem,
        };
        let axis_b = crate::ins::unit_axis(axis_b, ConfigField::TableAxis).map_err(|e| {
            let problem = match e.problem {
                crate::ins::ConfigProblem::NonFinite => ScheduleProblem::NonFinite,
                _ => ScheduleProblem::NotUnit,
            };
            whole(ScheduleField::Axis, problem)
        })?;
        if segments.is_empty() {
            return Err(whole(ScheduleField::Segments, ScheduleProblem::Empty));
        }
        let list = heapless::Vec::from_slice(segments)
            .map_err(|_| whole(ScheduleField::Segments, ScheduleProblem::OverCapacity))?;
        let last = segments.len() - 1;
        let mut lasts_any_time = false;
        for (i, seg) in segments.iter().enumerate() {
            check_segment(i, seg)?;
            match seg {
                Segment::Continuous { .. } if i != last => {
                    return Err(ScheduleError {
                        segment: u8::try_from(i).ok(),
                        field: ScheduleField::Segments,
                        problem: ScheduleProblem::ContinuousNotLast,
                    });
                }
                Segment::Dwell { time_s } if *time_s == 0.0 => {}
                _ => lasts_any_time = true,
            }
        }
        if !lasts_any_time {
            return Err(whole(ScheduleField::Segments, ScheduleProblem::ZeroCycle));
        }
        Ok(Self {
            axis_b,
            segments: list,
        })
    }

    /// No rotation: the table holds its start angle (a repeating one-second dwell).
    pub fn none(axis_b: [f64; 3]) -> Result<Self, ScheduleError> {
        Self::new(axis_b, &[Segment::Dwell { time_s: 1.0 }])
    }

    /// Continuous rotation at `rate_rad_per_s` (signed), spun up at `accel_rad_per_s2`.
    pub fn continuous(
        axis_b: [f64; 3],
        rate_rad_per_s: f64,
        accel_rad_per_s2: f64,
    ) -> Result<Self, ScheduleError> {
        Self::new(
            axis_b,
            &[Segment::Continuous {
                rate_rad_per_s,
                accel_rad_per_s2,
            }],
        )
    }

    /// Reversing (positive–negative) rotation, the paper's §3.4: +360° then −360°, each rest
    /// to rest at `rate_rad_per_s` and `accel_rad_per_s2`, repeated.
    pub fn reversing(
        axis_b: [f64; 3],
        rate_rad_per_s: f64,
        accel_rad_per_s2: f64,
    ) -> Result<Self, ScheduleError> {
        let turn = |angle_rad| Segment::Rotate {
            angle_rad,
            rate_rad_per_s,
            accel_rad_per_s2,
        };
        Self::new(axis_b, &[turn(TAU), turn(-TAU)])
    }

    /// Four-position indexing: dwell at 0°, 180°, 90°, 270°, then back to 0°. The moves
    /// alternate in sign (+180°, −90°, +180°, −270°) so the net angle per cycle is zero.
    pub fn four_position(
        axis_b: [f64; 3],
        rate_rad_per_s: f64,
        accel_rad_per_s2: f64,
        dwell_s: f64,
    ) -> Result<Self, ScheduleError> {
        Self::indexing(
            axis_b,
            &[PI, -PI / 2.0, PI, -1.5 * PI],
            rate_rad_per_s,
            accel_rad_per_s2,
            dwell_s,
        )
    }

    /// Eight-position indexing: dwell at 0°, 180°, 90°, 270°, 45°, 225°, 135°, 315°, then
    /// back to 0°; moves alternate in sign and the net angle per cycle is zero.
    pub fn eight_position(
        axis_b: [f64; 3],
        rate_rad_per_s: f64,
        accel_rad_per_s2: f64,
        dwell_s: f64,
    ) -> Result<Self, ScheduleError> {
        let q = PI / 4.0;
        Self::indexing(
            axis_b,
            &[
                4.0 * q,
                -2.0 * q,
                4.0 * q,
                -5.0 * q,
                4.0 * q,
                -2.0 * q,
                4.0 * q,
                -7.0 * q,
            ],
            rate_rad_per_s,
            accel_rad_per_s2,
            dwell_s,
        )
    }

    /// Dwell, move, dwell, move, …: one dwell before each move.
    /// Four-position indexing whose moves cancel too (docs/physics.md §6.6): dwell, +90°,
    /// four times (0° → 90° → 180° → 270° → 0°), then dwell, −90°, four times back. Every
    /// position is held twice per cycle for `dwell_s`, every 90° arc is crossed once each
    /// way with the same profile, and the net angle is zero, so the cycle average of `C_s^b`
    /// vanishes across U (dwells and moves alike) and so do the rate-driven terms
    /// `⟨θ̇·C_s^b⟩` (a closed path) and `⟨θ̇⟩` (scale factor). Period: 8 dwells + 8 moves of
    /// 90°. Residual: the component along U, as for every single-axis scheme.
    pub fn four_position_reversing(
        axis_b: [f64; 3],
        rate_rad_per_s: f64,
        accel_rad_per_s2: f64,
        dwell_s: f64,
    ) -> Result<Self, ScheduleError> {
        let q = PI / 2.0;
        Self::indexing(
            axis_b,
            &[q, q, q, q, -q, -q, -q, -q],
            rate_rad_per_s,
            accel_rad_per_s2,
            dwell_s,
        )
    }

    /// Eight-position indexing whose moves cancel (as [`Self::four_position_reversing`], in
    /// 45° steps): dwell, +45°, eight times round, then dwell, −45°, eight times back. Period:
    /// 16 dwells + 16 moves of 45°. Residual: the component along U.
    pub fn eight_position_reversing(
        axis_b: [f64; 3],
        rate_rad_per_s: f64,
        accel_rad_per_s2: f64,
        dwell_s: f64,
    ) -> Result<Self, ScheduleError> {
        let e = PI / 4.0;
        Self::indexing(
            axis_b,
            &[e, e, e, e, e, e, e, e, -e, -e, -e, -e, -e, -e, -e, -e],
            rate_rad_per_s,
            accel_rad_per_s2,
            dwell_s,
        )
    }

    fn indexing(
        axis_b: [f64; 3],
        moves_rad: &[f64],
        rate_rad_per_s: f64,
        accel_rad_per_s2: f64,
        dwell_s: f64,
    ) -> Result<Self, ScheduleError> {
        let mut segs: heapless::Vec<Segment, MAX_SEGMENTS> = heapless::Vec::new();
        for &angle_rad in moves_rad {
            let pair = [
                Segment::Dwell { time_s: dwell_s },
                Segment::Rotate {
                    angle_rad,
                    rate_rad_per_s,
                    accel_rad_per_s2,
                },
            ];
            segs.extend_from_slice(&pair).map_err(|_| ScheduleError {
                segment: None,
                field: ScheduleField::Segments,
                problem: ScheduleProblem::OverCapacity,
            })?;
        }
        Self::new(axis_b, &segs)
    }

    /// The table axis U (unit, in b and s).
    pub fn axis_b(&self) -> Vec3 {
        self.axis_b
    }

    /// The segments, in order.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Largest rate limit of any segment (rad/s); 0 for a pure dwell.
    pub fn max_rate_rad_per_s(&self) -> f64 {
        self.segments.iter().fold(0.0, |m, s| m.max(s.limits().0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const Z: [f64; 3] = [0.0, 0.0, 1.0];

    #[test]
    fn presets_build() {
        assert_eq!(Schedule::none(Z).map(|s| s.segments().len()), Ok(1));
        assert_eq!(
            Schedule::reversing(Z, 0.1, 0.1).map(|s| s.segments().len()),
            Ok(2)
        );
        assert_eq!(
            Schedule::four_position(Z, 0.5, 1.0, 10.0).map(|s| s.segments().len()),
            Ok(8)
        );
        let eight = Schedule::eight_position(Z, 0.5, 1.0, 10.0).map(|s| s.segments().len());
        assert_eq!(eight, Ok(16));
        // Net angle of every indexing preset is zero.
        for s in [
            Schedule::four_position(Z, 0.5, 1.0, 10.0),
            Schedule::eight_position(Z, 0.5, 1.0, 10.0),
        ] {
            let net: f64 = s
                .map(|s| {
                    s.segments()
                        .iter()
                        .map(|g| match g {
                            Segment::Rotate { angle_rad, .. } => *angle_rad,
                            _ => 0.0,
                        })
                        .sum()
                })
                .unwrap_or(f64::NAN);
            assert!(net.abs() < 1e-12, "net {net}");
        }
    }

    #[test]
    fn the_reversing_presets_dwell_at_every_position_going_round_and_back() {
        // Four-position: 90° steps, eight-position: 45° steps; the dwells visit every multiple
        // of the step once going round (0 … 360°) and once coming back, and the moves sum to
        // zero. A wrong step (180° instead of 45°) visits two positions, not eight.
        for (preset, n) in [
            (Schedule::four_position_reversing(Z, 0.5, 1.0, 10.0), 4u32),
            (Schedule::eight_position_reversing(Z, 0.5, 1.0, 10.0), 8),
        ] {
            let s = preset.unwrap();
            let step = core::f64::consts::TAU / f64::from(n);
            let mut angle = 0.0;
            let mut dwelt = [0u32; 8];
            for g in s.segments() {
                match g {
                    Segment::Rotate { angle_rad, .. } => {
                        assert!((angle_rad.abs() - step).abs() < 1e-15, "{angle_rad}");
                        angle += angle_rad;
                    }
                    Segment::Dwell { .. } => {
                        let k = (angle / step).round();
                        assert!((angle - k * step).abs() < 1e-12, "{angle}");
                        dwelt[(k.rem_euclid(f64::from(n))) as usize] += 1;
                    }
                    Segment::Continuous { .. } => panic!("no continuous segment"),
                }
            }
            assert!(angle.abs() < 1e-12, "net {angle}");
            assert!(
                dwelt[..n as usize].iter().all(|d| *d == 2),
                "{n}: {dwelt:?}"
            );
        }
    }
}
