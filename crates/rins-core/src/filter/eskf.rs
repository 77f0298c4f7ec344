//! The 15-state error-state Kalman filter of docs/physics.md §10: state, covariance,
//! propagation, feedback and accessors. The measurement updates are in
//! [`super::measurement`].
//!
//! Propagation exploits the block structure `Φ = [[A, B], [0, D]]` (A 9×9, B 9×6, D
//! diagonal; [`super::model`]) and the held vertical channel: on the NA active navigation
//! states (7 held, 9 free) and the six sensor states, `U = Φ_n P = [A P_nn + B P_sn,
//! A P_ns + B P_ss]`, then `P_nn ← U Φ_nᵀ` (upper triangle only), `P_ns ← U_s D`,
//! `P_ss ← D P_ss D` (≈ 1 600 multiply-adds held, 2 800 free, instead of 6 750 for the
//! dense `Φ P Φᵀ`), plus Q. P is kept exactly symmetric (each new entry is computed once and
//! mirrored), its diagonal clamped at ≥ 0, and the step is refused (nothing changed) when
//! anything new is not finite.

use super::config::{FilterConfig, FilterConfigError, FilterConfigField};
use super::error::{FilterError, FilterField};
use super::model::{self, Mat15, Propagation, Vec15};
use crate::earth::radii_m;
use crate::strapdown::update::MAX_ABS_LAT_RAD;
use crate::{Mat3, Vec3};
use nalgebra::SMatrix;

/// Index of φ (attitude misalignment, rad, n) in the state.
pub const PHI: usize = 0;
/// Index of δv^n (m/s).
pub const VEL: usize = 3;
/// Index of δL, δλ (rad), δh (m).
pub const POS: usize = 6;
/// Index of ε^s (rad/s).
pub const DRIFT: usize = 9;
/// Index of ∇^s (m/s²).
pub const BIAS: usize = 12;

/// The estimated errors handed back by [`Eskf::take_correction`] (computed − true).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Correction {
    /// Attitude misalignment φ in n (rad): apply with `q ← q(φ) ⊗ q`.
    pub phi_n_rad: Vec3,
    /// Velocity error (m/s): `v ← v − δv`.
    pub dv_n_m_per_s: Vec3,
    /// Position error (δL rad, δλ rad, δh m): `p ← p − δp`.
    pub dpos_rad_rad_m: Vec3,
    /// Gyro drift increment δε in s (rad/s): `ε̂ ← ε̂ + δε`.
    pub d_drift_s_rad_per_s: Vec3,
    /// Accelerometer bias increment δ∇ in s (m/s²): `∇̂ ← ∇̂ + δ∇`.
    pub d_bias_s_m_per_s2: Vec3,
}

/// The filter: configuration, error state x, covariance P and the sums of the sensor
/// corrections fed back so far.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Eskf {
    pub(super) cfg: FilterConfig,
    pub(super) x: Vec15,
    pub(super) p: Mat15,
    drift_total_s_rad_per_s: Vec3,
    bias_total_s_m_per_s2: Vec3,
    steps: u64,
}

impl Eskf {
    /// A filter with x = 0 and the prior covariance of `cfg` at latitude `lat_rad` and
    /// height `height_m` (they convert the horizontal σ to δL, δλ).
    pub fn new(cfg: &FilterConfig, lat_rad: f64, height_m: f64) -> Result<Self, FilterConfigError> {
        cfg.validate()?;
        if !lat_rad.is_finite() || libm::fabs(lat_rad) > MAX_ABS_LAT_RAD {
            return Err(FilterConfigError {
                field: FilterConfigField::Latitude,
            });
        }
        if !height_m.is_finite() || libm::fabs(height_m) >= 1e5 {
            return Err(FilterConfigError {
                field: FilterConfigField::Height,
            });
        }
        let (s, c) = (libm::sin(lat_rad), libm::cos(lat_rad));
        let r = radii_m(s);
        let sl = cfg.sigma0_level_rad;
        let sv = cfg.sigma0_velocity_m_per_s;
        let sh = cfg.sigma0_horizontal_m;
        let sd = cfg.sigma0_drift_rad_per_s;
        let sb = cfg.sigma0_bias_m_per_s2;
        let sig = [
            sl,
            sl,
            cfg.sigma0_heading_rad,
            sv,
            sv,
            sv,
            sh / (r.meridian_m + height_m),
            sh / ((r.prime_vertical_m + height_m) * c),
            cfg.sigma0_height_m,
            sd,
            sd,
            sd,
            sb,
            sb,
            sb,
        ];
        let mut p = Mat15::from_diagonal(&Vec15::from_iterator(sig.iter().map(|x| x * x)));
        if cfg.vertical_hold {
            hold(&mut p);
        }
        Ok(Self {
            cfg: *cfg,
            x: Vec15::zeros(),
            p,
            drift_total_s_rad_per_s: Vec3::zeros(),
            bias_total_s_m_per_s2: Vec3::zeros(),
            steps: 0,
        })
    }

    /// Propagates x and P over one step (docs/physics.md §10; [`super::model`]).
    /// On `Err` nothing changed.
    pub fn propagate(&mut self, step: &Propagation) -> Result<(), FilterError> {
        step.validate()?;
        let tr = model::transition(step, &self.cfg);
        let q = model::noise(step, &self.cfg);
        if self.cfg.vertical_hold {
            propagate_active::<7, 13>(&NAV_HOLD, &mut self.x, &mut self.p, &tr, &q)?;
        } else {
            propagate_active::<9, 15>(&NAV_FREE, &mut self.x, &mut self.p, &tr, &q)?;
        }
        self.steps = self.steps.saturating_add(1);
        Ok(())
    }

    /// Adds `var_rad2` to each axis of the attitude covariance: the uncertainty an IMU gap
    /// added ([`crate::ins::GapReport`], docs/physics.md §4.9–§4.10). Refused, with nothing
    /// changed, when negative or not finite.
    pub fn add_attitude_variance(&mut self, var_rad2: f64) -> Result<(), FilterError> {
        if !var_rad2.is_finite() {
            return Err(FilterError::NonFinite {
                field: super::FilterField::GapVariance,
            });
        }
        if var_rad2 < 0.0 {
            return Err(FilterError::OutOfRange {
                field: super::FilterField::GapVariance,
            });
        }
        let mut p = self.p;
        for i in PHI..PHI + 3 {
            if let Some(e) = p.get_mut((i, i)) {
                *e += var_rad2;
            }
        }
        self.commit(self.x, p)
    }

    /// Symmetrises and clamps `p`, applies the held vertical channel, checks finiteness,
    /// then stores `x` and `p`; on `Err` nothing changed.
    pub(super) fn commit(&mut self, mut x: Vec15, mut p: Mat15) -> Result<(), FilterError> {
        p = (p + p.transpose()) * 0.5;
        for i in 0..15 {
            if let Some(e) = p.get_mut((i, i)) {
                if *e < 0.0 {
                    *e = 0.0;
                }
            }
        }
        if self.cfg.vertical_hold {
            hold(&mut p);
            x.fixed_rows_mut::<1>(VEL + 2).fill(0.0);
            x.fixed_rows_mut::<1>(POS + 2).fill(0.0);
        }
        if !(p.iter().all(|v| v.is_finite()) && x.iter().all(|v| v.is_finite())) {
            return Err(FilterError::Diverged);
        }
        self.x = x;
        self.p = p;
        Ok(())
    }

    /// Hands back the estimated errors and zeroes them in x (closed-loop feedback,
    /// docs/physics.md §10). P is unchanged. The sensor parts are added to the running
    /// totals ([`Self::drift_total_s_rad_per_s`], [`Self::bias_total_s_m_per_s2`]).
    ///
    /// The caller applies them: `Ins::apply_correction(&phi_n, &dv_n, &dpos)`, and
    /// `Ins::set_sensor_compensation(ε̂ + δε, ∇̂ + δ∇)`.
    pub fn take_correction(&mut self) -> Correction {
        let c = self.correction();
        self.drift_total_s_rad_per_s += c.d_drift_s_rad_per_s;
        self.bias_total_s_m_per_s2 += c.d_bias_s_m_per_s2;
        self.x = Vec15::zeros();
        c
    }

    /// The correction [`Self::take_correction`] would return, without zeroing anything: a
    /// caller that may fail to apply it reads it first and takes it once applied.
    pub fn correction(&self) -> Correction {
        let v3 = |i: usize| Vec3::from(self.x.fixed_rows::<3>(i).into_owned());
        Correction {
            phi_n_rad: v3(PHI),
            dv_n_m_per_s: v3(VEL),
            dpos_rad_rad_m: v3(POS),
            d_drift_s_rad_per_s: v3(DRIFT),
            d_bias_s_m_per_s2: v3(BIAS),
        }
    }

    /// The error state x (computed − true; zero right after [`Self::take_correction`]).
    pub fn state(&self) -> &Vec15 {
        &self.x
    }

    /// The covariance P.
    pub fn covariance(&self) -> &Mat15 {
        &self.p
    }

    /// Replaces P (e.g. a restored calibration): refused when not finite, not symmetric
    /// within 1e-9 of its largest diagonal, or with a negative diagonal.
    pub fn set_covariance(&mut self, p: &Mat15) -> Result<(), FilterError> {
        let field = FilterField::Covariance;
        if !p.iter().all(|v| v.is_finite()) {
            return Err(FilterError::NonFinite { field });
        }
        let scale = p.diagonal().max();
        let asym = (p - p.transpose()).abs().max();
        if p.diagonal().min() < 0.0 || asym > 1e-9 * scale {
            return Err(FilterError::OutOfRange { field });
        }
        self.commit(self.x, *p)
    }

    /// Replaces x (e.g. to test an update); refused when not finite.
    pub fn set_state(&mut self, x: &Vec15) -> Result<(), FilterError> {
        if !x.iter().all(|v| v.is_finite()) {
            return Err(FilterError::NonFinite {
                field: FilterField::Measurement,
            });
        }
        self.commit(*x, self.p)
    }

    fn sigma3(&self, i: usize) -> Vec3 {
        Vec3::from(
            self.p
                .diagonal()
                .fixed_rows::<3>(i)
                .map(|v| libm::sqrt(v.max(0.0))),
        )
    }

    /// σ of φ_E, φ_N, φ_U (rad) from P.
    pub fn sigma_attitude_rad(&self) -> Vec3 {
        self.sigma3(PHI)
    }

    /// σ of the heading misalignment φ_U (rad); the yaw error is −φ_U for a level body.
    pub fn sigma_heading_rad(&self) -> f64 {
        self.sigma3(PHI).z
    }

    /// σ of the remaining gyro drift ε^s (rad/s).
    pub fn sigma_drift_s_rad_per_s(&self) -> Vec3 {
        self.sigma3(DRIFT)
    }

    /// σ of the remaining accelerometer bias ∇^s (m/s²).
    pub fn sigma_bias_s_m_per_s2(&self) -> Vec3 {
        self.sigma3(BIAS)
    }

    /// The gyro drift estimate in s (rad/s): the corrections fed back plus x's part.
    pub fn drift_total_s_rad_per_s(&self) -> Vec3 {
        self.drift_total_s_rad_per_s + Vec3::from(self.x.fixed_rows::<3>(DRIFT).into_owned())
    }

    /// The accelerometer bias estimate in s (m/s²), as [`Self::drift_total_s_rad_per_s`].
    pub fn bias_total_s_m_per_s2(&self) -> Vec3 {
        self.bias_total_s_m_per_s2 + Vec3::from(self.x.fixed_rows::<3>(BIAS).into_owned())
    }

    /// Propagation steps run.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The configuration.
    pub fn config(&self) -> &FilterConfig {
        &self.cfg
    }

    /// The attitude block of P (rad²), n frame.
    pub fn attitude_covariance(&self) -> Mat3 {
        self.p.fixed_view::<3, 3>(PHI, PHI).into_owned()
    }
}

/// The navigation states that move with the held vertical channel (δv_U and δh, whose rows
/// and columns of P are zero, left out).
const NAV_HOLD: [usize; 7] = [0, 1, 2, 3, 4, 6, 7];
/// All nine navigation states (free vertical channel).
const NAV_FREE: [usize; 9] = [0, 1, 2, 3, 4, 5, 6, 7, 8];

/// `m(i, j)`; the callers' indices come from the constant lists above, always in range.
fn at<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>, i: usize, j: usize) -> f64 {
    m.get((i, j)).copied().unwrap_or(0.0)
}

/// Sets `P(i, j)` and `P(j, i)`.
fn set_sym(p: &mut Mat15, i: usize, j: usize, v: f64) {
    if let Some(e) = p.get_mut((i, j)) {
        *e = v;
    }
    if let Some(e) = p.get_mut((j, i)) {
        *e = v;
    }
}

/// The step of [`Eskf::propagate`] on the NA active navigation states `nav` and the six
/// sensor states (NC = NA + 6), the held ones' rows and columns of P staying zero. With
/// the active part `P_c` and `Φ_n = [A B]` (its active navigation rows and columns),
/// `U = Φ_n P_c = [A P_nn + B P_sn, A P_ns + B P_ss]` and the new blocks are
/// `P_nn ← U Φ_nᵀ + Q_nn` (upper triangle, mirrored: P stays exactly symmetric),
/// `P_ns ← U_s D`, `P_ss ← D P_ss D + Q_ss`; negative diagonals are clamped to 0 and
/// nothing is written unless everything new is finite.
fn propagate_active<const NA: usize, const NC: usize>(
    nav: &[usize; NA],
    x: &mut Vec15,
    p: &mut Mat15,
    tr: &model::Transition,
    q: &model::Noise,
) -> Result<(), FilterError> {
    let idx: [usize; NC] = core::array::from_fn(|c| match nav.get(c) {
        Some(&i) => i,
        None => DRIFT + c - NA,
    });
    let phi: [[f64; NC]; NA] = core::array::from_fn(|r| {
        let i = nav.get(r).copied().unwrap_or(0);
        core::array::from_fn(|c| match nav.get(c) {
            Some(&j) => at(&tr.a, i, j),
            None => at(&tr.b, i, c - NA),
        })
    });
    let cols = &p.data.0;
    let mut pc = [[0.0; NC]; NC];
    for (pr, &i) in pc.iter_mut().zip(&idx) {
        if let Some(col) = cols.get(i) {
            for (e, &j) in pr.iter_mut().zip(&idx) {
                *e = col.get(j).copied().unwrap_or(0.0);
            }
        }
    }
    let xc: [f64; NC] = core::array::from_fn(|r| {
        x.get(idx.get(r).copied().unwrap_or(0))
            .copied()
            .unwrap_or(0.0)
    });
    // U = Φ_n P_c.
    let mut u = [[0.0; NC]; NA];
    for (ur, fr) in u.iter_mut().zip(&phi) {
        for (fk, pk) in fr.iter().zip(&pc) {
            for (uc, pkc) in ur.iter_mut().zip(pk) {
                *uc += fk * pkc;
            }
        }
    }
    let mut finite = 0.0;
    // P_nn (upper triangle) + Q.
    let mut nn = [[0.0; NA]; NA];
    for (a, (nr, ur)) in nn.iter_mut().zip(&u).enumerate() {
        let i = nav.get(a).copied().unwrap_or(0);
        for (b, (e, fr)) in nr.iter_mut().zip(&phi).enumerate().skip(a) {
            let j = nav.get(b).copied().unwrap_or(0);
            let mut v = ur.iter().zip(fr).fold(0.0, |s, (uk, fk)| s + uk * fk);
            if i < 3 && j < 3 {
                v += at(&q.q_phi, i, j);
            } else if (3..6).contains(&i) && (3..6).contains(&j) {
                v += at(&q.q_vel, i - 3, j - 3);
            }
            if a == b && v < 0.0 {
                v = 0.0;
            }
            finite += v * 0.0;
            *e = v;
        }
    }
    // P_ns = U_s D.
    let mut ns = [[0.0; 6]; NA];
    for (nr, ur) in ns.iter_mut().zip(&u) {
        for (l, (e, dl)) in nr.iter_mut().zip(tr.d.iter()).enumerate() {
            let v = ur.get(NA + l).copied().unwrap_or(0.0) * dl;
            finite += v * 0.0;
            *e = v;
        }
    }
    // P_ss = D P_ss D + Q (upper triangle).
    let mut ss = [[0.0; 6]; 6];
    for (r, sr) in ss.iter_mut().enumerate() {
        let dr = tr.d.get(r).copied().unwrap_or(0.0);
        let pr = pc.get(NA + r);
        for (c, e) in sr.iter_mut().enumerate().skip(r) {
            let dc = tr.d.get(c).copied().unwrap_or(0.0);
            let old = pr.and_then(|row| row.get(NA + c)).copied().unwrap_or(0.0);
            let mut v = old * (dr * dc);
            if r == c {
                v += q.q_sensor.get(r).copied().unwrap_or(0.0);
                if v < 0.0 {
                    v = 0.0;
                }
            }
            finite += v * 0.0;
            *e = v;
        }
    }
    // x.
    let mut xn = [0.0; NA];
    for (e, fr) in xn.iter_mut().zip(&phi) {
        *e = fr.iter().zip(&xc).fold(0.0, |s, (fk, xk)| s + fk * xk);
        finite += *e * 0.0;
    }
    let mut xs = [0.0; 6];
    for (l, (e, dl)) in xs.iter_mut().zip(tr.d.iter()).enumerate() {
        *e = xc.get(NA + l).copied().unwrap_or(0.0) * dl;
        finite += *e * 0.0;
    }
    if finite != 0.0 {
        return Err(FilterError::Diverged);
    }
    for (a, &i) in nav.iter().enumerate() {
        for (b, &j) in nav.iter().enumerate().skip(a) {
            set_sym(
                p,
                i,
                j,
                nn.get(a).and_then(|r| r.get(b)).copied().unwrap_or(0.0),
            );
        }
        for (l, v) in ns.get(a).into_iter().flatten().enumerate() {
            set_sym(p, i, DRIFT + l, *v);
        }
        if let Some(e) = x.get_mut(i) {
            *e = xn.get(a).copied().unwrap_or(0.0);
        }
    }
    for (r, sr) in ss.iter().enumerate() {
        for (c, v) in sr.iter().enumerate().skip(r) {
            set_sym(p, DRIFT + r, DRIFT + c, *v);
        }
        if let Some(e) = x.get_mut(DRIFT + r) {
            *e = xs.get(r).copied().unwrap_or(0.0);
        }
    }
    Ok(())
}

/// Zeroes the rows and columns of δv_U and δh (held vertical channel).
fn hold(p: &mut Mat15) {
    for k in [VEL + 2, POS + 2] {
        p.row_mut(k).fill(0.0);
        p.column_mut(k).fill(0.0);
    }
}
