//! 72 h soak (issue 6 §4): every §3 case with the recoverable IMU faults sprinkled through
//! it. No panic, every fault accounted for, the secular error still as predicted, and the
//! same seed gives the same bits.
#![allow(missing_docs, clippy::unwrap_used)]

use rayon::prelude::*;
use rins_core::turntable::Profile;
use rins_sim::paper::{predicted_dlon_rate, CASES};
use rins_sim::run::{run, RunOutput};
use rins_sim::scenario::{builtin, parse};

/// One of each recoverable IMU fault, 26 000 s (7 h 13 min) apart from 1 h on (so they fall
/// at every phase of the Schuler and table cycles).
const KINDS: [(&str, u32); 10] = [
    ("drop", 3),
    ("duplicate", 1),
    ("swap", 1),
    ("late", 1),
    ("nan", 1),
    ("inf", 1),
    ("crc", 1),
    ("saturated", 4),
    ("stuck", 10),
    ("frozen", 10),
];

fn at_s(i: usize) -> f64 {
    3600.0 + 26_000.0 * i as f64
}

fn sprinkled() -> String {
    let mut s = String::from("\n");
    for (i, (k, n)) in KINDS.iter().enumerate() {
        let at = at_s(i);
        s += &format!("[[imu.faults]]\nkind = \"{k}\"\nat_s = {at}\nsamples = {n}\n");
    }
    s
}

fn refused(o: &RunOutput, kind: &str) -> u64 {
    o.summary
        .counters
        .refused_by_kind
        .iter()
        .find(|(k, _)| k == kind)
        .map_or(0, |(_, n)| *n)
}

fn bits(o: &RunOutput) -> (String, String) {
    let mut s = o.summary.clone();
    s.wall_s = 0.0;
    (
        serde_json::to_string(&s).unwrap(),
        rins_sim::output::csv(&o.rows),
    )
}

#[test]
fn every_paper_case_for_72_hours_with_faults_sprinkled_in() {
    CASES.par_iter().for_each(|(name, _)| {
        let src = builtin::source(name).unwrap().replace(
            "vertical = \"hold\"",
            "vertical = \"hold\"\nmax_gap_fill = 20",
        ) + &sprinkled();
        let sc = parse(&src, name).unwrap();
        let a = run(&sc, &mut |_, _| {}).unwrap();
        let clean_src = builtin::source(name).unwrap().replace(
            "vertical = \"hold\"",
            "vertical = \"hold\"\nmax_gap_fill = 20",
        );
        let clean = run(&parse(&clean_src, name).unwrap(), &mut |_, _| {}).unwrap();
        let c = &a.summary.counters;
        // The silently frozen samples (status OK) are detected only while the table turns
        // (README: at rest they cannot be told from a still, noiseless IMU, and on a static
        // body with constant errors they are the same bits as the true ones). Every case
        // with a rotating schedule is turning at that moment (the 5 °/s and 1 °/s
        // continuous ones always; reversing 1 °/s is 585 s into its 720 s cycle, cruising
        // back), which the schedule's profile confirms.
        let (frozen_i, (_, n_frozen)) = KINDS
            .iter()
            .enumerate()
            .find(|(_, (k, _))| *k == "frozen")
            .unwrap();
        let sp = Profile::new(&sc.table.schedule).at(at_s(frozen_i));
        let rotating = !name.ends_with("no-rotation");
        assert_eq!(
            sp.rate_rad_per_s.abs() > 0.5f64.to_radians(),
            rotating,
            "{name}: table rate at the frozen fault {sp:?}"
        );
        let frozen_refused = if rotating { u64::from(*n_frozen) } else { 0 };
        // 33 faulty samples injected; the loop refused the corrupt ones (duplicate, nan, inf,
        // crc, 4 saturated, 10 stuck = 18, and the 10 frozen where the table turns), withdrew
        // the swap's early twin (held after the gap it seemed to leave, then shown early by
        // its late twin), bridged every gap, and ran every update.
        assert_eq!(c.imu_faults_injected, 33, "{name}: {c:?}");
        assert_eq!(refused(&a, "FrozenData"), frozen_refused, "{name}: {c:?}");
        assert_eq!(c.refused_samples, 18 + frozen_refused, "{name}: {c:?}");
        assert_eq!(c.withdrawn_samples, 1, "{name}: {c:?}");
        assert_eq!(c.lost_samples, 0, "{name}: {c:?}");
        assert_eq!(a.summary.steps, 72 * 3600 * 50, "{name}");
        // The faults cost nothing visible: the final longitude is still within 2 % of the
        // first-order prediction where there is a trend (as in the clean runs).
        let pred = predicted_dlon_rate(&sc) * sc.duration_s * rins_sim::errors::RAD_TO_ARCMIN;
        let ours = a.summary.final_.dlon_arcmin;
        if pred.abs() > 0.05 {
            assert!(
                (ours - pred).abs() < 0.02 * pred.abs(),
                "{name}: {ours} vs {pred}"
            );
        }
        // Against the same case without faults: the bridged gaps are exact for a static body
        // at constant table rate, so the faults must cost (almost) nothing: 1e-4′ of final
        // longitude (0.14 m here) and 1 cm of peak position error.
        let clean_dlon = clean.summary.final_.dlon_arcmin;
        assert!(
            (ours - clean_dlon).abs() < 1e-4,
            "{name}: {ours} vs clean {clean_dlon}"
        );
        let (pa, pc) = (a.summary.max_abs.dpos_m, clean.summary.max_abs.dpos_m);
        assert!((pa - pc).abs() < 0.01, "{name}: max δp {pa} vs clean {pc}");
        // Same seed, same bits.
        let b = run(&sc, &mut |_, _| {}).unwrap();
        assert_eq!(bits(&a), bits(&b), "{name}: not deterministic");
        println!("{name}: soak ok, final δλ {ours:.4}′ (first order {pred:.4}′), {c:?}");
    });
}
