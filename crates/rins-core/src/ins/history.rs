//! The last few integrated samples and the encoder angles around them: the "before" side of
//! a bridged gap (docs/physics.md §4.10).

use crate::Vec3;

/// Samples kept before a gap.
pub(crate) const BEFORE: usize = 4;

/// The last [`BEFORE`] integrated samples (Δθ, Δv in s, after the sensor and lever-arm
/// compensation) with the encoder angle at the end of each and at the start of the oldest:
/// a ring, so that keeping a sample is one write (this is on every sample's path).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct History {
    samples: [(Vec3, Vec3); BEFORE],
    /// `angles_rad[i]` ends the sample written at slot i; `start_rad` starts the oldest kept.
    angles_rad: [f64; BEFORE],
    start_rad: f64,
    /// The slot the next sample goes to, and how many are kept.
    head: u8,
    len: u8,
}

impl History {
    /// A history that starts at encoder angle `angle_rad`, with no sample yet.
    pub fn starting_at(angle_rad: f64) -> Self {
        Self {
            start_rad: angle_rad,
            angles_rad: [angle_rad; BEFORE],
            ..Self::default()
        }
    }

    /// Appends a sample ending at `angle_end_rad`, dropping the oldest when full.
    #[inline(always)]
    pub fn push(&mut self, dtheta: Vec3, dvel: Vec3, angle_end_rad: f64) {
        let i = usize::from(self.head);
        if let (Some(s), Some(a)) = (self.samples.get_mut(i), self.angles_rad.get_mut(i)) {
            if usize::from(self.len) == BEFORE {
                // The overwritten sample's end starts the oldest kept.
                self.start_rad = *a;
            }
            *s = (dtheta, dvel);
            *a = angle_end_rad;
        }
        self.head = if i + 1 == BEFORE { 0 } else { self.head + 1 };
        if usize::from(self.len) < BEFORE {
            self.len += 1;
        }
    }

    /// Forgets the samples (their time is no longer adjacent), keeping the last angle.
    pub fn clear(&mut self) {
        *self = Self::starting_at(self.last_angle_rad());
    }

    /// The slot of the k-th newest (0: the newest).
    fn slot(&self, k: usize) -> usize {
        (usize::from(self.head) + 2 * BEFORE - 1 - k) % BEFORE
    }

    /// The encoder angle at the end of the newest sample.
    pub fn last_angle_rad(&self) -> f64 {
        if self.len == 0 {
            return self.start_rad;
        }
        self.angles_rad
            .get(self.slot(0))
            .copied()
            .unwrap_or(self.start_rad)
    }

    /// The samples held, newest first: `(k, Δθ, Δv, angle at start, angle at end)` with
    /// k = 1 for the newest (it spans periods [−k, −k + 1] before the gap).
    pub fn newest_first(&self) -> impl Iterator<Item = (u32, &(Vec3, Vec3), f64, f64)> + '_ {
        let n = usize::from(self.len);
        (0..n).zip(1u32..).filter_map(move |(k, kk)| {
            let s = self.samples.get(self.slot(k))?;
            let end = *self.angles_rad.get(self.slot(k))?;
            let start = if k + 1 == n {
                self.start_rad
            } else {
                *self.angles_rad.get(self.slot(k + 1))?
            };
            Some((kk, s, start, end))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_newest_four_with_their_angles() {
        let mut h = History::starting_at(0.5);
        assert_eq!(h.newest_first().count(), 0);
        let angle = |i: u32| 0.5 + 0.1 * f64::from(i);
        for i in 1..=5 {
            let x = Vec3::new(f64::from(i), 0.0, 0.0);
            h.push(x, -x, angle(i));
        }
        let got: heapless::Vec<(u32, f64, f64, f64, f64), BEFORE> = h
            .newest_first()
            .map(|(k, s, a0, a1)| (k, s.0.x, s.1.x, a0, a1))
            .collect();
        let want: [(u32, f64, f64, f64, f64); BEFORE] = core::array::from_fn(|i| {
            let k = i as u32 + 1;
            let n = 6 - k;
            (k, f64::from(n), -f64::from(n), angle(n - 1), angle(n))
        });
        assert_eq!(got.as_slice(), &want);
        assert_eq!(h.last_angle_rad(), angle(5));
        h.clear();
        assert_eq!(h.newest_first().count(), 0);
        assert_eq!(h.last_angle_rad(), angle(5));
        // Two pushed: only two, the oldest starting where the history did.
        let mut h = History::starting_at(1.0);
        h.push(Vec3::x(), Vec3::y(), 1.1);
        h.push(Vec3::y(), Vec3::z(), 1.2);
        let got: heapless::Vec<(u32, f64, f64), BEFORE> =
            h.newest_first().map(|(k, _, a0, a1)| (k, a0, a1)).collect();
        assert_eq!(got.as_slice(), &[(1, 1.1, 1.2), (2, 1.0, 1.1)]);
    }
}
