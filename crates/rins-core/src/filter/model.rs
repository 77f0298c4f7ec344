//! The error model of docs/physics.md §10: F, its discretisation Φ and the process noise Q.
//!
//! State order ([`super`]): `x = [φ (0..3), δv^n (3..6), δL δλ δh (6..9), ε^s (9..12),
//! ∇^s (12..15)]`, computed − true, n = ENU, `C̃ = (I − [φ×])C`.
//!
//! With `C = C̄_s^n` (the mean over the step), f = f̄^n, v = v^n, L, h, R_M, R_N:
//!
//! - `φ̇ = −[ω_in×]φ + δω_in − C·ε`, `δω_in = δω_ie + δω_en`,
//!   `δω_ie = [0, −ω sinL δL, ω cosL δL]`,
//!   `δω_en = [−δv_N/(R_M+h) + v_N δh/(R_M+h)², δv_E/(R_N+h) − v_E δh/(R_N+h)²,
//!   δv_E tanL/(R_N+h) + v_E sec²L δL/(R_N+h) − v_E tanL δh/(R_N+h)²]`;
//! - `δv̇ = [f×]φ + C·∇ − [(2ω_ie + ω_en)×]δv + [v×](2δω_ie + δω_en) + [0, 0, 2g/R·δh]`
//!   (the last term, beyond §10's list, is the free-air gradient `−dg/dh = 3.086e-6 /s²`
//!   of the mechanisation's gravity; it matters only with a free vertical channel);
//! - `δL̇ = δv_N/(R_M+h) − v_N δh/(R_M+h)²`,
//!   `δλ̇ = δv_E secL/(R_N+h) + v_E secL tanL δL/(R_N+h) − v_E secL δh/(R_N+h)²`,
//!   `δḣ = δv_U`;
//! - `ε̇ = −ε/τ_g`, `∇̇ = −∇/τ_a` (0 for constants), plus white noise.
//!
//! The δh terms of δω_en and the position lines are the exact first-order terms §10 leaves
//! out (10⁻⁷ of the others at ship speeds). With `vertical_hold` the δv_U and δh rows and
//! columns are zero.
//!
//! Discretisation over T (the filter step): `Φ = I + F T + (F T)²/2` for the navigation
//! block, written as `Φ = [[A, B], [0, D]]` with the 9×9 navigation block A, the 9×6
//! coupling `B = T·F_ns + T²/2·(F_nn F_ns + F_ns F_ss)` and the diagonal sensor block
//! `D = e^{−T/τ}` (exact). Noise: `Q_φ = C̄ diag(ARW²) C̄ᵀ T`, `Q_δv = C̄ diag(VRW²) C̄ᵀ T`
//! (G Q Gᵀ T with G = ∓C for the sensor-frame white noises), and the sensor states' own
//! `Q_d` ([`super::BiasModel`]).

use super::config::FilterConfig;
use super::error::{FilterError, FilterField};
use crate::attitude::skew;
use crate::earth::{radii_m, FREE_AIR_GRADIENT_PER_S2, WGS84_OMEGA_IE_RAD_PER_S};
use crate::strapdown::update::MAX_ABS_LAT_RAD;
use crate::{Mat3, Vec3};
use nalgebra::{SMatrix, SVector};

/// 15×15 matrix (F, Φ, P).
pub type Mat15 = SMatrix<f64, 15, 15>;
/// 15-vector (the error state).
pub type Vec15 = SVector<f64, 15>;
/// The 9×9 navigation block.
pub type Mat9 = SMatrix<f64, 9, 9>;
/// The 9×6 navigation–sensor coupling block.
pub type Mat9x6 = SMatrix<f64, 9, 6>;

/// What one propagation step needs (docs/physics.md §10).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Propagation {
    /// Step length T (s), in (0, 10].
    pub dt_s: f64,
    /// Mean of `C_s^n` over the step, `∫C_s^n dt / T` (turns with the table).
    pub c_sn_mean: Mat3,
    /// Mean specific force in n over the step (m/s²).
    pub f_n_mean_m_per_s2: Vec3,
    /// Velocity v^n (ENU, m/s), at the step's end.
    pub v_n_m_per_s: Vec3,
    /// Latitude (rad), |L| ≤ 89.9°.
    pub lat_rad: f64,
    /// Height (m).
    pub height_m: f64,
}

impl Propagation {
    /// Checks every field (finite, in range).
    pub fn validate(&self) -> Result<(), FilterError> {
        let nf = |field| Err(FilterError::NonFinite { field });
        if !self.dt_s.is_finite() {
            return nf(FilterField::StepLength);
        }
        if !self.c_sn_mean.iter().all(|x| x.is_finite()) {
            return nf(FilterField::MeanCsn);
        }
        if !self.f_n_mean_m_per_s2.iter().all(|x| x.is_finite()) {
            return nf(FilterField::SpecificForce);
        }
        if !self.v_n_m_per_s.iter().all(|x| x.is_finite()) {
            return nf(FilterField::Velocity);
        }
        if !self.lat_rad.is_finite() {
            return nf(FilterField::Latitude);
        }
        if !self.height_m.is_finite() {
            return nf(FilterField::Height);
        }
        let oor = |field| Err(FilterError::OutOfRange { field });
        if self.dt_s <= 0.0 || self.dt_s > 10.0 {
            return oor(FilterField::StepLength);
        }
        if libm::fabs(self.lat_rad) > MAX_ABS_LAT_RAD {
            return oor(FilterField::Latitude);
        }
        if libm::fabs(self.height_m) >= 1e5 {
            return oor(FilterField::Height);
        }
        Ok(())
    }
}

/// Accumulates `∫C_s^n dt` and `∫f^n dt` over one filter step from the navigation updates.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepMeans {
    sum_c_sn_s: Mat3,
    sum_dv_n_m_per_s: Vec3,
    time_s: f64,
}

impl Default for StepMeans {
    fn default() -> Self {
        Self {
            sum_c_sn_s: Mat3::zeros(),
            sum_dv_n_m_per_s: Vec3::zeros(),
            time_s: 0.0,
        }
    }
}

impl StepMeans {
    /// Adds one interval of `dt_s` with the mean `C_s^n` over it and the specific-force
    /// velocity increment in n, `∫f^n dt` (m/s).
    pub fn add(&mut self, c_sn_mean: &Mat3, dv_n_m_per_s: &Vec3, dt_s: f64) {
        self.sum_c_sn_s += c_sn_mean * dt_s;
        self.sum_dv_n_m_per_s += dv_n_m_per_s;
        self.time_s += dt_s;
    }

    /// Time accumulated (s).
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// The step's input with the state at its end; `None` when nothing was accumulated.
    pub fn propagation(
        &self,
        v_n_m_per_s: &Vec3,
        lat_rad: f64,
        height_m: f64,
    ) -> Option<Propagation> {
        if self.time_s <= 0.0 {
            return None;
        }
        let inv = 1.0 / self.time_s;
        Some(Propagation {
            dt_s: self.time_s,
            c_sn_mean: self.sum_c_sn_s * inv,
            f_n_mean_m_per_s2: self.sum_dv_n_m_per_s * inv,
            v_n_m_per_s: *v_n_m_per_s,
            lat_rad,
            height_m,
        })
    }

    /// Empties the accumulator.
    pub fn clear(&mut self) {
        *self = Self::default();
    }
}

/// The 9×9 navigation block `F_nn` of the module doc (rows/columns φ, δv, δp).
pub fn nav_dynamics(p: &Propagation, vertical_hold: bool) -> Mat9 {
    let (s, c) = (libm::sin(p.lat_rad), libm::cos(p.lat_rad));
    let (sec, tan) = (1.0 / c, s / c);
    let r = radii_m(s);
    let rm = r.meridian_m + p.height_m;
    let rn = r.prime_vertical_m + p.height_m;
    let w = WGS84_OMEGA_IE_RAD_PER_S;
    let v = &p.v_n_m_per_s;
    let (ve, vn) = (v.x, v.y);
    let omega_ie = Vec3::new(0.0, w * c, w * s);
    let omega_en = Vec3::new(-vn / rm, ve / rn, ve * tan / rn);
    // ∂δω_en/∂δv, ∂δω_ie/∂δp, ∂δω_en/∂δp.
    let m_v = Mat3::new(0.0, -1.0 / rm, 0.0, 1.0 / rn, 0.0, 0.0, tan / rn, 0.0, 0.0);
    let m_ie_p = Mat3::new(0.0, 0.0, 0.0, -w * s, 0.0, 0.0, w * c, 0.0, 0.0);
    let m_en_p = Mat3::new(
        0.0,
        0.0,
        vn / (rm * rm),
        0.0,
        0.0,
        -ve / (rn * rn),
        ve * sec * sec / rn,
        0.0,
        -ve * tan / (rn * rn),
    );
    let v_x = skew(v);
    let f_aa = -skew(&(omega_ie + omega_en));
    let f_ap = m_ie_p + m_en_p;
    let f_va = skew(&p.f_n_mean_m_per_s2);
    let f_vv = -skew(&(omega_ie * 2.0 + omega_en)) + v_x * m_v;
    let mut f_vp = v_x * (m_ie_p * 2.0 + m_en_p);
    f_vp.m33 += -FREE_AIR_GRADIENT_PER_S2;
    let f_pv = Mat3::new(0.0, 1.0 / rm, 0.0, sec / rn, 0.0, 0.0, 0.0, 0.0, 1.0);
    let f_pp = Mat3::new(
        0.0,
        0.0,
        -vn / (rm * rm),
        ve * sec * tan / rn,
        0.0,
        -ve * sec / (rn * rn),
        0.0,
        0.0,
        0.0,
    );
    let mut f = Mat9::zeros();
    f.fixed_view_mut::<3, 3>(0, 0).copy_from(&f_aa);
    f.fixed_view_mut::<3, 3>(0, 3).copy_from(&m_v);
    f.fixed_view_mut::<3, 3>(0, 6).copy_from(&f_ap);
    f.fixed_view_mut::<3, 3>(3, 0).copy_from(&f_va);
    f.fixed_view_mut::<3, 3>(3, 3).copy_from(&f_vv);
    f.fixed_view_mut::<3, 3>(3, 6).copy_from(&f_vp);
    f.fixed_view_mut::<3, 3>(6, 3).copy_from(&f_pv);
    f.fixed_view_mut::<3, 3>(6, 6).copy_from(&f_pp);
    if vertical_hold {
        for k in [5, 8] {
            f.row_mut(k).fill(0.0);
            f.column_mut(k).fill(0.0);
        }
    }
    f
}

/// The dense 15×15 F of the module doc (for analysis and tests; the filter uses blocks).
pub fn dynamics(p: &Propagation, cfg: &FilterConfig) -> Mat15 {
    let mut f = Mat15::zeros();
    f.fixed_view_mut::<9, 9>(0, 0)
        .copy_from(&nav_dynamics(p, cfg.vertical_hold));
    f.fixed_view_mut::<3, 3>(0, 9).copy_from(&(-p.c_sn_mean));
    f.fixed_view_mut::<3, 3>(3, 12).copy_from(&p.c_sn_mean);
    if cfg.vertical_hold {
        f.fixed_view_mut::<1, 3>(5, 12).fill(0.0);
    }
    let (kg, ka) = (cfg.drift_model.decay_per_s(), cfg.bias_model.decay_per_s());
    for i in 0..3 {
        f.fixed_view_mut::<1, 1>(9 + i, 9 + i).fill(-kg);
        f.fixed_view_mut::<1, 1>(12 + i, 12 + i).fill(-ka);
    }
    f
}

/// The blocks of Φ over one step: `Φ = [[A, B], [0, diag(D)]]` (module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    /// Navigation block A (9×9).
    pub a: Mat9,
    /// Coupling B (9×6): how ε (columns 0..3) and ∇ (3..6) enter φ, δv, δp.
    pub b: Mat9x6,
    /// Diagonal of the sensor block D.
    pub d: SVector<f64, 6>,
}

/// Φ over the step `p` ([`Transition`]). `(F T)²` skips F's structural zeros (41 of its 81
/// entries are nonzero, fewer with the held vertical channel).
pub fn transition(p: &Propagation, cfg: &FilterConfig) -> Transition {
    let t = p.dt_s;
    let f = nav_dynamics(p, cfg.vertical_hold);
    // Column-major, as nalgebra stores them: `ft[j][i]` = (F T)(i, j).
    let ft: [[f64; 9]; 9] = f.data.0.map(|col| col.map(|x| x * t));
    let mut a = [[0.0; 9]; 9];
    for (j, (aj, ftj)) in a.iter_mut().zip(&ft).enumerate() {
        // Column j of (F T)² = Σ_k (F T)[:, k] (F T)(k, j).
        let mut sq = [0.0; 9];
        for (ftk, &fkj) in ft.iter().zip(ftj) {
            if fkj != 0.0 {
                for (e, x) in sq.iter_mut().zip(ftk) {
                    *e += x * fkj;
                }
            }
        }
        for (i, (e, (x, s))) in aj.iter_mut().zip(ftj.iter().zip(&sq)).enumerate() {
            let id = if i == j { 1.0 } else { 0.0 };
            *e = (id + x) + s * 0.5;
        }
    }
    let (dg, _) = cfg.drift_model.discrete(t);
    let (da, _) = cfg.bias_model.discrete(t);
    let (kg, ka) = (cfg.drift_model.decay_per_s(), cfg.bias_model.decay_per_s());
    // B = T F_ns + T²/2 (F_nn F_ns + F_ns F_ss), with F_ns = [[−C, 0], [0, C], [0, 0]]:
    // the ε columns are −G_e C, G_e = T(1 − T kg/2)E_φ + T²/2 F_nn[:, 0..3]; likewise ∇
    // with G_b = T(1 − T ka/2)E_δv + T²/2 F_nn[:, 3..6] (rows δv_U, δh zero when held).
    let half_t2 = 0.5 * t * t;
    let (se, sb) = (t * (1.0 - 0.5 * t * kg), t * (1.0 - 0.5 * t * ka));
    let hold = cfg.vertical_hold;
    let fc = &f.data.0;
    let g = |k: usize| -> [f64; 9] {
        let col = fc.get(k).copied().unwrap_or([0.0; 9]);
        core::array::from_fn(|i| {
            let x = col.get(i).copied().unwrap_or(0.0) * half_t2;
            let x = if i == k {
                x + if k < 3 { se } else { sb }
            } else {
                x
            };
            if k >= 3 && hold && (i == 5 || i == 8) {
                0.0
            } else {
                x
            }
        })
    };
    let (g0, g1, g2, g3, g4, g5) = (g(0), g(1), g(2), g(3), g(4), g(5));
    let c = &p.c_sn_mean.data.0; // c[j][k] = C(k, j)
    let mut b = [[0.0; 9]; 6];
    for (j, cj) in c.iter().enumerate() {
        let (c0, c1, c2) = (cj[0], cj[1], cj[2]);
        let e: [f64; 9] = core::array::from_fn(|i| {
            -((g0.get(i).copied().unwrap_or(0.0) * c0 + g1.get(i).copied().unwrap_or(0.0) * c1)
                + g2.get(i).copied().unwrap_or(0.0) * c2)
        });
        let v: [f64; 9] = core::array::from_fn(|i| {
            (g3.get(i).copied().unwrap_or(0.0) * c0 + g4.get(i).copied().unwrap_or(0.0) * c1)
                + g5.get(i).copied().unwrap_or(0.0) * c2
        });
        if let Some(col) = b.get_mut(j) {
            *col = e;
        }
        if let Some(col) = b.get_mut(3 + j) {
            *col = v;
        }
    }
    Transition {
        a: Mat9::from_data(nalgebra::ArrayStorage(a)),
        b: Mat9x6::from_data(nalgebra::ArrayStorage(b)),
        d: SVector::<f64, 6>::new(dg, dg, dg, da, da, da),
    }
}

/// The dense Φ (for analysis and tests).
pub fn transition_matrix(p: &Propagation, cfg: &FilterConfig) -> Mat15 {
    let tr = transition(p, cfg);
    let mut phi = Mat15::zeros();
    phi.fixed_view_mut::<9, 9>(0, 0).copy_from(&tr.a);
    phi.fixed_view_mut::<9, 6>(0, 9).copy_from(&tr.b);
    phi.fixed_view_mut::<6, 6>(9, 9)
        .copy_from(&SMatrix::<f64, 6, 6>::from_diagonal(&tr.d));
    phi
}

/// The process-noise blocks over the step: `Q_φ`, `Q_δv` (3×3, n) and the sensor states'
/// diagonal (module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noise {
    /// Attitude block (rad²).
    pub q_phi: Mat3,
    /// Velocity block (m²/s²).
    pub q_vel: Mat3,
    /// Drift (rad²/s²) and bias (m²/s⁴) diagonal.
    pub q_sensor: SVector<f64, 6>,
}

/// Q over the step `p`.
pub fn noise(p: &Propagation, cfg: &FilterConfig) -> Noise {
    let t = p.dt_s;
    let c = &p.c_sn_mean;
    // C diag(s²) Cᵀ T: upper triangle, mirrored (exactly symmetric).
    let cc = &c.data.0; // cc[k][i] = C(i, k)
    let sandwich = |s: [f64; 3]| {
        let s2 = s.map(|x| x * x);
        let v = |i: usize, j: usize| {
            cc.iter().zip(&s2).fold(0.0, |v, (ck, sk)| {
                v + ck.get(i).copied().unwrap_or(0.0) * sk * ck.get(j).copied().unwrap_or(0.0)
            }) * t
        };
        Mat3::from_fn(|i, j| if i <= j { v(i, j) } else { v(j, i) })
    };
    let q_phi = sandwich(cfg.arw_rad_per_sqrt_s);
    let mut q_vel = sandwich(cfg.vrw_m_per_s_per_sqrt_s);
    if cfg.vertical_hold {
        q_vel.row_mut(2).fill(0.0);
        q_vel.column_mut(2).fill(0.0);
    }
    let (_, qg) = cfg.drift_model.discrete(t);
    let (_, qa) = cfg.bias_model.discrete(t);
    Noise {
        q_phi,
        q_vel,
        q_sensor: SVector::<f64, 6>::new(qg, qg, qg, qa, qa, qa),
    }
}
