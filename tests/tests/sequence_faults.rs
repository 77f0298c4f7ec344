//! The sample counter through the whole loop: each of the 32 single-bit flips of one
//! sequence number, a counter reset, a wrap of the 32-bit counter and a real gap, each one
//! hour into a two-hour run (perfect sensors, table at 5 °/s about the tilted axis, so any
//! lost rotation shows at once), against a clean twin: the samples accepted, the loop's
//! clock (`clock_error_s`) and the position error at the end.
#![allow(missing_docs, clippy::unwrap_used)]

use rayon::prelude::*;
use rins_sim::run::{run, RunOutput};
use rins_sim::scenario::parse;

fn tilted(extra: &str, imu: &str) -> String {
    include_str!("../../host-sim/scenarios/zero-error-tilted.toml")
        .replace("duration_h = 72.0", "duration_h = 2.0")
        .replace("[table]\n", &format!("[imu]\n{imu}\n[table]\n"))
        + extra
}

fn go(src: &str) -> RunOutput {
    run(&parse(src, "sequence.toml").unwrap(), &mut |_, _| {}).unwrap()
}

/// One sample period at 100 Hz: the bound the clock must keep.
const DT_S: f64 = 0.01;

#[test]
fn single_bit_flips_resets_and_wraps_cost_nothing() {
    let clean = go(&tilted("", ""));
    let c0 = &clean.summary.counters;
    assert_eq!(c0.refused_samples, 0);
    assert!(c0.clock_error_s.abs() < 1e-6, "{}", c0.clock_error_s);
    let mut cases: Vec<(String, String, String)> = (0..32)
        .map(|bit| {
            (
                format!("bit {bit}"),
                format!("\n[[imu.faults]]\nkind = \"sequence-flip\"\nat_s = 3600.0\nbit = {bit}\n"),
                String::new(),
            )
        })
        .collect();
    cases.push((
        "counter reset".into(),
        "\n[[imu.faults]]\nkind = \"counter-reset\"\nat_s = 3600.0\n".into(),
        String::new(),
    ));
    // The 32-bit counter passes 2³² − 1 → 0 one hour in.
    cases.push((
        "wrap".into(),
        String::new(),
        format!("first_sequence = {}", u32::MAX - 359_999),
    ));
    cases.par_iter().for_each(|(name, fault, imu)| {
        let o = go(&tilted(fault, imu));
        let c = &o.summary.counters;
        println!(
            "{name}: refused {}, withdrawn {}, bridged {}, lost {}, clock error {:.1e} s, \
             final δp {:.2e} m",
            c.refused_samples,
            c.withdrawn_samples,
            c.filled_samples,
            c.lost_samples,
            c.clock_error_s,
            o.summary.final_.dpos_m
        );
        // Recognised within two samples: a flip inside the bridging window (0.5 s: bits 0 … 5
        // here) is held as the sample after a gap and withdrawn when the genuine next one
        // arrives inside that gap; any other stray number, and the first sample of a
        // restarted counter, is refused alone. Each refused or withdrawn period is bridged,
        // none is lost, and every update of the clean run runs.
        let seen = c.refused_samples + u64::from(c.withdrawn_samples);
        assert!(seen <= 2, "{name}: {c:?}");
        assert_eq!(u64::from(c.filled_samples), seen, "{name}");
        assert_eq!(c.lost_samples, 0, "{name}");
        assert_eq!(o.summary.steps, clean.summary.steps, "{name}");
        assert!(
            (c.clock_error_s - c0.clock_error_s).abs() < 1e-9,
            "{name}: clock {} s",
            c.clock_error_s
        );
        // Velocity and attitude at the end against the clean run (position alone is blind
        // here: at this floor its steps fall below half an ulp of the angle).
        let (a, b) = (o.rows.last().unwrap(), clean.rows.last().unwrap());
        let dv = ((a.dve_m_per_s - b.dve_m_per_s).powi(2)
            + (a.dvn_m_per_s - b.dvn_m_per_s).powi(2))
        .sqrt();
        let datt = (a.dpitch_arcsec - b.dpitch_arcsec)
            .abs()
            .max((a.droll_arcsec - b.droll_arcsec).abs())
            .max((a.dyaw_arcsec - b.dyaw_arcsec).abs());
        let d = (o.summary.max_abs.dpos_m - clean.summary.max_abs.dpos_m).abs();
        println!("{name}: end differs by {dv:.1e} m/s, {datt:.1e}″; max δp by {d:.1e} m");
        // The bridge is exact for a static body at constant table rate, so the run must stay
        // on the clean one to the zero-error floor (1.6e-8 m/s, 4.8e-6″ over 72 h). (Before
        // the withdrawal, a flip by 1 or 2 was taken as that number and its increments stood
        // one or two periods late: 7.6 cm and 20 cm of Schuler error.)
        assert!(d < 1e-3, "{name}: max δp differs by {d} m");
        assert!(dv < 1e-7 && datt < 1e-4, "{name}: {dv} m/s, {datt}″");
        if name != "wrap" {
            assert!(seen >= 1, "{name}: the fault was not seen");
        } else {
            assert_eq!(seen, 0, "a wrap is not a fault");
        }
    });
}

#[test]
fn a_real_gap_is_put_on_the_clock() {
    // 150 samples never arrive (beyond the default max_gap_fill = 2). The first sample after
    // the gap is refused until the second confirms the new count; the 151 periods go on the
    // clock unintegrated, with the table's rotation over them from the encoder (the
    // body's motion held: exact here). Assert the report, the clock and the loop's rate.
    let o = go(&tilted(
        "\n[[imu.faults]]\nkind = \"drop\"\nat_s = 3600.0\nsamples = 150\n",
        "",
    ));
    let c = &o.summary.counters;
    assert_eq!(c.refused_samples, 1, "{c:?}");
    assert_eq!(c.lost_samples, 151, "{c:?}");
    assert!(c.clock_error_s.abs() < DT_S, "clock {} s", c.clock_error_s);
    // 720 000 − 151 samples integrated.
    assert_eq!(o.summary.steps, (720_000 - 151) / 2);
}
