//! Input validation: every sample is checked before it can touch the state.

use super::{InsConfig, InsError, SampleField};
use crate::sensors::ImuSample;

/// Checks status, finiteness, period and range of one sample, in that order.
pub fn check_sample(
    s: &ImuSample,
    table_angle_rad: f64,
    cfg: &InsConfig,
    nominal_dt_s: f64,
) -> Result<(), InsError> {
    if !s.status.is_ok() {
        return Err(InsError::SensorFault { status: s.status });
    }
    let [tx, ty, tz] = s.dtheta_rad;
    let [vx, vy, vz] = s.dvel_m_per_s;
    // Fast path: the sum is finite iff every term is, unless finite terms overflow it, which
    // only the slow search can tell (it then finds no culprit and the range check refuses
    // the huge value).
    let sum = tx + ty + tz + vx + vy + vz + s.dt_s + table_angle_rad;
    if !sum.is_finite() {
        if let Some(field) = non_finite_field(s, table_angle_rad) {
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
fn fields(s: &ImuSample, table_angle_rad: f64) -> [(SampleField, f64); 8] {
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
    ]
}

/// The first non-finite field (off the hot path: the table is built only for a bad sample).
#[cold]
#[inline(never)]
fn non_finite_field(s: &ImuSample, table_angle_rad: f64) -> Option<SampleField> {
    fields(s, table_angle_rad)
        .iter()
        .find(|(_, v)| !v.is_finite())
        .map(|(f, _)| *f)
}

/// The first increment beyond its range.
#[cold]
#[inline(never)]
fn out_of_range(s: &ImuSample, gyro_limit: f64, accel_limit: f64) -> Option<InsError> {
    fields(s, 0.0)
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
    /// Refuse the sample.
    Refuse(InsError),
}

/// Tracks the wrapping sample counter of accepted samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SequenceTracker {
    last: Option<u32>,
}

impl SequenceTracker {
    /// Judges `seq` and, unless it is refused as repeated or out of order, records it.
    pub fn verdict(&mut self, seq: u32, max_gap_fill: u8) -> SeqVerdict {
        let Some(last) = self.last else {
            self.last = Some(seq);
            return SeqVerdict::Next;
        };
        let expected = last.wrapping_add(1);
        let ahead = seq.wrapping_sub(last);
        if ahead == 0 {
            return SeqVerdict::Refuse(InsError::RepeatedSequence { seq });
        }
        if ahead > u32::MAX / 2 {
            return SeqVerdict::Refuse(InsError::OutOfOrder { expected, got: seq });
        }
        self.last = Some(seq);
        let missing = ahead - 1;
        if missing == 0 {
            SeqVerdict::Next
        } else if missing <= u32::from(max_gap_fill) {
            SeqVerdict::Bridge { missing }
        } else {
            SeqVerdict::Refuse(InsError::SequenceGap {
                expected,
                got: seq,
                lost: ahead,
            })
        }
    }
}
