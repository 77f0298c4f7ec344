//! Bad scenario files: each class names the file, line and key (issue 4 §5).
#![allow(missing_docs, clippy::unwrap_used)]

use rins_sim::scenario::{builtin, parse, ScenarioError};

const GOOD: &str = include_str!("../scenarios/paper-3.3-optimal-axis.toml");

fn line_of(src: &str, needle: &str) -> usize {
    src.lines().position(|l| l.contains(needle)).unwrap() + 1
}

fn bad(src: &str) -> ScenarioError {
    match parse(src, "bad.toml") {
        Err(e) => e,
        Ok(_) => panic!("accepted:\n{src}"),
    }
}

#[test]
fn every_builtin_parses() {
    for name in builtin::names() {
        let src = builtin::source(name).unwrap();
        let s = parse(src, name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.file.name, name);
    }
}

#[test]
fn unknown_key_is_named_with_its_line() {
    let src = GOOD.replace(
        "rate_deg_per_s = 5.0",
        "rate_deg_per_s = 5.0\nrate_dps = 3.0",
    );
    let e = bad(&src);
    assert_eq!(e.file, "bad.toml");
    assert_eq!(e.line, line_of(&src, "rate_dps"));
    assert_eq!(e.key, "table.rate_dps");
    assert!(e.message.contains("unknown field"), "{e}");
    assert!(e
        .to_string()
        .starts_with(&format!("bad.toml:{}: key `table.rate_dps`", e.line)));
}

#[test]
fn wrong_type_is_named_with_its_line() {
    let src = GOOD.replace("duration_h = 72.0", "duration_h = \"three days\"");
    let e = bad(&src);
    assert_eq!(
        (e.line, e.key.as_str()),
        (line_of(&src, "duration_h"), "duration_h")
    );
    assert!(e.message.contains("invalid type"), "{e}");
    let src = GOOD.replace("lat_deg = 39.9461", "lat_deg = [39.9461]");
    let e = bad(&src);
    assert_eq!(
        (e.line, e.key.as_str()),
        (line_of(&src, "lat_deg"), "site.lat_deg")
    );
}

#[test]
fn malformed_toml_is_located() {
    let src = GOOD.replace("seed = 1", "seed = = 1");
    let e = bad(&src);
    assert_eq!(e.line, line_of(&src, "seed = = 1"));
    assert_eq!(e.key, "seed");
}

#[test]
fn missing_key_is_named() {
    let src = GOOD.replace("samples_per_update = 2\n", "");
    let e = bad(&src);
    assert_eq!(e.key, "samples_per_update");
    assert!(e.message.contains("missing field"), "{e}");
    let src = GOOD.replace("vertical = \"hold\"\n", "");
    assert_eq!(bad(&src).key, "nav.vertical");
}

#[test]
fn out_of_range_values_are_named_with_their_line() {
    for (from, to, key, needle) in [
        (
            "lat_deg = 39.9461",
            "lat_deg = 95.0",
            "site.lat_deg",
            "lat_deg",
        ),
        (
            "duration_h = 72.0",
            "duration_h = -1.0",
            "duration_h",
            "duration_h",
        ),
        (
            "samples_per_update = 2",
            "samples_per_update = 9",
            "samples_per_update",
            "samples_per_update",
        ),
        (
            "imu_rate_hz = 100.0",
            "imu_rate_hz = 0.0",
            "imu_rate_hz",
            "imu_rate_hz",
        ),
        (
            "rate_deg_per_s = 5.0",
            "rate_deg_per_s = 0.0",
            "table.rate_deg_per_s",
            "rate_deg_per_s",
        ),
        (
            "rate_deg_per_s = 5.0",
            "rate_deg_per_s = nan",
            "table.rate_deg_per_s",
            "rate_deg_per_s",
        ),
    ] {
        let src = GOOD.replace(from, to);
        let e = bad(&src);
        assert_eq!(e.key, key, "{e}");
        assert_eq!(e.line, line_of(&src, needle), "{e}");
    }
}

#[test]
fn axes_off_unit_length_are_refused_and_near_unit_ones_normalised() {
    let src = GOOD.replace(
        "axis = [-0.7071067811865476, 0.0, 0.7071067811865476]",
        "axis = [-0.7, 0.0, 0.7]",
    );
    let e = bad(&src);
    assert_eq!(e.key, "table.axis");
    assert_eq!(e.line, line_of(&src, "axis = "));
    assert!(e.message.contains("unit vector"), "{e}");
    let src = GOOD.replace(
        "axis = [-0.7071067811865476, 0.0, 0.7071067811865476]",
        "axis = [-0.7071070, 0.0, 0.7071070]",
    );
    let s = parse(&src, "near.toml").unwrap();
    assert!((s.table.schedule.axis_b().norm() - 1.0).abs() < 1e-15);
}

#[test]
fn table_faults_and_motion_amplitudes_are_validated() {
    // Found in review: these were accepted and the run reported a perfect 0 m.
    for (extra, needle) in [
        (
            "\n[[table.faults]]\nkind = \"runaway\"\nat_s = 10.0\nrate_deg_per_s = inf\n",
            "rate_deg_per_s",
        ),
        (
            "\n[[table.faults]]\nkind = \"encoder-jump\"\nat_s = 10.0\nby_deg = inf\n",
            "by_deg",
        ),
        ("\n[[table.faults]]\nkind = \"stall\"\nat_s = nan\n", "at_s"),
    ] {
        let e = bad(&format!("{GOOD}{extra}"));
        assert_eq!(e.key, "table.faults", "{e}");
        assert!(e.message.contains(needle), "{e}");
    }
    let ship = include_str!("../scenarios/ship-moored.toml")
        .replace("yaw = [1.5, 13.0]", "yaw = [1e300, 2.0]");
    let e = bad(&ship);
    assert_eq!(e.key, "trajectory.yaw", "{e}");
    assert_eq!(e.line, line_of(&ship, "yaw = [1e300"));
}
