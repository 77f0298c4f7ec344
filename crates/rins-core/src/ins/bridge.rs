//! Bridging a sequence gap (docs/physics.md §4.10): the missing samples rebuilt from the
//! samples on both sides of it.
//!
//! The table's part and the body's part of each sample are separated with the encoder:
//! `δθ_b = R(U, θ̄)(Δθ_s − τU)`, `δv_b = R(U, θ̄)Δv_s`, with τ the table's turn over the sample
//! and θ̄ its mid angle. The body's increments are smooth even on a rolling ship, and the
//! table's rotation is known from the encoder, so each body component is fitted with a
//! polynomial in time ([`super::polyfit`]) through the [`super::history::BEFORE`] samples
//! before the gap and the one or two after it, exactly (degree 4 with two after, 3 with one).
//! The first sample after the gap starts at an angle the encoder did not read; its table turn
//! τ₁ is its gyro's U component less the fitted body rate about U (fitted without it). The table
//! angle over the gap is the cubic Hermite through the angles and rates at its two ends, and
//! each rebuilt sample is put back into s: `Δθ_s = R(U, −θ̄)δθ_b + τU`, `Δv_s = R(U, −θ̄)δv_b`.
//! Whatever the table did inside the gap, the sensor attitude after it has turned by exactly
//! the encoder's angle, and `C_s^n·Δv_s = C_b^n·δv_b` holds for the rebuilt samples, so the
//! assumed split of the turn among them cancels to first order.
//!
//! The degree is chosen per gap (`Bridge::fit`): a high degree follows the motion, a low one
//! averages the sensor noise, which the extrapolation from closely spaced samples amplifies
//! by the fit's gain. With the noise the configuration states, the fit with the least
//! expected error is taken, and that error is the uncertainty the solution reports. The body's
//! rotation about U, which the encoder's quantisation falls on, is held at zero where no low
//! degree shows it; and the gyro's whole U component, fitted through both sides, replaces the
//! encoder's turn where the two agree within the encoder's noise (a table at constant rate),
//! so that the encoder's LSB costs nothing there (docs/physics.md §4.10).

use super::history::History;
use super::polyfit::{Constraint, Fit, MAX_TERMS};
use crate::attitude::rodrigues;
use crate::turntable::angle::wrap_pi;
use crate::{Mat3, Vec3};
use nalgebra::SVector;

/// The zeroth-order bridge (after a lost span, when there is no history): missing sample j
/// (1 … n) is `R(U, −δ_j)·x_prev` for both Δθ and Δv, with `δ_j = j/(n+1)·wrap(θ_next −
/// θ_prev)`: exact for a static body at constant table rate; on a moving body the b-frame
/// change over the gap is held at zero.
pub(crate) fn bridged(
    axis: &Vec3,
    prev: &(Vec3, Vec3),
    angle_prev_rad: f64,
    angle_next_rad: f64,
    j: u32,
    n: u32,
) -> (Vec3, Vec3) {
    let frac = f64::from(j) / f64::from(n.saturating_add(1));
    let delta = wrap_pi(angle_next_rad - angle_prev_rad) * frac;
    let c = rodrigues(axis, -delta);
    (c * prev.0, c * prev.1)
}

/// A sample after the gap, as accepted (compensated Δθ, Δv in s; encoder angle at its end).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct After {
    pub dtheta: Vec3,
    pub dvel: Vec3,
    pub angle_rad: f64,
}

/// The fitted gap: ready to rebuild its samples.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bridge {
    axis: Vec3,
    missing: f64,
    /// δθ_b (3) and δv_b (3) per period.
    body: Fit<6>,
    /// The table angle at the gap's two ends (unwrapped from the last angle before it) and the
    /// turn rates there (rad per period).
    theta0_rad: f64,
    theta_m_rad: f64,
    rate0: f64,
    rate_m: f64,
    /// The navigation frame's rotation in b over a period, `C_n^b·ω_in^n·t_s` (rad): the
    /// fits are of the body's rotation relative to n, this put back.
    w_in_b: Vec3,
    /// The body's rotation about U relative to n is held at zero: no fit shows it above the
    /// noise (the encoder's quantisation falls on it).
    hold_u: bool,
    /// The gyro's whole U component (body and table) fitted through the samples on both
    /// sides, when it agrees with the encoder's turn plus the body's: the rebuilt samples'
    /// rotation about U then owes nothing to the encoder's quantisation.
    total_u: Option<Fit<1>>,
    /// The estimated attitude uncertainty the gap added (rad).
    pub sigma_rad: f64,
}

/// A sample's body part: `(δθ_b, δv_b)` for a table turn `tau` ending at `end`.
fn body_of(axis: &Vec3, s: (&Vec3, &Vec3), tau: f64, end_rad: f64) -> SVector<f64, 6> {
    let r: Mat3 = rodrigues(axis, end_rad - 0.5 * tau);
    let th = r * (s.0 - axis * tau);
    let dv = r * s.1;
    SVector::<f64, 6>::from_column_slice(&[th.x, th.y, th.z, dv.x, dv.y, dv.z])
}

/// `(δθ, δv)` of a body vector.
fn halves(d: &SVector<f64, 6>) -> (Vec3, Vec3) {
    (
        d.fixed_rows::<3>(0).into_owned(),
        d.fixed_rows::<3>(3).into_owned(),
    )
}

fn one(v: f64) -> SVector<f64, 1> {
    SVector::<f64, 1>::new(v)
}

/// The per-sample noise of the gyro (rad) and the accelerometer (m/s), one σ per axis.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Noise {
    pub dtheta_rad: f64,
    pub dvel_m_per_s: f64,
    /// The body's rotation about U in a sample: the gyro's U component less the encoder's
    /// turn.
    pub about_u_rad: f64,
    /// The encoder's turn over a span: two readings, σ = LSB/√12 each.
    pub turn_rad: f64,
    /// The gyro alone.
    pub gyro_rad: f64,
}

impl Noise {
    /// The noise of one sample of `dt_s` as `cfg` states it. The encoder's turn over a
    /// sample is a difference of two readings, each uniform within its count (σ = LSB/√12,
    /// never below f64's rounding of an angle within 2π, 1e-15 rad); it falls on the gyro's
    /// U component alone, so it counts a third per axis.
    pub fn per_sample(cfg: &super::InsConfig, dt_s: f64) -> Self {
        let root_dt = libm::sqrt(dt_s);
        let lsb = cfg.encoder_resolution_rad.max(1e-15);
        let turn_var = 4.0 * lsb * lsb / 12.0;
        let gyro = cfg.gyro_arw_rad_per_sqrt_s * root_dt;
        Self {
            dtheta_rad: libm::sqrt(gyro * gyro + turn_var / 3.0),
            dvel_m_per_s: cfg.accel_vrw_m_per_s_per_sqrt_s * root_dt,
            about_u_rad: libm::sqrt(gyro * gyro + turn_var),
            turn_rad: lsb * libm::sqrt(2.0 / 12.0),
            gyro_rad: gyro.max(1e-15),
        }
    }
}

/// The first `N` items of `items`. heapless's `collect` panics past its capacity (and links
/// that panic into the target image even where, as here, the count cannot exceed it).
fn bounded<T, const N: usize>(items: impl Iterator<Item = T>) -> heapless::Vec<T, N> {
    let mut v = heapless::Vec::new();
    for item in items.take(N) {
        let _ = v.push(item);
    }
    v
}

/// The 1-component fit of the least expected error (bias by the change to one more term, the
/// last extrapolated; noise `σ·gain`), and its gain on the gap's integral over [0, m].
fn select_1(
    cons: &[Constraint<1>],
    centre: f64,
    half: f64,
    m: f64,
    sigma: f64,
) -> Option<(Fit<1>, f64)> {
    let fits: heapless::Vec<(Fit<1>, f64, f64), MAX_TERMS> =
        bounded((1..=cons.len()).filter_map(|t| {
            let (f, gain) = Fit::new(cons, t, centre, half, (0.0, m))?;
            Some((f, f.integral(0.0, m).x, gain))
        }));
    let mut bias: heapless::Vec<f64, MAX_TERMS> =
        bounded(fits.windows(2).filter_map(|w| match w {
            [a, b] => Some(libm::fabs(a.1 - b.1)),
            _ => None,
        }));
    let last = match bias.as_slice() {
        [.., b1, b2] if *b1 > 0.0 => b2 * b2 / b1,
        [.., b] => *b,
        [] => 0.0,
    };
    let _ = bias.push(last);
    fits.iter()
        .zip(bias.iter())
        .map(|((f, _, gain), b)| (b + sigma * gain, *f, *gain))
        .fold(None, |acc: Option<(f64, Fit<1>, f64)>, x| match acc {
            Some(a) if a.0 <= x.0 => Some(a),
            _ => Some(x),
        })
        .map(|(_, f, gain)| (f, gain))
}

/// What is known of a gap besides the history.
#[derive(Clone, Copy)]
struct Gap<'a> {
    missing: u32,
    first: &'a After,
    second: Option<&'a After>,
    turn_rad: f64,
    w_in_b: &'a Vec3,
    hold_u: bool,
    /// σ of the encoder's turn over the gap (two readings) and of one gyro sample (rad).
    turn_sigma_rad: f64,
    gyro_sigma_rad: f64,
    /// Fit the gyro's whole U component too (only for the chosen degree).
    with_total: bool,
}

/// Metres of Schuler error per radian of tilt (R) and per m/s of velocity (1/ω_s = √(R/g)):
/// the common scale on which the degree of the fit is chosen.
const M_PER_RAD: f64 = 6.371e6;
const M_PER_M_PER_S: f64 = 806.0;

impl Bridge {
    /// Fits a gap of `missing` samples between `hist` and `first` (and `second` when it has
    /// come), with `turn_rad` the encoder's turn from the end of `hist` to the end of `first`
    /// (2π resolved). The degree is chosen for the least expected error: for d + 1 terms, the
    /// bias is estimated by the change in the gap's integral from d + 1 to d + 2 terms (for the
    /// highest, extrapolated geometrically) and the noise by the fit's gain on the sensor noise,
    /// both as metres of Schuler error. Perfect data takes the highest degree (5 with four
    /// samples before and two after); noisy data a lower one the longer the gap. `None` when
    /// every fit is singular (not for distinct periods).
    #[allow(clippy::too_many_arguments)]
    pub fn fit(
        axis: &Vec3,
        hist: &History,
        missing: u32,
        first: &After,
        second: Option<&After>,
        turn_rad: f64,
        w_in_b: &Vec3,
        noise: Noise,
    ) -> Option<Self> {
        let n = hist.newest_first().count() + if second.is_some() { 2 } else { 1 };
        let gap = |hold_u: bool, with_total: bool| Gap {
            missing,
            first,
            second,
            turn_rad,
            w_in_b,
            hold_u,
            turn_sigma_rad: noise.turn_rad,
            gyro_sigma_rad: noise.gyro_rad,
            with_total,
        };
        // (terms, the gap's integral, the noise gain) of each degree: only these are kept,
        // the chosen fit is made again (a fit is 0.4 kB, and this is on the IMU task's stack).
        let fits_with = |hold_u: bool| -> heapless::Vec<(usize, SVector<f64, 6>, f64), MAX_TERMS> {
            bounded((1..=n).filter_map(|terms| {
                let (b, gain) = Self::fit_with(axis, hist, terms, &gap(hold_u, false))?;
                Some((terms, b.body.integral(0.0, f64::from(missing)), gain))
            }))
        };
        let mut fits = fits_with(false);
        // The body's rotation about U relative to n: where no degree shows it above 3σ of
        // its noise (a static base, the encoder's quantisation on top), it is held at zero,
        // as exact there as the hold of a lost span (docs/physics.md §4.9).
        // Degrees 0 and 1 decide: the higher ones' gains are large and their noise, an
        // encoder's differenced quantisation, is far from white, so they would raise false
        // alarms; a body turning about U shows in its mean rate or its trend.
        let quiet_u = fits.iter().take(2).all(|(_, i, gain)| {
            let (th, _) = halves(i);
            libm::fabs(th.dot(axis)) <= 5.0 * noise.about_u_rad * gain
        });
        let hold_u = quiet_u && !fits.is_empty();
        if hold_u {
            fits = fits_with(true);
        }
        let split = |d: SVector<f64, 6>| {
            let (th, dv) = halves(&d);
            let th = th.norm();
            (th, th * M_PER_RAD + dv.norm() * M_PER_M_PER_S)
        };
        let root3 = libm::sqrt(3.0);
        let noise_m = root3 * (noise.dtheta_rad * M_PER_RAD + noise.dvel_m_per_s * M_PER_M_PER_S);
        // Bias of each fit: the change to the next; the last extrapolates the trend.
        let mut biases: heapless::Vec<(f64, f64), MAX_TERMS> =
            bounded(fits.windows(2).filter_map(|w| match w {
                [a, b] => Some(split(a.1 - b.1)),
                _ => None,
            }));
        let last = match biases.as_slice() {
            [.., (t1, m1), (t2, m2)] if *m1 > 0.0 => (t2 * m2 / m1, m2 * m2 / m1),
            [.., b] => *b,
            [] => (0.0, 0.0),
        };
        let _ = biases.push(last);
        let best = fits
            .iter()
            .zip(biases.iter())
            .enumerate()
            .map(|(i, ((b, _, gain), (_, bias_m)))| (bias_m + noise_m * gain, i, b, gain))
            .fold(
                None,
                |acc: Option<(f64, usize, &usize, &f64)>, x| match acc {
                    Some(a) if a.0 <= x.0 => Some(a),
                    _ => Some(x),
                },
            )?;
        // The uncertainty reported: the change from the fit one degree lower (the embedded
        // estimate of the lower one's error, an upper bound for the chosen one's when the
        // degrees converge), and the noise through the fit's gain.
        let (_, i, terms, gain) = best;
        let change = match (i.checked_sub(1).and_then(|j| fits.get(j)), fits.get(i)) {
            (Some(lower), Some(this)) => split(this.1 - lower.1).0,
            _ => biases.get(i).map_or(0.0, |b| b.0),
        };
        let (chosen, _) = Self::fit_with(axis, hist, *terms, &gap(hold_u, true))?;
        Some(Self {
            sigma_rad: change + root3 * noise.dtheta_rad * gain,
            ..chosen
        })
    }

    /// The fit of `terms` terms through the history and the samples after the gap, and its
    /// noise gain on the gap's integral.
    fn fit_with(axis: &Vec3, hist: &History, terms: usize, g: &Gap) -> Option<(Self, f64)> {
        let Gap {
            missing,
            first,
            second,
            turn_rad,
            w_in_b,
            hold_u,
            ..
        } = *g;
        let m = f64::from(missing);
        let w6 =
            SVector::<f64, 6>::from_column_slice(&[w_in_b.x, w_in_b.y, w_in_b.z, 0.0, 0.0, 0.0]);
        let w_u = w_in_b.dot(axis);
        let theta0 = hist.last_angle_rad();
        let theta_a1 = theta0 + turn_rad;
        let mut u_cons: heapless::Vec<Constraint<1>, MAX_TERMS> = heapless::Vec::new();
        let mut b_cons: heapless::Vec<Constraint<6>, MAX_TERMS> = heapless::Vec::new();
        // History: unwrapped backwards from θ0.
        let mut end = theta0;
        let mut rate0 = None;
        for (k, s, a0, a1) in hist.newest_first() {
            let tau = wrap_pi(a1 - a0);
            rate0.get_or_insert(tau);
            let (t0, t1) = (-f64::from(k), 1.0 - f64::from(k));
            let y = body_of(axis, (&s.0, &s.1), tau, end) - w6;
            let u = s.0.dot(axis) - tau - w_u;
            let _ = u_cons.push(Constraint { t0, t1, y: one(u) });
            let _ = b_cons.push(Constraint { t0, t1, y });
            end -= tau;
        }
        let second = second.map(|s| {
            let tau = wrap_pi(s.angle_rad - first.angle_rad);
            (s, tau, theta_a1 + tau)
        });
        if let Some((s, tau, _)) = second {
            let (t0, t1) = (m + 1.0, m + 2.0);
            let u = s.dtheta.dot(axis) - tau - w_u;
            let _ = u_cons.push(Constraint { t0, t1, y: one(u) });
        }
        // The fitted span, mapped onto [−1, 1].
        let lo = -(b_cons.len() as f64);
        let hi = m + if second.is_some() { 2.0 } else { 1.0 };
        let (centre, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        // τ₁: the first sample's gyro along U less the body's fitted rate about U.
        let tau1 = if hold_u {
            first.dtheta.dot(axis) - w_u
        } else if u_cons.is_empty() {
            turn_rad / (m + 1.0)
        } else {
            let terms_u = terms.min(u_cons.len());
            let (fu, _) = Fit::new(&u_cons, terms_u, centre, half, (m, m + 1.0))?;
            first.dtheta.dot(axis) - w_u - fu.integral(m, m + 1.0).x
        };
        let y = body_of(axis, (&first.dtheta, &first.dvel), tau1, theta_a1) - w6;
        let _ = b_cons.push(Constraint {
            t0: m,
            t1: m + 1.0,
            y,
        });
        if let Some((s, tau, end2)) = second {
            let y = body_of(axis, (&s.dtheta, &s.dvel), tau, end2) - w6;
            let _ = b_cons.push(Constraint {
                t0: m + 1.0,
                t1: m + 2.0,
                y,
            });
        }
        let (body, gain) = Fit::new(&b_cons, terms, centre, half, (0.0, m))?;
        // The whole U rotation from the gyro alone, against the encoder's turn plus the body's
        // fitted rotation over the gap: within the encoder's reading noise (two readings,
        // σ = LSB/√12 each, `turn_sigma_rad`) and the fits', the gyro's is taken. A table that
        // accelerates inside the gap (a move's ramp) is no polynomial: the two disagree, and
        // the encoder's turn stands.
        let total_u = if !g.with_total {
            None
        } else {
            let mut cons: heapless::Vec<Constraint<1>, MAX_TERMS> = heapless::Vec::new();
            for (k, smp, _, _) in hist.newest_first() {
                let (t0, t1) = (-f64::from(k), 1.0 - f64::from(k));
                let _ = cons.push(Constraint {
                    t0,
                    t1,
                    y: one(smp.0.dot(axis)),
                });
            }
            let _ = cons.push(Constraint {
                t0: m,
                t1: m + 1.0,
                y: one(first.dtheta.dot(axis)),
            });
            if let Some((smp, _, _)) = second {
                let _ = cons.push(Constraint {
                    t0: m + 1.0,
                    t1: m + 2.0,
                    y: one(smp.dtheta.dot(axis)),
                });
            }
            select_1(&cons, centre, half, m, g.gyro_sigma_rad).and_then(|(f, g_t)| {
                let gyro = f.integral(0.0, m).x;
                let body_u = {
                    let (th, _) = halves(&body.integral(0.0, m));
                    if hold_u {
                        w_u * m
                    } else {
                        th.dot(axis) + w_u * m
                    }
                };
                let encoder = (theta_a1 - tau1 - theta0) + body_u;
                let tol = 5.0 * (g.turn_sigma_rad + g.gyro_sigma_rad * g_t.max(gain));
                (libm::fabs(gyro - encoder) <= tol).then_some(f)
            })
        };
        let bridge = Self {
            axis: *axis,
            missing: m,
            body,
            theta0_rad: theta0,
            theta_m_rad: theta_a1 - tau1,
            rate0: rate0.unwrap_or((theta_a1 - tau1 - theta0) / m),
            rate_m: tau1,
            w_in_b: *w_in_b,
            hold_u,
            total_u,
            sigma_rad: 0.0,
        };
        Some((bridge, gain))
    }

    /// The table angle at `t` (periods, 0 … missing): the cubic Hermite through the gap's end
    /// angles and rates.
    fn theta(&self, t: f64) -> f64 {
        let m = self.missing;
        let u = t / m;
        let (u2, u3) = (u * u, u * u * u);
        let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
        let h10 = u3 - 2.0 * u2 + u;
        let h01 = -2.0 * u3 + 3.0 * u2;
        let h11 = u3 - u2;
        h00 * self.theta0_rad
            + h10 * m * self.rate0
            + h01 * self.theta_m_rad
            + h11 * m * self.rate_m
    }

    /// Rebuilt sample j (1 … missing): `(Δθ_s, Δv_s, encoder angle at its end)`.
    pub fn sample(&self, j: u32) -> (Vec3, Vec3, f64) {
        let (t0, t1) = (f64::from(j) - 1.0, f64::from(j));
        let (a0, a1) = (self.theta(t0), self.theta(t1));
        let tau = a1 - a0;
        let b = self.body.integral(t0, t1);
        let back: Mat3 = rodrigues(&self.axis, -(a1 - 0.5 * tau));
        let (mut b_th, b_dv) = halves(&b);
        if self.hold_u {
            b_th -= self.axis * b_th.dot(&self.axis);
        }
        let mut th = back * (b_th + self.w_in_b) + self.axis * tau;
        if let Some(f) = &self.total_u {
            // Its rotation about U from the gyro's fit instead.
            th += self.axis * (f.integral(t0, t1).x - th.dot(&self.axis));
        }
        let dv = back * b_dv;
        (th, dv, a1)
    }
}
