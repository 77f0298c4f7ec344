//! The sub-samples of one navigation update (docs/physics.md §4: T = N·t_s).

use super::coning::MAX_SUBSAMPLES;
use crate::Vec3;

/// Fixed-capacity buffer of the gyro and accelerometer increments of one update. Two
/// buffers are equal when they hold the same samples (slots past `len` do not count).
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
pub struct Subsamples {
    dtheta_rad: [Vec3; MAX_SUBSAMPLES],
    dvel_m_per_s: [Vec3; MAX_SUBSAMPLES],
    len: usize,
    dt_s: f64,
}

impl Default for Subsamples {
    fn default() -> Self {
        Self {
            dtheta_rad: [Vec3::zeros(); MAX_SUBSAMPLES],
            dvel_m_per_s: [Vec3::zeros(); MAX_SUBSAMPLES],
            len: 0,
            dt_s: 0.0,
        }
    }
}

impl PartialEq for Subsamples {
    fn eq(&self, other: &Self) -> bool {
        let (a, b) = (self.interval(), other.interval());
        a.dtheta_rad == b.dtheta_rad && a.dvel_m_per_s == b.dvel_m_per_s && a.dt_s == b.dt_s
    }
}

/// A position in the buffer ([`Subsamples::mark`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SubsampleMark {
    len: usize,
    dt_s: f64,
}

/// A full interval, ready for the update.
#[derive(Clone, Copy, Debug)]
pub struct Interval<'a> {
    /// Gyro increments Δθ_i (rad).
    pub dtheta_rad: &'a [Vec3],
    /// Accelerometer increments Δv_i (m/s).
    pub dvel_m_per_s: &'a [Vec3],
    /// T = Σ t_s (s).
    pub dt_s: f64,
}

impl Interval<'_> {
    /// `(Δθ, Δv) = (ΣΔθ_i, ΣΔv_i)`.
    #[inline]
    pub fn totals(&self) -> (Vec3, Vec3) {
        let sum = |x: &[Vec3]| x.iter().fold(Vec3::zeros(), |a, b| a + b);
        (sum(self.dtheta_rad), sum(self.dvel_m_per_s))
    }
}

impl Subsamples {
    /// Number of samples held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when no sample is held.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Appends one sample; returns false (and keeps nothing) when full.
    pub fn push(&mut self, dtheta_rad: Vec3, dvel_m_per_s: Vec3, dt_s: f64) -> bool {
        match (
            self.dtheta_rad.get_mut(self.len),
            self.dvel_m_per_s.get_mut(self.len),
        ) {
            (Some(th), Some(dv)) => {
                *th = dtheta_rad;
                *dv = dvel_m_per_s;
                self.len += 1;
                self.dt_s += dt_s;
                true
            }
            _ => false,
        }
    }

    /// The samples held, as an interval.
    pub fn interval(&self) -> Interval<'_> {
        Interval {
            dtheta_rad: self.dtheta_rad.get(..self.len).unwrap_or(&[]),
            dvel_m_per_s: self.dvel_m_per_s.get(..self.len).unwrap_or(&[]),
            dt_s: self.dt_s,
        }
    }

    /// Where the buffer stands, for [`Self::restore`].
    pub fn mark(&self) -> SubsampleMark {
        SubsampleMark {
            len: self.len,
            dt_s: self.dt_s,
        }
    }

    /// Drops the samples pushed since `mark` (the period total is restored exactly, not
    /// recomputed).
    pub fn restore(&mut self, mark: SubsampleMark) {
        if mark.len <= self.len {
            self.len = mark.len;
            self.dt_s = mark.dt_s;
        }
    }

    /// Re-expresses the samples held in a frame turned by `c` (`x ← c·x` for every Δθ and
    /// Δv): after a gap the sensor frame has turned under a pending sample.
    pub fn rotate(&mut self, c: &crate::Mat3) {
        let n = self.len;
        for x in self
            .dtheta_rad
            .iter_mut()
            .take(n)
            .chain(self.dvel_m_per_s.iter_mut().take(n))
        {
            *x = c * *x;
        }
    }

    /// Empties the buffer.
    pub fn clear(&mut self) {
        self.len = 0;
        self.dt_s = 0.0;
    }
}
