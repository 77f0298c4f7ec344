//! A ship's motion phases carried from step to step by angle addition (libm's sin_cos of
//! six phases was the largest single cost of a ship's truth).

pub use super::ship::Phases;
use super::ship::Trajectory;

/// Steps between two libm anchors of the carried phases.
const REANCHOR: u8 = 16;

/// A ship's six motion phases `(sin ωt, cos ωt)` at the start of the last step, carried to
/// the next step's start by angle addition with the constant rotations `ω·h` (kept for one
/// step length h), re-anchored on libm every
/// [`REANCHOR`] steps and whenever a step does not start where the last one ended
/// (within 1e-9 of h, or a few ulps of t: `k·dt` is itself rounded). Each addition rounds a
/// few times at 1e-16; sixteen of them add at most 5e-15 to
/// the anchor's own error, which is libm's: its argument ω·t is rounded to ulp(ω·t),
/// 2.9e-11 rad at 72 h (ω·t ≈ 2.3e5 rad), so the carried phases are as good as libm's.
#[derive(Clone, Debug, Default)]
pub struct PhaseCarry {
    valid: bool,
    h_bits: u64,
    t0_s: f64,
    at: Phases,
    step: Phases,
    /// `rotate(at, step)`, when [`Self::end`] has computed it since the last start.
    next: Option<Phases>,
    left: u8,
}

/// Whether a step of `h_s` starting at `t0_s` starts where the last one ended, at `end_s`:
/// within 1e-9 of h, or a few ulps of t (`k·dt` is itself rounded).
#[inline]
pub fn follows(end_s: f64, t0_s: f64, h_s: f64) -> bool {
    (t0_s - end_s).abs() <= 1e-9 * h_s + 4.0 * f64::EPSILON * t0_s.abs()
}

/// `(sin(a + b), cos(a + b))` from `(sin a, cos a)` and `(sin b, cos b)`.
pub fn rotate(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 * b.1 + a.1 * b.0, a.1 * b.1 - a.0 * b.0)
}

impl PhaseCarry {
    /// The phases at `t0_s` (and the node rotations for `h_s`).
    pub fn start(&mut self, traj: &Trajectory, t0_s: f64, h_s: f64) -> Phases {
        let follows = self.valid
            && self.h_bits == h_s.to_bits()
            && self.left > 0
            && follows(self.t0_s + h_s, t0_s, h_s);
        if follows {
            self.at = match self.next {
                Some(next) => next,
                None => core::array::from_fn(|m| rotate(self.at[m], self.step[m])),
            };
            self.left -= 1;
        } else {
            if !(self.valid && self.h_bits == h_s.to_bits()) {
                let w = traj.omegas();
                self.step = w.map(|w| (w * h_s).sin_cos());
                self.h_bits = h_s.to_bits();
            }
            self.at = traj.phases(t0_s);
            self.left = REANCHOR - 1;
            self.valid = true;
        }
        self.t0_s = t0_s;
        self.next = None;
        self.at
    }

    /// The phases at the end of the step that [`Self::start`] began: `rotate(at, step)`, kept
    /// for the next start that follows (the same bits it would compute).
    pub fn end(&mut self) -> Phases {
        let next = core::array::from_fn(|m| rotate(self.at[m], self.step[m]));
        self.next = Some(next);
        next
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rins_core::attitude::Euler;

    #[test]
    fn carried_ship_phases_stay_on_libm() {
        // A ship's six phases carried over 3000 samples at 100 Hz (re-anchored every 16),
        // at the step starts and ends, against libm at the same times: within
        // PhaseCarry's bound, 5e-15 plus the rounding of libm's own argument ω·t (its ulp,
        // 1e-14 at ω·t = 46 rad here: libm is not exact either). A rotation in the wrong sense
        // or a node offset off by one would be off by ~1e-2. A step that does not follow
        // re-anchors.
        let ship = crate::truth::ship::test_ship_motion(0.0);
        let traj = Trajectory::ship(0.7, 0.0, 0.0, Euler::default(), ship);
        let mut c = PhaseCarry::default();
        let h = 0.01;
        let mut worst = 0.0f64;
        let mut carried = 0;
        for k in (0..3000).chain(5000..5100) {
            let t0 = f64::from(k) * h;
            let left = c.left;
            let at = c.start(&traj, t0, h);
            if c.valid && c.left + 1 == left {
                carried += 1;
            }
            // The end as the carry gives it (every other step, so that both ways of
            // reaching the next start are taken) must be rotate(at, step) to the bit.
            let end: Phases = core::array::from_fn(|j| rotate(at[j], c.step[j]));
            if k % 2 == 0 {
                assert_eq!(c.end(), end);
            }
            for (t, ph) in [(t0 + h, end), (t0, at)] {
                for (a, b) in ph.iter().zip(traj.phases(t)) {
                    worst = worst.max((a.0 - b.0).abs()).max((a.1 - b.1).abs());
                }
            }
        }
        let arg = traj.omegas().iter().fold(0.0f64, |a, w| a.max(*w)) * 51.0;
        let bound = 5e-15 + arg * f64::EPSILON;
        assert!(worst < bound, "worst {worst:e}, bound {bound:e}");
        assert!(carried > 2700, "carried {carried}");
    }
}
