//! Covariance prediction against Monte Carlo (issue 14 item 3, docs/physics.md §11 (11.4)):
//! the σ envelopes of position and heading that the core's error model (§10) propagates
//! along the nominal trajectory agree with a 200-run campaign's, at every row time, for no
//! rotation, continuous rotation about z and the optimal axis, with every scale factor and
//! misalignment drawn ((11.5)) about z and the optimal axis, and with the installation error
//! drawn about the optimal axis (about z it was checked once, README: it adds 20 s of CI);
//! and a base's own installation error moves the predicted mean as it moves the run.
#![allow(missing_docs, clippy::unwrap_used)]

use std::path::Path;

use rins_sim::campaign::{self, predict::predict};

/// Runs `base` as a 200-run campaign (σ drift 0.005 °/h, σ bias 30 µg per axis, 4 h, rows
/// every 20 min) and compares its σ's with the prediction.
fn compare(base: &str, seed: u64) {
    compare_with(
        base,
        seed,
        4.0,
        "drift_deg_per_h = [0.005, 0.005, 0.005]\nbias_ug = [30.0, 30.0, 30.0]\n",
    );
}

/// Runs `base` as a 200-run campaign of `duration_h` (rows every 20 min) with the `[sigma]`
/// lines `sigma` and compares its σ's with the prediction.
fn compare_with(base: &str, seed: u64, duration_h: f64, sigma: &str) {
    const RUNS: f64 = 200.0;
    let text = format!(
        "base = \"{base}\"\nduration_h = {duration_h}\nruns = 200\nseed = {seed}\n\
         csv_interval_s = 1200.0\n[sigma]\n{sigma}"
    );
    let c = campaign::parse(&text, "cov.toml", Path::new(".")).unwrap();
    let dir = std::env::temp_dir().join(format!("rins-cov-{}-{base}-{seed}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let j = campaign::run(&c, &dir, None, true).unwrap().merged.unwrap();
    let o = j.points[0].over_time.as_ref().unwrap();
    let pred = predict(&c.points[0].scenario, &c.file.sigma, &o.t_s, 1.0).unwrap();
    assert_eq!(pred.t_s, o.t_s);
    // `campaign run` wrote the same prediction (predicted.json) and merge attached it.
    assert_eq!(j.points[0].predicted.as_ref(), Some(&pred));
    // (11.2): a σ from n Gaussian samples has a standard error σ/√(2(n − 1)), 5.0 % here.
    // Three of them at every time. The times share the same 200 draws, so they are not
    // independent chances to fail; the measured deviations are printed. A prediction that
    // dropped the table's turning (C̄_s^n fixed), a drift in b instead of s, or a sign in F
    // misses by far more than 15 % at some time in at least one of the three cases.
    let se = |s: f64| s / (2.0 * (RUNS - 1.0)).sqrt();
    let mut worst: f64 = 0.0;
    for k in 1..o.t_s.len() {
        for (name, mc, p) in [
            ("dlat", o.dlat_arcmin.sigma[k], pred.sigma_dlat_arcmin[k]),
            ("dlon", o.dlon_arcmin.sigma[k], pred.sigma_dlon_arcmin[k]),
            (
                "heading",
                o.dyaw_arcsec.sigma[k],
                pred.sigma_heading_arcsec[k],
            ),
        ] {
            let z = (mc - p) / se(p);
            worst = worst.max(z.abs());
            eprintln!(
                "{base} t = {:.2} h {name}: Monte Carlo {mc:.5}, predicted {p:.5} ({z:+.2} SE)",
                o.t_s[k] / 3600.0
            );
            assert!(
                z.abs() <= 3.0,
                "{base} t = {} s {name}: {mc} vs {p}",
                o.t_s[k]
            );
        }
    }
    eprintln!("{base}: worst {worst:.2} standard errors");
    // CEP95 at the end: the Monte Carlo's (about the base's own mean error, which the
    // prediction propagates as x) against the Gaussian of the predicted mean and P. A 95 %
    // quantile from 200 samples has a standard error √(p(1 − p)/n)/f(q): 5.1 % of q for a
    // circular error (Rayleigh, q = 2.45σ), 6.7 % for one along a line (|N(0, σ²)|,
    // q = 1.96σ, the elongated ellipse of these cases); three of them: 20 %. Measured:
    // −2.3 %, −12.7 % and +6.7 % (Monte Carlo against the prediction; printed).
    let (mc, p) = (
        *o.dpos_m.cep95.last().unwrap(),
        *pred.cep95_m.last().unwrap(),
    );
    eprintln!(
        "{base}: final CEP95 Monte Carlo {mc:.1} m, predicted {p:.1} m; mean dlat {:.4}′ dlon \
         {:.4}′, predicted mean E {:.1} m N {:.1} m",
        o.dlat_arcmin.mean.last().unwrap(),
        o.dlon_arcmin.mean.last().unwrap(),
        pred.mean_en_m.last().unwrap()[0],
        pred.mean_en_m.last().unwrap()[1]
    );
    assert!((mc - p).abs() <= 0.2 * p, "{base}: CEP95 {mc} vs {p}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn no_rotation_sigmas_match_the_prediction() {
    compare("paper-3.1-no-rotation", 5);
}

#[test]
fn z_axis_rotation_sigmas_match_the_prediction() {
    compare("paper-3.2-z-axis", 6);
}

#[test]
fn optimal_axis_sigmas_match_the_prediction() {
    compare("paper-3.3-optimal-axis", 7);
}

/// The §3 sensors with every scale factor and misalignment drawn (issue 14 item 3): σ 5 ppm
/// and 5″ on the gyros, 100 ppm and 20″ on the accelerometers, no drift or bias spread, 2 h
/// about z and about the optimal axis. These are the terms the paper's closed form and the
/// 15-state model leave out; at 5 °/s the z gyro's scale factor alone turns the heading by
/// σ_K·θ̇·t = 648″ in 2 h, and the misalignments tie the table's rate into the level axes. A
/// prediction without them predicts nothing for these campaigns (σ 0), one that took ω in b
/// instead of s, or dropped the table's rate θ̇U from ω_is^s, misses the heading by far
/// more than 3 standard errors.
const MATRIX_SIGMAS: &str = "drift_deg_per_h = [0.0, 0.0, 0.0]\nbias_ug = [0.0, 0.0, 0.0]\n\
    gyro_scale_factor_ppm = [5.0, 5.0, 5.0]\n\
    gyro_misalignment_arcsec = [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]\n\
    accel_scale_factor_ppm = [100.0, 100.0, 100.0]\n\
    accel_misalignment_arcsec = [20.0, 20.0, 20.0, 20.0, 20.0, 20.0]\n";

#[test]
fn scale_factor_and_misalignment_sigmas_match_the_prediction_about_z() {
    compare_with("paper-3.2-z-axis", 11, 2.0, MATRIX_SIGMAS);
}

#[test]
fn scale_factor_and_misalignment_sigmas_match_the_prediction_about_the_optimal_axis() {
    compare_with("paper-3.3-optimal-axis", 12, 2.0, MATRIX_SIGMAS);
}

/// The installation error drawn (σ 30″ about each axis of s, nothing else): the whole triad
/// rotated on the table, so both sensors see `−[δ×]` at once (matrix_terms). Its level
/// components start Schuler oscillations of R·δ ≈ 0.9 km and its azimuth one turns the
/// heading; a prediction that drew it into one sensor only, or missed the table's rate in
/// ω_is^s, misses by more than 3 standard errors.
const INSTALLATION_SIGMAS: &str = "drift_deg_per_h = [0.0, 0.0, 0.0]\nbias_ug = [0.0, 0.0, 0.0]\n\
    installation_arcsec = [30.0, 30.0, 30.0]\n";

#[test]
fn installation_sigmas_match_the_prediction_about_the_optimal_axis() {
    compare_with("paper-3.3-optimal-axis", 13, 2.0, INSTALLATION_SIGMAS);
}

#[test]
fn a_bases_own_installation_error_moves_the_predicted_mean() {
    // A base with a fixed installation error (20, −30, 40)″ and the paper's drift and bias,
    // nothing drawn: the one run's position error against the predicted mean, every 20 min
    // over 2 h. The mean is the linear response (11.5) to −[δ×] in both triads plus the
    // drift's and bias's; second order in δ is |δ| ≈ 2.6e-4 of it (measured: 0.37 m of
    // 1,961 m at most, 1.9e-4). Bound: 0.2 % of the largest error over the run plus 1 m
    // (4.9 m). Without the installation in the mean the prediction is off by the whole
    // Schuler swing (~2 km); with its sign flipped, by twice that.
    let dir = std::env::temp_dir().join(format!("rins-cov-install-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = rins_sim::scenario::builtin::source("paper-3.3-optimal-axis").unwrap();
    let base = format!("{base}\n[imu]\ninstallation_arcsec = [20.0, -30.0, 40.0]\n");
    std::fs::write(dir.join("installed.toml"), base).unwrap();
    let text = "base = \"installed.toml\"\nduration_h = 2.0\nruns = 1\nseed = 3\n\
                csv_interval_s = 1200.0\n[sigma]\ndrift_deg_per_h = [0.0, 0.0, 0.0]\n\
                bias_ug = [0.0, 0.0, 0.0]\n";
    let c = campaign::parse(text, "install.toml", &dir).unwrap();
    let out = dir.join("out");
    let j = campaign::run(&c, &out, None, true).unwrap().merged.unwrap();
    let o = j.points[0].over_time.as_ref().unwrap();
    let sc = &c.points[0].scenario;
    let pred = predict(sc, &c.file.sigma, &o.t_s, 1.0).unwrap();
    let lat = sc.trajectory.at(0.0).lat_rad;
    let r = rins_core::earth::radii_m(lat.sin());
    let arcmin = core::f64::consts::PI / (180.0 * 60.0);
    let run: Vec<[f64; 2]> = (0..o.t_s.len())
        .map(|k| {
            [
                o.dlon_arcmin.mean[k] * arcmin * r.prime_vertical_m * lat.cos(),
                o.dlat_arcmin.mean[k] * arcmin * r.meridian_m,
            ]
        })
        .collect();
    let largest = run.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    for (k, (mc, p)) in run.iter().zip(&pred.mean_en_m).enumerate() {
        let miss = ((mc[0] - p[0]).powi(2) + (mc[1] - p[1]).powi(2)).sqrt();
        eprintln!(
            "t = {:.2} h: run E {:.1} N {:.1} m, predicted E {:.1} N {:.1} m, miss {miss:.2} m",
            o.t_s[k] / 3600.0,
            mc[0],
            mc[1],
            p[0],
            p[1]
        );
        assert!(
            miss <= 0.002 * largest + 1.0,
            "t = {} s: {mc:?} vs {p:?}",
            o.t_s[k]
        );
    }
    assert!(
        largest > 100.0,
        "the installation error moved nothing: {largest} m"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_budget_ranks_axes_as_a_monte_carlo_sweep_does() {
    // `design-axis --budget`: random drifts of σ 0.005 °/h on each axis leave (U·ε)U
    // unmodulated whatever U, so the paper's axis (perpendicular to the base's ε) is no longer
    // best. The covariance ranking of three axes over 6 h must be the ranking of a 60-run
    // Monte Carlo sweep, and each Monte-Carlo CEP95 within 35 % of its prediction (a 95 %
    // quantile from 60 runs has a standard error of 9–12 %, (11.2)'s analogue; three of
    // them). The predictions are 25 % and 8.5 % apart; the runs draw the same sensors at
    // every point (common random numbers), so the Monte Carlo's differences between points
    // are paired and far less noisy than each point's CEP95.
    // Measured: z 4,590 / 4,637 m, tilted 5,723 / 6,153 m, x 6,212 / 7,189 m (predicted /
    // Monte Carlo). Over 72 h the order turns: x first (README, `design-axis --budget`).
    let text = "base = \"paper-3.3-optimal-axis\"\nduration_h = 6.0\nruns = 60\nseed = 21\n\
                csv_interval_s = 3600.0\n[sigma]\ndrift_deg_per_h = [0.005, 0.005, 0.005]\n\
                bias_ug = [0.0, 0.0, 0.0]\n[grid]\naxis = [[0.0, 0.0, 1.0], \
                [-0.7071067811865476, 0.0, 0.7071067811865476], [1.0, 0.0, 0.0]]\n";
    let c = campaign::parse(text, "budget.toml", Path::new(".")).unwrap();
    let b = campaign::budget::budget(&c, 1.0).unwrap();
    let dir = std::env::temp_dir().join(format!("rins-budget-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let j = campaign::run(&c, &dir, None, true).unwrap().merged.unwrap();
    let mut mc: Vec<(&str, f64)> = j
        .points
        .iter()
        .map(|p| (p.label.as_str(), p.final_.dpos_m.cep95))
        .collect();
    mc.sort_by(|a, b| a.1.total_cmp(&b.1));
    for (k, p) in b.points.iter().enumerate() {
        let m = j
            .points
            .iter()
            .find(|q| q.label == p.label)
            .unwrap()
            .final_
            .dpos_m
            .cep95;
        eprintln!(
            "rank {}: {} predicted CEP95 {:.1} m, Monte Carlo {:.1} m (Monte Carlo rank {})",
            p.rank,
            p.label,
            p.cep95_m,
            m,
            mc.iter().position(|(l, _)| *l == p.label).unwrap() + 1
        );
        assert_eq!(mc[k].0, p.label, "rank {}", k + 1);
        assert!(
            (m - p.cep95_m).abs() <= 0.35 * p.cep95_m,
            "{}: {m} vs {}",
            p.label,
            p.cep95_m
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
