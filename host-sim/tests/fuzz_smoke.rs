//! Bounded, deterministic "smoke fuzz" of the scenario parser for CI (issue 6 §3): the body
//! of the cargo-fuzz target `scenario` (fuzz/src/scenario.rs) over every built-in scenario
//! and a few thousand mutants: byte-level ones (bit flips, truncation, splicing; made UTF-8
//! lossily) and TOML-aware ones (a value replaced by a boundary literal, a line deleted,
//! duplicated or moved). The long runs are `cargo +nightly fuzz run scenario`
//! (fuzz/README.md).
#![allow(missing_docs)]

#[path = "../../fuzz/src/mutate.rs"]
mod mutate;
#[path = "../../fuzz/src/scenario.rs"]
mod scenario;

use mutate::Rng;
use rins_core::turntable::{Schedule, ScheduleError, ScheduleField, ScheduleProblem};
use rins_sim::scenario::{builtin, parse, ScenarioError};

/// Values that sit on or beyond the documented limits, or are of the wrong type.
const LITERALS: &[&str] = &[
    "0",
    "-0.0",
    "1",
    "-1",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "5e-324",
    "1e-306",
    "89.9",
    "90.0",
    "1000.0",
    "1000.0001",
    "10000",
    "31",
    "32",
    "\"\"",
    "\"sequence\"",
    "\"four-position\"",
    "\"damped\"",
    "\"ship\"",
    "true",
    "[]",
    "[0.0, 0.0]",
    "[0.0, 0.0, 1.0]",
    "[0.0, 0.0, 1.000001]",
    "[0.0, 0.0, 1.0000011]",
    "[nan, 0.0, 1.0]",
    "[1.0, 2.0]",
    "{}",
    "1979-05-27",
];

/// Extra lines that exercise optional keys and tables.
const LINES: &[&str] = &[
    "[[table.sequence]]",
    "rotate_deg = 90.0",
    "dwell_s = 0.0",
    "continuous = true",
    "[[table.faults]]",
    "kind = \"encoder-jump\"",
    "at_s = 10.0",
    "[trajectory]",
    "kind = \"ship\"",
    "roll = [2.0, 1.0]",
    "control_rate_hz = 3.0",
    "servo_bandwidth_hz = 100.0",
    "x = 1",
    "[",
];

/// One TOML-aware mutation of `src`.
fn mutate_lines(rng: &mut Rng, src: &str) -> String {
    let mut lines: Vec<String> = src.lines().map(str::to_string).collect();
    if lines.is_empty() {
        return src.to_string();
    }
    let i = rng.below(lines.len());
    match rng.below(5) {
        0 | 1 => {
            if let Some((k, _)) = lines[i].split_once('=') {
                lines[i] = format!("{k}= {}", LITERALS[rng.below(LITERALS.len())]);
            }
        }
        2 => {
            lines.remove(i);
        }
        3 => {
            let l = lines[i].clone();
            lines.insert(rng.below(lines.len() + 1), l);
        }
        _ => lines.insert(i, LINES[rng.below(LINES.len())].to_string()),
    }
    lines.join("\n")
}

#[test]
fn parser_survives_mutants_of_every_builtin() {
    let t0 = std::time::Instant::now();
    let seeds: Vec<Vec<u8>> = builtin::names()
        .into_iter()
        .filter_map(builtin::source)
        .map(|s| s.as_bytes().to_vec())
        .collect();
    for s in &seeds {
        let src = std::str::from_utf8(s).expect("UTF-8");
        assert!(scenario::check(src), "a built-in is refused");
    }
    let (mut accepted, mut n) = (0usize, 0usize);
    // Byte-level mutants.
    for m in mutate::mutants(&seeds, 3000, 0x5CE7_0001) {
        accepted += usize::from(scenario::check(&String::from_utf8_lossy(&m)));
        n += 1;
    }
    // TOML-aware mutants: 1…3 line mutations of a built-in.
    let mut rng = Rng::new(0x5CE7_0002);
    for _ in 0..7000 {
        let base = std::str::from_utf8(&seeds[rng.below(seeds.len())]).expect("UTF-8");
        let mut src = base.to_string();
        for _ in 0..1 + rng.below(3) {
            src = mutate_lines(&mut rng, &src);
        }
        accepted += usize::from(scenario::check(&src));
        n += 1;
    }
    // Both outcomes are exercised.
    assert!(
        accepted > seeds.len() && accepted < n,
        "{accepted} of {n} accepted"
    );
    eprintln!("{n} inputs, {accepted} accepted, in {:?}", t0.elapsed());
}

/// Found with the fuzz body (fuzz/README.md): a tiny positive `rate_deg_per_s` passes
/// validation (rins-core's schedule has no lower rate bound), and the accepted scenario's
/// profile has an infinite cycle: 1e-306 °/s is 1.7e-308 rad/s, a turn of 2π takes
/// 3.6e308 s = +inf. Fixed: rins-core now refuses rates below 1e-6 rad/s (`TooSmall`).
#[test]
fn tiny_table_rate_is_refused() {
    let src = builtin::source("paper-3.4-sf-reversing").expect("built-in");
    let line = src
        .lines()
        .find(|l| l.starts_with("rate_deg_per_s"))
        .expect("has a rate");
    let bad = src.replace(line, "rate_deg_per_s = 1e-306");
    let line_no = 1 + bad
        .lines()
        .position(|l| l == "rate_deg_per_s = 1e-306")
        .expect("replaced");
    // The core refuses the rate itself, typed: segment 0 (the +360° turn), field Rate,
    // TooSmall (not NotPositive: 1.7e-308 rad/s is positive; not TooLarge).
    let w = 1e-306f64.to_radians();
    assert!(w > 0.0);
    assert_eq!(
        Schedule::reversing([0.0, 0.0, 1.0], w, 5f64.to_radians()),
        Err(ScheduleError {
            segment: Some(0),
            field: ScheduleField::Rate,
            problem: ScheduleProblem::TooSmall,
        })
    );
    // The parser reports that refusal at the rate's key and line, with the TooSmall text.
    assert_eq!(
        parse(&bad, scenario::FILE).err(),
        Some(ScenarioError {
            file: scenario::FILE.to_string(),
            line: line_no,
            key: "table.rate_deg_per_s".to_string(),
            message: "is too small (at least 1e-6 rad/s or rad/s²)".to_string(),
        })
    );
    // And the fuzz body (which panics on an accepted infinite cycle) sees a refusal.
    assert!(
        !scenario::check(&bad),
        "a 1e-306 °/s table rate was accepted"
    );
}
