//! The simulator end to end (issue 4): zero-error floors over 72 h, the paper's §3 against
//! the first-order predictions, determinism.
#![allow(missing_docs, clippy::unwrap_used)]

use rayon::prelude::*;
use rins_sim::paper::predicted_dlon_rate;
use rins_sim::run::{run, RunOutput};
use rins_sim::scenario::{self, Scenario};

fn go(sc: &Scenario) -> RunOutput {
    run(sc, &mut |_, _| {}).unwrap()
}

fn builtin(name: &str) -> Scenario {
    scenario::load(name).unwrap()
}

/// Largest horizontal velocity error (m/s) and body attitude error (arcsec, the largest of
/// pitch, roll and yaw) over the rows of errors.csv (one per `csv_interval_s`, 60 s; the
/// summary keeps only position maxima).
fn max_velocity_attitude(o: &RunOutput) -> (f64, f64) {
    o.rows.iter().fold((0.0f64, 0.0f64), |(v, a), r| {
        (
            v.max(r.dve_m_per_s.hypot(r.dvn_m_per_s)),
            a.max(r.dpitch_arcsec.abs())
                .max(r.droll_arcsec.abs())
                .max(r.dyaw_arcsec.abs()),
        )
    })
}

#[test]
fn zero_error_floors_over_72_hours() {
    // Issue bounds: static < 0.05 m, tilted continuous 5 °/s < 1 m, reversing 1 °/s about z
    // < 0.05 m, moored ship < 10 m. Measured: 0 and 0 for static and reversing (position
    // steps below one ulp of latitude), 2.2e-4 m for the tilted spin, and 0.09 m for the ship
    // (its rolling makes real coning and sculling at 100 Hz).
    // The second bound of each is the sensitive one: ten times the measured value or 1 mm,
    // which the docs/physics.md §4 trap (metres) or a table-angle rounding drift (29 m, found
    // and fixed in SimTable) would break.
    //
    // A position of exactly 0 cannot fail its bound, so velocity (horizontal) and body
    // attitude (largest of pitch, roll, yaw) are bounded too, over the errors.csv rows (one a
    // minute). Measured (m/s; arcsec): static 9.4e-17; 1.9e-16 (rounding), reversing
    // 7.2e-9; 4.0e-6, tilted 2.6e-8; 5.3e-6, ship 1.58e-6; 7.2e-4 (the same within 2 %
    // whether the truth is evaluated at four Gauss nodes a sample, at three nodes, or at the
    // ends with its slopes). Bounds about 3× measured
    // (the runs are deterministic; the margin is for rounding changes in the mechanisation,
    // which move these floors far less); for the static case, whose floor is a few ulps,
    // the static_run bounds 1e-12 m/s and 1e-9″ (README "Error floors").
    let cases = [
        ("zero-error-static", 0.05, 1e-3, 1e-12, 1e-9),
        ("zero-error-tilted", 1.0, 1e-3, 8e-8, 1.6e-5),
        ("zero-error-reversing", 0.05, 1e-3, 2e-8, 1.2e-5),
        ("zero-error-ship-moored", 10.0, 1.0, 5e-6, 2.5e-3),
    ];
    cases
        .par_iter()
        .for_each(|(name, issue, tight, dv_bound, att_bound)| {
            let o = go(&builtin(name));
            let m = o.summary.max_abs.dpos_m;
            let (dv, att) = max_velocity_attitude(&o);
            println!("{name}, 72 h: max δp {m:e} m, δv {dv:e} m/s, attitude {att:e}″");
            assert_eq!(o.rows.len(), 72 * 60 + 1, "{name}: one row a minute");
            assert!(dv < *dv_bound, "{name}: velocity {dv} m/s");
            assert!(att < *att_bound, "{name}: attitude {att}″");
            assert_eq!(o.summary.samples, 72 * 3600 * 100);
            assert!(m < *issue && m < *tight, "{name}: {m} m");
            assert_eq!(o.summary.counters.refused_samples, 0);
            assert!(
                o.summary.counters.table_faults.is_empty(),
                "{:?}",
                o.summary.counters
            );
        });
}

#[test]
fn paper_cases_follow_the_first_order_prediction() {
    // docs/physics.md §7: δλ(72 h) ≈ (ε̄ⁿ·[0, cos L, sin L])·t. Issue bound 2 %; measured within
    // 0.3 % for every case with a secular term (the rest is the bounded Schuler and 24 h
    // response, which nearly vanishes after three sidereal days).
    let with_trend = [
        "paper-3.1-no-rotation",
        "paper-3.2-z-axis",
        "paper-3.4-sf-no-rotation",
        "paper-3.4-sf-continuous",
        "paper-3.4-sf-reversing",
    ];
    let optimal = ["paper-3.3-optimal-axis", "paper-3.3-unequal-drifts"];
    let all: Vec<&str> = with_trend.iter().chain(&optimal).copied().collect();
    let results: Vec<(String, f64, f64)> = all
        .par_iter()
        .map(|name| {
            let sc = builtin(name);
            let pred = predicted_dlon_rate(&sc) * sc.duration_s * rins_sim::errors::RAD_TO_ARCMIN;
            (name.to_string(), go(&sc).summary.final_.dlon_arcmin, pred)
        })
        .collect();
    let no_rotation = results[0].1;
    for (name, ours, pred) in &results {
        println!("{name}: final δλ {ours:.4}′, first order {pred:.4}′");
        if with_trend.contains(&name.as_str()) {
            assert!(
                (ours - pred).abs() < 0.02 * pred.abs(),
                "{name}: {ours} vs {pred}"
            );
        } else {
            // No constant drift survives: both the prediction and the run stay below 1 % of
            // the unmodulated case (measured 0.002′ and 0.044′ against 30.5′).
            assert!(
                pred.abs() < 1e-6 && ours.abs() < 0.01 * no_rotation,
                "{name}: {ours}"
            );
        }
    }
    // Reversing removes the rate term: the continuous case is 150× the reversing one.
    let get = |n: &str| results.iter().find(|r| r.0 == n).unwrap().1;
    assert!(get("paper-3.4-sf-continuous") > 100.0 * get("paper-3.4-sf-reversing"));
}

#[test]
fn same_scenario_and_seed_give_the_same_bits() {
    // Every stochastic term switched on, one hour; the summary (wall time aside) and the CSV
    // must be byte-identical, and a different seed must change them.
    let src = include_str!("../../host-sim/scenarios/ship-moored.toml")
        .replace("duration_h = 72.0", "duration_h = 1.0")
        .replace(
            "scale_factor_ppm = [0.0, 0.0, 0.0]\n",
            "scale_factor_ppm = [3.0, -2.0, 1.0]\nmisalignment_arcsec = [2.0, -1.0, 3.0, 1.5, -2.5, 0.5]\narw_deg_per_sqrt_h = [0.001, 0.001, 0.001]\nbias_instability_deg_per_h = [0.002, 0.002, 0.002]\nbias_correlation_s = 300.0\nrate_random_walk_deg_per_h_per_sqrt_h = [0.0005, 0.0005, 0.0005]\nquantisation_arcsec = 0.05\n",
        )
        .replace(
            "bias_ug = [50.0, 50.0, 50.0]\n",
            "bias_ug = [50.0, 50.0, 50.0]\nvrw_ug_per_sqrt_hz = [10.0, 10.0, 10.0]\nbias_instability_ug = [5.0, 5.0, 5.0]\nbias_correlation_s = 600.0\nquantisation_m_per_s = 1e-5\nlever_arm_m = [0.05, 0.02, 0.0]\n",
        )
        .replace("[table]\n", "[table]\nencoder_bits = 22\nencoder_error_arcsec = 2.0\n");
    // Each replacement must have hit its template text, or the noise it claims is not on.
    for key in [
        "misalignment_arcsec = [2.0",
        "arw_deg_per_sqrt_h",
        "bias_instability_ug",
        "lever_arm_m",
        "encoder_bits = 22",
    ] {
        assert!(src.contains(key), "{key} was not switched on");
    }
    let sc = scenario::parse(&src, "noisy.toml").unwrap();
    let bytes = |o: &RunOutput| {
        let mut s = o.summary.clone();
        s.wall_s = 0.0;
        (
            serde_json::to_string(&s).unwrap(),
            rins_sim::output::csv(&o.rows),
        )
    };
    let (a, b) = (bytes(&go(&sc)), bytes(&go(&sc)));
    assert_eq!(a, b);
    let other = scenario::parse(&src.replace("seed = 1", "seed = 2"), "noisy.toml").unwrap();
    assert_ne!(a, bytes(&go(&other)));
}

#[test]
fn zero_error_ship_under_way_exercises_coriolis_and_transport_rate() {
    // 5 m/s due north for 6 h (108 km, 1° of latitude) while rolling, with four-position
    // indexing and perfect sensors. The truth's f^n contains (2ω_ie + ω_en)×v ≈ 7e-4 m/s²
    // here; a wrong sign or frame in the mechanisation's Coriolis or transport-rate terms
    // would cost kilometres. Measured 0.67 mm; bound 1 cm.
    let src = include_str!("../../host-sim/scenarios/ship-under-way.toml")
        .replace("duration_h = 72.0", "duration_h = 6.0")
        .replace(
            "drift_deg_per_h = [0.005, 0.005, 0.005]",
            "drift_deg_per_h = [0.0, 0.0, 0.0]",
        )
        .replace("bias_ug = [50.0, 50.0, 50.0]", "bias_ug = [0.0, 0.0, 0.0]");
    let o = go(&scenario::parse(&src, "under-way.toml").unwrap());
    let m = o.summary.max_abs.dpos_m;
    println!("ship under way, zero errors, 6 h: max δp {m:e} m");
    assert!(m < 0.01, "{m} m");
    assert!(o.summary.counters.table_faults.is_empty());
}
