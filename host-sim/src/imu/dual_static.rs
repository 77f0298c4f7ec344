//! Increments of a static body, the IMU on a two-axis table (docs/physics.md §6.7).
//!
//! `C_s^b = R(U_o, α)·R(U_i, β)`, the gimbals following a [`DualSchedule`] (one moves at a
//! time, each piece a constant acceleration). The IMU senses
//!
//! ```text
//! ω_is^s = C_b^s ω_ib^b + ω_bs^s,   ω_bs^s = β̇·U_i + α̇·R(U_i, β)ᵀU_o,   f^s = C_b^s f^b
//! ```
//!
//! and reports `Δθ = ∫((I + M)ω_is^s + ε)dt`, `Δv = ∫(f^s + ∇)dt` over each sample. Each
//! sample is split where a profile piece ends, and each part is integrated by 5-point
//! Gauss–Legendre. Within a piece the integrand is a smooth function of an angle quadratic in
//! time, so the rule's error is `O((θ̇h)^10)`: about 1e-26 of the increment at 10 °/s and
//! 100 Hz. A sample wholly inside a dwell is the dwell's constant rates (from its first
//! sample, computed once) times the sample's own span, so the samples tile time exactly.

use core::convert::Infallible;
use nalgebra::{Matrix3, Vector3};
use rins_core::attitude::{dcm_from_euler, rodrigues, Euler};
use rins_core::earth::{normal_gravity_m_per_s2, omega_ie_n};
use rins_core::modulation::average::GL5;
use rins_core::sensors::{ImuSample, ImuSensor, ImuStatus};
use rins_core::turntable::angle::wrap_two_pi;
use rins_core::turntable::dual::{DualSchedule, Gimbal};
use rins_core::turntable::{Piece, Segment};

type Vec3 = Vector3<f64>;

/// Constant sensor errors in s.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ConstantErrors {
    /// Gyro drift ε (rad/s).
    pub drift_s: Vec3,
    /// Accelerometer bias ∇ (m/s²).
    pub bias_s: Vec3,
    /// Gyro scale factor and misalignment M (dimensionless).
    pub gyro_matrix_s: Matrix3<f64>,
}

/// One piece of one step, on the cycle's clock.
#[derive(Clone, Copy, Debug)]
struct TimedPiece {
    t0_s: f64,
    piece: Piece,
    gimbal: Gimbal,
    moving: bool,
    /// Gimbal angles (α, β) at the start of the step.
    base: (f64, f64),
}

/// A perfect (or constant-error) IMU on a two-axis table, on a static body.
#[derive(Clone, Debug)]
pub struct DualStaticImu {
    pieces: Vec<TimedPiece>,
    cycle_s: f64,
    inner: Vec3,
    outer: Vec3,
    omega_ib_b: Vec3,
    f_b: Vec3,
    c_bn: Matrix3<f64>,
    errors: ConstantErrors,
    dt_s: f64,
    k: u64,
    /// The piece the last sample started in.
    cursor: usize,
    /// A whole-dwell piece's constant `ω_is^s` and `f^s` (per second), from its first sample:
    /// each sample of the dwell is them times its own span, so the increments still tile time
    /// (the first sample's increments reused as they were would scale the Earth's rate by that
    /// sample's span over dt, off by the rounding of the times: up to one ulp of them,
    /// 2.9e-11 s, or 2.9e-9 of dt at 72 h and 100 Hz).
    dwell_memo: Option<(usize, [f64; 3], [f64; 3])>,
}

impl DualStaticImu {
    /// A static body at `lat_rad` with attitude `att`, the table following `schedule` from
    /// both angles 0, sampled every `dt_s`.
    pub fn new(
        lat_rad: f64,
        att: Euler,
        schedule: &DualSchedule,
        errors: ConstantErrors,
        dt_s: f64,
    ) -> Self {
        let mut pieces = Vec::new();
        let mut t = 0.0;
        for ts in schedule.timed_steps() {
            let moving = matches!(ts.step.segment, Segment::Rotate { .. });
            for p in ts.profile.pieces() {
                pieces.push(TimedPiece {
                    t0_s: ts.start_s + p.t0_s,
                    piece: *p,
                    gimbal: ts.step.gimbal,
                    moving,
                    base: (ts.alpha0_rad, ts.beta0_rad),
                });
            }
            t = ts.start_s + ts.profile.cycle_s();
        }
        let c_bn = dcm_from_euler(&att);
        let c_nb = c_bn.transpose();
        let g = normal_gravity_m_per_s2(lat_rad.sin(), 0.0);
        Self {
            pieces,
            cycle_s: t,
            inner: schedule.inner_axis_g(),
            outer: schedule.outer_axis_b(),
            omega_ib_b: c_nb * omega_ie_n(lat_rad.sin(), lat_rad.cos()),
            f_b: c_nb * Vec3::new(0.0, 0.0, g),
            c_bn,
            errors,
            dt_s,
            k: 0,
            cursor: 0,
            dwell_memo: None,
        }
    }

    /// The gimbal angles (α, β) and rates at `t_s` within piece `i` of the cycle.
    fn state(&self, i: usize, tau_s: f64) -> (f64, f64, f64, f64) {
        let Some(tp) = self.pieces.get(i) else {
            return (0.0, 0.0, 0.0, 0.0);
        };
        let (th, rate) = tp.piece.at(tau_s);
        let (a, b) = tp.base;
        match tp.gimbal {
            Gimbal::Outer => (a + th, b, rate, 0.0),
            Gimbal::Inner => (a, b + th, 0.0, rate),
        }
    }

    /// The gimbal angles (α outer, β inner), in [0, 2π), at `t_s`: what absolute encoders
    /// read, the table following its profile exactly. The search starts at the last sample's
    /// piece when `t_s` is not before it (the loop asks for each sample's end).
    pub fn angles_at(&self, t_s: f64) -> (f64, f64) {
        let tc = t_s - (t_s / self.cycle_s).floor() * self.cycle_s;
        let starts_before = |i: usize| self.pieces.get(i).is_some_and(|p| p.t0_s <= tc);
        let mut i = if starts_before(self.cursor) {
            self.cursor
        } else {
            0
        };
        while starts_before(i + 1) {
            i += 1;
        }
        let t0 = self.pieces.get(i).map_or(0.0, |p| p.t0_s);
        let (a, b, _, _) = self.state(i, tc - t0);
        (wrap_two_pi(a), wrap_two_pi(b))
    }

    /// `C_s^b` at `t_s` (for the truth), docs/physics.md (6.14).
    pub fn c_sb_at(&self, t_s: f64) -> Matrix3<f64> {
        let (a, b) = self.angles_at(t_s);
        rodrigues(&self.outer, a) * rodrigues(&self.inner, b)
    }

    /// The true sensor attitude `C_s^n` at `t_s`.
    pub fn c_sn_at(&self, t_s: f64) -> Matrix3<f64> {
        self.c_bn * self.c_sb_at(t_s)
    }

    /// `∫ω_is^s dt` and `∫f^s dt` over `[τ0, τ1]` within piece `i` (times into the piece).
    fn integrate(&self, i: usize, tau0: f64, tau1: f64) -> (Vec3, Vec3) {
        let (half, mid) = (0.5 * (tau1 - tau0), 0.5 * (tau0 + tau1));
        let (mut w, mut f) = (Vec3::zeros(), Vec3::zeros());
        for (x, wt) in GL5 {
            let (a, b, da, db) = self.state(i, mid + half * x);
            let axes = (&self.inner, &self.outer);
            let (dw, df) = sensed_s(axes, &self.omega_ib_b, &self.f_b, (a, b), (da, db));
            w += dw * wt;
            f += df * wt;
        }
        (w * half, f * half)
    }
}

/// What the IMU senses on a two-axis table carrying a static body (module doc):
/// `(ω_is^s, f^s)` from the body's `ω_ib^b`, `f^b`, the gimbals' axes `(U_i, U_o)`, angles
/// `(α, β)` and rates `(α̇, β̇)`, with `ω_bs^s = β̇·U_i + α̇·R(U_i, β)ᵀU_o`.
pub(crate) fn sensed_s(
    (inner, outer): (&Vec3, &Vec3),
    omega_ib_b: &Vec3,
    f_b: &Vec3,
    (a, b): (f64, f64),
    (da, db): (f64, f64),
) -> (Vec3, Vec3) {
    let r_i = rodrigues(inner, b);
    let c_bs = (rodrigues(outer, a) * r_i).transpose();
    let w_bs = inner * db + r_i.transpose() * outer * da;
    (c_bs * omega_ib_b + w_bs, c_bs * f_b)
}

impl ImuSensor for DualStaticImu {
    type Error = Infallible;

    fn read_sample(&mut self) -> Result<ImuSample, Infallible> {
        let n = self.pieces.len();
        // Both ends from the sample count: this sample's end is the next one's start bit for bit,
        // so the increments tile time without the slivers of `t1 + dt`'s rounding.
        let t1 = self.k as f64 * self.dt_s;
        let t2 = (self.k + 1) as f64 * self.dt_s;
        let cycle = (t1 / self.cycle_s).floor();
        // Clamped: the remainder can round to the cycle's length itself.
        let mut t = (t1 - cycle * self.cycle_s).clamp(0.0, self.cycle_s);
        let end = t2 - cycle * self.cycle_s;
        let piece_end = |p: &TimedPiece| p.t0_s + p.piece.dur_s;
        // Back to the cycle's first piece when the sample starts a new cycle (or the cursor
        // ran past the last piece on a rounding-sized remainder).
        if self.cursor >= n || self.pieces.get(self.cursor).is_some_and(|p| p.t0_s > t) {
            self.cursor = 0;
        }
        // Never past the last piece: a time at or beyond its end (by rounding) is in it.
        while self.cursor + 1 < n
            && self
                .pieces
                .get(self.cursor)
                .is_some_and(|p| piece_end(p) <= t)
        {
            self.cursor += 1;
        }
        let whole_dwell = self
            .pieces
            .get(self.cursor)
            .is_some_and(|p| !p.moving && piece_end(p) >= end);
        let span = end - t;
        let (w, f) = match self.dwell_memo {
            Some((i, w, f)) if whole_dwell && i == self.cursor => {
                (Vec3::from(w) * span, Vec3::from(f) * span)
            }
            _ => {
                let (mut w, mut f) = (Vec3::zeros(), Vec3::zeros());
                let mut i = self.cursor;
                while t < end {
                    let (t0, stop) = match self.pieces.get(i % n) {
                        Some(p) => {
                            // Past the cycle's end: the next cycle's pieces.
                            let shift = (i / n) as f64 * self.cycle_s;
                            (p.t0_s + shift, (piece_end(p) + shift).min(end))
                        }
                        None => break,
                    };
                    let (dw, df) = self.integrate(i % n, t - t0, stop - t0);
                    w += dw;
                    f += df;
                    t = stop;
                    i += 1;
                }
                if whole_dwell {
                    let (w, f) = (w / span, f / span);
                    self.dwell_memo = Some((self.cursor, [w.x, w.y, w.z], [f.x, f.y, f.z]));
                }
                (w, f)
            }
        };
        let m = self.errors.gyro_matrix_s;
        let dtheta = w + m * w + self.errors.drift_s * self.dt_s;
        let dvel = f + self.errors.bias_s * self.dt_s;
        let seq = self.k as u32;
        self.k += 1;
        Ok(ImuSample {
            dtheta_rad: [dtheta.x, dtheta.y, dtheta.z],
            dvel_m_per_s: [dvel.x, dvel.y, dvel.z],
            dt_s: self.dt_s,
            seq,
            status: ImuStatus::OK,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Late in a 72 h run (t ≈ 2.5e5 s, where the times' rounding is 3e-11 s), every sample of
    /// a dwell equals the integral over its own span (the constant rates times it), not the
    /// dwell's first sample again: reused as it was, that one's span over dt is off by up to
    /// 2.9e-9, a scale error on the Earth's rate per dwell that left most of the 0.035 m the
    /// 72 h floor still had once the sample ends were fixed. Checks Δθ; the rates are from
    /// the same quadrature, so this tests the scaling and the memo's key, not the rule.
    #[test]
    fn dwell_samples_are_integrated_over_their_own_spans_late_in_a_run() {
        let d = DualSchedule::sixteen_position(
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            10f64.to_radians(),
            10f64.to_radians(),
            60.0,
        )
        .unwrap();
        let dt = 0.01;
        let mut imu = DualStaticImu::new(0.7, Euler::default(), &d, ConstantErrors::default(), dt);
        imu.k = 25_000_000;
        let (mut checked, mut worst) = (0, 0.0f64);
        for _ in 0..20_000 {
            let k = imu.k;
            let s = imu.read_sample().unwrap_or_else(|e| match e {});
            let (t1, t2) = (k as f64 * dt, (k + 1) as f64 * dt);
            let cycle = (t1 / imu.cycle_s).floor();
            let (t, end) = (t1 - cycle * imu.cycle_s, t2 - cycle * imu.cycle_s);
            let Some(p) = imu.pieces.get(imu.cursor) else {
                continue;
            };
            if p.moving || p.t0_s + p.piece.dur_s < end || p.t0_s > t {
                continue;
            }
            let (w, _) = imu.integrate(imu.cursor, t - p.t0_s, end - p.t0_s);
            worst = worst.max((Vec3::from(s.dtheta_rad) - w).norm() / w.norm());
            checked += 1;
        }
        assert!(checked > 10_000, "{checked}");
        // Both are the constant rate times the same span: a few roundings apart.
        assert!(worst < 1e-13, "{worst:e}");
    }

    /// The increments against a fine midpoint rule over the same motion, across piece ends.
    #[test]
    fn increments_match_fine_quadrature_across_piece_ends() {
        let d = DualSchedule::sixteen_position(
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            10f64.to_radians(),
            5f64.to_radians(),
            0.3,
        )
        .unwrap();
        let dt = 0.01;
        let mut imu = DualStaticImu::new(0.7, Euler::default(), &d, ConstantErrors::default(), dt);
        let mut worst: f64 = 0.0;
        for k in 0..6000u64 {
            let s = imu.read_sample().unwrap_or_else(|e| match e {});
            if k % 37 != 0 {
                continue;
            }
            // Midpoint rule with 2000 panels; the rates by central differences of C_s^b.
            let (t1, n) = (k as f64 * dt, 2000);
            let h = dt / f64::from(n);
            let mut f = Vec3::zeros();
            for j in 0..n {
                let t = t1 + (f64::from(j) + 0.5) * h;
                f += imu.c_sb_at(t).transpose() * imu.f_b * h;
            }
            worst = worst.max((Vec3::from(s.dvel_m_per_s) - f).norm());
        }
        // Midpoint error ~ h²/24·|f̈|·dt with |f̈| ≲ g·θ̇² + g·|θ̈|: ~1e-14 m/s.
        assert!(worst < 1e-10, "{worst:e}");
    }

    /// Δθ against `∫(C_b^s ω_ib^b + ω_bs^s)dt` with `[ω_bs^s×] = C_b^s·Ċ_s^b` from central
    /// differences of `C_s^b`, over an unbalanced ±90° sequence about tilted axes (so that
    /// `R_i` is not symmetric during the outer moves and a transposed `R_i` would show).
    #[test]
    fn angle_increments_match_the_attitude_derivative() {
        use rins_core::turntable::dual::DualStep;
        let (w, a) = (10f64.to_radians(), 5f64.to_radians());
        let rot = |gimbal, deg: f64| DualStep {
            gimbal,
            segment: Segment::Rotate {
                angle_rad: deg.to_radians(),
                rate_rad_per_s: w,
                accel_rad_per_s2: a,
            },
        };
        let d = DualSchedule::new(
            [0.0, 0.6, 0.8],
            [1.0, 0.0, 0.0],
            &[
                rot(Gimbal::Inner, 90.0),
                rot(Gimbal::Outer, 90.0),
                rot(Gimbal::Inner, -90.0),
                rot(Gimbal::Outer, -90.0),
            ],
        )
        .unwrap();
        let dt = 0.01;
        let mut imu = DualStaticImu::new(0.7, Euler::default(), &d, ConstantErrors::default(), dt);
        let mut worst: f64 = 0.0;
        for k in 0..8000u64 {
            let s = imu.read_sample().unwrap_or_else(|e| match e {});
            if k % 23 != 0 {
                continue;
            }
            let (t1, n, e) = (k as f64 * dt, 400, 1e-6);
            let h = dt / f64::from(n);
            let mut th = Vec3::zeros();
            for j in 0..n {
                let t = t1 + (f64::from(j) + 0.5) * h;
                let c = imu.c_sb_at(t);
                let c_dot = (imu.c_sb_at(t + e) - imu.c_sb_at(t - e)) / (2.0 * e);
                let wx = c.transpose() * c_dot;
                let w_bs = Vec3::new(wx[(2, 1)], wx[(0, 2)], wx[(1, 0)]);
                th += (c.transpose() * imu.omega_ib_b + w_bs) * h;
            }
            worst = worst.max((Vec3::from(s.dtheta_rad) - th).norm());
        }
        // Central differences with e = 1e-6 s: rounding ~1e-16/e = 1e-10 rad/s, times dt:
        // ~1e-12 rad (truncation e²·θ̇³ is far smaller). A transposed R_i errs by about
        // θ̇·dt·|U_o − R_iU_o| ≈ 1e-3 rad.
        assert!(worst < 1e-10, "{worst:e}");
    }
}
