//! Host-in-the-loop (issue 6 §1): the loop the firmware runs (`Ins` + `TableController`)
//! against rins-sim's IMU and servo table, for every preset scheme on both trajectories.
#![allow(missing_docs, clippy::unwrap_used)]

use rayon::prelude::*;
use rins_sim::run::run;
use rins_sim::scenario::parse;

const SCHEMES: &[(&str, &str)] = &[
    ("none", "scheme = \"none\"\nrate_deg_per_s = 0.0\n"),
    ("continuous", "scheme = \"continuous\"\nrate_deg_per_s = 5.0\n"),
    ("reversing", "scheme = \"reversing\"\nrate_deg_per_s = 5.0\n"),
    ("four-position", "scheme = \"four-position\"\nrate_deg_per_s = 10.0\ndwell_s = 120.0\n"),
    ("eight-position", "scheme = \"eight-position\"\nrate_deg_per_s = 10.0\ndwell_s = 60.0\n"),
    (
        "four-position-reversing",
        "scheme = \"four-position-reversing\"\nrate_deg_per_s = 10.0\ndwell_s = 60.0\n",
    ),
    (
        "eight-position-reversing",
        "scheme = \"eight-position-reversing\"\nrate_deg_per_s = 10.0\ndwell_s = 30.0\n",
    ),
    (
        "sequence",
        "scheme = \"sequence\"\nrate_deg_per_s = 6.0\n[[table.sequence]]\ndwell_s = 30.0\n[[table.sequence]]\nrotate_deg = 90.0\n[[table.sequence]]\ndwell_s = 30.0\n[[table.sequence]]\nrotate_deg = -90.0\naccel_deg_per_s2 = 2.0\n",
    ),
];

fn scenario(trajectory: &str, scheme: &str) -> String {
    let base = match trajectory {
        "static" => include_str!("../../host-sim/scenarios/zero-error-tilted.toml"),
        _ => include_str!("../../host-sim/scenarios/zero-error-ship-moored.toml"),
    };
    // Replace the [table] section's scheme lines by this scheme's (the table stays last but
    // one: [nav] follows, so the sequence steps are inserted before it).
    let (head, rest) = base
        .split_once("scheme = \"continuous\"\nrate_deg_per_s = 5.0\n")
        .unwrap();
    format!("{head}{scheme}{rest}").replace("duration_h = 72.0", "duration_h = 1.0")
}

#[test]
fn every_scheme_on_both_trajectories() {
    // Perfect sensors, one hour. Bounds: static 1 cm (the zero-error floor is < 1e-3 m for
    // every scheme: the mechanisation is exact for any table motion to rounding and coning
    // of the servo's per-tick acceleration changes), ship 1 m (its 72 h floor is 0.09 m).
    let cases: Vec<(&str, &str, &str)> = ["static", "ship"]
        .iter()
        .flat_map(|t| SCHEMES.iter().map(move |(n, s)| (*t, *n, *s)))
        .collect();
    cases.par_iter().for_each(|(traj, name, scheme)| {
        let src = scenario(traj, scheme);
        let sc = parse(&src, "hil.toml").unwrap_or_else(|e| panic!("{traj}/{name}: {e}"));
        let o = run(&sc, &mut |_, _| {}).unwrap();
        let c = &o.summary.counters;
        let bound = if *traj == "static" { 0.01 } else { 1.0 };
        println!("{traj}/{name}: max δp {:.2e} m", o.summary.max_abs.dpos_m);
        assert!(c.table_faults.is_empty(), "{traj}/{name}: {c:?}");
        assert_eq!(c.refused_samples, 0, "{traj}/{name}: {c:?}");
        assert_eq!(o.summary.steps, 180_000, "{traj}/{name}");
        assert!(
            o.summary.max_abs.dpos_m < bound,
            "{traj}/{name}: {} m",
            o.summary.max_abs.dpos_m
        );
        // Body attitude from the encoder stays on the truth while the table turns: 0.1″ static
        // (issue 3's bound; measured ≤ 1.2e-6″), 0.01″ on the rolling ship (measured 4e-4″).
        let att = rins_tests::max_body_attitude_arcsec(&o.rows);
        let att_bound = if *traj == "static" { 0.1 } else { 0.01 };
        println!("{traj}/{name}: max body attitude error {att:.2e}″");
        assert!(att < att_bound, "{traj}/{name}: {att}″");
        // The table really turned as scheduled (except `none`).
        let turned = o.rows.iter().any(|r| r.table_angle_deg.abs() > 1.0);
        assert_eq!(turned, *name != "none", "{traj}/{name}");
    });
}

#[test]
fn lever_arm_through_acceleration_phases() {
    // Accelerometers 0.1 m off the axis, reversing at 5 °/s with 5 °/s² ramps: the size
    // effect has its θ̈·U×r term at every reversal (1.7 mm/s per ramp) as well as the
    // centripetal θ̇²·r⊥ one. Compensated from the encoder rate, the hour stays near the
    // zero-error floor; uncompensated the per-ramp velocity steps ring at Schuler. Measured
    // 1.2 mm compensated (the encoder-rate estimate lags half a sample on the θ̈ term) and
    // 0.15 m raw; bounds < 1 cm and > 0.1 m.
    let src = scenario("static", SCHEMES[2].1).replace(
        "bias_ug = [0.0, 0.0, 0.0]\n",
        "bias_ug = [0.0, 0.0, 0.0]\nlever_arm_m = [0.1, 0.05, 0.0]\n",
    );
    let comp = run(&parse(&src, "lever.toml").unwrap(), &mut |_, _| {}).unwrap();
    let raw_src = src.replace(
        "vertical = \"hold\"",
        "vertical = \"hold\"\ncompensate_lever_arm = false",
    );
    let raw = run(&parse(&raw_src, "lever.toml").unwrap(), &mut |_, _| {}).unwrap();
    let (c, r) = (comp.summary.max_abs.dpos_m, raw.summary.max_abs.dpos_m);
    println!("lever arm, reversing 5 °/s, 1 h: {c:.3e} m compensated, {r:.3} m raw");
    assert!(c < 0.01, "compensated {c} m");
    assert!(r > 0.1, "raw {r} m");
}

#[test]
fn the_two_axis_scheme_through_both_servo_loops() {
    // `dual-16-position` with `control_rate_hz`: both gimbals servo-driven by the two-axis
    // controller, the loop fed both encoders, perfect sensors, one hour, the static body
    // (the two-axis table has no ship motion yet). The bounds of the single-axis schemes
    // above: 1 cm (the exact profile's 72 h floor is 7.8e-4 m) and 0.1″ of body attitude.
    let base = include_str!("../../host-sim/scenarios/zero-error-dual-16-position.toml");
    let src = base
        .replace("duration_h = 72.0", "duration_h = 1.0")
        .replacen(
            "dwell_s = 60.0",
            "dwell_s = 60.0\ncontrol_rate_hz = 50.0",
            1,
        );
    assert_ne!(src, base);
    let sc = parse(&src, "hil-dual.toml").unwrap_or_else(|e| panic!("{e}"));
    let o = run(&sc, &mut |_, _| {}).unwrap();
    let c = &o.summary.counters;
    println!("two axes: max δp {:.2e} m", o.summary.max_abs.dpos_m);
    assert!(c.table_faults.is_empty(), "{c:?}");
    assert_eq!(c.refused_samples, 0, "{c:?}");
    assert_eq!(o.summary.steps, 180_000);
    assert!(
        o.summary.max_abs.dpos_m < 0.01,
        "{}",
        o.summary.max_abs.dpos_m
    );
    let att = rins_tests::max_body_attitude_arcsec(&o.rows);
    println!("two axes: max body attitude error {att:.2e}″");
    assert!(att < 0.1, "{att}″");
    // Both gimbals turned: the rows carry the inner angle, the controller both modes.
    assert!(o.rows.iter().any(|r| r.table_angle_deg.abs() > 1.0));
    assert_eq!(
        c.final_table_mode,
        Some(rins_core::turntable::TableMode::Running)
    );
}
