//! True increments of an IMU riding a turntable on a moving body (docs/physics.md §5).
//!
//! Over one sample `[t0, t0 + h]` the table turns as `θ(τ) = θ0 + θ̇0·τ + ½θ̈τ²` (one servo
//! tick of constant acceleration). With `C_b^s = R(U, −θ)`:
//! `Δθ = ∫C_b^s·ω_ib^b dt + (θ(h) − θ0)·U`, `Δv = ∫C_b^s·f^b dt + Δv_lever`, where
//! `Δv_lever = θ̈h·U×r + (∫θ̇²dτ)·U×(U×r)` is the size effect of accelerometers at r (in s).
//! The table's angle is taken about the mid-sample angle `θm`: `θ(τ) = θm + φ(u)`,
//! `φ = θ̇m·u + ½θ̈u²`, with cos φ, sin φ from their Taylor series while |φ| ≤ 0.05 rad
//! (truncation below 1e-18).
//!
//! A static body evaluates the truth once, not at the nodes. Its integrals use 4-point
//! Gauss–Legendre quadrature, exact for polynomials of degree 7, so the table term's error is
//! `(θ̇h)⁸/8!`-small (1e-28 at 5 °/s and 100 Hz). Its increments depend only on the table's
//! motion over the sample: a table at rest repeats the last sample's bits, which are kept and
//! reused.
//!
//! A moving body (the ship) has its truth evaluated at the sample's ends only, with the time
//! derivatives of ω_ib^b and f^b ([`Trajectory::rates_at_phases`]). The end is kept as the
//! next sample's start, so that is one evaluation per sample. ω_ib^b and f^b are the cubic
//! Hermite interpolants through the ends' values and slopes, and their product with the
//! table's exact turning is integrated by 3-point Gauss–Legendre. That rule is exact to
//! degree 5: a cubic times the turning's expansion leaves `(θ̇h/2)⁴/500`, 1e-13 at 30 °/s.
//! With the table still, the Hermite rule's error is `(2πh/T)⁴/720` of the increment of a
//! motion of period T: 9.0e-12 at T = 7 s and 100 Hz, 1.4e-9 at the shortest period allowed
//! (2 s). It acts as a scale factor of that size on an oscillation, which rectifies to nothing
//! at first order. The interpolation error is even about the sample's middle, so a turning
//! table, whose angle is odd there, adds nothing at the next order either. Truth at the ends
//! and the middle with Simpson's rule (the previous scheme: a quarter of this error, twice the
//! evaluations) gave the same zero-error floor of the moored ship
//! (`zero_error_floors_over_72_hours` in `tests/tests/scenarios.rs`).

use nalgebra::Vector3;

use crate::table::TickMotion;
use crate::truth::phases::{follows, PhaseCarry};
use crate::truth::ship::Rates;
use crate::truth::Trajectory;

type Vec3 = Vector3<f64>;

/// Gauss–Legendre, 4 points on [−1, 1].
const GL4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// Gauss–Legendre, 3 points on [−1, 1]: ±√(3/5) and 0, weights 5/9 and 8/9.
const GL3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

// Reciprocals of the series' denominators (multiplying is exact enough and much faster
// than dividing: these run once per sample).
const C6: f64 = 1.0 / 6.0;
const C12: f64 = 1.0 / 12.0;
const C30: f64 = 1.0 / 30.0;
const C56: f64 = 1.0 / 56.0;
const C72: f64 = 1.0 / 72.0;
const C20: f64 = 1.0 / 20.0;
const C42: f64 = 1.0 / 42.0;
const C40: f64 = 1.0 / 40.0;
const C5_14: f64 = 5.0 / 14.0;
const C3_10: f64 = 3.0 / 10.0;
const C5_84: f64 = 5.0 / 84.0;

/// (cos φ, sin φ): Taylor while small, libm otherwise.
#[inline]
fn cos_sin_small(phi: f64) -> (f64, f64) {
    if phi.abs() > 0.05 {
        let (s, c) = phi.sin_cos();
        return (c, s);
    }
    let p2 = phi * phi;
    let c = 1.0 - p2 * 0.5 * (1.0 - p2 * C12 * (1.0 - p2 * C30 * (1.0 - p2 * C56)));
    let s = phi * (1.0 - p2 * C6 * (1.0 - p2 * C20 * (1.0 - p2 * C42 * (1.0 - p2 * C72))));
    (c, s)
}

/// `Σ_k M_k p_k` for the cubic `p(u) = Σ_k p_k u^k` on [−1, 1] through `x₀ = p(−1)`,
/// `x₁ = p(1)` with slopes `p'(∓1) = H·ẋ₀,₁`, as weights on `(x₀, x₁, ẋ₀, ẋ₁)`: with the
/// moments `M_k = ∫ m(u) u^k du` of a weight m, `∫ m·p du`. From `p₂ = H(ẋ₁ − ẋ₀)/4`,
/// `p₃ = (H(ẋ₀ + ẋ₁) − (x₁ − x₀))/4`, `p₀ = (x₀ + x₁)/2 − p₂`, `p₁ = (x₁ − x₀)/2 − p₃`.
#[inline]
fn hermite_weights(m: [f64; 4], half: f64) -> [f64; 4] {
    [
        0.5 * m[0] - 0.75 * m[1] + 0.25 * m[3],
        0.5 * m[0] + 0.75 * m[1] - 0.25 * m[3],
        0.25 * half * (m[0] - m[1] - m[2] + m[3]),
        0.25 * half * (-m[0] - m[1] + m[2] + m[3]),
    ]
}

/// Exact-to-rounding increments over one sample.
#[derive(Clone, Debug)]
pub struct Synth {
    axis: Vec3,
    lever_s_m: Vec3,
    /// Static body: (x, U·x, U×x) of ω_ib^b and f^b, constant.
    fixed: Option<[(Vec3, f64, Vec3); 2]>,
    /// The last sample's increments; for a static body also its motion and length (bits).
    memo_key: Memo,
    memo_valid: bool,
    memo_out: (Vec3, Vec3),
    /// sin and cos of the last mid-sample angle, carried to the next one.
    trig: TrigCarry,
    /// A ship's motion phases at the last sample's start, carried to the next one.
    phases: PhaseCarry,
    /// A ship's truth at the last sample's end: the next sample's first node.
    end: EndNode,
}

/// The body's rate and specific force (in b) and their derivatives at the end of the last
/// sample, and when that was.
#[derive(Clone, Copy, Debug, Default)]
struct EndNode {
    valid: bool,
    t_s: f64,
    h_bits: u64,
    rates: Rates,
}

impl EndNode {
    /// Whether a sample of `h_s` starting at `t0_s` starts where the last one ended.
    fn starts(&self, t0_s: f64, h_s: f64) -> bool {
        self.valid && self.h_bits == h_s.to_bits() && follows(self.t_s, t0_s, h_s)
    }
}

/// sin θ and cos θ of the last mid-sample angle, and how many more samples may carry them by
/// angle addition before libm is asked again.
#[derive(Clone, Copy, Debug, Default)]
struct TrigCarry {
    theta_rad: f64,
    sin: f64,
    cos: f64,
    left: u8,
}

/// Samples between two libm evaluations of the mid-sample sine and cosine. The step δ, a
/// difference of nearby angles, is exact; each carried step rounds three times per component
/// (cos δ, the two products and their sum: ≤ 3.3e-16, the rotation keeps earlier errors' size),
/// so after the 15 carried steps the pair is within 15 × 3.3e-16 ≈ 5e-15 of libm's, beside
/// libm's own 1e-16. That is 5e-15 of the attitude of the truth: far below anything a 72 h run
/// can see. libm's sincos was the single largest cost of a turning table's sample (15 ns).
const TRIG_REANCHOR: u8 = 16;

/// The bits of one sample's table motion and length.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Memo {
    theta0: u64,
    rate0: u64,
    accel: u64,
    h: u64,
}

impl Synth {
    /// Table axis U (unit, in b and s), accelerometer lever arm r (in s, m), for `traj`.
    pub fn new(axis: Vec3, lever_s_m: Vec3, traj: &Trajectory) -> Self {
        let fixed = traj.is_static().then(|| {
            let b = traj.at(0.0);
            let terms = |x: Vec3| (x, axis.dot(&x), axis.cross(&x));
            [terms(b.omega_ib_b), terms(b.f_b)]
        });
        Self {
            axis,
            lever_s_m,
            fixed,
            memo_key: Memo::default(),
            memo_valid: false,
            memo_out: (Vec3::zeros(), Vec3::zeros()),
            trig: TrigCarry::default(),
            phases: PhaseCarry::default(),
            end: EndNode::default(),
        }
    }

    /// True (Δθ, Δv) in s over `[t0_s, t0_s + h_s]` with the table moving as `m`.
    #[inline]
    pub fn increments(
        &mut self,
        traj: &Trajectory,
        t0_s: f64,
        h_s: f64,
        m: &TickMotion,
    ) -> &(Vec3, Vec3) {
        if self.fixed.is_none() {
            self.memo_out = self.evaluate(traj, t0_s, h_s, m);
            return &self.memo_out;
        }
        // A static body's increments are a function of (m, h) alone: the same bits give the
        // same answer, so a table at rest costs one comparison per sample. (Scalars compared
        // as integers: a compare of the packed key would read it back in wider loads than it
        // was written with, and stall store forwarding on every sample.)
        let key = Memo {
            theta0: m.theta0_rad.to_bits(),
            rate0: m.rate0_rad_per_s.to_bits(),
            accel: m.accel_rad_per_s2.to_bits(),
            h: h_s.to_bits(),
        };
        // Both paths return the kept copy: on a hit it was written long before, so reading it
        // never waits on a store in flight.
        if !(self.memo_valid && self.memo_key == key) {
            self.memo_out = self.evaluate(traj, t0_s, h_s, m);
            self.memo_key = key;
            self.memo_valid = true;
        }
        &self.memo_out
    }

    /// (sin θ, cos θ) of the mid-sample angle: carried from the last sample by angle addition
    /// while the step is small (|δ| ≤ 0.01 rad: the series' first dropped terms, δ⁷/5040 and
    /// δ⁸/40320, are below 2e-18), from libm every [`TRIG_REANCHOR`] samples and after any
    /// larger step (the wrap at 2π, a first call, a non-finite angle).
    fn mid_sin_cos(&mut self, theta_m: f64) -> (f64, f64) {
        let c = &mut self.trig;
        let d = theta_m - c.theta_rad;
        if c.left > 0 && d.abs() <= 0.01 {
            let d2 = d * d;
            let sd = d * (1.0 - d2 * C6 * (1.0 - d2 * C20));
            let cd = 1.0 - d2 * 0.5 * (1.0 - d2 * C12 * (1.0 - d2 * C30));
            let (sin, cos) = (c.sin * cd + c.cos * sd, c.cos * cd - c.sin * sd);
            *c = TrigCarry {
                theta_rad: theta_m,
                sin,
                cos,
                left: c.left - 1,
            };
            return (sin, cos);
        }
        let (sin, cos) = theta_m.sin_cos();
        *c = TrigCarry {
            theta_rad: theta_m,
            sin,
            cos,
            left: TRIG_REANCHOR - 1,
        };
        (sin, cos)
    }

    fn evaluate(&mut self, traj: &Trajectory, t0_s: f64, h_s: f64, m: &TickMotion) -> (Vec3, Vec3) {
        let a = m.accel_rad_per_s2;
        let half = 0.5 * h_s;
        let theta_m = m.theta0_rad + half * (m.rate0_rad_per_s + 0.5 * a * half);
        let rate_m = m.rate0_rad_per_s + a * half;
        let (sm, cm) = self.mid_sin_cos(theta_m);
        let u = &self.axis;
        let node = |x: f64| {
            let uu = half * x;
            let (cp, sp) = cos_sin_small(uu * (rate_m + 0.5 * a * uu));
            (cm * cp - sm * sp, sm * cp + cm * sp)
        };
        let (mut dth, mut dv);
        if let Some([w, f]) = &self.fixed {
            let (sc, ss) = if (rate_m * half).abs() <= 0.01 && (a * half * half).abs() <= 1e-4 {
                // ∫e^{iφ(u)}du over [−H, H], φ = ωu + ½au², by moments of u: the odd terms
                // vanish; kept to (ωH)⁶ and (aH²)²; the dropped terms are below 1e-18 relative.
                let (x2, y) = ((rate_m * half).powi(2), a * half * half);
                let h2 = 2.0 * half;
                let re = h2 * (1.0 - x2 * C6 * (1.0 - x2 * C20 * (1.0 - x2 * C42)))
                    - h2 * y * y * C40 * (1.0 - x2 * C5_14);
                let im = h2 * y * C6 * (1.0 - x2 * C3_10 * (1.0 - x2 * C5_84));
                // e^{iθm}·(re + i·im).
                (cm * re - sm * im, sm * re + cm * im)
            } else {
                let (mut sc, mut ss) = (0.0, 0.0);
                for (x, w) in GL4 {
                    let (c, s) = node(x);
                    sc += w * c;
                    ss += w * s;
                }
                (half * sc, half * ss)
            };
            let int = |(x, ux, uxx): &(Vec3, f64, Vec3)| x * sc + u * ((h_s - sc) * ux) - uxx * ss;
            dth = int(w);
            dv = int(f);
        } else {
            // The sample's two ends (module doc), the first kept from the last sample's end.
            let at0 = self.phases.start(traj, t0_s, h_s);
            let r0 = if self.end.starts(t0_s, h_s) {
                self.end.rates
            } else {
                traj.rates_at_phases(t0_s, &at0)
            };
            let t_end = t0_s + h_s;
            let at1 = self.phases.end();
            let r1 = traj.rates_at_phases(t_end, &at1);
            self.end = EndNode {
                valid: true,
                t_s: t_end,
                h_bits: h_s.to_bits(),
                rates: r1,
            };
            // The body's ω and f as the cubic Hermite interpolants in u ∈ [−1, 1] (values and
            // derivatives at both ends; d/du = H·d/dt), the table's turning applied at the
            // 3-point Gauss–Legendre nodes (exact to degree 5). With C_b^s(θ)x = cos θ·x +
            // (1 − cos θ)·U(U·x) − sin θ·U×x the integral is A + U(U·(P − A)) − U×S, where A,
            // S and P are the cubic's moments against cos θ(u), sin θ(u) and 1: weights on the
            // ends' values and slopes ([`hermite_weights`]), shared by ω and f.
            let (cn, sn) = node(-GL3[2].0);
            let (cp, sp) = node(GL3[2].0);
            let (w_end, w_mid) = (GL3[2].1, GL3[1].1);
            let moments = |lo: f64, mid: f64, hi: f64| {
                let (even, odd) = (w_end * (lo + hi), w_end * (hi - lo));
                let r = GL3[2].0;
                [
                    even + w_mid * mid,
                    odd * r,
                    even * (r * r),
                    odd * (r * r * r),
                ]
            };
            let wc = hermite_weights(moments(cn, cm, cp), half);
            let ws = hermite_weights(moments(sn, sm, sp), half);
            let wp = hermite_weights([2.0, 0.0, 2.0 / 3.0, 0.0], half);
            let integral = |x0: &Vec3, d0: &Vec3, x1: &Vec3, d1: &Vec3| {
                let dot = |w: &[f64; 4]| x0 * w[0] + x1 * w[1] + d0 * w[2] + d1 * w[3];
                let (a, s, p) = (dot(&wc), dot(&ws), dot(&wp));
                a + u * u.dot(&(p - a)) - u.cross(&s)
            };
            dth = integral(
                &r0.omega_ib_b,
                &r0.omega_dot_ib_b,
                &r1.omega_ib_b,
                &r1.omega_dot_ib_b,
            );
            dv = integral(&r0.f_b, &r0.f_dot_b, &r1.f_b, &r1.f_dot_b);
            dth *= half;
            dv *= half;
        }
        let w0 = m.rate0_rad_per_s;
        dth += u * (h_s * (w0 + 0.5 * a * h_s));
        if self.lever_s_m != Vec3::zeros() {
            let u_x_r = u.cross(&self.lever_s_m);
            let int_w2 = h_s * (w0 * w0 + w0 * a * h_s + a * a * h_s * h_s / 3.0);
            dv += u_x_r * (a * h_s) + u.cross(&u_x_r) * int_w2;
        }
        (dth, dv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rins_core::attitude::{rodrigues, Euler};

    #[test]
    fn matches_fine_simpson_with_acceleration() {
        let u = Vec3::new(-1.0, 0.0, 1.0).normalize();
        let traj = Trajectory::fixed(0.7, 0.0, 0.0, Euler::default());
        let mut synth = Synth::new(u, Vec3::zeros(), &traj);
        let m = TickMotion {
            theta0_rad: 1.3,
            rate0_rad_per_s: 0.4,
            accel_rad_per_s2: 2.0,
        };
        let h = 0.01;
        let (_, dv) = *synth.increments(&traj, 0.0, h, &m);
        let f_b = traj.at(0.0).f_b;
        assert!((dv - simpson_dv(&u, &f_b, &m, h)).norm() < 1e-15);
        // The moment series (small ωh, ah²) against the same reference: equal to rounding
        // (2e-15 relative: ten ulps).
        let slow = TickMotion {
            rate0_rad_per_s: 0.09,
            accel_rad_per_s2: 0.5,
            ..m
        };
        let (_, dv_series) = *synth.increments(&traj, 0.0, h, &slow);
        let want = simpson_dv(&u, &f_b, &slow, h);
        assert!((dv_series - want).norm() < 2e-15 * want.norm());
    }

    #[test]
    fn memo_returns_what_a_fresh_evaluation_gives() {
        // Table at rest (the memo's hit path) and after a change of motion (it must not return
        // the stale increments): every answer equals a fresh synthesiser's bit for bit.
        let u = Vec3::new(-1.0, 0.0, 1.0).normalize();
        let traj = Trajectory::fixed(0.7, 0.0, 0.0, Euler::default());
        let at = |theta0_rad: f64, rate0_rad_per_s: f64| TickMotion {
            theta0_rad,
            rate0_rad_per_s,
            accel_rad_per_s2: 0.0,
        };
        let fresh = |m: &TickMotion, h: f64| {
            *Synth::new(u, Vec3::zeros(), &traj).increments(&traj, 0.0, h, m)
        };
        let mut synth = Synth::new(u, Vec3::zeros(), &traj);
        for (m, h) in [
            (at(1.3, 0.0), 0.01),
            (at(1.3, 0.0), 0.01),
            (at(2.9, 0.0), 0.01),
            (at(1.3, 0.0), 0.01),
            (at(1.3, 0.0), 0.005),
            (at(1.3, 0.2), 0.01),
            (at(1.3, 0.0), 0.01),
        ] {
            let got = *synth.increments(&traj, 0.0, h, &m);
            assert_eq!(got, fresh(&m, h), "{m:?}, h = {h}");
        }
    }

    #[test]
    fn carried_sin_cos_stay_on_libm() {
        // A table accelerating through several turns and wraps at 100 Hz: the carried pair
        // must stay within the 16-step rounding bound (16 × 1.1e-16, doc of TRIG_REANCHOR) of
        // libm's sin and cos at every sample. Carrying with the step in the wrong sign, a
        // missing series term (δ³/6 ≈ 1.2e-7 here) or no re-anchoring would exceed it.
        let traj = Trajectory::fixed(0.7, 0.0, 0.0, Euler::default());
        let mut synth = Synth::new(Vec3::z(), Vec3::zeros(), &traj);
        let (mut worst, mut carried) = (0.0f64, 0usize);
        for k in 0..20_000 {
            let t = f64::from(k) * 0.01;
            let theta = rins_core::turntable::angle::wrap_two_pi(0.3 + 0.5 * t + 0.001 * t * t);
            let left = synth.trig.left;
            let (s, c) = synth.mid_sin_cos(theta);
            if left > 0 && synth.trig.left == left - 1 {
                carried += 1;
            }
            worst = worst
                .max((s - theta.sin()).abs())
                .max((c - theta.cos()).abs());
        }
        // The bound of TRIG_REANCHOR's doc (5e-15); measured 6.7e-16 (three ulps of 1).
        assert!(worst < 5e-15, "worst {worst:e}");
        assert!(carried > 18_000, "carried only {carried} of 20000");
    }

    #[test]
    fn ship_increments_match_a_fine_quadrature() {
        // The moored ship's motion under a table accelerating to 30 °/s, 3000 samples at
        // 100 Hz in turn (the kept end node and the carried phases at work, re-anchoring
        // included), against 4-point Gauss–Legendre on 16 panels of each sample with the truth
        // from libm (error (h/16)⁸-small). Bound (module doc): the Hermite rule's
        // (2πh/T)⁴/720 at the shortest period, 7 s: 9.0e-12 of the motion's increment, here of
        // the whole one (table and gravity included), so looser than of the motion's own;
        // rounding is 1e-16 of it. Measured 5.2e-12 (Δθ) and 5.5e-13 (Δv). A dropped weight or
        // slope (the slopes' term is (ωh)²/12 ≈ 7e-6 of it), a stale first node (one sample
        // late: ~1e-3) or a node at the wrong time is far outside. Samples that do not follow
        // (a jump in time) and a change of sample length must not take the kept end node.
        let ship = crate::truth::ship::test_ship_motion(0.0);
        let att = Euler {
            pitch_rad: 0.01,
            roll_rad: -0.02,
            yaw_rad: 0.6,
        };
        let traj = Trajectory::ship(0.7, 0.0, 0.0, att, ship);
        let u = Vec3::new(-1.0, 0.0, 1.0).normalize();
        let mut synth = Synth::new(u, Vec3::zeros(), &traj);
        let h = 0.01;
        let bound = (core::f64::consts::TAU * h / 7.0).powi(4) / 720.0;
        let (mut worst_th, mut worst_v) = (0.0f64, 0.0f64);
        // 3000 samples in turn, a jump of 2000 samples, then 100 samples of half the length.
        let samples = (0..3000)
            .map(|k| (f64::from(k) * h, h))
            .chain((5000..5100).map(|k| (f64::from(k) * h, h)))
            .chain((0..100).map(|k| (51.0 + f64::from(k) * 0.5 * h, 0.5 * h)));
        for (t0, h) in samples {
            // 0 to 30 °/s (0.52 rad/s) over the 30 s.
            let a = 0.52 / 30.0;
            let mo = TickMotion {
                theta0_rad: 0.4 + 0.5 * a * t0 * t0,
                rate0_rad_per_s: a * t0,
                accel_rad_per_s2: a,
            };
            let (dth, dv) = *synth.increments(&traj, t0, h, &mo);
            let (mut rth, mut rv) = (Vec3::zeros(), Vec3::zeros());
            let panel = h / 16.0;
            for p in 0..16 {
                for (x, w) in GL4 {
                    let tau = panel * (f64::from(p) + 0.5 * (1.0 + x));
                    let th = mo.theta0_rad
                        + tau * (mo.rate0_rad_per_s + 0.5 * mo.accel_rad_per_s2 * tau);
                    let b = traj.at(t0 + tau);
                    let r = rodrigues(&u, -th);
                    rth += r * b.omega_ib_b * (w * 0.5 * panel);
                    rv += r * b.f_b * (w * 0.5 * panel);
                }
            }
            rth += u * (h * (mo.rate0_rad_per_s + 0.5 * mo.accel_rad_per_s2 * h));
            worst_th = worst_th.max((dth - rth).norm() / rth.norm());
            worst_v = worst_v.max((dv - rv).norm() / rv.norm());
        }
        eprintln!("relative: Δθ {worst_th:e}, Δv {worst_v:e}, bound {bound:e}");
        assert!(
            worst_th < bound && worst_v < bound,
            "{worst_th:e} {worst_v:e} {bound:e}"
        );
    }

    /// `∫₀^h R(U, −θ(t))·f dt` by Simpson's rule on 2000 panels (error ~ (h/2000)⁴·θ̇⁴:
    /// far below 1e-16 relative).
    fn simpson_dv(u: &Vec3, f_b: &Vec3, m: &TickMotion, h: f64) -> Vec3 {
        let n = 2000;
        let step = h / f64::from(n);
        let mut acc = Vec3::zeros();
        for i in 0..=n {
            let t = step * f64::from(i);
            let th = m.theta0_rad + m.rate0_rad_per_s * t + 0.5 * m.accel_rad_per_s2 * t * t;
            let w = match i {
                0 => 1.0,
                _ if i == n => 1.0,
                _ if i % 2 == 1 => 4.0,
                _ => 2.0,
            };
            acc += rodrigues(u, -th) * f_b * w;
        }
        acc * (step / 3.0)
    }
}
