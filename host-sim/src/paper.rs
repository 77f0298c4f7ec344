//! `rins-sim paper`: every experiment of the paper's §3, run in parallel, compared with the
//! numbers the paper states and with the first-order prediction of docs/physics.md §7.
//!
//! Prediction: the longitude error grows at the component of the cycle-averaged n-frame
//! drift along the Earth's spin axis, `δλ(t) ≈ (ε̄^n·[0, cos L, sin L])·t`, where
//! `ε̄^n = C_b^n·(⟨C_s^b⟩ε + ⟨θ̇C_s^b⟩M·U + ⟨C_s^b M C_b^s⟩ω_ie^b)` (M = δK + E, scale factor and
//! misalignment): the constant drift that survives modulation, the gyro error matrix on the
//! table rate, and on the Earth rate. The first two come from the core's `modulation::Residuals`, the third
//! from a 4096-point average over one cycle of the profile.

use std::fmt::Write as _;
use std::path::Path;
use std::sync::Mutex;

use nalgebra::Vector3;
use rayon::prelude::*;
use rins_core::attitude::rodrigues;
use rins_core::earth::{omega_ie_n, radii_m};
use rins_core::modulation::{Residuals, SensorErrors};
use rins_core::turntable::{Profile, ProfileGenerator};
use serde::Serialize;

use crate::errors::RAD_TO_ARCMIN;
use crate::plot::{draw_mixed, Panel, Series, PREDICTION_SUFFIX};
use crate::run::{run, Row, Summary};
use crate::scenario::{self, Scenario};

/// What the paper states for a case (None: no number given).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PaperClaim {
    /// Section.
    pub section: &'static str,
    /// Latitude error bound or value (arcmin).
    pub dlat_arcmin: Option<f64>,
    /// Longitude error at 72 h (arcmin).
    pub dlon_arcmin: Option<f64>,
    /// Position error (m).
    pub dpos_m: Option<f64>,
    /// The paper's words.
    pub words: &'static str,
}

/// The cases, in the paper's order.
pub const CASES: &[(&str, PaperClaim)] = &[
    (
        "paper-3.1-no-rotation",
        PaperClaim {
            section: "3.1",
            dlat_arcmin: Some(3.0),
            dlon_arcmin: Some(27.0),
            dpos_m: Some(40_000.0),
            words: "latitude within 3', longitude 27' at 72 h, position up to 40 km",
        },
    ),
    (
        "paper-3.2-z-axis",
        PaperClaim {
            section: "3.2",
            dlat_arcmin: Some(1.2),
            dlon_arcmin: Some(6.0),
            dpos_m: Some(14_000.0),
            words: "1.2' latitude, 6' longitude, 14 km",
        },
    ),
    (
        "paper-3.3-optimal-axis",
        PaperClaim {
            section: "3.3",
            dlat_arcmin: None,
            dlon_arcmin: None,
            dpos_m: None,
            words: "much better than 3.1 and 3.2 (no numbers)",
        },
    ),
    (
        "paper-3.3-unequal-drifts",
        PaperClaim {
            section: "3.3",
            dlat_arcmin: None,
            dlon_arcmin: None,
            dpos_m: None,
            words: "the m = 0 axis for drifts (0.003, 0.004, 0.005) deg/h (no numbers)",
        },
    ),
    (
        "paper-3.4-sf-no-rotation",
        PaperClaim {
            section: "3.4",
            dlat_arcmin: Some(0.003),
            dlon_arcmin: Some(0.4),
            dpos_m: Some(900.0),
            words: "scale factor 5 ppm alone: 0.003', 0.4', 900 m",
        },
    ),
    (
        "paper-3.4-sf-continuous",
        PaperClaim {
            section: "3.4",
            dlat_arcmin: None,
            dlon_arcmin: None,
            dpos_m: None,
            words: "continuous rotation makes the scale-factor error grow",
        },
    ),
    (
        "paper-3.4-sf-reversing",
        PaperClaim {
            section: "3.4",
            dlat_arcmin: None,
            dlon_arcmin: None,
            dpos_m: None,
            words: "reversing rotation at 1 deg/s reduces it",
        },
    ),
];

/// One case's line of the comparison.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseReport {
    /// Scenario name.
    pub name: String,
    /// The paper's statement.
    pub paper: PaperClaim,
    /// Our run.
    pub ours: Summary,
    /// Largest |δL| over the run (arcmin).
    pub max_dlat_arcmin: f64,
    /// First-order longitude error at the end (arcmin).
    pub predicted_dlon_arcmin: f64,
    /// First-order secular drift along the spin axis (deg/h).
    pub predicted_spin_axis_drift_deg_per_h: f64,
    /// (ours − predicted)/|predicted| of the final longitude, when the prediction is not ~0.
    pub dlon_vs_prediction: Option<f64>,
    /// Why the numbers differ, in one line.
    pub explanation: String,
}

/// The first-order secular longitude rate (rad/s) of a scenario (module doc).
pub fn predicted_dlon_rate(sc: &Scenario) -> f64 {
    let g = &sc.errors.gyro;
    // The whole gyro error matrix M (scale factor and misalignment) acts on the Earth rate.
    let dk = g.matrix;
    let res = Residuals::of(
        &sc.table.schedule,
        &SensorErrors {
            drift_s: g.bias,
            bias_s: sc.errors.accel.bias,
            gyro_matrix_s: g.matrix,
        },
    );
    let (s, c) = sc.lat_rad.sin_cos();
    let c_bn = rins_core::attitude::dcm_from_euler(&sc.trajectory.at(0.0).attitude);
    let w_ie_b = c_bn.transpose() * omega_ie_n(s, c);
    // ⟨C_s^b·M·C_b^s⟩·ω_ie^b over one cycle, 4096 points.
    let p = Profile::new(&sc.table.schedule);
    let n = 4096;
    let mut gen = ProfileGenerator::new(p.clone(), p.cycle_s() / f64::from(n));
    while gen.time_s() < p.prologue_s() {
        gen.next_setpoint();
    }
    let u = sc.table.schedule.axis_b();
    let mut earth = Vector3::zeros();
    for _ in 0..n {
        let c_sb = rodrigues(&u, gen.next_setpoint().angle_rad);
        earth += c_sb * (dk * (c_sb.transpose() * w_ie_b));
    }
    earth /= f64::from(n);
    let eps_n = c_bn * (res.drift_b + res.rate_drift_b + earth);
    eps_n.dot(&Vector3::new(0.0, c, s))
}

fn explain(name: &str, r: &CaseReport, sc: &Scenario) -> String {
    let ours = r.ours.final_.dlon_arcmin;
    let pred = r.predicted_dlon_arcmin;
    let (s, c) = sc.lat_rad.sin_cos();
    let km_per_arcmin = radii_m(s).prime_vertical_m * c / RAD_TO_ARCMIN / 1000.0;
    match name {
        "paper-3.1-no-rotation" => format!(
            "Unmodulated drift: the secular term is (eps_N cosL + eps_U sinL)·t = 0.005·(cosL + sinL) deg/h = {:.5} deg/h, i.e. {pred:.1}' at 72 h; the paper's 27' is {:.0} % lower than that first-order value; ours {ours:.1}'.",
            r.predicted_spin_axis_drift_deg_per_h,
            100.0 * (1.0 - 27.0 / pred)
        ),
        "paper-3.2-z-axis" => format!(
            "A z axis leaves the whole z drift: 0.005·sinL deg/h = {:.5} deg/h, {pred:.1}' at 72 h ({:.1} km of longitude); the paper's 6' is not consistent with its own 14 km (6' is {:.1} km here) nor with physics: physics wins, ours {ours:.1}'.",
            r.predicted_spin_axis_drift_deg_per_h,
            pred.abs() * km_per_arcmin,
            6.0 * km_per_arcmin
        ),
        "paper-3.3-optimal-axis" | "paper-3.3-unequal-drifts" => format!(
            "U is perpendicular to the drift, so no constant drift survives: predicted {pred:.3}', ours {ours:.3}' (bounded Schuler and Earth-rate terms remain); the paper gives no number."
        ),
        "paper-3.4-sf-no-rotation" => format!(
            "Scale factor on the Earth rate only: k·omega_ie·t = {pred:.3}' at 72 h; the paper's 0.4' is the same order; ours {ours:.3}'."
        ),
        "paper-3.4-sf-continuous" => format!(
            "The table rate reaches the gyro: U(U^T dK U)·rate = 5e-6 · 1 deg/s = 0.018 deg/h along z, so {pred:.1}' at 72 h; ours {ours:.1}'. This is the growth the paper describes."
        ),
        "paper-3.4-sf-reversing" => format!(
            "Reversing cancels the rate term over each +/- pair, leaving the Earth-rate term of the no-rotation case: {pred:.3}'; ours {ours:.3}'."
        ),
        _ => String::new(),
    }
}

/// One figure of several cases: latitude and longitude errors (with each case's first-order
/// longitude, dashed), the position error (km above 10 km), and the position error on a log
/// scale, where the modulated cases' metres can be read beside the unmodulated kilometres.
/// `runs`: (name, rows, first-order longitude rate in arcmin/h).
fn group_plot(
    dir: &Path,
    file: &str,
    title: &str,
    runs: &[(String, Vec<Row>, f64)],
) -> Result<(), String> {
    let series = |f: fn(&Row) -> f64| -> Vec<Series> {
        runs.iter()
            .map(|(n, rows, _)| Series {
                label: n.clone(),
                points: rows.iter().map(|r| (r.t_s / 3600.0, f(r))).collect(),
            })
            .collect()
    };
    let mut dlon = series(|r| r.dlon_arcmin);
    for (n, rows, rate) in runs {
        let end_h = rows.last().map_or(0.0, |r| r.t_s / 3600.0);
        dlon.push(Series {
            label: format!("{n}{PREDICTION_SUFFIX}"),
            points: vec![(0.0, 0.0), (end_h, rate * end_h)],
        });
    }
    let km = runs
        .iter()
        .any(|(_, rows, _)| rows.iter().any(|r| r.dpos_m > 1e4));
    let scale = if km { 1e-3 } else { 1.0 };
    let mut dpos = series(|r| r.dpos_m);
    for s in &mut dpos {
        for p in &mut s.points {
            p.1 *= scale;
        }
    }
    let lat = Panel {
        y_label: "latitude error δL (arcmin)".into(),
        series: series(|r| r.dlat_arcmin),
    };
    let lon = Panel {
        y_label: "longitude error δλ (arcmin)".into(),
        series: dlon,
    };
    let pos = Panel {
        y_label: format!("position error δp ({})", if km { "km" } else { "m" }),
        series: dpos,
    };
    let log = Panel {
        y_label: "position error δp (m, log)".into(),
        series: series(|r| r.dpos_m),
    };
    draw_mixed(
        &dir.join(file),
        title,
        &[(&lat, false), (&lon, false), (&pos, false), (&log, true)],
    )
}

/// Runs every case for `hours` into `out`; returns paper.md's text.
pub fn run_paper(out: &Path, hours: f64, quiet: bool) -> Result<String, String> {
    if !(hours.is_finite() && hours > 0.0 && hours <= 1000.0) {
        return Err("--hours must be in (0, 1000]".into());
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let bars = indicatif::MultiProgress::new();
    if quiet {
        bars.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let results: Mutex<Vec<(usize, CaseReport, Vec<Row>)>> = Mutex::new(Vec::new());
    CASES
        .par_iter()
        .enumerate()
        .try_for_each(|(i, (name, claim))| {
            let mut sc = scenario::load(name).map_err(|e| e.to_string())?;
            sc.duration_s = hours * 3600.0;
            sc.file.duration_h = hours;
            let bar = bars.add(indicatif::ProgressBar::new(0));
            bar.set_style(
                indicatif::ProgressStyle::with_template("{msg:28} {wide_bar} {percent:>3}%")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            bar.set_message((*name).to_string());
            let mut progress = |d: u64, t: u64| {
                bar.set_length(t);
                bar.set_position(d);
            };
            let o = run(&sc, &mut progress).map_err(|e| e.to_string())?;
            bar.finish();
            crate::output::write_run(&out.join(name), &o).map_err(|e| format!("{name}: {e}"))?;
            let rate = predicted_dlon_rate(&sc);
            let pred = rate * sc.duration_s * RAD_TO_ARCMIN;
            let ours = o.summary.final_.dlon_arcmin;
            let mut r = CaseReport {
                name: (*name).to_string(),
                paper: *claim,
                max_dlat_arcmin: o.summary.max_abs.dlat_arcmin,
                predicted_dlon_arcmin: pred,
                predicted_spin_axis_drift_deg_per_h: rate.to_degrees() * 3600.0,
                dlon_vs_prediction: (pred.abs() > 0.05).then(|| (ours - pred) / pred.abs()),
                explanation: String::new(),
                ours: o.summary,
            };
            r.explanation = explain(name, &r, &sc);
            results
                .lock()
                .map_err(|e| e.to_string())?
                .push((i, r, o.rows));
            Ok::<(), String>(())
        })?;
    let mut results = results.into_inner().map_err(|e| e.to_string())?;
    results.sort_by_key(|(i, _, _)| *i);
    let pick = |names: &[&str]| -> Vec<(String, Vec<Row>, f64)> {
        results
            .iter()
            .filter(|(_, r, _)| names.contains(&r.name.as_str()))
            .map(|(_, r, rows)| {
                (
                    r.name.clone(),
                    rows.clone(),
                    r.predicted_dlon_arcmin / hours,
                )
            })
            .collect()
    };
    group_plot(
        out,
        "paper-figs-5-16-drift-and-bias.png",
        "§3.1–3.3: no rotation, z axis, optimal axes (drift 0.005 °/h on each axis, or (3, 4, 5) m°/h; bias 50 µg)",
        &pick(&[
            "paper-3.1-no-rotation",
            "paper-3.2-z-axis",
            "paper-3.3-optimal-axis",
            "paper-3.3-unequal-drifts",
        ]),
    )?;
    group_plot(
        out,
        "paper-figs-17-22-scale-factor.png",
        "§3.4: gyro scale factor 5 ppm: no rotation, continuous and reversing at 1 °/s",
        &pick(&[
            "paper-3.4-sf-no-rotation",
            "paper-3.4-sf-continuous",
            "paper-3.4-sf-reversing",
        ]),
    )?;
    let reports: Vec<&CaseReport> = results.iter().map(|(_, r, _)| r).collect();
    let json = serde_json::to_string_pretty(&reports).map_err(|e| e.to_string())?;
    crate::output::write_atomic(&out.join("paper.json"), json.as_bytes())
        .map_err(|e| e.to_string())?;
    let md = markdown(&reports, hours);
    crate::output::write_atomic(&out.join("paper.md"), md.as_bytes()).map_err(|e| e.to_string())?;
    Ok(md)
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_string(), |x| format!("{x}"))
}

fn markdown(reports: &[&CaseReport], hours: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# The paper's §3, reproduced ({hours} h, 100 Hz, lat 39.9461°)\n"
    );
    let _ = writeln!(s, "Errors are computed − true. \"first order\" is docs/physics.md §7: the cycle-averaged drift along the Earth's spin axis, integrated.\n");
    let _ = writeln!(s, "| case | paper | ours: final δλ (′) | first order δλ (′) | ours vs first order | ours: max \\|δL\\| (′) | ours: final / max δp (m) | paper δL / δλ / δp |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for r in reports {
        let _ = writeln!(
            s,
            "| {} (§{}) | {} | {:.3} | {:.3} | {} | {:.3} | {:.0} / {:.0} | {} / {} / {} |",
            r.name,
            r.paper.section,
            r.paper.words,
            r.ours.final_.dlon_arcmin,
            r.predicted_dlon_arcmin,
            r.dlon_vs_prediction
                .map_or_else(|| "(≈ 0)".to_string(), |x| format!("{:+.2} %", 100.0 * x)),
            r.max_dlat_arcmin,
            r.ours.final_.dpos_m,
            r.ours.max_abs.dpos_m,
            opt(r.paper.dlat_arcmin),
            opt(r.paper.dlon_arcmin),
            opt(r.paper.dpos_m),
        );
    }
    let _ = writeln!(s, "\n## Where ours and the paper differ, and why\n");
    for r in reports {
        let _ = writeln!(s, "- **{}**: {}", r.name, r.explanation);
    }
    s
}
