//! The command line: bad input exits 2 with a message naming file, line and key; a failed
//! run leaves no summary; the listing commands work.
#![allow(missing_docs, clippy::unwrap_used)]

use std::process::Command;

fn rins_sim(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_rins-sim"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("rins-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn bad_scenarios_exit_2_naming_file_line_and_key() {
    let dir = tmp("bad");
    let good = include_str!("../scenarios/paper-3.3-optimal-axis.toml");
    let cases = [
        (
            "unknown",
            good.replace("seed = 1", "seed = 1\ncolour = \"red\""),
            "colour",
        ),
        ("type", good.replace("seed = 1", "seed = \"one\""), "seed"),
        (
            "range",
            good.replace("lat_deg = 39.9461", "lat_deg = 91.0"),
            "site.lat_deg",
        ),
        (
            "axis",
            good.replace("0.7071067811865476]", "0.8]"),
            "table.axis",
        ),
        ("syntax", good.replace("[table]", "[table"), "table"),
    ];
    for (name, text, key) in cases {
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, &text).unwrap();
        let out = dir.join(name);
        let (code, _, err) = rins_sim(&[
            "--quiet",
            "run",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{name}: {err}");
        let file = path.to_str().unwrap();
        assert!(err.starts_with(&format!("error: {file}:")), "{name}: {err}");
        assert!(err.contains(&format!("key `{key}`")), "{name}: {err}");
        assert!(
            !out.join("summary.json").exists(),
            "{name}: summary written"
        );
    }
    let (code, _, err) = rins_sim(&["run", "no-such-scenario", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.starts_with("error: no-such-scenario: no such file or built-in scenario (built-ins: paper-3.1-no-rotation"),
        "{err}"
    );
    // A near miss: the nearest built-in suggested, no `:0: key` noise.
    let (code, _, err) = rins_sim(&["run", "zero-error-tiltd", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert_eq!(
        err.trim(),
        "error: zero-error-tiltd: no such file or built-in scenario; did you mean `zero-error-tilted`?"
    );
    // `static`: the flag named, through Display.
    let (code, _, err) = rins_sim(&["static", "--axis", "1,1,1", "--hours", "0.01"]);
    assert_eq!(code, 2);
    assert!(
        err.starts_with("error: --axis must be a unit vector"),
        "{err}"
    );
}

#[test]
fn a_short_run_writes_every_output() {
    let dir = tmp("run");
    let src = include_str!("../scenarios/paper-3.2-z-axis.toml")
        .replace("duration_h = 72.0", "duration_h = 0.1");
    let path = dir.join("short.toml");
    std::fs::write(&path, src).unwrap();
    let out = dir.join("out");
    let (code, stdout, err) = rins_sim(&[
        "--quiet",
        "run",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("paper-3.2-z-axis"), "{stdout}");
    for f in [
        "summary.json",
        "errors.csv",
        "position.png",
        "attitude.png",
        "velocity.png",
        "table.png",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for k in ["name", "duration_s", "imu_rate_hz", "steps", "wall_s"] {
        assert!(summary.get(k).is_some(), "{k}");
    }
    for k in ["dlat_arcmin", "dlon_arcmin", "dpos_m"] {
        assert!(
            summary["final"][k].is_f64() && summary["max_abs"][k].is_f64(),
            "{k}"
        );
    }
    let csv = std::fs::read_to_string(out.join("errors.csv")).unwrap();
    assert!(csv.starts_with("t_s,dlat_arcmin,dlon_arcmin,dpos_m,"));
    // 6 minutes at one row per 60 s: the start, six rows.
    assert_eq!(csv.lines().count(), 1 + 7, "{csv}");
}

#[test]
fn listing_and_design_commands() {
    let (code, out, _) = rins_sim(&["scenarios", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v
        .as_array()
        .unwrap()
        .iter()
        .any(|s| s["name"] == "ship-moored"));
    // A built-in as TOML: the file it was made from, and it parses back to itself.
    let (code, out, _) = rins_sim(&["scenarios", "--show", "ship-moored"]);
    assert_eq!(code, 0);
    assert_eq!(out, include_str!("../scenarios/ship-moored.toml"));
    let (code, _, err) = rins_sim(&["scenarios", "--show", "ship-mored"]);
    assert_eq!(code, 2);
    assert!(err.contains("did you mean `ship-moored`"), "{err}");
    let (code, out, _) = rins_sim(&[
        "design-axis",
        "--drift-deg-per-h",
        "0.003,0.004,0.005",
        "--bias-ug",
        "50,-20,35",
        "--json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["kind"], "unique");
    let cont = &v["residuals"][1];
    assert_eq!(cont["scheme"], "continuous");
    let left: f64 = cont["drift_deg_per_h"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap().abs())
        .sum();
    assert!(left < 1e-15, "{cont}");
    let (code, out, _) = rins_sim(&[
        "design-axis",
        "--drift-deg-per-h",
        "0.005,0.005,0.005",
        "--bias-ug",
        "50,50,50",
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("family"), "{out}");
    // Computation noise is not printed as values (it was `-2.37e-19`).
    assert!(!out.contains("e-19") && !out.contains("+0.00e0"), "{out}");
    // About a given axis: continuous rotation about x leaves exactly the x components
    // (U·ε)U and (U·∇)U, docs/physics.md §6.4.
    let (code, out, _) = rins_sim(&[
        "design-axis",
        "--drift-deg-per-h",
        "0.005,0.005,0.005",
        "--bias-ug",
        "50,50,50",
        "--axis",
        "1,0,0",
        "--scale-factor-ppm",
        "5,5,5",
        "--json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let about_x = v["residuals"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["scheme"] == "continuous about --axis")
        .unwrap();
    let d: Vec<f64> = about_x["drift_deg_per_h"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(
        (d[0] - 0.005).abs() < 1e-15 && d[1] == 0.0 && d[2] == 0.0,
        "{about_x}"
    );
    let b: Vec<f64> = about_x["bias_ug"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(
        (b[0] - 50.0).abs() < 1e-12 && b[1] == 0.0 && b[2] == 0.0,
        "{about_x}"
    );
    assert!(v["residuals"]
        .as_array()
        .unwrap()
        .iter()
        .any(|r| r["scheme"] == "four-position about z"));
    // Continuous rotation about z at 5 °/s: the period is 72 s and the perpendicular drift
    // |ε⊥| = 0.005·√2 °/h swings the attitude by ∫ε⊥·(cos, sin)(θ̇t) dt, at most 2|ε⊥|/θ̇
    // (0.162″); the midpoint rule with 20 000 steps is far inside 1 %.
    let cz = v["residuals"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["scheme"] == "continuous about z")
        .unwrap();
    let w = 5f64.to_radians();
    let eps_perp = 0.005f64.to_radians() / 3600.0 * 2f64.sqrt();
    let expect = 2.0 * eps_perp / w * 180.0 / std::f64::consts::PI * 3600.0;
    let got = cz["peak_attitude_arcsec"].as_f64().unwrap();
    assert!((got / expect - 1.0).abs() < 0.01, "{got}″ vs {expect}″");
    assert!(
        (cz["period_s"].as_f64().unwrap() - 72.0).abs() < 1e-9,
        "{cz}"
    );
    let none = &v["residuals"][0];
    assert!(
        none["period_s"].is_null() && none["peak_attitude_arcsec"] == 0.0,
        "{none}"
    );
    // Two axes (docs/physics.md §6.7): inner z, outer x; nothing left in any direction,
    // where every single axis about z keeps the z components whole. Period at 5 °/s and
    // 5 °/s²: 16 × (60 s + 180°/θ̇ + θ̇/a) = 16 × 97 s.
    let find = |name: &str| {
        v["residuals"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["scheme"] == name)
            .unwrap_or_else(|| panic!("no {name}"))
            .clone()
    };
    let dz = find("dual-16-position about z");
    assert_eq!(dz["outer_axis"], serde_json::json!([1.0, 0.0, 0.0]), "{dz}");
    for key in ["drift_deg_per_h", "bias_ug", "scale_factor_drift_deg_per_h"] {
        assert_eq!(dz[key], serde_json::json!([0.0, 0.0, 0.0]), "{key}: {dz}");
    }
    assert!(
        (dz["period_s"].as_f64().unwrap() - 1552.0).abs() < 1e-9,
        "{dz}"
    );
    assert!(dz["peak_attitude_arcsec"].as_f64().unwrap() > 0.0, "{dz}");
    // The scale factor's column is not zero by default: continuous rotation keeps k·θ̇ on z.
    let cont_z = find("continuous about z");
    assert!(
        cont_z["scale_factor_drift_deg_per_h"][2].as_f64().unwrap() > 0.0,
        "{cont_z}"
    );
    let single = find("eight-position-reversing about z");
    assert!((single["drift_deg_per_h"][2].as_f64().unwrap() - 0.005).abs() < 1e-15);
    let dx = find("dual-16-position about --axis");
    let o: Vec<f64> = dx["outer_axis"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(
        o[0].abs() < 1e-12 && (o[1].hypot(o[2]) - 1.0).abs() < 1e-12,
        "{dx}"
    );
    assert!(find("continuous")["outer_axis"].is_null());
    let (code, _, err) = rins_sim(&[
        "design-axis",
        "--drift-deg-per-h",
        "0.005,0.005,0.005",
        "--bias-ug",
        "50,50,50",
        "--axis",
        "1,1,1",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--axis must be a unit vector"), "{err}");
    let (code, _, err) = rins_sim(&[
        "design-axis",
        "--drift-deg-per-h",
        "1,2",
        "--bias-ug",
        "1,1,1",
    ]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn out_of_range_hours_exit_2() {
    for args in [
        ["static", "--hours", "nan"],
        ["static", "--hours", "1e12"],
        ["paper", "--hours", "0"],
    ] {
        let mut a: Vec<&str> = args.to_vec();
        if a[0] == "paper" {
            a.extend(["--out", "/tmp/rins-cli-never"]);
        }
        let (code, _, err) = rins_sim(&a);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("--hours"), "{err}");
    }
}

#[test]
fn telemetry_with_no_frame_that_decodes_exits_3_and_writes_nothing() {
    let dir = tmp("telemetry-junk");
    for (name, bytes) in [
        ("empty.bin", Vec::new()),
        (
            "junk.bin",
            (0u8..=255).cycle().take(4096).collect::<Vec<u8>>(),
        ),
    ] {
        let input = dir.join(name);
        std::fs::write(&input, &bytes).unwrap();
        let out = dir.join(format!("out-{name}"));
        let (code, _, err) = rins_sim(&[
            "--quiet",
            "telemetry",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 3, "{name}: {err}");
        assert!(err.contains("no telemetry frame decodes"), "{name}: {err}");
        assert!(!out.join("errors.csv").exists(), "{name}");
    }
}

/// Implausible values: refused past the loop's sensor ranges (every sample would be
/// refused), warned far beyond a navigation-grade rotary INS, with file, line and key.
#[test]
fn implausible_values_are_warned_or_refused() {
    let dir = tmp("implausible");
    let good = include_str!("../scenarios/paper-3.3-optimal-axis.toml")
        .replace("duration_h = 72.0", "duration_h = 0.01");
    let write = |name: &str, text: String| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let out = dir.join("out");
    let refused = write(
        "refused.toml",
        good.replace(
            "drift_deg_per_h = [0.005, 0.005, 0.005]",
            "drift_deg_per_h = [2e6, 0.0, 0.0]",
        ),
    );
    let (code, _, err) = rins_sim(&["run", &refused, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("key `gyro.drift_deg_per_h`") && err.contains("gyro range"),
        "{err}"
    );
    let fast = write(
        "fast.toml",
        good.replace("rate_deg_per_s = 5.0", "rate_deg_per_s = 1000.0"),
    );
    let (code, _, err) = rins_sim(&["run", &fast, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("key `table.rate_deg_per_s`"), "{err}");
    let warned = write(
        "warned.toml",
        good.replace(
            "drift_deg_per_h = [0.005, 0.005, 0.005]",
            "drift_deg_per_h = [1000.0, 0.0, 0.0]",
        ),
    );
    let (code, _, err) = rins_sim(&["--quiet", "run", &warned, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.starts_with(&format!("warning: {warned}:"))
            && err.contains("key `gyro.drift_deg_per_h`: 1000 °/h"),
        "{err}"
    );
    // A plausible scenario says nothing.
    let quiet = write("good.toml", good.clone());
    let (code, _, err) = rins_sim(&["--quiet", "run", &quiet, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0);
    assert!(!err.contains("warning"), "{err}");
}
