//! Alignment in the simulator: the `[align]` section turned into a [`NavigatorConfig`], the
//! alignment trace (true misalignment against the filter's σ), the `alignment` object of
//! `summary.json` and `alignment.png` (docs/physics.md §9–§10).
//!
//! The navigator is given the known position (with the scenario's `position_error_m`), the
//! sensor specification for its Q, and never the true attitude: it starts from
//! `yaw_guess_deg` and level.

use std::path::Path;

use nalgebra::Vector3;
use rins_core::attitude::{dcm_from_euler, quat_from_dcm, rotvec_from_quat, Euler};
use rins_core::earth::radii_m;
use rins_core::filter::{BiasModel, FilterConfig};
use rins_core::navigator::{Base, Mode, Navigator, NavigatorConfig};
use rins_core::strapdown::Vertical;
use rins_core::Mat3;
use serde::Serialize;

use crate::errors::{RAD_TO_ARCMIN, RAD_TO_ARCSEC};
use crate::imu::TriadErrors;
use crate::plot::{draw_x, Panel, Series};
use crate::scenario::{AlignSetup, Scenario};
use crate::truth::BodyTruth;

use crate::units::{DEG_PER_H, UG};

/// The filter's evolution model of one triad's constant error, from the scenario's spec.
fn bias_model(t: &TriadErrors) -> BiasModel {
    let gm = t.gm_sigma.max();
    if gm > 0.0 && t.gm_tau_s > 0.0 {
        BiasModel::GaussMarkov {
            sigma: gm,
            tau_s: t.gm_tau_s,
        }
    } else {
        BiasModel::Constant {
            random_walk_per_sqrt_s: t.bias_walk.max(),
        }
    }
}

/// The navigator's configuration for scenario `sc` (whose `[align]` is `a`), with the loop
/// configuration `ins`, starting at truth `t0` with the encoder at `angle_rad`.
pub fn navigator_config(
    sc: &Scenario,
    a: &AlignSetup,
    ins: rins_core::ins::InsConfig,
    t0: &BodyTruth,
    angle_rad: f64,
) -> NavigatorConfig {
    navigator_config_for(&sc.errors, sc.vertical, a, ins, t0, angle_rad)
}

/// [`navigator_config`] from the sensor errors `e` (their noise and bias models set Q) and
/// the vertical channel, without a scenario (a replayed log).
pub fn navigator_config_for(
    e: &crate::imu::ImuErrors,
    vertical: Vertical,
    a: &AlignSetup,
    ins: rins_core::ins::InsConfig,
    t0: &BodyTruth,
    angle_rad: f64,
) -> NavigatorConfig {
    let r = radii_m(t0.lat_rad.sin());
    let [de, dn] = a.position_error_m;
    let hold = matches!(vertical, Vertical::Hold);
    let horizontal_m = (de.hypot(dn)).max(a.position_sigma_m).max(1.0);
    // The priors must cover the coarse solution's errors, or the filter splits the
    // unobservable tilt–bias pair wrongly: on a swaying base the inertial-frame method is
    // good to arcminutes only (the sway velocity enters its integrated vectors; measured
    // 11′ of level with perfect sensors), a static base to the bias, ∇/g ≈ 10″.
    let (level0, heading0) = if a.moored {
        (1e-2, 5f64.to_radians())
    } else {
        (1e-3, 1f64.to_radians())
    };
    let filter = FilterConfig {
        sigma0_level_rad: level0,
        sigma0_heading_rad: heading0,
        sigma0_horizontal_m: horizontal_m,

        sigma0_drift_rad_per_s: a.drift_sigma_rad_per_s,
        sigma0_bias_m_per_s2: a.bias_sigma_m_per_s2,
        arw_rad_per_sqrt_s: e.gyro.random_walk.into(),
        vrw_m_per_s_per_sqrt_s: e.accel.random_walk.into(),
        drift_model: bias_model(&e.gyro),
        bias_model: bias_model(&e.accel),
        vertical_hold: hold,
        ..FilterConfig::default()
    };
    let mut cfg = NavigatorConfig::at(
        t0.lat_rad + dn / r.meridian_m,
        t0.lon_rad + de / (r.prime_vertical_m * t0.lat_rad.cos()),
        t0.height_m,
    );
    cfg.ins = ins;
    cfg.attitude_guess = Euler {
        yaw_rad: a.yaw_guess_rad,
        ..Euler::default()
    };
    cfg.table_angle_rad = angle_rad;
    cfg.base = if a.moored {
        Base::Moored {
            position_sigma_m: a.position_sigma_m,
        }
    } else {
        Base::Static {
            zero_velocity_sigma_m_per_s: a.zero_velocity_sigma_m_per_s,
        }
    };
    cfg.coarse_s = a.coarse_s;
    cfg.fine_s = a.fine_s;
    cfg.heading_sigma_done_rad = a.heading_sigma_done_rad;
    cfg.filter_period_s = a.filter_period_s;
    cfg.filter = filter;
    cfg
}

/// One row of the alignment trace: the true misalignment φ (computed − true, n frame,
/// `C̃ = (I − [φ×])C`) and the filter's σ of it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AlignRow {
    /// Time (s).
    pub t_s: f64,
    /// Mode (0 coarse, 1 fine, 2 navigate).
    pub mode: u8,
    /// φ_E, φ_N (arcsec).
    pub phi_level_arcsec: [f64; 2],
    /// Heading error, computed − true yaw (arcmin): −φ_U.
    pub heading_error_arcmin: f64,
    /// σ of φ_E, φ_N (arcsec), 0 before the filter runs.
    pub sigma_level_arcsec: [f64; 2],
    /// σ of the heading (arcmin), 0 before the filter runs.
    pub sigma_heading_arcmin: f64,
}

/// The true misalignment φ of the computed `c_bn` against the truth (rad, n frame):
/// `C̃Cᵀ = exp(−[φ×])` (to first order `I − [φ×]`), so φ is minus the rotation vector of C̃Cᵀ;
/// exact for any size, so the coarse phase's large errors are traced right too.
pub fn misalignment_n_rad(c_bn: &Mat3, truth: &Euler) -> Vector3<f64> {
    let m = c_bn * dcm_from_euler(truth).transpose();
    -rotvec_from_quat(&quat_from_dcm(&m))
}

fn mode_code(m: Mode) -> u8 {
    match m {
        Mode::CoarseAlign => 0,
        Mode::FineAlign => 1,
        Mode::Navigate => 2,
    }
}

/// The trace row of `nav` now against `truth`.
pub fn trace_row(nav: &Navigator, truth: &BodyTruth) -> AlignRow {
    let phi = misalignment_n_rad(&nav.c_bn(), &truth.attitude);
    let rep = nav.report();
    let sl = rep.sigma_level_rad.unwrap_or([0.0; 2]);
    AlignRow {
        t_s: nav.ins().time_s(),
        mode: mode_code(rep.mode),
        phi_level_arcsec: [phi.x * RAD_TO_ARCSEC, phi.y * RAD_TO_ARCSEC],
        heading_error_arcmin: -phi.z * RAD_TO_ARCMIN,
        sigma_level_arcsec: [sl[0] * RAD_TO_ARCSEC, sl[1] * RAD_TO_ARCSEC],
        sigma_heading_arcmin: rep.sigma_heading_rad.unwrap_or(0.0) * RAD_TO_ARCMIN,
    }
}

/// `summary.json`'s `alignment`: at the end of fine alignment, errors computed − true,
/// estimates and truths in the sensor frame s.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AlignmentSummary {
    /// Heading (yaw) error (arcmin).
    pub heading_error_arcmin: f64,
    /// Pitch error (arcsec).
    pub pitch_error_arcsec: f64,
    /// Roll error (arcsec).
    pub roll_error_arcsec: f64,
    /// σ of the heading from P (arcmin).
    pub heading_sigma_arcmin: f64,
    /// ε̂ in s (°/h).
    pub drift_estimate_deg_per_h: [f64; 3],
    /// True constant drift in s (°/h).
    pub drift_true_deg_per_h: [f64; 3],
    /// ∇̂ in s (µg).
    pub bias_estimate_ug: [f64; 3],
    /// True constant bias in s (µg).
    pub bias_true_ug: [f64; 3],
    /// σ of ε̂ in s from P (°/h).
    pub drift_sigma_deg_per_h: [f64; 3],
    /// σ of ∇̂ in s from P (µg).
    pub bias_sigma_ug: [f64; 3],
    /// Time the fine alignment ended (s).
    pub end_s: f64,
    /// σ of φ_E, φ_N from P (arcsec).
    pub level_sigma_arcsec: [f64; 2],
    /// The true misalignment φ_E, φ_N (arcsec).
    pub level_error_arcsec: [f64; 2],
    /// NEES of the attitude: `φᵀ P_φφ⁻¹ φ` with the true φ (χ² with 3 degrees of freedom
    /// when the filter is consistent); null when P is singular.
    pub attitude_nees: Option<f64>,
    /// Measurements accepted by the χ² gate.
    pub measurements_accepted: u32,
    /// Measurements refused by the χ² gate.
    pub measurements_rejected: u32,
}

use rins_core::turntable::angle::wrap_pi;

/// The summary of `nav` now (the end of fine alignment) against `truth`, for a sensor
/// whose true constant drift and bias in s are `drift_s`, `bias_s` (SI).
pub fn summary(
    nav: &Navigator,
    truth: &BodyTruth,
    drift_s: &Vector3<f64>,
    bias_s: &Vector3<f64>,
) -> AlignmentSummary {
    let rep = nav.report();
    let a = rep.attitude_b;
    let t = truth.attitude;
    let row = trace_row(nav, truth);
    let c = rep.counters;
    let scale = |v: [f64; 3], k: f64| v.map(|x| x / k);
    let phi = misalignment_n_rad(&nav.c_bn(), &truth.attitude);
    let nees = nav
        .filter()
        .and_then(|f| f.attitude_covariance().try_inverse())
        .map(|p_inv| (phi.transpose() * p_inv * phi)[(0, 0)]);
    AlignmentSummary {
        heading_error_arcmin: wrap_pi(a.yaw_rad - t.yaw_rad) * RAD_TO_ARCMIN,
        pitch_error_arcsec: wrap_pi(a.pitch_rad - t.pitch_rad) * RAD_TO_ARCSEC,
        roll_error_arcsec: wrap_pi(a.roll_rad - t.roll_rad) * RAD_TO_ARCSEC,
        heading_sigma_arcmin: row.sigma_heading_arcmin,
        drift_estimate_deg_per_h: scale(rep.drift_s_rad_per_s, DEG_PER_H),
        drift_true_deg_per_h: scale((*drift_s).into(), DEG_PER_H),
        bias_estimate_ug: scale(rep.bias_s_m_per_s2, UG),
        bias_true_ug: scale((*bias_s).into(), UG),
        drift_sigma_deg_per_h: scale(rep.sigma_drift_s_rad_per_s.unwrap_or([0.0; 3]), DEG_PER_H),
        bias_sigma_ug: scale(rep.sigma_bias_s_m_per_s2.unwrap_or([0.0; 3]), UG),
        end_s: nav.ins().time_s(),
        level_sigma_arcsec: row.sigma_level_arcsec,
        level_error_arcsec: row.phi_level_arcsec,
        attitude_nees: nees,
        measurements_accepted: c.zero_velocity_accepted + c.position_accepted,
        measurements_rejected: c.zero_velocity_rejected + c.position_rejected,
    }
}

/// `alignment.png`: level and heading error against time (min) with the filter's ±3σ.
pub fn plot(dir: &Path, name: &str, rows: &[AlignRow]) -> Result<(), String> {
    let line = |label: &str, f: &dyn Fn(&AlignRow) -> f64| Series {
        label: label.to_string(),
        points: rows.iter().map(|r| (r.t_s / 60.0, f(r))).collect(),
    };
    let fine: Vec<AlignRow> = rows.iter().copied().filter(|r| r.mode > 0).collect();
    let band = |label: &str, f: &dyn Fn(&AlignRow) -> f64| Series {
        label: label.to_string(),
        points: fine.iter().map(|r| (r.t_s / 60.0, f(r))).collect(),
    };
    let level = Panel {
        y_label: "level φ (arcsec)".into(),
        series: vec![
            line("φ_E", &|r| r.phi_level_arcsec[0]),
            line("φ_N", &|r| r.phi_level_arcsec[1]),
            band("+3σ_E", &|r| 3.0 * r.sigma_level_arcsec[0]),
            band("−3σ_E", &|r| -3.0 * r.sigma_level_arcsec[0]),
        ],
    };
    let heading = Panel {
        y_label: "heading error (arcmin)".into(),
        series: vec![
            line("heading", &|r| r.heading_error_arcmin),
            band("+3σ", &|r| 3.0 * r.sigma_heading_arcmin),
            band("−3σ", &|r| -3.0 * r.sigma_heading_arcmin),
        ],
    };
    // The filter's priors and the coarse transient swamp the scale: a second pair of panels
    // shows fine alignment once the σ's are within 3× of their final values.
    let last = fine.last().copied();
    let settled: Vec<AlignRow> = fine
        .iter()
        .copied()
        .filter(|r| {
            last.is_some_and(|l| {
                r.sigma_heading_arcmin <= 3.0 * l.sigma_heading_arcmin
                    && r.sigma_level_arcsec[0] <= 3.0 * l.sigma_level_arcsec[0]
            })
        })
        .collect();
    let band = |label: &str, f: &dyn Fn(&AlignRow) -> f64| Series {
        label: label.to_string(),
        points: settled.iter().map(|r| (r.t_s / 60.0, f(r))).collect(),
    };
    let level_fine = Panel {
        y_label: "level φ, fine (arcsec)".into(),
        series: vec![
            band("φ_E", &|r| r.phi_level_arcsec[0]),
            band("φ_N", &|r| r.phi_level_arcsec[1]),
            band("+3σ_E", &|r| 3.0 * r.sigma_level_arcsec[0]),
            band("−3σ_E", &|r| -3.0 * r.sigma_level_arcsec[0]),
        ],
    };
    let heading_fine = Panel {
        y_label: "heading, fine (arcmin)".into(),
        series: vec![
            band("heading", &|r| r.heading_error_arcmin),
            band("+3σ", &|r| 3.0 * r.sigma_heading_arcmin),
            band("−3σ", &|r| -3.0 * r.sigma_heading_arcmin),
        ],
    };
    draw_x(
        &dir.join("alignment.png"),
        &format!("{name}: alignment (computed − true, filter ±3σ)"),
        "time (min)",
        &[level, heading, level_fine, heading_fine],
    )
}

/// The navigator in the simulator's loop: it records the trace, the summary at the end of
/// fine alignment, the navigation errors from then on, and gives the position fixes.
pub(crate) struct Aligned {
    /// The navigator.
    pub(crate) nav: Navigator,
    /// The trace (every second until navigation starts, and its first row).
    pub(crate) rows: Vec<AlignRow>,
    /// At the end of fine alignment.
    pub(crate) summary: Option<AlignmentSummary>,
    next_trace_s: f64,
    started: bool,
    drift_true_s: Vector3<f64>,
    bias_true_s: Vector3<f64>,
    /// Fixes: (interval s, σ m), the next fix time and the noise generator.
    fixes: Option<(f64, f64)>,
    next_fix_s: f64,
    rng: rand_chacha::ChaCha8Rng,
}

impl Aligned {
    /// The navigator for scenario `sc` with `[align]` `a`.
    pub(crate) fn new(sc: &Scenario, a: &AlignSetup, cfg: NavigatorConfig) -> Result<Self, String> {
        use rand::SeedableRng;
        let nav = Navigator::new(cfg).map_err(|e| format!("{e:?}"))?;
        Ok(Self {
            nav,
            rows: Vec::new(),
            summary: None,
            next_trace_s: 0.0,
            started: false,
            drift_true_s: sc.errors.gyro.bias,
            bias_true_s: sc.errors.accel.bias,
            fixes: a.fixes,
            next_fix_s: 0.0,
            rng: rand_chacha::ChaCha8Rng::seed_from_u64(sc.file.seed ^ 0xF1C5_F1C5),
        })
    }

    /// One sample through the navigator.
    pub(crate) fn feed(
        &mut self,
        rec: &mut crate::run::Recorder<'_>,
        sample: &rins_core::sensors::ImuSample,
        angle_rad: f64,
        is_last: bool,
    ) {
        self.feed_angles(rec, sample, angle_rad, None, is_last);
    }

    /// [`Self::feed`] on a two-axis table: the inner and the outer encoder angle.
    pub(crate) fn feed_dual(
        &mut self,
        rec: &mut crate::run::Recorder<'_>,
        sample: &rins_core::sensors::ImuSample,
        (inner_rad, outer_rad): (f64, f64),
        is_last: bool,
    ) {
        self.feed_angles(rec, sample, inner_rad, Some(outer_rad), is_last);
    }

    fn feed_angles(
        &mut self,
        rec: &mut crate::run::Recorder<'_>,
        sample: &rins_core::sensors::ImuSample,
        angle_rad: f64,
        outer_rad: Option<f64>,
        is_last: bool,
    ) {
        use rins_core::navigator::NavigatorError;
        let fed = match outer_rad {
            None => self.nav.feed(sample, angle_rad),
            Some(outer) => self.nav.feed_dual(sample, angle_rad, outer),
        };
        let step = match fed {
            Ok(step) => step,
            Err(NavigatorError::Ins(e)) => return rec.refused(&e),
            Err(e) => return rec.refused(&e),
        };
        if !self.started {
            self.started = true;
            rec.first_row(self.nav.ins());
        }
        let t = self.nav.ins().time_s();
        // Only at an update is the state at the loop's clock (a pending sub-sample is up to
        // 10 ms ahead of it: 2′ of roll on a swaying ship).
        if step.nav_updated && step.mode != Mode::Navigate && t >= self.next_trace_s {
            let truth = rec.truth_at(t);
            self.rows.push(trace_row(&self.nav, &truth));
            self.next_trace_s += 1.0;
        }
        if step.transition && step.mode == Mode::Navigate {
            let truth = rec.truth_at(t);
            self.rows.push(trace_row(&self.nav, &truth));
            self.summary = Some(summary(
                &self.nav,
                &truth,
                &self.drift_true_s,
                &self.bias_true_s,
            ));
            rec.track_max = true;
            self.next_fix_s = t + self.fixes.map_or(0.0, |(dt, _)| dt);
        }
        if !step.nav_updated {
            return;
        }
        if let Some(h) = rec.updated(self.nav.ins(), is_last) {
            let _ = self.nav.set_height_reference(h);
        }
        if let (Mode::Navigate, Some((interval_s, sigma_m))) = (step.mode, self.fixes) {
            if t >= self.next_fix_s {
                self.next_fix_s += interval_s;
                self.fix(rec, t, sigma_m);
            }
        }
    }

    /// A position fix: the truth plus white noise of σ `sigma_m` east and north.
    fn fix(&mut self, rec: &mut crate::run::Recorder<'_>, t: f64, sigma_m: f64) {
        use rand_distr::{Distribution, Normal};
        let truth = rec.truth_at(t);
        let n = Normal::new(0.0, sigma_m).unwrap_or_else(|_| Normal::new(0.0, 1.0).unwrap());
        let (de, dn) = (n.sample(&mut self.rng), n.sample(&mut self.rng));
        let r = radii_m(truth.lat_rad.sin());
        let lat = truth.lat_rad + dn / r.meridian_m;
        let lon = truth.lon_rad + de / (r.prime_vertical_m * truth.lat_rad.cos());
        if let Err(e) = self.nav.position_fix(lat, lon, truth.height_m, sigma_m) {
            rec.refused(&e);
        }
    }
}
