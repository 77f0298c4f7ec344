//! Alignment and the filter through the whole simulated loop (docs/physics.md §9–§10): the
//! INS is never told its attitude. Each claim is checked against the closed forms of §9.
#![allow(missing_docs, clippy::unwrap_used)]

use nalgebra::Vector3;
use rayon::prelude::*;
use rins_core::attitude::{dcm_from_euler, Euler};
use rins_core::earth::WGS84_OMEGA_IE_RAD_PER_S;
use rins_sim::alignment::AlignmentSummary;
use rins_sim::run::{run, RunOutput};
use rins_sim::scenario::{builtin, parse};

const DEG: f64 = core::f64::consts::PI / 180.0;
const RAD_TO_ARCMIN: f64 = 60.0 / DEG;
const RAD_TO_ARCSEC: f64 = 3600.0 / DEG;
const UG: f64 = 9.80665e-6;
const DEG_PER_H: f64 = DEG / 3600.0;
const G: f64 = 9.8;

fn go(src: &str) -> RunOutput {
    run(&parse(src, "align.toml").unwrap(), &mut |_, _| {}).unwrap()
}

fn builtin_src(name: &str) -> String {
    builtin::source(name).unwrap().to_string()
}

fn aligned(o: &RunOutput) -> &AlignmentSummary {
    o.summary.alignment.as_ref().unwrap_or_else(|| {
        panic!(
            "{}: never left alignment: {:?}",
            o.summary.name, o.summary.counters
        )
    })
}

/// The classical, unobservable limits of a non-rotating IMU on a static base (§9):
/// `φ_E = −∇_N/g`, `φ_N = ∇_E/g`, `φ_U = φ_N tanL − ε_E/(ω_ie cosL)`, with ε and ∇ (in s =
/// b, table at rest at angle 0) turned into n by the true attitude. Returns
/// (φ_E ″, φ_N ″, heading error = −φ_U ′).
fn classical_limit(
    att: Euler,
    lat_deg: f64,
    drift_deg_per_h: f64,
    bias_ug: f64,
) -> (f64, f64, f64) {
    let c_bn = dcm_from_euler(&att);
    let eps_n = c_bn * Vector3::repeat(drift_deg_per_h * DEG_PER_H);
    let bias_n = c_bn * Vector3::repeat(bias_ug * UG);
    let lat = lat_deg * DEG;
    let phi_e = -bias_n.y / G;
    let phi_n = bias_n.x / G;
    let phi_u = phi_n * lat.tan() - eps_n.x / (WGS84_OMEGA_IE_RAD_PER_S * lat.cos());
    (
        phi_e * RAD_TO_ARCSEC,
        phi_n * RAD_TO_ARCSEC,
        -phi_u * RAD_TO_ARCMIN,
    )
}

fn within(got: f64, want: f64, rel: f64) -> bool {
    (got - want).abs() <= rel * want.abs()
}

#[test]
fn a_static_base_without_rotation_ends_at_the_unobservable_limit() {
    // The case: level body at yaw 0, 0.005 °/h and 50 µg on each axis, 2 min coarse
    // + 15 min fine. The INS starts from a guessed heading 120° off. Closed form: level
    // 10.3″, heading +1.35′ (yaw error = −φ_U).
    let src = builtin_src("align-static")
        .replace("pitch_deg = 1.0", "pitch_deg = 0.0")
        .replace("roll_deg = -2.0", "roll_deg = 0.0")
        .replace("yaw_deg = 37.0", "yaw_deg = 0.0")
        + "yaw_guess_deg = -120.0\n";
    let level = Euler::default();
    let (pe, pn, h) = classical_limit(level, 39.9461, 0.005, 50.0);
    let o = go(&src);
    let a = aligned(&o);
    println!(
        "level φ ({:.2}″, {:.2}″) vs ({pe:.2}″, {pn:.2}″); heading {:.3}′ vs {h:.3}′, σ {:.3}′",
        a.level_error_arcsec[0],
        a.level_error_arcsec[1],
        a.heading_error_arcmin,
        a.heading_sigma_arcmin
    );
    assert!(
        (h - 1.347).abs() < 0.01 && (pn - 10.31).abs() < 0.05,
        "closed form {h} {pn}"
    );
    // 15 %: the bound; the filter also estimates ε and ∇ and splits the same total
    // between them by its priors (measured within 0.3 % in heading, 2.5 % in level).
    assert!(within(a.heading_error_arcmin, h, 0.15), "{a:?}");
    assert!(within(a.level_error_arcsec[0], pe, 0.15), "{a:?}");
    assert!(within(a.level_error_arcsec[1], pn, 0.15), "{a:?}");
    // Honest σ: the error is unobservable, so the filter must not claim to have beaten it.
    assert!(
        a.heading_sigma_arcmin >= a.heading_error_arcmin.abs(),
        "{a:?}"
    );
    assert!(
        a.level_sigma_arcsec[0] >= 0.5 * a.level_error_arcsec[0].abs(),
        "{a:?}"
    );
    assert_eq!(a.measurements_rejected, 0);
    // The summary's time is the end of fine alignment.
    assert!((a.end_s - 1020.0).abs() < 0.02, "{}", a.end_s);
}

#[test]
fn a_tilted_body_at_another_heading_matches_the_general_closed_form() {
    // The built-in: pitch 1°, roll −2°, yaw 37°, the INS guessing yaw 0. The same limits with
    // ε and ∇ turned into n by the attitude (the heading limit is then only 0.25′).
    let o = go(&builtin_src("align-static"));
    let a = aligned(&o);
    let att = Euler {
        pitch_rad: 1.0 * DEG,
        roll_rad: -2.0 * DEG,
        yaw_rad: 37.0 * DEG,
    };
    let (pe, pn, h) = classical_limit(att, 39.9461, 0.005, 50.0);
    println!(
        "level φ ({:.2}″, {:.2}″) vs ({pe:.2}″, {pn:.2}″); heading {:.4}′ vs {h:.4}′",
        a.level_error_arcsec[0], a.level_error_arcsec[1], a.heading_error_arcmin
    );
    // 15 % of each; the small φ_N (1.9″) gets 0.5″ (5 % of the 10″ level scale) instead.
    assert!(within(a.heading_error_arcmin, h, 0.15), "{a:?}");
    assert!(within(a.level_error_arcsec[0], pe, 0.15), "{a:?}");
    assert!((a.level_error_arcsec[1] - pn).abs() < 0.5, "{a:?}");
}

#[test]
fn turning_the_table_during_alignment_beats_the_limit_and_calibrates() {
    // The heading limit of a non-rotating IMU for this attitude, ε_E/(ω_ie cosL) with ε in n.
    let att = Euler {
        pitch_rad: 1.0 * DEG,
        roll_rad: -2.0 * DEG,
        yaw_rad: 37.0 * DEG,
    };
    let eps_n = dcm_from_euler(&att) * Vector3::repeat(0.005 * DEG_PER_H);
    let lat = 39.9461 * DEG;
    let limit = (eps_n.x / (WGS84_OMEGA_IE_RAD_PER_S * lat.cos())).abs() * RAD_TO_ARCMIN;
    // At yaw 0 the limit is the 1.35′; the stricter of the two is used.
    let limit = limit.min(1.347);
    let runs: Vec<(String, RunOutput)> = ["align-static-continuous", "align-static-four-position"]
        .par_iter()
        .map(|n| (n.to_string(), go(&builtin_src(n))))
        .collect();
    for (name, o) in &runs {
        let a = aligned(o);
        println!(
            "{name}: heading {:.4}′ (limit {limit:.3}′), σ {:.4}′; ε̂ {:?} °/h, ∇̂ {:?} µg",
            a.heading_error_arcmin,
            a.heading_sigma_arcmin,
            a.drift_estimate_deg_per_h,
            a.bias_estimate_ug
        );
        // At least 10× below the non-rotating limit (measured 170× and 1000×).
        assert!(a.heading_error_arcmin.abs() < limit / 10.0, "{name}: {a:?}");
        // And the σ says so honestly: within 3σ.
        assert!(
            a.heading_error_arcmin.abs() <= 3.0 * a.heading_sigma_arcmin,
            "{name}: {a:?}"
        );
    }
    // Four-position indexing (60 s dwells) separates drift and bias across the axis (x, y of
    // s): both within 20 % (measured 1.2 % and 0.01 %). Continuous constant-rate rotation
    // cannot separate the drift from the bias across the axis — the drift's tilt enters
    // δv̇ exactly like a bias −(g/θ̇)ε — so only its bias estimate is asserted: ∇ − (g/θ̇)·ε
    // rotated, within 1 µg of 50 µg here (the drift term is 0.23 µg at 6 °/s).
    let four = aligned(&runs[1].1);
    for i in 0..2 {
        assert!(
            within(four.drift_estimate_deg_per_h[i], 0.005, 0.2),
            "{four:?}"
        );
        assert!(within(four.bias_estimate_ug[i], 50.0, 0.2), "{four:?}");
    }
    let cont = aligned(&runs[0].1);
    for i in 0..2 {
        assert!((cont.bias_estimate_ug[i] - 50.0).abs() < 1.0, "{cont:?}");
    }
}

#[test]
fn two_axes_during_alignment_calibrate_the_vertical_bias_too() {
    // `align-dual-16-position`: the 16-position sequence (inner z, outer x) during a 30 min
    // fine alignment, drift (0.003, 0.004, 0.005) °/h and 50 µg on every axis, the attitude
    // not told. Against one axis indexing about z (`align-static-four-position`, the same
    // spans): about z the vertical accelerometer's bias never leaves the vertical, where only
    // the held height's coupling sees it, weakly; the second axis turns it into the
    // horizontal, where the zero-velocity updates see it as a tilt.
    let runs: Vec<RunOutput> = ["align-dual-16-position", "align-static-four-position"]
        .par_iter()
        .map(|n| go(&builtin_src(n)))
        .collect();
    let (two, one) = (aligned(&runs[0]), aligned(&runs[1]));
    println!("two axes: {two:?}\none axis: {one:?}");
    // No refusals; the run navigates on after alignment (1 h in all).
    assert_eq!(runs[0].summary.counters.refused_samples, 0);
    assert!((two.end_s - 1920.0).abs() < 1.0, "{}", two.end_s);
    // Every component of ε and ∇ within 20 % (the bound of the single-axis claims above;
    // measured within 0.1 %: the data are noise-free) and inside 3σ of the filter's own P.
    for i in 0..3 {
        let (d, b) = (two.drift_true_deg_per_h[i], two.bias_true_ug[i]);
        assert!(within(two.drift_estimate_deg_per_h[i], d, 0.2), "{two:?}");
        assert!(within(two.bias_estimate_ug[i], b, 0.2), "{two:?}");
        assert!((two.drift_estimate_deg_per_h[i] - d).abs() <= 3.0 * two.drift_sigma_deg_per_h[i]);
        assert!((two.bias_estimate_ug[i] - b).abs() <= 3.0 * two.bias_sigma_ug[i]);
    }
    // The vertical bias: one axis barely resolves it (σ above half the 100 µg prior,
    // measured 66.5 µg, the estimate 27 µg, 46 % off), two axes do (σ below 1 µg, measured
    // 0.29 µg).
    assert!(one.bias_sigma_ug[2] > 50.0, "{one:?}");
    assert!(!within(one.bias_estimate_ug[2], 50.0, 0.2), "{one:?}");
    assert!(two.bias_sigma_ug[2] < 1.0, "{two:?}");
    // Heading: ≥ 10× below the non-rotating limit ε_E/(ω_ie cosL) for this attitude and
    // drift, within 3σ, and the σ below the single axis's (measured 0.0010′ against 0.0100′).
    let att = Euler {
        pitch_rad: 1.0 * DEG,
        roll_rad: -2.0 * DEG,
        yaw_rad: 37.0 * DEG,
    };
    let eps_n = dcm_from_euler(&att) * Vector3::new(0.003, 0.004, 0.005) * DEG_PER_H;
    let limit = (eps_n.x / (WGS84_OMEGA_IE_RAD_PER_S * (39.9461 * DEG).cos())).abs();
    println!("heading limit {:.3}′", limit * RAD_TO_ARCMIN);
    // 0.029′: x and y drifts nearly cancel in the east at yaw 37°; still 4000× the error.
    assert!(limit * RAD_TO_ARCMIN > 0.02, "not a comparison with zero");
    assert!(
        two.heading_error_arcmin.abs() < 0.1 * limit * RAD_TO_ARCMIN,
        "{two:?}"
    );
    assert!(two.heading_error_arcmin.abs() <= 3.0 * two.heading_sigma_arcmin);
    assert!(two.heading_sigma_arcmin < one.heading_sigma_arcmin);
}

/// Wilson–Hilferty: the `z`-quantile of χ² with `k` degrees of freedom.
fn chi2_quantile(k: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + z * a.sqrt()).powi(3)
}

#[test]
fn the_filter_sigma_is_honest_over_two_hundred_seeds() {
    // ARW 0.001 °/√h and VRW 10 µg/√Hz, and each seed's constant drift and bias drawn from the
    // filter's own priors (σ 0.005 °/h, 50 µg per axis), so that truth and model agree. The
    // attitude NEES φᵀP⁻¹φ at the end of fine alignment, averaged over n runs, must lie in
    // the 95 % band of χ²(3n)/n. Static base with the table at rest (the unobservable split
    // is then the priors' honesty), with four-position indexing (the calibration's) and on
    // two axes (every component calibrated). 200 seeds: over the first 50 alone the
    // two-axis mean was 2.40, inside that smaller test's wider band [2.36, 3.72] by a hair.
    const N: u64 = 200;
    let draw = |seed: u64, k: u64| {
        // A small deterministic normal generator (Box–Muller on a splitmix64 stream), so the
        // test needs no RNG crate of its own.
        let mut x =
            seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (k.wrapping_mul(0xBF58_476D_1CE4_E5B9));
        let mut next = || {
            x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let (u1, u2) = (next().max(1e-300), next());
        (-2.0 * u1.ln()).sqrt() * (2.0 * core::f64::consts::PI * u2).cos()
    };
    // Each line of `src` that starts with `key` replaced by `line`.
    let set = |src: String, key: &str, line: &str| -> String {
        src.lines()
            .map(|l| if l.starts_with(key) { line } else { l })
            .collect::<Vec<_>>()
            .join("\n")
            + "\n"
    };
    for name in [
        "align-static",
        "align-static-four-position",
        "align-dual-16-position",
    ] {
        let nees: Vec<f64> = (1..=N)
            .into_par_iter()
            .map(|seed| {
                let d: Vec<f64> = (0..3).map(|k| 0.005 * draw(seed, k)).collect();
                let b: Vec<f64> = (3..6).map(|k| 50.0 * draw(seed, k)).collect();
                let src = set(builtin_src(name), "seed =", &format!("seed = {seed}"));
                let src = set(
                    src,
                    "drift_deg_per_h =",
                    &format!("drift_deg_per_h = {d:?}\narw_deg_per_sqrt_h = [0.001, 0.001, 0.001]"),
                );
                let src = set(
                    src,
                    "bias_ug =",
                    &format!("bias_ug = {b:?}\nvrw_ug_per_sqrt_hz = [10.0, 10.0, 10.0]"),
                ) + "drift_sigma_deg_per_h = 0.005\nbias_sigma_ug = 50.0\n";
                let o = go(&src);
                aligned(&o).attitude_nees.unwrap()
            })
            .collect();
        let k = 3.0 * N as f64;
        let (lo, hi) = (
            chi2_quantile(k, -1.96) / N as f64,
            chi2_quantile(k, 1.96) / N as f64,
        );
        let mean = nees.iter().sum::<f64>() / N as f64;
        println!(
            "{name}: mean attitude NEES over {N} seeds {mean:.3}, 95 % band [{lo:.3}, {hi:.3}]"
        );
        assert!(
            (lo..=hi).contains(&mean),
            "{name}: NEES {mean} outside [{lo}, {hi}]: {nees:?}"
        );
    }
}

#[test]
fn a_moored_ship_aligns_where_the_static_method_refuses() {
    // The static method refuses the swaying base at the end of each coarse span (the rate
    // RMS is far above 20·ω_ie) and never leaves coarse alignment.
    let refused =
        go(&builtin_src("align-moored").replace("base = \"moored\"", "base = \"static\""));
    assert!(refused.summary.alignment.is_none());
    let c = &refused.summary.counters;
    assert!(
        c.refused_by_kind
            .iter()
            .any(|(k, n)| k == "Align" && *n >= 1),
        "{c:?}"
    );
    assert!(
        c.last_error.as_deref().unwrap_or("").contains("NotStatic"),
        "{c:?}"
    );
    // The inertial-frame method converges, and fine alignment on the quay position ends
    // within 2× of the static base's heading error for the same sensor and attitude (the
    // unobservable 1.35′ at yaw 0; measured −0.45′).
    let o = go(&builtin_src("align-moored"));
    let a = aligned(&o);
    let (_, _, h_static) = classical_limit(Euler::default(), 39.9461, 0.005, 50.0);
    println!(
        "moored: heading {:.3}′ (static base {h_static:.3}′), level ({:.1}″, {:.1}″), σ {:.3}′",
        a.heading_error_arcmin,
        a.level_error_arcsec[0],
        a.level_error_arcsec[1],
        a.heading_sigma_arcmin
    );
    assert!(
        a.heading_error_arcmin.abs() <= 2.0 * h_static.abs(),
        "{a:?}"
    );
    // The level is what a moored base gets: the sway (±0.6 m at 11 s) is the quay-position
    // measurement's error and it is not white; measured 15″ and 14″ against the static
    // base's 10″. Bound 3× the static base's level (30″).
    assert!(a.level_error_arcsec.iter().all(|x| x.abs() < 31.0), "{a:?}");
}

#[test]
fn thirty_minutes_of_alignment_then_seventy_two_hours_of_navigation() {
    // The paper's §3.3 optimal axis: from a perfect start the position error stays within
    // 10.4 m over 72 h (max). Aligned for 30 min with the table turning about that axis the
    // INS is not only as good: it has calibrated the accelerometer bias (and part of the
    // drift), so its 72 h error is smaller (measured 1.93 m against 10.37 m).
    let (aligned_run, perfect) = rayon::join(
        || go(&builtin_src("align-optimal-axis-72h")),
        || go(&builtin_src("paper-3.3-optimal-axis")),
    );
    let a = aligned(&aligned_run);
    let (m_al, m_pf) = (
        aligned_run.summary.max_abs.dpos_m,
        perfect.summary.max_abs.dpos_m,
    );
    println!(
        "aligned: heading {:.4}′, ∇̂ {:?} µg; 72 h max δp {m_al:.2} m against {m_pf:.2} m from a perfect start",
        a.heading_error_arcmin, a.bias_estimate_ug
    );
    assert!(a.heading_error_arcmin.abs() < 0.01, "{a:?}");
    for b in a.bias_estimate_ug {
        assert!((b - 50.0).abs() < 2.0, "{a:?}");
    }
    assert!(m_al < m_pf, "aligned {m_al} m, perfect start {m_pf} m");
    // The navigation hours are the same length as the perfect-start run's.
    assert!((aligned_run.summary.duration_s - perfect.summary.duration_s - 1800.0).abs() < 1e-6);
}

#[test]
fn a_bad_align_section_names_its_file_line_and_key() {
    let src = builtin_src("align-static").replace("coarse_s = 120.0", "coarse_s = 1.0");
    let e = parse(&src, "bad.toml").unwrap_err();
    let line = src.lines().position(|l| l.starts_with("coarse_s")).unwrap() + 1;
    assert_eq!(
        (e.file.as_str(), e.line, e.key.as_str()),
        ("bad.toml", line, "align.coarse_s")
    );
    let src =
        builtin_src("paper-3.1-no-rotation").replace("[nav]\n", "[nav]\naiding = \"position\"\n");
    let e = parse(&src, "bad.toml").unwrap_err();
    assert_eq!(e.key, "nav.aiding", "{e:?}");
    // Alignment must fit in the run (duration_h is the whole run, alignment included).
    let src = builtin_src("align-static").replace("duration_h = 0.5", "duration_h = 0.2");
    assert_eq!(parse(&src, "bad.toml").unwrap_err().key, "align.fine_s");
}
