//! The IMU error model, every term in the sensor frame s (issue 4 §1).
//!
//! For each sample of length h, with true increments (Δθ, Δv):
//! 1. installation error: the triad is rotated by δ from the table's s frame, so it
//!    measures `R(δ)ᵀ·x`;
//! 2. `x' = (I + M)·x + b·h + noise`: M is scale factor (diagonal) plus misalignment and
//!    non-orthogonality (off-diagonal); b the constant bias plus a first-order Gauss–Markov
//!    bias (σ, τ: `b_{k+1} = e^{−h/τ}b_k + σ√(1 − e^{−2h/τ})·n`) plus a random walk
//!    (`b_{k+1} = b_k + q√h·n`); noise the angle / velocity random walk `N√h·n`;
//! 3. quantisation to the LSB with the remainder carried to the next sample (so nothing is
//!    lost over time).
//!
//! Random numbers are ChaCha8 from the scenario's seed: the same seed gives the same bits.

use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

type Vec3 = Vector3<f64>;
type Mat3 = Matrix3<f64>;

/// One sensor triad's errors, SI units (rad, rad/s, m/s, m/s², …) in s.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TriadErrors {
    /// Constant bias (rad/s or m/s²).
    pub bias: Vec3,
    /// I + this multiplies the input: scale factor on the diagonal, misalignment off it.
    pub matrix: Mat3,
    /// White noise density: angle random walk (rad/√s) or velocity random walk (m/s/√s).
    pub random_walk: Vec3,
    /// Gauss–Markov bias instability σ (rad/s or m/s²).
    pub gm_sigma: Vec3,
    /// Gauss–Markov correlation time (s).
    pub gm_tau_s: f64,
    /// Bias random walk (rad/s/√s or m/s²/√s).
    pub bias_walk: Vec3,
    /// Quantisation LSB of the increment (rad or m/s); 0 is none.
    pub lsb: f64,
}

impl TriadErrors {
    fn is_zero(&self) -> bool {
        *self == Self::default()
    }

    fn terms(&self) -> Terms {
        let z = Vec3::zeros();
        Terms {
            matrix: self.matrix != Mat3::zeros(),
            white: self.random_walk != z,
            gm: self.gm_sigma != z && self.gm_tau_s > 0.0,
            walk: self.bias_walk != z,
            quantised: self.lsb > 0.0,
        }
    }
}

/// Which terms of a triad are on (decided once, not per sample).
#[derive(Clone, Copy, Debug, Default)]
struct Terms {
    matrix: bool,
    white: bool,
    gm: bool,
    walk: bool,
    quantised: bool,
}

/// Errors of the whole IMU.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ImuErrors {
    /// Gyro triad.
    pub gyro: TriadErrors,
    /// Accelerometer triad.
    pub accel: TriadErrors,
    /// Installation error of the IMU on the table, a small rotation (rad).
    pub installation_rad: Vec3,
}

/// State of one triad's stochastic terms.
#[derive(Clone, Debug, Default)]
struct TriadState {
    terms: Terms,
    gm: Vec3,
    walk: Vec3,
    carry: Vec3,
}

/// The error model with its random state.
#[derive(Clone, Debug)]
pub struct ErrorModel {
    e: ImuErrors,
    install_t: Option<Mat3>,
    gyro: TriadState,
    accel: TriadState,
    rng: ChaCha8Rng,
    perfect: bool,
    /// Only the constant biases are on: the measurement is `x + b·h`.
    bias_only: bool,
    /// `(b_gyro·h, b_accel·h)` for the sample length `h` whose bits are kept beside them.
    bias_h: (u64, Vec3, Vec3),
}

fn normal3(rng: &mut ChaCha8Rng) -> Vec3 {
    Vec3::new(
        rng.sample(StandardNormal),
        rng.sample(StandardNormal),
        rng.sample(StandardNormal),
    )
}

impl ErrorModel {
    /// The model for `e`, its random numbers from `seed`.
    pub fn new(e: ImuErrors, seed: u64) -> Self {
        let install_t = (e.installation_rad != Vec3::zeros()).then(|| {
            rins_core::attitude::dcm_from_quat(&rins_core::attitude::quat_from_rotvec(
                &e.installation_rad,
            ))
            .transpose()
        });
        let only_bias = |t: &TriadErrors| {
            *t == TriadErrors {
                bias: t.bias,
                ..TriadErrors::default()
            }
        };
        Self {
            perfect: e.gyro.is_zero() && e.accel.is_zero() && install_t.is_none(),
            bias_only: only_bias(&e.gyro) && only_bias(&e.accel) && install_t.is_none(),
            bias_h: (0.0f64.to_bits(), Vec3::zeros(), Vec3::zeros()),
            e,
            install_t,
            gyro: TriadState {
                terms: e.gyro.terms(),
                ..TriadState::default()
            },
            accel: TriadState {
                terms: e.accel.terms(),
                ..TriadState::default()
            },
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// [`Self::apply`] as the arrays of an `ImuSample`, the common biases-only case in plain
    /// scalars (nalgebra's 24-byte vectors go through the stack in ways that stall store
    /// forwarding; this runs once per sample).
    #[inline(always)]
    pub fn measure(&mut self, dtheta: &Vec3, dvel: &Vec3, h_s: f64) -> ([f64; 3], [f64; 3]) {
        if self.perfect {
            return ([dtheta.x, dtheta.y, dtheta.z], [dvel.x, dvel.y, dvel.z]);
        }
        if self.bias_only {
            // The same expression as `triad` (x + b·h), with b·h formed once per length.
            if self.bias_h.0 != h_s.to_bits() {
                self.bias_h = (
                    h_s.to_bits(),
                    self.e.gyro.bias * h_s,
                    self.e.accel.bias * h_s,
                );
            }
            let (bg, ba) = (&self.bias_h.1, &self.bias_h.2);
            return (
                [dtheta.x + bg.x, dtheta.y + bg.y, dtheta.z + bg.z],
                [dvel.x + ba.x, dvel.y + ba.y, dvel.z + ba.z],
            );
        }
        let (g, a) = self.apply(*dtheta, *dvel, h_s);
        ([g.x, g.y, g.z], [a.x, a.y, a.z])
    }

    /// The measured (Δθ, Δv) of a sample of length `h_s` from the true ones, every term
    /// through `triad` (the general path; [`Self::measure`] is the loop's).
    #[inline]
    pub fn apply(&mut self, dtheta: Vec3, dvel: Vec3, h_s: f64) -> (Vec3, Vec3) {
        if self.perfect {
            return (dtheta, dvel);
        }
        let (dtheta, dvel) = match &self.install_t {
            Some(c) => (c * dtheta, c * dvel),
            None => (dtheta, dvel),
        };
        let g = triad(&self.e.gyro, &mut self.gyro, &mut self.rng, dtheta, h_s);
        let a = triad(&self.e.accel, &mut self.accel, &mut self.rng, dvel, h_s);
        (g, a)
    }
}

#[inline]
fn triad(e: &TriadErrors, st: &mut TriadState, rng: &mut ChaCha8Rng, x: Vec3, h: f64) -> Vec3 {
    let t = st.terms;
    let mut y = x + e.bias * h;
    if t.matrix {
        y += e.matrix * x;
    }
    if t.white {
        y += normal3(rng).component_mul(&e.random_walk) * h.sqrt();
    }
    if t.gm {
        let phi = (-h / e.gm_tau_s).exp();
        st.gm = st.gm * phi + normal3(rng).component_mul(&e.gm_sigma) * (1.0 - phi * phi).sqrt();
        y += st.gm * h;
    }
    if t.walk {
        st.walk += normal3(rng).component_mul(&e.bias_walk) * h.sqrt();
        y += st.walk * h;
    }
    if t.quantised {
        let want = y + st.carry;
        let q = want.map(|v| (v / e.lsb).round() * e.lsb);
        st.carry = want - q;
        y = q;
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    fn errors(gyro: TriadErrors, accel: TriadErrors) -> ImuErrors {
        ImuErrors {
            gyro,
            accel,
            installation_rad: Vec3::zeros(),
        }
    }

    #[test]
    fn the_biases_only_path_is_the_general_one() {
        // `measure` takes a shortcut when only constant biases are set; it must give the bits
        // of `apply` (the general `triad`), and any other term must leave the shortcut.
        let bias = |b: [f64; 3]| TriadErrors {
            bias: Vec3::from(b),
            ..TriadErrors::default()
        };
        let (g, a) = (bias([1e-7, -2e-7, 3e-7]), bias([4e-4, -5e-4, 6e-4]));
        let with_sf = TriadErrors {
            matrix: Mat3::from_diagonal(&Vec3::new(5e-6, 0.0, -5e-6)),
            ..g
        };
        for e in [errors(g, a), errors(with_sf, a)] {
            let (mut fast, mut general) = (ErrorModel::new(e, 7), ErrorModel::new(e, 7));
            for k in 0..100 {
                let x = f64::from(k);
                let (th, dv) = (
                    Vec3::new(1e-5 * x, -2e-6, 3e-4),
                    Vec3::new(0.01, -0.02 * x, 0.098),
                );
                let h = if k % 3 == 0 { 0.01 } else { 0.005 };
                let (mt, mv) = fast.measure(&th, &dv, h);
                let (gt, gv) = general.apply(th, dv, h);
                assert_eq!((mt, mv), ([gt.x, gt.y, gt.z], [gv.x, gv.y, gv.z]));
            }
        }
        assert!(ErrorModel::new(errors(g, a), 1).bias_only);
        assert!(!ErrorModel::new(errors(with_sf, a), 1).bias_only);
    }
}
