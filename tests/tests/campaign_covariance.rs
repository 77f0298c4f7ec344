//! Covariance prediction against Monte Carlo (issue 14 item 3, docs/physics.md §11 (11.4)):
//! the σ envelopes of position and heading that the core's error model (§10) propagates
//! along the nominal trajectory agree with a 200-run campaign's, at every row time, for no
//! rotation, continuous rotation about z and the optimal axis.
#![allow(missing_docs, clippy::unwrap_used)]

use std::path::Path;

use rins_sim::campaign::{self, predict::predict};

/// Runs `base` as a 200-run campaign (σ drift 0.005 °/h, σ bias 30 µg per axis, 4 h, rows
/// every 20 min) and compares its σ's with the prediction.
fn compare(base: &str, seed: u64) {
    const RUNS: f64 = 200.0;
    let text = format!(
        "base = \"{base}\"\nduration_h = 4.0\nruns = 200\nseed = {seed}\ncsv_interval_s = 1200.0\n\
         [sigma]\ndrift_deg_per_h = [0.005, 0.005, 0.005]\nbias_ug = [30.0, 30.0, 30.0]\n"
    );
    let c = campaign::parse(&text, "cov.toml", Path::new(".")).unwrap();
    let dir = std::env::temp_dir().join(format!("rins-cov-{}-{base}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let j = campaign::run(&c, &dir, None, true).unwrap().merged.unwrap();
    let o = j.points[0].over_time.as_ref().unwrap();
    let pred = predict(&c.points[0].scenario, &c.file.sigma, &o.t_s, 1.0).unwrap();
    assert_eq!(pred.t_s, o.t_s);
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
