//! IMU gaps (docs/physics.md §4.9–§4.10): a gap bridged from both sides costs at most what
//! the body's motion over it leaves unknown, a gap beyond the bridge still keeps the table,
//! and every kind of bad sample makes the same gap as a drop.
//!
//! Each case is a 2 h zero-error run with the gap one hour in, compared with the clean run:
//! the largest difference of horizontal position error over the rows (every 60 s; the
//! Schuler swing the gap starts has an 84 min period, so the rows see its peak within 2 %).
#![allow(missing_docs, clippy::unwrap_used)]

use rayon::prelude::*;
use rins_sim::run::{run, RunOutput};
use rins_sim::scenario::parse;

const LENGTHS: [u32; 8] = [1, 2, 3, 5, 10, 20, 50, 100];
const STATIC: &str = include_str!("../../host-sim/scenarios/zero-error-tilted.toml");
const SHIP: &str = include_str!("../../host-sim/scenarios/zero-error-ship-moored.toml");

/// `base` for 2 h, bridging up to `fill` samples, with `extra` appended.
fn scenario(base: &str, fill: u32, extra: &str) -> String {
    base.replace("duration_h = 72.0", "duration_h = 2.0")
        .replace(
            "vertical = \"hold\"",
            &format!("vertical = \"hold\"\nmax_gap_fill = {fill}"),
        )
        + extra
}

/// Four-position indexing about the same tilted axis instead of the continuous turn (5 °/s
/// moves, 10 °/s², 10 s dwells: the table is moving at the hour).
fn four_position(src: &str) -> String {
    src.replace(
        "scheme = \"continuous\"",
        "scheme = \"four-position\"\naccel_deg_per_s2 = 10.0\ndwell_s = 10.0",
    )
}

fn fault(kind: &str, at_s: f64, samples: u32) -> String {
    format!("\n[[imu.faults]]\nkind = \"{kind}\"\nat_s = {at_s}\nsamples = {samples}\n")
}

fn go(src: &str) -> RunOutput {
    run(&parse(src, "gap.toml").unwrap(), &mut |_, _| {}).unwrap()
}

/// Largest difference of horizontal position error between two runs (m).
fn max_diff_m(a: &RunOutput, b: &RunOutput) -> f64 {
    const M_PER_ARCMIN: f64 = 6.371e6 * std::f64::consts::PI / (180.0 * 60.0);
    let cos_lat = 39.9461_f64.to_radians().cos();
    a.rows
        .iter()
        .zip(&b.rows)
        .map(|(r, s)| {
            let n = (r.dlat_arcmin - s.dlat_arcmin) * M_PER_ARCMIN;
            let e = (r.dlon_arcmin - s.dlon_arcmin) * M_PER_ARCMIN * cos_lat;
            n.hypot(e)
        })
        .fold(0.0, f64::max)
}

/// Each gap length injected as a drop at 1 h; the difference from the clean run (m).
fn sweep(base: &str) -> Vec<(u32, f64, RunOutput)> {
    let clean = go(&scenario(base, 100, ""));
    LENGTHS
        .par_iter()
        .map(|&n| {
            let o = go(&scenario(base, 100, &fault("drop", 3600.0, n)));
            let c = &o.summary.counters;
            // Bridged, every period integrated: as many updates as the clean run.
            assert_eq!((c.filled_samples, c.lost_samples), (n, 0), "{n}: {c:?}");
            assert_eq!(o.summary.steps, clean.summary.steps, "{n}");
            (n, max_diff_m(&o, &clean), o)
        })
        .collect()
}

#[test]
fn a_static_base_bridges_every_gap_to_a_centimetre() {
    // A static body: the body's increments are constant, which every degree of the fit
    // reproduces, and the table's rotation comes from the encoder, so only rounding and the
    // table angle's interpolation inside the gap remain (measured ≤ 4e-5 m, continuous and
    // four-position, every length). Bound 1 cm (the issue's), which a lost tenth of a second
    // of table rotation would exceed a thousandfold.
    for (name, base) in [
        ("continuous", STATIC.to_string()),
        ("four-position", four_position(STATIC)),
    ] {
        for (n, d, _) in sweep(&base) {
            println!("static {name}: gap of {n}: {d:.2e} m");
            assert!(d < 0.01, "static {name}: gap of {n}: {d} m");
        }
    }
    // Four-position indexing accelerates and brakes the table (0.5 s ramps at 10 °/s²): ten
    // 1 s gaps 7.3 s apart fall at every phase of a 46.5 s move-and-dwell step, ramps
    // included, where the table angle inside the gap is only interpolated (its total turn is
    // the encoder's). Bound 1 cm for all ten together.
    let base = four_position(STATIC);
    let clean = go(&scenario(&base, 100, ""));
    let gaps: String = (0..10)
        .map(|k| fault("drop", 3600.0 + 7.3 * f64::from(k), 100))
        .collect();
    let o = go(&scenario(&base, 100, &gaps));
    assert_eq!(o.summary.counters.filled_samples, 1000);
    let d = max_diff_m(&o, &clean);
    println!("static four-position: ten gaps of 100 across the moves: {d:.2e} m");
    assert!(d < 0.01, "{d} m");
}

#[test]
fn a_quantised_encoder_in_the_servo_loop_costs_next_to_nothing() {
    // A 24-bit encoder (3.7e-7 rad a count), which the table's servo also reads. Separating
    // the table by the encoder would put its reading error (σ ≈ LSB/√6 per turn) on the
    // rotation about U; where the gyro's own U component, fitted through both sides, agrees
    // with the encoder's turn within that noise, the bridge takes the gyro's (docs/physics.md
    // §4.10), so the encoder's quantisation costs nothing but in the rotation of the rebuilt
    // samples. Measured: 1 sample 0 m, 10: 1.7e-4 m, 50: 4.1e-3 m, continuous; the hold of a
    // 10-sample lost span 8.8 cm, and before the gyro's fit the bridge 1.2 m, 3.1 m, 2.2 m.
    // Four-position: ramps are no polynomial, the encoder's turn stands there. Bound 1 cm.
    let enc = |src: String| src.replace("[table]\n", "[table]\nencoder_bits = 24\n");
    for (name, base) in [
        ("continuous", enc(STATIC.to_string())),
        ("four-position", enc(four_position(STATIC))),
    ] {
        let clean = go(&scenario(&base, 100, ""));
        for n in [1u32, 10, 50] {
            let o = go(&scenario(&base, 100, &fault("drop", 3600.0, n)));
            let d = max_diff_m(&o, &clean);
            println!("24-bit encoder, static {name}: gap of {n}: {d:.2e} m");
            assert!(d < 0.01, "{name}: gap of {n}: {d} m");
        }
    }
}

#[test]
fn a_moored_ship_bridges_its_motion() {
    // The moored ship (roll 5° at 9 s, pitch 2° at 7 s, heave 0.8 m …) on the tilted axis at
    // 5 °/s. The bridge fits a degree-5 polynomial through four samples before the gap and
    // two after; its error grows as the gap's sixth power (docs/physics.md §4.10). Measured:
    // 3 samples 1e-5 m (at the floor), 10: 3e-4 m, 50: 0.60 m, 100: 22 m. Bounds the issue's:
    // before, repeating the last sample cost 214 m, 1.95 km, 44 km and 169 km.
    let bound = |n: u32| match n {
        0..=3 => 0.1,
        4..=10 => 1.0,
        11..=50 => 50.0,
        _ => 500.0,
    };
    for (n, d, _) in sweep(SHIP) {
        println!("moored ship: gap of {n}: {d:.2e} m (bound {} m)", bound(n));
        assert!(d < bound(n), "moored ship: gap of {n}: {d} m");
    }
}

#[test]
fn every_bad_sample_kind_makes_the_same_gap_as_a_drop() {
    // Refused for its data or its status, a run of bad samples leaves the same hole in the
    // sequence as dropped ones: the bridge sees the same samples on both sides, so the run
    // is bit-identical to the drop of that length.
    let kinds = ["nan", "inf", "saturated", "crc", "stuck", "frozen"];
    let cases: Vec<(&str, &str, u32)> = [("static", STATIC), ("ship", SHIP)]
        .iter()
        .flat_map(|(name, base)| [3u32, 10, 50].into_iter().map(move |n| (*name, *base, n)))
        .collect();
    cases.par_iter().for_each(|(name, base, n)| {
        let drop = go(&scenario(base, 100, &fault("drop", 3600.0, *n)));
        for kind in kinds {
            let o = go(&scenario(base, 100, &fault(kind, 3600.0, *n)));
            let c = &o.summary.counters;
            assert_eq!(
                c.refused_samples,
                u64::from(*n),
                "{name} {kind} ×{n}: {c:?}"
            );
            assert_eq!(c.filled_samples, *n, "{name} {kind} ×{n}: {c:?}");
            assert_eq!(o.rows, drop.rows, "{name} {kind} ×{n}");
        }
    });
}

#[test]
fn beyond_the_bridge_the_table_is_kept_and_only_the_body_is_unknown() {
    // A 5 s gap on the moored ship, past the bridge (100 samples): its periods go on the
    // clock with the body held and the sensor frame turned by the encoder's 25°. What is
    // left is the ship's own motion over the 5 s, which nothing measured: holding a rolling
    // ship's attitude for 5 s tilts the solution by up to its roll, and the Schuler swing
    // that starts reaches 5.97e5 m. The same gap with the table held still costs the same,
    // to four digits (measured 5.974e5 m both): the table's 25° cost nothing. Had it been
    // lost as well, the sensor frame would be off by 25° on top. Bound: within 2 % of the
    // still table's.
    let gap = fault("drop", 3600.0, 500);
    let still = |src: String| src.replace("scheme = \"continuous\"", "scheme = \"none\"");
    let turning = go(&scenario(SHIP, 100, &gap));
    let held = go(&still(scenario(SHIP, 100, &gap)));
    let clean_turning = go(&scenario(SHIP, 100, ""));
    let clean_held = go(&still(scenario(SHIP, 100, "")));
    for o in [&turning, &held] {
        let c = &o.summary.counters;
        assert_eq!(c.lost_samples, 501, "{c:?}");
        assert_eq!(
            o.summary
                .counters
                .refused_by_kind
                .iter()
                .find(|(k, _)| k == "SequenceGap")
                .map(|(_, n)| *n),
            Some(1)
        );
    }
    let (a, b) = (
        max_diff_m(&turning, &clean_turning),
        max_diff_m(&held, &clean_held),
    );
    println!("5 s gap on the moored ship: table turning {a:.3e} m, table still {b:.3e} m");
    assert!((a - b).abs() < 0.02 * b, "turning {a} m, still {b} m");
}
