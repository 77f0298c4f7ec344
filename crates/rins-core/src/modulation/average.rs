//! Cycle averages of `C_s^b = R(U, θ(t))` over one cycle of a profile (docs/physics.md §6).
//!
//! Rodrigues is linear in cos θ and sin θ for a fixed U, so
//! `⟨C_s^b⟩ = ⟨cos θ⟩(I − UUᵀ) + UUᵀ + ⟨sin θ⟩[U×]`, and likewise with the weight θ̇ (the
//! scale-factor and misalignment terms, whose rate is θ̇U). The rate-weighted integrals are
//! exact per piece (`∫θ̇ cos θ dt = Δ sin θ`); the plain ones are exact for dwells and constant
//! rate and use composite 5-point Gauss–Legendre quadrature on the acceleration phases
//! (≤ 0.05 rad of table angle per panel: quadrature error far below 1e-14).
//! The profile origin is taken as table angle 0.
//!
//! A sequence whose cycle does not return to its start angle (net angle r ≢ 0 mod 2π, e.g.
//! a +90° walk) repeats only after q cycles with q·r ≡ 0: over that true period cycle k is
//! cycle 0 turned by k·r, and `Σ_k cos(kr) = Σ_k sin(kr) = 0`, so `⟨cos θ⟩`, `⟨sin θ⟩` and
//! the rate-weighted ones vanish exactly while `⟨θ̇⟩` is the cycle's. That is what
//! [`CycleAverage::of`] returns, with the true period (or, when no q ≤ 10 000 closes it, the
//! same long-run limits and an infinite period).

use crate::attitude::skew;
use crate::turntable::{Piece, Profile};
use crate::{Mat3, Vec3};

/// Gauss–Legendre nodes and weights on [−1, 1], 5 points (exact for polynomials of degree 9).
pub const GL5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// Largest table-angle change per quadrature panel (rad).
const PANEL_RAD: f64 = 0.05;

/// Time averages over one cycle of a profile.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct CycleAverage {
    /// The averaging period T (s): one cycle, or the q cycles after which a sequence with a
    /// net angle per cycle returns to its start (infinite when none up to 10 000 does).
    pub duration_s: f64,
    /// `⟨cos θ⟩`.
    pub cos_mean: f64,
    /// `⟨sin θ⟩`.
    pub sin_mean: f64,
    /// `⟨θ̇⟩` (rad/s).
    pub rate_mean_rad_per_s: f64,
    /// `⟨θ̇ cos θ⟩` (rad/s).
    pub rate_cos_mean_rad_per_s: f64,
    /// `⟨θ̇ sin θ⟩` (rad/s).
    pub rate_sin_mean_rad_per_s: f64,
}

/// `∫ (cos θ, sin θ) dτ` over one piece.
fn integral_cos_sin(p: &Piece) -> (f64, f64) {
    let (th0, th1) = (p.theta0_rad, p.theta_end_rad());
    if p.accel_rad_per_s2 == 0.0 {
        let w = p.rate0_rad_per_s;
        if w == 0.0 {
            return (p.dur_s * libm::cos(th0), p.dur_s * libm::sin(th0));
        }
        return (
            (libm::sin(th1) - libm::sin(th0)) / w,
            (libm::cos(th0) - libm::cos(th1)) / w,
        );
    }
    let span = libm::fabs(th1 - th0);
    // At most a few thousand panels for any valid segment; at least one.
    let panels = libm::ceil(span / PANEL_RAD).clamp(1.0, 1e6);
    let h = p.dur_s / panels;
    let (mut c, mut s) = (0.0, 0.0);
    let mut k = 0.0;
    while k < panels {
        let mid = (k + 0.5) * h;
        for (x, w) in GL5 {
            let (th, _) = p.at(mid + 0.5 * h * x);
            c += w * libm::cos(th);
            s += w * libm::sin(th);
        }
        k += 1.0;
    }
    (0.5 * h * c, 0.5 * h * s)
}

impl CycleAverage {
    /// The averages over the true period of `profile`'s repeating part (the prologue is left
    /// out; see the module doc for sequences with a net angle per cycle).
    pub fn of(profile: &Profile) -> Self {
        let one = Self::of_one_cycle(profile);
        let r = profile.cycle_net_rad();
        if libm::fabs(r) <= 1e-12 {
            return one;
        }
        let tau = core::f64::consts::TAU;
        let mut q = 2.0;
        let period = loop {
            let turns = q * r / tau;
            if libm::fabs(turns - libm::round(turns)) < 1e-9 {
                break q * one.duration_s;
            }
            if q >= 10_000.0 {
                break f64::INFINITY;
            }
            q += 1.0;
        };
        Self {
            duration_s: period,
            cos_mean: 0.0,
            sin_mean: 0.0,
            rate_cos_mean_rad_per_s: 0.0,
            rate_sin_mean_rad_per_s: 0.0,
            ..one
        }
    }

    /// The averages over one cycle of `profile` as it runs from angle 0.
    pub fn of_one_cycle(profile: &Profile) -> Self {
        let t = profile.cycle_s();
        let (mut c, mut s, mut r, mut rc, mut rs) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for p in profile.cycle_pieces() {
            let (ic, is) = integral_cos_sin(p);
            c += ic;
            s += is;
            let (th0, th1) = (p.theta0_rad, p.theta_end_rad());
            r += th1 - th0;
            rc += libm::sin(th1) - libm::sin(th0);
            rs += libm::cos(th0) - libm::cos(th1);
        }
        if t <= 0.0 {
            return Self::default();
        }
        Self {
            duration_s: t,
            cos_mean: c / t,
            sin_mean: s / t,
            rate_mean_rad_per_s: r / t,
            rate_cos_mean_rad_per_s: rc / t,
            rate_sin_mean_rad_per_s: rs / t,
        }
    }

    /// `⟨C_s^b⟩` for the unit axis U.
    pub fn c_sb_mean(&self, axis: &Vec3) -> Mat3 {
        rodrigues_from(axis, self.cos_mean, 1.0, self.sin_mean)
    }

    /// `⟨θ̇·C_s^b⟩` (rad/s) for the unit axis U.
    pub fn rate_c_sb_mean(&self, axis: &Vec3) -> Mat3 {
        rodrigues_from(
            axis,
            self.rate_cos_mean_rad_per_s,
            self.rate_mean_rad_per_s,
            self.rate_sin_mean_rad_per_s,
        )
    }
}

/// `c·(I − UUᵀ) + u·UUᵀ + s·[U×]`: Rodrigues with its three coefficients averaged.
fn rodrigues_from(axis: &Vec3, c: f64, u: f64, s: f64) -> Mat3 {
    let uut = axis * axis.transpose();
    (Mat3::identity() - uut) * c + uut * u + skew(axis) * s
}
