//! The loop's clock (docs/physics.md §4.9): whole nominal periods counted in an integer,
//! plus the running sum of each sample's deviation from the nominal period. A regular stream's
//! time is then `k·T` rounded once, where summing T k times drifts (at 100 Hz, 89 µs after
//! 72 h: 0.01 is not a binary fraction and every addition rounds).

use serde::{Deserialize, Serialize};

/// Time since start as `periods·T + deviation_s` for the nominal period T. The count is an
/// integer-valued f64 (exact to 2⁵³ periods, 285 000 years at 1 kHz): adding 1.0 and the
/// product are single FPU instructions on the target, where a u64 would need a library call
/// to convert.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub(crate) struct Clock {
    periods: f64,
    deviation_s: f64,
}

impl Clock {
    /// One sample of period `dt_s` (nominal `nominal_dt_s`): exactly one period when they
    /// are equal.
    #[inline(always)]
    pub(crate) fn tick(&mut self, dt_s: f64, nominal_dt_s: f64) {
        self.periods += 1.0;
        self.deviation_s += dt_s - nominal_dt_s;
    }

    /// `n` nominal periods (a lost span).
    pub(crate) fn skip(&mut self, n: u32) {
        self.periods += f64::from(n);
    }

    /// The time (s).
    #[inline]
    pub(crate) fn seconds(&self, nominal_dt_s: f64) -> f64 {
        self.periods * nominal_dt_s + self.deviation_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_regular_stream_keeps_exact_time() {
        // 72 h at 100 Hz: the count gives 259200 exactly; the plain sum drifts by ~89 µs.
        let (dt, n) = (0.01, 25_920_000u32);
        let mut c = Clock::default();
        let mut sum = 0.0f64;
        for _ in 0..n {
            c.tick(dt, dt);
            sum += dt;
        }
        assert_eq!(c.seconds(dt), 259_200.0);
        assert!((sum - 259_200.0).abs() > 1e-5, "the plain sum: {sum}");
        c.skip(100);
        assert_eq!(c.seconds(dt), 259_201.0);
    }

    #[test]
    fn irregular_periods_are_summed() {
        let dt = 0.005;
        let mut c = Clock::default();
        for k in 0..1000u32 {
            let jitter = if k % 2 == 0 { 1e-6 } else { -0.5e-6 };
            c.tick(dt + jitter, dt);
        }
        // 500·1e-6 − 500·0.5e-6 = 2.5e-4 s over 5 s.
        assert!(
            (c.seconds(dt) - (5.0 + 2.5e-4)).abs() < 1e-12,
            "{}",
            c.seconds(dt)
        );
    }
}
