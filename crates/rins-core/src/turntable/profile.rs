//! The commanded motion: a piecewise constant-acceleration (trapezoidal) profile, exactly
//! periodic (issue 3 §2).
//!
//! Each [`Segment`] becomes at most three [`Piece`]s of constant acceleration:
//! `θ(τ) = θ0 + ω0·τ + ½·a·τ²`, `θ̇(τ) = ω0 + a·τ`. Moves and dwells start and end at rest, so
//! angle and rate are continuous across every join. The repeating part (the whole sequence,
//! or one revolution of a final continuous segment) is evaluated from the time within the
//! cycle, `t − n·T`, never by accumulation, and every dwell sits at its nominal angle
//! (the exact sum of the preceding segment angles): after any number of cycles the indexed
//! positions do not drift.

use core::f64::consts::TAU;

use super::angle::wrap_two_pi;
use super::schedule::{Schedule, Segment, MAX_SEGMENTS};

/// Most pieces a profile has: three per segment.
pub const MAX_PIECES: usize = 3 * MAX_SEGMENTS;

/// A stretch of constant acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// Start time (s): absolute for the prologue, from the cycle start for the repeating part.
    pub t0_s: f64,
    /// Duration (s), > 0.
    pub dur_s: f64,
    /// Angle at the start (rad, unwrapped within the cycle).
    pub theta0_rad: f64,
    /// Rate at the start (rad/s).
    pub rate0_rad_per_s: f64,
    /// Constant acceleration (rad/s²).
    pub accel_rad_per_s2: f64,
    /// The schedule segment it belongs to.
    pub segment: u8,
}

impl Piece {
    /// Angle (unwrapped) and rate `tau_s` into the piece.
    #[inline]
    pub fn at(&self, tau_s: f64) -> (f64, f64) {
        let a = self.accel_rad_per_s2;
        let theta = self.theta0_rad + tau_s * (self.rate0_rad_per_s + 0.5 * a * tau_s);
        (theta, self.rate0_rad_per_s + a * tau_s)
    }

    /// Angle at the end of the piece.
    pub fn theta_end_rad(&self) -> f64 {
        self.at(self.dur_s).0
    }
}

/// The commanded state at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Setpoint {
    /// Angle relative to the profile origin, wrapped to [0, 2π) (rad).
    pub angle_rad: f64,
    /// Rate (rad/s).
    pub rate_rad_per_s: f64,
    /// Acceleration (rad/s²).
    pub accel_rad_per_s2: f64,
    /// Schedule segment being executed.
    pub segment: u8,
}

/// A schedule turned into pieces: a prologue run once, then a repeating cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    pieces: heapless::Vec<Piece, MAX_PIECES>,
    repeat_from: usize,
    prologue_s: f64,
    cycle_s: f64,
    /// Net angle of one cycle modulo 2π, in (−π, π]; exactly 0 for whole turns.
    cycle_net_rad: f64,
}

/// Rest-to-rest move by `angle` from `theta_s`: (accel, cruise, decel) pieces.
fn trapezoid(theta_s: f64, angle: f64, rate: f64, accel: f64) -> [(f64, f64, f64, f64); 3] {
    let d = libm::fabs(angle);
    let s = if angle < 0.0 { -1.0 } else { 1.0 };
    let (peak, t_acc, t_cruise) = if d >= rate * rate / accel {
        (rate, rate / accel, (d - rate * rate / accel) / rate)
    } else {
        let peak = libm::sqrt(d * accel);
        (peak, peak / accel, 0.0)
    };
    let ramp = 0.5 * peak * t_acc;
    [
        (t_acc, theta_s, 0.0, s * accel),
        (t_cruise, theta_s + s * ramp, s * peak, 0.0),
        // Defined from the end so that it lands on theta_s + angle.
        (t_acc, theta_s + angle - s * ramp, s * peak, -s * accel),
    ]
}

impl Profile {
    /// The profile of a validated schedule.
    pub fn new(schedule: &Schedule) -> Self {
        let mut pieces: heapless::Vec<Piece, MAX_PIECES> = heapless::Vec::new();
        let mut t = 0.0;
        let mut theta_nominal = 0.0;
        let add = |pieces: &mut heapless::Vec<Piece, MAX_PIECES>,
                   t: &mut f64,
                   (dur_s, theta0_rad, rate0_rad_per_s, accel_rad_per_s2): (f64, f64, f64, f64),
                   segment: u8| {
            if dur_s > 0.0 {
                // Capacity: at most three pieces per segment, MAX_SEGMENTS segments.
                let _ = pieces.push(Piece {
                    t0_s: *t,
                    dur_s,
                    theta0_rad,
                    rate0_rad_per_s,
                    accel_rad_per_s2,
                    segment,
                });
                *t += dur_s;
            }
        };
        for (i, seg) in schedule.segments().iter().enumerate() {
            let idx = u8::try_from(i).unwrap_or(u8::MAX);
            match *seg {
                Segment::Rotate {
                    angle_rad,
                    rate_rad_per_s,
                    accel_rad_per_s2,
                } => {
                    for p in trapezoid(theta_nominal, angle_rad, rate_rad_per_s, accel_rad_per_s2) {
                        add(&mut pieces, &mut t, p, idx);
                    }
                    theta_nominal += angle_rad;
                }
                Segment::Dwell { time_s } => {
                    add(&mut pieces, &mut t, (time_s, theta_nominal, 0.0, 0.0), idx);
                }
                Segment::Continuous {
                    rate_rad_per_s,
                    accel_rad_per_s2,
                } => {
                    let s = if rate_rad_per_s < 0.0 { -1.0 } else { 1.0 };
                    let w = libm::fabs(rate_rad_per_s);
                    let ramp = (
                        w / accel_rad_per_s2,
                        theta_nominal,
                        0.0,
                        s * accel_rad_per_s2,
                    );
                    add(&mut pieces, &mut t, ramp, idx);
                    // One revolution at constant rate, repeated forever.
                    let start = wrap_two_pi(theta_nominal + s * 0.5 * w * w / accel_rad_per_s2);
                    let repeat_from = pieces.len();
                    let prologue = t;
                    t = 0.0;
                    add(
                        &mut pieces,
                        &mut t,
                        (TAU / w, start, rate_rad_per_s, 0.0),
                        idx,
                    );
                    return Self {
                        pieces,
                        repeat_from,
                        prologue_s: prologue,
                        cycle_s: t,
                        cycle_net_rad: 0.0,
                    };
                }
            }
        }
        // The sequence starts at 0, so its net angle is where it ends.
        let net = theta_nominal;
        let mut r = net - TAU * libm::round(net / TAU);
        if libm::fabs(r) < 1e-12 {
            r = 0.0;
        }
        Self {
            pieces,
            repeat_from: 0,
            prologue_s: 0.0,
            cycle_s: t,
            cycle_net_rad: r,
        }
    }

    /// Every piece: the prologue, then the repeating cycle.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// The pieces of one repeating cycle (times from the cycle start).
    pub fn cycle_pieces(&self) -> &[Piece] {
        self.pieces.get(self.repeat_from..).unwrap_or(&[])
    }

    /// Duration of the one-off start (the spin-up of a continuous schedule), s.
    pub fn prologue_s(&self) -> f64 {
        self.prologue_s
    }

    /// Duration of one cycle, s.
    pub fn cycle_s(&self) -> f64 {
        self.cycle_s
    }

    /// Net table angle of one cycle modulo 2π (rad); 0 for whole turns.
    pub fn cycle_net_rad(&self) -> f64 {
        self.cycle_net_rad
    }

    /// The setpoint at time `t_s` ≥ 0 from the start (stateless; see [`ProfileGenerator`]
    /// for the fixed-rate form).
    pub fn at(&self, t_s: f64) -> Setpoint {
        self.eval(t_s, &mut 0, &mut 0.0)
    }

    /// Evaluates at `t_s`, starting the piece search at `*hint` and the cycle count at
    /// `*cycle`, and leaving the ones used there (a fixed-rate caller then needs no division).
    // Inlined into the fixed-rate generator: a returned `Setpoint` copied back from memory
    // stalls store forwarding on x86 (a third of a tick).
    #[inline]
    fn eval(&self, t_s: f64, hint: &mut usize, cycle: &mut f64) -> Setpoint {
        let t_s = if t_s > 0.0 { t_s } else { 0.0 };
        let (range, tin, base) = if t_s < self.prologue_s {
            (0..self.repeat_from, t_s, 0.0)
        } else {
            let tr = t_s - self.prologue_s;
            let mut n = *cycle;
            let mut tin = tr - n * self.cycle_s;
            if !(0.0..self.cycle_s).contains(&tin) {
                n = libm::floor(tr / self.cycle_s);
                // max/min, not `clamp`: clamp panics when its bounds are NaN or crossed,
                // and links that panic (with core's float formatting) into the target.
                tin = (tr - n * self.cycle_s).max(0.0).min(self.cycle_s);
            }
            *cycle = n;
            let base = if self.cycle_net_rad == 0.0 {
                0.0
            } else {
                n * self.cycle_net_rad
            };
            (self.repeat_from..self.pieces.len(), tin, base)
        };
        let mut i = if range.contains(hint) {
            *hint
        } else {
            range.start
        };
        // Back to the start of the range if the hint is past t (a new cycle).
        if self.pieces.get(i).is_some_and(|p| tin < p.t0_s) {
            i = range.start;
        }
        while i + 1 < range.end && self.pieces.get(i + 1).is_some_and(|p| tin >= p.t0_s) {
            i += 1;
        }
        *hint = i;
        match self.pieces.get(i) {
            Some(p) => {
                let tau = (tin - p.t0_s).min(p.dur_s);
                let (theta, rate) = p.at(tau);
                Setpoint {
                    angle_rad: wrap_two_pi(base + theta),
                    rate_rad_per_s: rate,
                    accel_rad_per_s2: p.accel_rad_per_s2,
                    segment: p.segment,
                }
            }
            None => Setpoint::default(),
        }
    }
}

/// A profile evaluated at a fixed tick rate: tick k is at `t = k·dt`.
#[derive(Clone, Debug)]
pub struct ProfileGenerator {
    profile: Profile,
    dt_s: f64,
    tick: u64,
    hint: usize,
    cycle: f64,
}

impl ProfileGenerator {
    /// Ticks `profile` every `dt_s` (> 0) seconds, starting at t = 0.
    pub fn new(profile: Profile, dt_s: f64) -> Self {
        Self {
            profile,
            dt_s,
            tick: 0,
            hint: 0,
            cycle: 0.0,
        }
    }

    /// The setpoint of the present tick, then advances one tick.
    #[inline]
    pub fn next_setpoint(&mut self) -> Setpoint {
        // u64 → f64 is exact below 2^53 ticks (28 years at 10 kHz).
        #[allow(clippy::cast_precision_loss)]
        let t = self.tick as f64 * self.dt_s;
        self.tick = self.tick.wrapping_add(1);
        self.profile.eval(t, &mut self.hint, &mut self.cycle)
    }

    /// Ticks done so far.
    pub fn ticks(&self) -> u64 {
        self.tick
    }

    /// Time of the next tick (s).
    pub fn time_s(&self) -> f64 {
        #[allow(clippy::cast_precision_loss)]
        let t = self.tick as f64 * self.dt_s;
        t
    }

    /// The profile.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// Tick period (s).
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }
}
