//! Indexing whose moves cancel (docs/physics.md §6.6), in a whole 72 h run: a north gyro
//! drift of 0.005 °/h with the table indexing about z, at 10 °/s, 10 °/s², 60 s dwells.
//!
//! With the cycle average zero, what is left is the attitude error accumulated inside one
//! cycle, at most ε·T/2 for a cycle of T; as a tilt or heading offset it drives the Schuler
//! and Earth-rate oscillations, bounded by 2R·(ε·T/2) = R·ε·T (86 m for T = 560 s). Today's
//! `four-position` keeps ~7 % of the drift across U and its longitude error grows without
//! bound (1.7 km at 72 h, three times its first day's), which the same bounds refuse.
#![allow(missing_docs, clippy::unwrap_used)]

use rayon::prelude::*;
use rins_core::turntable::Profile;
use rins_sim::run::run;
use rins_sim::scenario::parse;

const BASE: &str = include_str!("../../host-sim/scenarios/paper-3.3-optimal-axis.toml");

fn scenario(scheme: &str) -> String {
    BASE.replace(
        "drift_deg_per_h = [0.005, 0.005, 0.005]",
        "drift_deg_per_h = [0.0, 0.005, 0.0]",
    )
    .replace("bias_ug = [50.0, 50.0, 50.0]", "bias_ug = [0.0, 0.0, 0.0]")
    .replace(
        "axis = [-0.7071067811865476, 0.0, 0.7071067811865476]",
        "axis = [0.0, 0.0, 1.0]",
    )
    .replace(
        "scheme = \"continuous\"\nrate_deg_per_s = 5.0",
        &format!(
            "scheme = \"{scheme}\"\nrate_deg_per_s = 10.0\naccel_deg_per_s2 = 10.0\ndwell_s = 60.0"
        ),
    )
}

#[test]
fn indexing_whose_moves_cancel_has_no_secular_error() {
    let eps = 0.005f64.to_radians() / 3600.0;
    let results: Vec<(String, f64, f64, f64, f64)> = [
        "four-position-reversing",
        "eight-position-reversing",
        "four-position",
    ]
    .par_iter()
    .map(|name| {
        let sc = parse(&scenario(name), "schemes.toml").unwrap();
        let cycle_s = Profile::new(&sc.table.schedule).cycle_s();
        let o = run(&sc, &mut |_, _| {}).unwrap();
        let day = |lo: f64, hi: f64| {
            o.rows
                .iter()
                .filter(|r| (lo..hi).contains(&r.t_s))
                .fold(0.0f64, |m, r| m.max(r.dlon_arcmin.abs()))
        };
        let (first, last) = (day(0.0, 86_400.0), day(172_800.0, 1e9));
        println!(
            "{name}: cycle {cycle_s:.0} s, max δp {:.2} m, max |δλ| first day {first:.4}′, last day {last:.4}′",
            o.summary.max_abs.dpos_m
        );
        (name.to_string(), cycle_s, o.summary.max_abs.dpos_m, first, last)
    })
    .collect();
    for (name, cycle_s, max_m, first, last) in results {
        let bound_m = 6.378e6 * eps * cycle_s;
        let bounded = max_m <= bound_m && last <= 1.2 * first;
        if name == "four-position" {
            assert!(
                !bounded,
                "{name}: the bounds must refuse a scheme that leaves drift"
            );
        } else {
            assert!(max_m <= bound_m, "{name}: {max_m} m > R·ε·T = {bound_m} m");
            // No growth: the last day's longitude error within 20 % of the first's.
            assert!(last <= 1.2 * first, "{name}: {first}′ then {last}′");
        }
    }
}
