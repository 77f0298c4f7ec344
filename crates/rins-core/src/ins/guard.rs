//! Input validation: every sample is checked before it can touch the state.

use super::{InsConfig, InsError, SampleField};
use crate::sensors::ImuSample;

/// Checks status, finiteness, period and range of one sample, in that order.
pub fn check_sample(
    s: &ImuSample,
    table_angle_rad: f64,
    outer_angle_rad: f64,
    cfg: &InsConfig,
    nominal_dt_s: f64,
) -> Result<(), InsError> {
    if !s.status.is_ok() {
        return Err(InsError::SensorFault { status: s.status });
    }
    let [tx, ty, tz] = s.dtheta_rad;
    let [vx, vy, vz] = s.dvel_m_per_s;
    // Fast path: the sum is finite iff every term is, unless finite terms overflow it, which
    // only the slow search can tell (it then finds no culprit: huge increments are refused by
    // the range check below; huge finite angles are accepted, as any finite encoder angle is,
    // and are wrapped where the loop differences them).
    let sum = tx + ty + tz + vx + vy + vz + s.dt_s + table_angle_rad + outer_angle_rad;
    if !sum.is_finite() {
        if let Some(field) = non_finite_field(s, table_angle_rad, outer_angle_rad) {
            return Err(InsError::NonFinite { field });
        }
    }
    if s.dt_s <= 0.0 {
        return Err(InsError::BadPeriod { dt_s: s.dt_s });
    }
    if libm::fabs(s.dt_s - nominal_dt_s) > cfg.period_tolerance * nominal_dt_s {
        return Err(InsError::IrregularPeriod {
            dt_s: s.dt_s,
            nominal_s: nominal_dt_s,
        });
    }
    let gyro_limit = cfg.gyro_range_rad_per_s * s.dt_s;
    let accel_limit = cfg.accel_range_m_per_s2 * s.dt_s;
    let max_abs = |a: f64, b: f64, c: f64| libm::fabs(a).max(libm::fabs(b)).max(libm::fabs(c));
    if max_abs(tx, ty, tz) <= gyro_limit && max_abs(vx, vy, vz) <= accel_limit {
        return Ok(());
    }
    out_of_range(s, gyro_limit, accel_limit).map_or(Ok(()), Err)
}

/// The fields in the order they are checked (and reported).
fn fields(s: &ImuSample, table_angle_rad: f64, outer_angle_rad: f64) -> [(SampleField, f64); 9] {
    use SampleField as F;
    let [tx, ty, tz] = s.dtheta_rad;
    let [vx, vy, vz] = s.dvel_m_per_s;
    [
        (F::DthetaX, tx),
        (F::DthetaY, ty),
        (F::DthetaZ, tz),
        (F::DvelX, vx),
        (F::DvelY, vy),
        (F::DvelZ, vz),
        (F::Period, s.dt_s),
        (F::TableAngle, table_angle_rad),
        (F::OuterAngle, outer_angle_rad),
    ]
}

/// The first non-finite field (off the hot path: the table is built only for a bad sample).
#[cold]
#[inline(never)]
fn non_finite_field(
    s: &ImuSample,
    table_angle_rad: f64,
    outer_angle_rad: f64,
) -> Option<SampleField> {
    fields(s, table_angle_rad, outer_angle_rad)
        .iter()
        .find(|(_, v)| !v.is_finite())
        .map(|(f, _)| *f)
}

/// The first increment beyond its range.
#[cold]
#[inline(never)]
fn out_of_range(s: &ImuSample, gyro_limit: f64, accel_limit: f64) -> Option<InsError> {
    fields(s, 0.0, 0.0)
        .iter()
        .take(6)
        .enumerate()
        .find_map(|(i, (field, v))| {
            let limit = if i < 3 { gyro_limit } else { accel_limit };
            (libm::fabs(*v) > limit).then_some(InsError::OutOfRange {
                field: *field,
                value: *v,
                limit,
            })
        })
}

/// What the sequence counter says of a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SeqVerdict {
    /// The expected next sample (or the first one).
    Next,
    /// `missing` samples were skipped; bridge them.
    Bridge {
        /// How many.
        missing: u32,
    },
    /// The sample follows the refused candidate: the counter really moved (a reset, a wrap
    /// of a narrower counter, or a gap longer than `max_gap_fill`). Accept the sample after
    /// putting `lost` sample periods on the clock unintegrated and bridging `missing`.
    Rejoin {
        /// Sample periods lost (not integrated), the candidate's included when not bridged.
        lost: u32,
        /// Sample periods bridged before this one (the candidate's slot after a reset).
        missing: u32,
    },
    /// Refuse the sample.
    Refuse(InsError),
}

/// Tracks the wrapping sample counter of accepted samples.
///
/// A number outside the window `last + 1 … last + 1 + max_gap_fill` is refused and kept as a
/// *candidate*; it is adopted only when the next sample follows it (candidate + 1). So a
/// single corrupt number (a flipped bit) costs one sample, bridged by the next genuine one,
/// and never moves the counter or the clock; a counter reset or a long gap is rejoined at
/// the second sample of the new count. Forward of the last accepted number by
/// d ≤ [`MAX_GAP_SAMPLES`] the rejoin is a gap of d periods (put on the clock); further, or
/// behind it, a reset: the counter jumped or restarted with no time lost. A number less than [`STALE_WINDOW`] behind is a stale re-read or a late
/// delivery, never a reset: refused, not a candidate. Candidates that follow each other within
/// the bridging window (the restarted counter's first samples, some refused for their data)
/// form one chain, and the reset's rejoin counts every period since the chain's first number:
/// up to `max_gap_fill` of them bridged, the rest put on the clock.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct SequenceTracker {
    last: Option<u32>,
    /// The refused candidate and the first number of its chain.
    candidate: Option<(u32, u32)>,
}

/// The longest forward jump rejoined as a real gap (2²⁴ samples: 46 h at 100 Hz). Further
/// ahead is not a plausible silence but a high counter bit gone wrong for good (stuck, or
/// flipped in two samples running): rejoined as a reset, with no time put on the clock.
pub const MAX_GAP_SAMPLES: u32 = 1 << 24;

/// Numbers this close behind the last accepted one are stale (a re-read frame, a late
/// delivery), not a counter reset: 256 samples, 1.3 s at 200 Hz.
pub const STALE_WINDOW: u32 = 256;

impl SequenceTracker {
    /// Judges `seq` without recording it: the verdict and the tracker to keep if the sample
    /// is taken (for a refusal: the tracker to keep anyway, holding the candidate).
    pub fn judge(&self, seq: u32, max_gap_fill: u8) -> (SeqVerdict, Self) {
        let Some(last) = self.last else {
            return (SeqVerdict::Next, Self::at(seq));
        };
        let expected = last.wrapping_add(1);
        let ahead = seq.wrapping_sub(last);
        if ahead == 0 {
            return (
                SeqVerdict::Refuse(InsError::RepeatedSequence { seq }),
                *self,
            );
        }
        let missing = ahead - 1;
        if missing <= u32::from(max_gap_fill) {
            let verdict = if missing == 0 {
                SeqVerdict::Next
            } else {
                SeqVerdict::Bridge { missing }
            };
            return (verdict, Self::at(seq));
        }
        if let Some((c, first)) = self.candidate {
            if seq == c.wrapping_add(1) {
                let d = c.wrapping_sub(last);
                let verdict = if d <= MAX_GAP_SAMPLES {
                    SeqVerdict::Rejoin {
                        lost: d,
                        missing: 0,
                    }
                } else {
                    // A reset: the periods of the chain (first … c) are missing.
                    let periods = c.wrapping_sub(first).saturating_add(1);
                    let bridged = periods.min(u32::from(max_gap_fill));
                    SeqVerdict::Rejoin {
                        lost: periods - bridged,
                        missing: bridged,
                    }
                };
                return (verdict, Self::at(seq));
            }
            if seq == c {
                return (
                    SeqVerdict::Refuse(InsError::RepeatedSequence { seq }),
                    *self,
                );
            }
        }
        let behind = last.wrapping_sub(seq);
        let error = if ahead > u32::MAX / 2 {
            InsError::OutOfOrder { expected, got: seq }
        } else {
            InsError::SequenceGap {
                expected,
                got: seq,
                lost: ahead,
            }
        };
        if ahead > u32::MAX / 2 && behind <= STALE_WINDOW {
            // Stale: refused, and the candidate (if any) kept.
            return (SeqVerdict::Refuse(error), *self);
        }
        // A new candidate continues the chain when it follows the last one closely.
        let first = match self.candidate {
            Some((c, f)) if seq.wrapping_sub(c) <= 1 + u32::from(max_gap_fill) => f,
            _ => seq,
        };
        let keep = Self {
            last: self.last,
            candidate: Some((seq, first)),
        };
        (SeqVerdict::Refuse(error), keep)
    }

    /// Judges `seq` and records what [`Self::judge`] says to keep.
    pub fn verdict(&mut self, seq: u32, max_gap_fill: u8) -> SeqVerdict {
        let (verdict, next) = self.judge(seq, max_gap_fill);
        *self = next;
        verdict
    }

    /// The last accepted number.
    pub fn last(&self) -> Option<u32> {
        self.last
    }

    fn at(seq: u32) -> Self {
        Self {
            last: Some(seq),
            candidate: None,
        }
    }
}
