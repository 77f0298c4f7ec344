//! Covariance prediction (docs/physics.md §11, (11.4)): the σ envelopes a campaign should
//! show, without running it. P is propagated with the core's own error model (§10,
//! `rins_core::filter`) along the nominal trajectory: the truth's attitude, specific force,
//! velocity and position, and the table's scheduled angle, so `C̄_s^n` turns with the
//! table. No measurement (free inertial navigation from the true state): P₀ holds only the
//! σ² of the drawn constants (the campaign's `[sigma]`, per axis of s), and Q the scenario's
//! white noise (random walk and quantisation, per axis) and bias walk or Gauss–Markov
//! instability.
//!
//! The base's own drift and bias are the same in every run: they move the mean, which is
//! propagated as the filter's x (its response is linear too). Scale factors and
//! misalignments (the base's, and the campaign's σ's of them) are not states of §10's model;
//! [`super::matrix_terms`] adds their responses to P and to the mean ((11.5)). Alignment is
//! left out: a base with `[align]` starts from its own alignment errors, which the prediction
//! does not model, so [`ensure`] predicts none for it. A Gauss–Markov bias is taken with its largest axis' σ and the gyro's τ for all
//! three axes (the core's model has one of each).

use nalgebra::{Matrix3, Vector3};
use rins_core::attitude::rodrigues;
use rins_core::earth::radii_m;
use rins_core::filter::{BiasModel, Eskf, FilterConfig, Mat15, Propagation, BIAS, DRIFT};
use rins_core::strapdown::Vertical;
use rins_core::turntable::profile::Profile;
use serde::{Deserialize, Serialize};

use super::file::Sigma;
use super::matrix_terms::{installation_matrix, Forcing, MatrixTerms};
use crate::imu::errors::TriadErrors;
use crate::scenario::Scenario;
use crate::units::{DEG_PER_H, UG};

/// The predicted σ at each row time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Predicted {
    /// Times (s).
    pub t_s: Vec<f64>,
    /// σ of δL (arcmin).
    pub sigma_dlat_arcmin: Vec<f64>,
    /// σ of δλ (arcmin).
    pub sigma_dlon_arcmin: Vec<f64>,
    /// σ of the heading error φ_U (arcsec).
    pub sigma_heading_arcsec: Vec<f64>,
    /// The horizontal position covariance (m²): east–east, east–north, north–north.
    pub p_en_m2: Vec<[f64; 3]>,
    /// The mean horizontal position error (m, east and north): the response to the base's
    /// own drift and bias, propagated as the filter's x, and to its own scale factors and
    /// misalignments ((11.5)).
    pub mean_en_m: Vec<[f64; 2]>,
    /// CEP95 (m) of the Gaussian horizontal error of that mean and covariance ([`cep`]).
    pub cep95_m: Vec<f64>,
}

/// The p-quantile (0 < p < 1) of |x| for x ~ N(mean, P) in the plane (P as east–east,
/// east–north, north–north): the type-1 quantile of |mean + L·z| over 4096 fixed normal
/// pairs z (Box–Muller on the Halton points of bases 2 and 3; L the Cholesky factor of P).
/// Deterministic; the points' own sampling error of a 95 % quantile is about 1 %.
pub fn cep(mean: [f64; 2], p: [f64; 3], prob: f64) -> f64 {
    const N: u32 = 4096;
    let halton = |mut i: u32, b: u32| {
        let (mut f, mut r) = (1.0, 0.0);
        while i > 0 {
            f /= f64::from(b);
            r += f * f64::from(i % b);
            i /= b;
        }
        r
    };
    let l11 = p[0].max(0.0).sqrt();
    let l21 = if l11 > 0.0 { p[1] / l11 } else { 0.0 };
    let l22 = (p[2] - l21 * l21).max(0.0).sqrt();
    let radii: Vec<f64> = (1..=N)
        .map(|i| {
            let (u1, u2) = (halton(i, 2), halton(i, 3));
            let r = (-2.0 * (1.0 - u1).ln()).sqrt();
            let (s, c) = (core::f64::consts::TAU * u2).sin_cos();
            let (z1, z2) = (r * c, r * s);
            let e = mean[0] + l11 * z1;
            let n = mean[1] + l21 * z1 + l22 * z2;
            (e * e + n * n).sqrt()
        })
        .collect();
    super::stats::quantile(&radii, prob)
}

/// The filter configuration whose Q is the scenario's noise (P₀ is set apart). The white
/// noise is the random walk alone: the simulated quantiser carries its remainder from sample
/// to sample (`imu::errors`), so its error stays below half an LSB instead of walking.
fn model(sc: &Scenario) -> FilterConfig {
    let white = |t: &TriadErrors| core::array::from_fn(|k| t.random_walk[k]);
    let evolution = |t: &TriadErrors, tau_s: f64| {
        if t.gm_sigma.amax() > 0.0 && tau_s > 0.0 {
            BiasModel::GaussMarkov {
                sigma: t.gm_sigma.amax(),
                tau_s,
            }
        } else {
            BiasModel::Constant {
                random_walk_per_sqrt_s: t.bias_walk.amax(),
            }
        }
    };
    let (g, a) = (&sc.errors.gyro, &sc.errors.accel);
    FilterConfig {
        arw_rad_per_sqrt_s: white(g),
        vrw_m_per_s_per_sqrt_s: white(a),
        drift_model: evolution(g, g.gm_tau_s),
        bias_model: evolution(a, a.gm_tau_s),
        // A damped channel is held to its reference, like a held one; only a free channel is
        // free (and diverges as e^{t/570 s}: its prediction stops when P overflows).
        vertical_hold: !matches!(sc.vertical, Vertical::Free),
        ..FilterConfig::default()
    }
}

/// The nominal sensor frame at `t_s`: `C_s^n`, `ω_is^s` and `f^s`. `C_s^n` is the truth's
/// `C_b^n` times `C_s^b = R(U, θ)`, with θ the table's start angle plus its schedule's angle
/// (the servo's lag of a few ms is left out); `ω_is^s = R(U, θ)ᵀω_ib^b + θ̇U`, `f^s = R(U, θ)ᵀf^b`.
fn sensor_frame(
    b: &crate::truth::BodyTruth,
    sc: &Scenario,
    profile: &Profile,
    u: &rins_core::Vec3,
    t_s: f64,
) -> (Matrix3<f64>, rins_core::Vec3, rins_core::Vec3) {
    let set = profile.at(t_s);
    let c_sb = rodrigues(u, sc.table.start_angle_rad + set.angle_rad);
    let c_bs = c_sb.transpose();
    (
        b.c_bn * c_sb,
        c_bs * b.omega_ib_b + u * set.rate_rad_per_s,
        c_bs * b.f_b,
    )
}

/// σ per entry of the gyro's and the accelerometer's matrices, as the campaign draws them.
fn sigma_matrices(sigma: &Sigma) -> [Matrix3<f64>; 2] {
    use crate::scenario::resolve::triad_matrix;
    [
        triad_matrix(sigma.gyro_scale_factor_ppm, sigma.gyro_misalignment_arcsec),
        triad_matrix(
            sigma.accel_scale_factor_ppm,
            sigma.accel_misalignment_arcsec,
        ),
    ]
}

/// Predicts the σ's of `sc` with constants drawn from `sigma` at `row_times` (s, ascending,
/// from 0), in steps of at most `step_s` (≤ 10 s). `C̄_s^n` and f̄ⁿ are averaged over each
/// step at 20 points (the midpoint rule: exact to (θ̇T)²/(24·20²) of the table's swing).
pub fn predict(
    sc: &Scenario,
    sigma: &Sigma,
    row_times: &[f64],
    step_s: f64,
) -> Result<Predicted, String> {
    let cfg = model(sc);
    let t0 = sc.trajectory.at(0.0);
    let mut eskf = Eskf::new(&cfg, t0.lat_rad, t0.height_m).map_err(|e| format!("{e:?}"))?;
    let mut p0 = Mat15::zeros();
    for k in 0..3 {
        p0[(DRIFT + k, DRIFT + k)] = (sigma.drift_deg_per_h[k] * DEG_PER_H).powi(2);
        p0[(BIAS + k, BIAS + k)] = (sigma.bias_ug[k] * UG).powi(2);
        if let BiasModel::GaussMarkov { sigma: s, .. } = cfg.drift_model {
            p0[(DRIFT + k, DRIFT + k)] += s * s;
        }
        if let BiasModel::GaussMarkov { sigma: s, .. } = cfg.bias_model {
            p0[(BIAS + k, BIAS + k)] += s * s;
        }
    }
    eskf.set_covariance(&p0).map_err(|e| format!("{e:?}"))?;
    let mut x0 = rins_core::filter::Vec15::zeros();
    for k in 0..3 {
        x0[DRIFT + k] = sc.errors.gyro.bias[k];
        x0[BIAS + k] = sc.errors.accel.bias[k];
    }
    eskf.set_state(&x0).map_err(|e| format!("{e:?}"))?;
    let profile = Profile::new(&sc.table.schedule);
    let u = sc.table.schedule.axis_b();
    let install = installation_matrix(&sc.errors.installation_rad);
    let mut matrices = MatrixTerms::new(
        sigma_matrices(sigma),
        Vector3::from(sigma.installation_arcsec) * crate::units::ARCSEC,
        [
            sc.errors.gyro.matrix + install,
            sc.errors.accel.matrix + install,
        ],
        cfg.vertical_hold,
    );
    let mut out = Predicted {
        t_s: Vec::with_capacity(row_times.len()),
        sigma_dlat_arcmin: Vec::with_capacity(row_times.len()),
        sigma_dlon_arcmin: Vec::with_capacity(row_times.len()),
        sigma_heading_arcsec: Vec::with_capacity(row_times.len()),
        p_en_m2: Vec::with_capacity(row_times.len()),
        mean_en_m: Vec::with_capacity(row_times.len()),
        cep95_m: Vec::with_capacity(row_times.len()),
    };
    let step_s = step_s.clamp(1e-3, 10.0);
    let mut t = 0.0;
    for &row in row_times {
        while t < row - 1e-9 {
            let h = (row - t).min(step_s);
            const NODES: u32 = 20;
            let (mut c, mut f) = (Matrix3::zeros(), rins_core::Vec3::zeros());
            let mut forcing = Forcing::default();
            for j in 0..NODES {
                let tj = t + h * (f64::from(j) + 0.5) / f64::from(NODES);
                let b = sc.trajectory.at(tj);
                let (c_sn, omega_s, f_s) = sensor_frame(&b, sc, &profile, &u, tj);
                c += c_sn;
                f += b.c_bn * b.f_b;
                if matrices.is_some() {
                    forcing.add(&c_sn, &omega_s, &f_s);
                }
            }
            let end = sc.trajectory.at(t + h);
            let step = Propagation {
                dt_s: h,
                c_sn_mean: c / f64::from(NODES),
                f_n_mean_m_per_s2: f / f64::from(NODES),
                v_n_m_per_s: end.v_enu_m_per_s,
                lat_rad: end.lat_rad,
                height_m: end.height_m,
            };
            eskf.propagate(&step).map_err(|e| format!("{e:?}"))?;
            if let Some(m) = matrices.as_mut() {
                m.propagate(&step, &forcing);
            }
            t += h;
        }
        let (mut p, mut x) = (*eskf.covariance(), *eskf.state());
        if let Some(m) = &matrices {
            let mut nav = p.fixed_view_mut::<9, 9>(0, 0);
            nav += m.covariance();
            let mut xn = x.fixed_rows_mut::<9>(0);
            xn += m.mean();
        }
        let b = sc.trajectory.at(t);
        let r = radii_m(b.lat_rad.sin());
        let (rm, rn_cos) = (
            r.meridian_m + b.height_m,
            (r.prime_vertical_m + b.height_m) * b.lat_rad.cos(),
        );
        let arcmin = 60.0 * 180.0 / core::f64::consts::PI;
        out.t_s.push(t);
        out.sigma_dlat_arcmin
            .push(p[(6, 6)].max(0.0).sqrt() * arcmin);
        out.sigma_dlon_arcmin
            .push(p[(7, 7)].max(0.0).sqrt() * arcmin);
        out.sigma_heading_arcsec
            .push(p[(2, 2)].max(0.0).sqrt() * arcmin * 60.0);
        let p_en = [
            p[(7, 7)] * rn_cos * rn_cos,
            p[(6, 7)] * rm * rn_cos,
            p[(6, 6)] * rm * rm,
        ];
        let mean = [x[7] * rn_cos, x[6] * rm];
        out.p_en_m2.push(p_en);
        out.mean_en_m.push(mean);
        out.cep95_m.push(cep(mean, p_en, 0.95));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_prediction_of_an_older_model_is_not_read() {
        // predicted.json from before the (11.5) terms has no `model` field: it must not be
        // taken for this campaign's, or a campaign with scale-factor σ's would keep σ's
        // that leave them out.
        let dir = std::env::temp_dir().join(format!("rins-pred-model-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = PredictedFile {
            fingerprint: 7,
            model: MODEL,
            points: Vec::new(),
        };
        let mut v = serde_json::to_value(&f).unwrap();
        std::fs::write(dir.join("predicted.json"), v.to_string()).unwrap();
        assert_eq!(read(&dir, 7), Some(f));
        assert_eq!(read(&dir, 8), None);
        v.as_object_mut().unwrap().remove("model");
        std::fs::write(dir.join("predicted.json"), v.to_string()).unwrap();
        assert_eq!(read(&dir, 7), None);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn cep_of_a_circular_gaussian_is_the_rayleigh_quantile() {
        // σ per axis 1: CEP50 = √(2 ln 2) = 1.1774, CEP95 = √(−2 ln 0.05) = 2.4477; the 4096
        // fixed points resolve them to about 1 % (a wrong Cholesky factor or a lost axis
        // would be off by tens of %). A far offset with little spread is the offset.
        let c50 = cep([0.0, 0.0], [1.0, 0.0, 1.0], 0.5);
        let c95 = cep([0.0, 0.0], [1.0, 0.0, 1.0], 0.95);
        assert!((c50 - 1.1774).abs() < 0.012, "{c50}");
        assert!((c95 - 2.4477).abs() < 0.025, "{c95}");
        let far = cep([30.0, 40.0], [1e-4, 0.0, 1e-4], 0.95);
        assert!((far - 50.0).abs() < 0.05, "{far}");
        // All the variance on one axis: the 95 % quantile of |N(0, 1)| is 1.96.
        let line = cep([0.0, 0.0], [0.0, 0.0, 1.0], 0.95);
        assert!((line - 1.96).abs() < 0.03, "{line}");
    }
}

/// `DIR/predicted.json`: the prediction of every point at the campaign's row times.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PredictedFile {
    /// The campaign's fingerprint.
    pub fingerprint: u64,
    /// The prediction's model ([`MODEL`]): a file of an older model is predicted again.
    #[serde(default)]
    pub model: u32,
    /// One per grid point, in the grid's order.
    pub points: Vec<Predicted>,
}

/// The prediction's model: 1 for the 15 states alone (files without the field), 2 with the
/// scale-factor and misalignment terms of (11.5), 3 with the installation error's too.
pub const MODEL: u32 = 3;

/// Most grid points predicted with every campaign run (about 0.5 s each per 72 h).
pub const MOST_POINTS: usize = 200;

/// The row times of a run of `sc`: 0, every `csv_interval_s` before the end, and the end.
pub fn row_times(sc: &Scenario) -> Vec<f64> {
    let (c, end) = (sc.file.csv_interval_s, sc.duration_s);
    let update_s = f64::from(sc.file.samples_per_update) / sc.file.imu_rate_hz;
    let mut t = vec![0.0];
    let mut k = 1.0;
    while k * c < end - 0.5 * update_s {
        t.push(k * c);
        k += 1.0;
    }
    t.push(end);
    t
}

/// Writes `DIR/predicted.json` for `c` unless one of this campaign is there (or the grid has
/// more than [`MOST_POINTS`] points: `design-axis --budget` predicts those).
pub fn ensure(dir: &std::path::Path, c: &super::Campaign) -> Result<(), super::CampaignError> {
    let p = dir.join("predicted.json");
    if let Ok(text) = std::fs::read_to_string(&p) {
        if serde_json::from_str::<PredictedFile>(&text)
            .is_ok_and(|f| f.fingerprint == c.fingerprint && f.model == MODEL)
        {
            return Ok(());
        }
    }
    if c.points.len() > MOST_POINTS || c.base.align.is_some() {
        return Ok(());
    }
    use rayon::prelude::*;
    let points = c
        .points
        .par_iter()
        .map(|pt| {
            predict(&pt.scenario, &c.file.sigma, &row_times(&pt.scenario), 1.0)
                .map_err(|e| format!("{}: {e}", pt.label))
        })
        .collect::<Result<Vec<_>, String>>();
    // The prediction is a companion of the runs, not a condition for them: a step the model
    // refuses (a free vertical channel's P overflowing, say) leaves it out, and says so.
    let points = match points {
        Ok(p) => p,
        Err(e) => {
            eprintln!("note: no covariance prediction ({e})");
            return Ok(());
        }
    };
    let f = PredictedFile {
        fingerprint: c.fingerprint,
        model: MODEL,
        points,
    };
    let json = serde_json::to_string(&f).map_err(|e| super::CampaignError::Io {
        path: p.clone(),
        message: e.to_string(),
    })?;
    crate::output::write_atomic(&p, json.as_bytes()).map_err(|e| super::CampaignError::io(&p, &e))
}

/// Reads `DIR/predicted.json` when it is of the campaign with `fingerprint`.
pub fn read(dir: &std::path::Path, fingerprint: u64) -> Option<PredictedFile> {
    let text = std::fs::read_to_string(dir.join("predicted.json")).ok()?;
    serde_json::from_str::<PredictedFile>(&text)
        .ok()
        .filter(|f| f.fingerprint == fingerprint && f.model == MODEL)
}
