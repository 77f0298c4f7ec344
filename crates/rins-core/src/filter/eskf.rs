//! The 15-state error-state Kalman filter of docs/physics.md §10: state, covariance,
//! propagation, feedback and accessors. The measurement updates are in
//! [`super::measurement`].
//!
//! Propagation exploits the block structure `Φ = [[A, B], [0, D]]` (A 9×9, B 9×6, D
//! diagonal; [`super::model`]): with `P = [[P_nn, P_ns], [P_sn, P_ss]]`,
//! `M = A P_ns + B P_ss`, `N = A P_nn + B P_sn`, the new blocks are `P_nn ← N Aᵀ + M Bᵀ`,
//! `P_ns ← M D`, `P_ss ← D P_ss D` (≈ 3 200 multiply-adds instead of 6 750 for the dense
//! `Φ P Φᵀ`), then `P += Q`. After every step P is symmetrised, its diagonal clamped at
//! ≥ 0, and the step is refused (nothing changed) when anything is not finite.

use super::config::{FilterConfig, FilterConfigError, FilterConfigField};
use super::error::{FilterError, FilterField};
use super::model::{self, Mat15, Mat9, Mat9x6, Propagation, Vec15};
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
#[derive(Clone, Debug, PartialEq)]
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
        let (a, b, d) = (&tr.a, &tr.b, &tr.d);

        let x_n = self.x.fixed_rows::<9>(0);
        let x_s = self.x.fixed_rows::<6>(9);
        let mut x = Vec15::zeros();
        x.fixed_rows_mut::<9>(0).copy_from(&(a * x_n + b * x_s));
        x.fixed_rows_mut::<6>(9).copy_from(&x_s.component_mul(d));

        let p_nn: Mat9 = self.p.fixed_view::<9, 9>(0, 0).into_owned();
        let p_ns: Mat9x6 = self.p.fixed_view::<9, 6>(0, 9).into_owned();
        let p_ss: SMatrix<f64, 6, 6> = self.p.fixed_view::<6, 6>(9, 9).into_owned();
        let m = a * p_ns + b * p_ss;
        let n = a * p_nn + b * p_ns.transpose();
        let mut new_nn = n * a.transpose() + m * b.transpose();
        let new_ns = m * SMatrix::<f64, 6, 6>::from_diagonal(d);
        let mut new_ss = p_ss;
        for (j, dj) in d.iter().enumerate() {
            for (i, di) in d.iter().enumerate() {
                if let Some(e) = new_ss.get_mut((i, j)) {
                    *e *= di * dj;
                }
            }
        }
        {
            let mut blk = new_nn.fixed_view_mut::<3, 3>(0, 0);
            blk += q.q_phi;
        }
        {
            let mut blk = new_nn.fixed_view_mut::<3, 3>(3, 3);
            blk += q.q_vel;
        }
        for (i, qi) in q.q_sensor.iter().enumerate() {
            if let Some(e) = new_ss.get_mut((i, i)) {
                *e += qi;
            }
        }
        let mut p = Mat15::zeros();
        p.fixed_view_mut::<9, 9>(0, 0).copy_from(&new_nn);
        p.fixed_view_mut::<9, 6>(0, 9).copy_from(&new_ns);
        p.fixed_view_mut::<6, 9>(9, 0)
            .copy_from(&new_ns.transpose());
        p.fixed_view_mut::<6, 6>(9, 9).copy_from(&new_ss);
        self.commit(x, p)?;
        self.steps = self.steps.saturating_add(1);
        Ok(())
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
        let v3 = |i: usize| Vec3::from(self.x.fixed_rows::<3>(i).into_owned());
        let c = Correction {
            phi_n_rad: v3(PHI),
            dv_n_m_per_s: v3(VEL),
            dpos_rad_rad_m: v3(POS),
            d_drift_s_rad_per_s: v3(DRIFT),
            d_bias_s_m_per_s2: v3(BIAS),
        };
        self.drift_total_s_rad_per_s += c.d_drift_s_rad_per_s;
        self.bias_total_s_m_per_s2 += c.d_bias_s_m_per_s2;
        self.x = Vec15::zeros();
        c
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

/// Zeroes the rows and columns of δv_U and δh (held vertical channel).
fn hold(p: &mut Mat15) {
    for k in [VEL + 2, POS + 2] {
        p.row_mut(k).fill(0.0);
        p.column_mut(k).fill(0.0);
    }
}
