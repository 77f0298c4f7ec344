//! The fault matrix (issue 6 §2): each IMU and turntable fault, injected one hour into a
//! two-hour run, is reported, the loop keeps its rate, and navigation continues with the
//! stated error growth over the next hour.
#![allow(missing_docs, clippy::unwrap_used)]

use rayon::prelude::*;
use rins_core::turntable::{TableFault, TableMode};
use rins_sim::run::{run, RunOutput};
use rins_sim::scenario::parse;

/// Perfect sensors, table at 5 °/s about the tilted axis (rotation lost in a gap would show at
/// once), gaps up to 100 samples bridged, two hours.
fn tilted(extra: &str) -> String {
    include_str!("../../host-sim/scenarios/zero-error-tilted.toml")
        .replace("duration_h = 72.0", "duration_h = 2.0")
        .replace(
            "vertical = \"hold\"",
            "vertical = \"hold\"\nmax_gap_fill = 100",
        )
        + extra
}

fn go(src: &str) -> RunOutput {
    run(&parse(src, "fault.toml").unwrap(), &mut |_, _| {}).unwrap()
}

/// Largest position error in the hour after the fault (rows every 60 s).
fn after_fault_m(o: &RunOutput) -> f64 {
    o.rows
        .iter()
        .filter(|r| r.t_s >= 3600.0)
        .map(|r| r.dpos_m)
        .fold(0.0, f64::max)
}

fn refused(o: &RunOutput, kind: &str) -> u64 {
    o.summary
        .counters
        .refused_by_kind
        .iter()
        .find(|(k, _)| k == kind)
        .map_or(0, |(_, n)| *n)
}

#[test]
fn imu_faults_are_refused_or_bridged_and_navigation_continues() {
    // (kind, samples, expected refusals by kind, expected bridged samples)
    type Case<'a> = (&'a str, u32, &'a [(&'a str, u64)], u32);
    let cases: &[Case] = &[
        ("drop", 1, &[], 1),
        ("drop", 50, &[], 50),
        ("duplicate", 1, &[("RepeatedSequence", 1)], 0),
        // The early one is held after the gap it seems to leave, then withdrawn when the late
        // one arrives inside that gap: nothing refused, its slot bridged.
        ("swap", 1, &[], 1),
        ("late", 1, &[], 0),
        ("nan", 1, &[("NonFinite", 1)], 1),
        ("inf", 1, &[("NonFinite", 1)], 1),
        ("saturated", 5, &[("SensorFault", 5)], 5),
        ("crc", 1, &[("SensorFault", 1)], 1),
        ("stuck", 20, &[("SensorFault", 20)], 20),
        ("frozen", 20, &[("FrozenData", 20)], 20),
    ];
    cases.par_iter().for_each(|(kind, n, want, bridged)| {
        let extra = format!("\n[[imu.faults]]\nkind = \"{kind}\"\nat_s = 3600.0\nsamples = {n}\n");
        let o = go(&tilted(&extra));
        let c = &o.summary.counters;
        // The loop kept its rate: every sample was generated and every update ran (a bridged
        // gap is integrated, so the update count is that of a clean run).
        assert_eq!(o.summary.samples, 720_000, "{kind}");
        assert_eq!(o.summary.steps, 360_000, "{kind}: {c:?}");
        assert_eq!(c.imu_faults_injected, u64::from(*n), "{kind}");
        for (k, m) in *want {
            assert_eq!(refused(&o, k), *m, "{kind}: {c:?}");
        }
        assert_eq!(
            c.refused_samples,
            want.iter().map(|(_, m)| m).sum::<u64>(),
            "{kind}: {c:?}"
        );
        assert_eq!(c.filled_samples, *bridged, "{kind}: {c:?}");
        // Bridging turns the last sample by the encoder's rotation: exact for a constant table
        // rate on a static body,
        // so the run stays at the zero-error floor. Bound 1 cm over the next hour (a lost
        // 0.01 s of 5 °/s rotation would tilt the solution by 3″ and cost ~10 m).
        let m = after_fault_m(&o);
        println!("imu fault {kind} ×{n}: {c:?}; max δp in the next hour {m:.2e} m");
        assert!(m < 0.01, "{kind}: {m} m");
    });
}

#[test]
fn a_gap_longer_than_the_bridge_is_refused_reported_and_keeps_the_table() {
    // 150 and 6 000 samples (1.5 s, 60 s) lost with max_gap_fill = 100: refused as a sequence
    // gap, the periods go on the clock unintegrated, and the table's rotation over them
    // (7.5°, 300°) is taken from the encoder (docs/physics.md §4.9). The body is static and
    // the table turns at a constant rate, so holding C_b^n and turning C_s^n by the encoder
    // is exact: the run stays at the zero-error floor. Bound 1 cm over the next hour; before
    // the table was kept, the 150-sample gap cost kilometres (the lost 7.5° tilted the
    // solution).
    for n in [150u32, 6_000] {
        let o = go(&tilted(&format!(
            "\n[[imu.faults]]\nkind = \"drop\"\nat_s = 3600.0\nsamples = {n}\n"
        )));
        let c = &o.summary.counters;
        assert_eq!(refused(&o, "SequenceGap"), 1, "{c:?}");
        assert_eq!(c.lost_samples, n + 1, "{c:?}");
        assert!(o.summary.steps > 359_900 - u64::from(n) / 2, "{c:?}");
        let m = after_fault_m(&o);
        println!("gap of {n}: max δp in the next hour {m:.3e} m");
        assert!(m < 0.01, "gap of {n}: {m} m");
    }
}

/// The paper's sensor errors on the tilted axis, two hours, with `fault` at one hour.
fn paper_with(fault: &str) -> RunOutput {
    let src = include_str!("../../host-sim/scenarios/paper-3.3-optimal-axis.toml")
        .replace("duration_h = 72.0", "duration_h = 2.0")
        + "\n[[table.faults]]\n"
        + fault
        + "\n";
    go(&src)
}

#[test]
fn table_faults_enter_the_safe_state_and_navigation_continues_unmodulated() {
    let clean = paper_with("kind = \"stall\"\nat_s = 1e9");
    let clean_m = after_fault_m(&clean);
    // (fault, expected detection, latency in control ticks at 50 Hz). The controller's stated
    // latencies (crates/rins-core/src/turntable/controller.rs) count ticks after the first
    // reading that shows the fault; the simulated drive shows a driver fault one tick after
    // it happens, and a stall or runaway moves the encoder only from the next tick on.
    let dt = 1.0 / 50.0;
    let cases = [
        ("kind = \"stall\"\nat_s = 3600.0", TableFault::Stall, 10 + 1),
        (
            "kind = \"encoder-jump\"\nat_s = 3600.0\nby_deg = 10.0",
            TableFault::EncoderJump,
            1,
        ),
        (
            "kind = \"driver-fault\"\nat_s = 3600.0",
            TableFault::Driver,
            1 + 1,
        ),
        (
            "kind = \"dead-encoder\"\nat_s = 3600.0",
            TableFault::EncoderDead,
            1,
        ),
        (
            "kind = \"runaway\"\nat_s = 3600.0\nrate_deg_per_s = 30.0",
            TableFault::Overspeed,
            3 + 1,
        ),
    ];
    cases.par_iter().for_each(|(spec, want, ticks)| {
        let within_s = f64::from(*ticks) * dt + 1e-6;
        let o = paper_with(spec);
        let c = &o.summary.counters;
        let (t, f) = *c.table_faults.first().unwrap_or_else(|| panic!("{spec}: not detected"));
        assert_eq!(f, *want, "{spec}");
        assert!((3600.0..=3600.0 + within_s).contains(&t), "{spec}: detected at {t} s");
        assert_eq!(c.final_table_mode, Some(TableMode::Safe(*want)));
        // The loop ran on: every sample integrated.
        assert_eq!(o.summary.steps, 360_000, "{spec}");
        assert_eq!(c.refused_samples, 0, "{spec}");
        // Degraded mode: the table stands still and nothing is modulated any more. Over the
        // next hour the error may grow by the unmodulated drift, |ε|·t·R = 0.0087 °/h · 1 h ·
        // R ≈ 0.96 km, plus the Schuler response to the unmodulated bias, at most
        // 2·|∇|/g·R = 2 · 87 µg · R ≈ 1.1 km: 2.1 km over the healthy run. Measured ≈ 1.08 km
        // (stall, driver, encoder faults); a runaway keeps modulating (11 m).
        let m = after_fault_m(&o);
        println!("table fault {want:?} at {t:.3} s: max δp in the next hour {m:.0} m (healthy {clean_m:.0} m)");
        // A runaway keeps the IMU turning, so it stays modulated: its own bound, clean + 50 m
        // (measured +3 m).
        let bound = if *want == TableFault::Overspeed { clean_m + 50.0 } else { clean_m + 2100.0 };
        assert!(m < bound, "{spec}: {m} m");
    });
}

#[test]
fn power_on_at_an_unknown_table_angle() {
    // The controller takes the first encoder reading as its origin and the loop starts from
    // it: no homing, no fault, zero-error floor as from 0°.
    let src = tilted("").replace("[table]\n", "[table]\nstart_angle_deg = 123.4\n");
    let o = go(&src);
    assert!(o.summary.counters.table_faults.is_empty());
    assert!(
        o.summary.max_abs.dpos_m < 1e-3,
        "{}",
        o.summary.max_abs.dpos_m
    );
    assert!((o.rows[0].table_angle_deg - 123.4).abs() < 1e-9);
}

#[test]
fn body_attitude_stays_right_through_a_stall() {
    // Perfect sensors: the table jams at 1 h and the controller holds. The encoder still
    // reads the true angle, so the body attitude (C_s^n·R(U, θ)ᵀ) stays on the truth: the
    // 0.1″ bound of issue 3 (measured ~1e-6″ before and after).
    let o = go(&tilted(
        "\n[[table.faults]]\nkind = \"stall\"\nat_s = 3600.0\n",
    ));
    assert_eq!(o.summary.counters.table_faults.len(), 1);
    let att = rins_tests::max_body_attitude_arcsec(&o.rows);
    assert!(att < 0.1, "{att}″");
    assert!(
        o.summary.max_abs.dpos_m < 0.01,
        "{}",
        o.summary.max_abs.dpos_m
    );
}

#[test]
fn late_and_swapped_samples_are_told_apart_from_a_clean_run() {
    let clean = go(&tilted(""));
    let fault = |kind: &str, at: f64| format!("\n[[imu.faults]]\nkind = \"{kind}\"\nat_s = {at}\n");
    // A late sample arrives in order, with the encoder angle of its own end: the loop cannot
    // and need not tell, and the run is bit-identical to the clean one.
    let late = go(&tilted(&fault("late", 3600.0)));
    let c = &late.summary.counters;
    assert_eq!(c.imu_faults_injected, 1);
    assert_eq!((c.refused_samples, c.filled_samples), (0, 0), "{c:?}");
    assert_eq!(late.rows, clean.rows);
    // A swap after a late one is still a swap (each hold is released by its own fault): the
    // early sample is held after the gap it seems to leave; the late one arrives inside that
    // gap, so the early one's place in time is in doubt: it is withdrawn, the late one taken,
    // and the early one's slot bridged from both sides.
    let both = go(&tilted(&(fault("late", 3600.0) + &fault("swap", 3700.0))));
    let c = &both.summary.counters;
    assert_eq!(c.imu_faults_injected, 2);
    assert_eq!(
        (c.refused_samples, c.withdrawn_samples, c.filled_samples),
        (0, 1, 1),
        "{c:?}"
    );
    // The bridge is exact at constant table rate on a static body, so the swap costs
    // nothing measurable either (the zero-error floor, well below 1 mm).
    assert!(both.summary.max_abs.dpos_m < 1e-3);
    assert_ne!(
        both.rows, clean.rows,
        "the bridged sample is not the genuine one"
    );
}
