//! `rins-sim export` and `rins-sim replay` on the command line: the outputs, refused
//! records named by file and line, exit 2 for a bad header or option file, exit 3 when no
//! record can be fed, and memory that does not grow with the log.
#![allow(missing_docs, clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rins-sim");

fn rins_sim(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(BIN).args(args).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rins-replay-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The zero-error tilted case for `hours`, written into `dir`.
fn scenario(dir: &Path, hours: f64) -> String {
    let src = include_str!("../scenarios/zero-error-tilted.toml")
        .replace("duration_h = 72.0", &format!("duration_h = {hours}"));
    let p = dir.join(format!("tilted-{hours}.toml"));
    std::fs::write(&p, src).unwrap();
    p.display().to_string()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn export_then_replay_writes_every_output() {
    let dir = tmp("outputs");
    let sc = scenario(&dir, 0.1);
    let log = dir.join("a.csv");
    let (code, _, err) = rins_sim(&["export", &sc, "--format", "rins-csv", "--out", s(&log)]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("36000 records"), "{err}");
    let out = dir.join("out");
    let (code, stdout, err) = rins_sim(&["--quiet", "replay", s(&log), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("36000 records"), "{stdout}");
    for f in ["solution.csv", "solution.png", "summary.json"] {
        assert!(out.join(f).exists(), "{f}");
    }
    // No truth, no errors.
    assert!(!out.join("errors.csv").exists());
    let j = json(&out.join("summary.json"));
    assert_eq!(j["samples"], 36000);
    assert_eq!(j["steps"], 18000);
    assert!(j.get("final").is_none());
    assert_eq!(j["log"]["format"], "rins-csv");
    // With the truth: run's outputs too, and run's final error.
    let (code, _, err) = rins_sim(&[
        "--quiet",
        "replay",
        s(&log),
        "--out",
        s(&out),
        "--truth",
        &sc,
    ]);
    assert_eq!(code, 0, "{err}");
    for f in ["errors.csv", "position.png", "attitude.png", "velocity.png"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let run_dir = dir.join("run");
    let (code, _, err) = rins_sim(&["--quiet", "run", &sc, "--out", s(&run_dir)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        std::fs::read_to_string(out.join("errors.csv")).unwrap(),
        std::fs::read_to_string(run_dir.join("errors.csv")).unwrap()
    );
}

#[test]
fn a_bad_record_is_named_and_bridged() {
    let dir = tmp("bad-record");
    let sc = scenario(&dir, 0.05);
    let log = dir.join("a.csv");
    assert_eq!(
        rins_sim(&["export", &sc, "--format", "rins-csv", "--out", s(&log)]).0,
        0
    );
    let text = std::fs::read_to_string(&log).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let i = lines.iter().position(|l| l.starts_with("10.01,")).unwrap();
    lines[i] = lines[i].replacen(",0.01,", ",zero,", 1);
    std::fs::write(&log, lines.join("\n") + "\n").unwrap();
    let out = dir.join("out");
    let (code, _, err) = rins_sim(&[
        "--quiet",
        "replay",
        s(&log),
        "--out",
        s(&out),
        "--truth",
        &sc,
    ]);
    assert_eq!(code, 0, "{err}");
    let expect = format!("{}: line {}: column `dt_s`", log.display(), i + 1);
    assert!(err.contains(&expect), "{err}\nexpected {expect}");
    let j = json(&out.join("summary.json"));
    assert_eq!(j["log"]["refused_records"], 1);
    assert_eq!(
        j["counters"]["filled_samples"], 1,
        "the lost sample bridged"
    );
    assert_eq!(j["log"]["errors"][0]["at"]["line"], i as u64 + 1);
    // Bridged on a perfect sensor: still at the floor.
    assert!(
        j["max_abs"]["dpos_m"].as_f64().unwrap() < 1e-3,
        "{}",
        j["max_abs"]
    );
}

#[test]
fn a_bad_header_exits_2_naming_file_line_and_key() {
    let dir = tmp("bad-header");
    let sc = scenario(&dir, 0.01);
    let log = dir.join("a.csv");
    assert_eq!(
        rins_sim(&["export", &sc, "--format", "rins-csv", "--out", s(&log)]).0,
        0
    );
    let text = std::fs::read_to_string(&log).unwrap();
    let bad = text.replace("# lat_deg = 39.9461", "# lat_deg = \"north\"");
    std::fs::write(&log, &bad).unwrap();
    let line = bad.lines().position(|l| l.contains("\"north\"")).unwrap() + 1;
    let out = dir.join("out");
    let (code, _, err) = rins_sim(&["--quiet", "replay", s(&log), "--out", s(&out)]);
    assert_eq!(code, 2, "{err}");
    let expect = format!("{}: line {line}: header key `lat_deg`", log.display());
    assert!(err.contains(&expect), "{err}\nexpected {expect}");
    assert!(!out.join("summary.json").exists());
    // A bad calibration file: its file, line and key.
    std::fs::write(&log, &text).unwrap();
    let cal = dir.join("cal.toml");
    std::fs::write(&cal, "[gyro]\ndrift_deg_per_h = [0.0, 0.0]\n").unwrap();
    let (code, _, err) = rins_sim(&[
        "replay",
        s(&log),
        "--out",
        s(&out),
        "--calibration",
        s(&cal),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(&format!("{}:2: key `gyro.drift_deg_per_h`", cal.display())),
        "{err}"
    );
}

#[test]
fn no_record_to_feed_exits_3_and_writes_nothing() {
    let dir = tmp("empty");
    let sc = scenario(&dir, 0.01);
    let log = dir.join("a.bin");
    assert_eq!(
        rins_sim(&["export", &sc, "--format", "rins-bin", "--out", s(&log)]).0,
        0
    );
    let out = dir.join("out");
    // A window after the end.
    let (code, _, err) = rins_sim(&[
        "--quiet",
        "replay",
        s(&log),
        "--out",
        s(&out),
        "--from-s",
        "9999",
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("no record to feed"), "{err}");
    assert!(!out.exists());
    // Junk.
    let junk = dir.join("junk.imu");
    std::fs::write(&junk, b"\x00\x01 not a log").unwrap();
    let (code, _, err) = rins_sim(&["--quiet", "replay", s(&junk), "--out", s(&out)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not an IMU log"), "{err}");
    // A PSINS export of a scenario whose delivery drops samples: refused, nothing left.
    let faulty = std::fs::read_to_string(&sc).unwrap()
        + "\n[[imu.faults]]\nkind = \"drop\"\nat_s = 10.0\nsamples = 3\n";
    let fsc = dir.join("faulty.toml");
    std::fs::write(&fsc, faulty).unwrap();
    let imu = dir.join("f.imu");
    let (code, _, err) = rins_sim(&["export", s(&fsc), "--format", "psins-imu", "--out", s(&imu)]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("cannot carry a gap"), "{err}");
    assert!(!imu.exists());
}

/// Streaming: a log read from a pipe, 1 h and 8 h (2.8 and 22 MB of records); the replay's
/// peak resident memory may not grow by more than 4 MB between them (the CSV rows at 60 s
/// are 480 rows: 0.1 MB), while a replay that held the log would grow by 20 MB.
#[test]
fn replay_memory_does_not_grow_with_the_log() {
    let dir = tmp("rss");
    let peak = |hours: f64| {
        let sc = scenario(&dir, hours);
        let out = dir.join(format!("out-{hours}"));
        let cmd = format!(
            "'{BIN}' export '{sc}' --format rins-bin --out - --quiet | '{BIN}' --quiet replay - --out '{}'",
            out.display()
        );
        let o = Command::new("sh").arg("-c").arg(&cmd).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let j = json(&out.join("summary.json"));
        assert_eq!(j["samples"].as_f64().unwrap(), hours * 360_000.0);
        j["peak_rss_kb"].as_u64().unwrap()
    };
    let (short, long) = (peak(1.0), peak(8.0));
    println!("replay peak RSS: 1 h {short} kB, 8 h {long} kB");
    assert!(long < short + 4096, "1 h {short} kB, 8 h {long} kB");
}
