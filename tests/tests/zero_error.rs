//! Zero-error runs: perfect sensors, exact increments. Their error floor is the quality of
//! the mechanisation (docs/physics.md §4, §7), so every mechanisation change meets them first.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use rins_core::ins::InsConfig;
use rins_sim::static_run::{run_static, StaticOutcome, StaticRun};

const TILTED: [f64; 3] = [
    -std::f64::consts::FRAC_1_SQRT_2,
    0.0,
    std::f64::consts::FRAC_1_SQRT_2,
];

fn run(hours: f64, n: u8, axis: [f64; 3], rate_deg_per_s: f64) -> StaticOutcome {
    run_static(&StaticRun {
        duration_h: hours,
        table_rate_deg_per_s: rate_deg_per_s,
        ins: InsConfig {
            samples_per_update: n,
            table_axis_b: axis,
            ..InsConfig::default()
        },
        ..StaticRun::default()
    })
    .unwrap()
}

#[test]
fn static_72h_at_100hz_is_exact() {
    // Issue bounds: < 0.05 m and < 0.01″. With exact increments and the n-frame rotation to
    // second order the update is exact to rounding: measured 9e-17 m/s and 2e-16″. The
    // velocity bound is the sensitive check: the first-order n-frame rotation alone leaves
    // 1.4e-9 m/s (a T³ω_ie²g/12 bias), so 1e-12 m/s fails if a term is lost.
    let o = run(72.0, 2, [0.0, 0.0, 1.0], 0.0);
    println!("static 72 h: {o:?}");
    assert_eq!(o.updates, 72 * 3600 * 50);
    assert!(o.max_dpos_m < 0.05, "{o:?}");
    assert!(o.max_attitude_arcsec < 0.01, "{o:?}");
    assert!(o.max_dv_horizontal_m_per_s < 1e-12, "{o:?}");
    assert!(o.max_attitude_arcsec < 1e-9, "{o:?}");
}

#[test]
fn tilted_axis_trap_72h_at_5_deg_per_s() {
    // docs/physics.md §4: U = (−1, 0, 1)/√2 at 5 °/s. Without the second-order rotation term the
    // two-sample update leaves a T³ω²f/6 ≈ 0.36 µg bias: measured 3.2 m peak (the "few
    // metres" of a mature C++ toolbox). With it the velocity error stays below 1.6e-8 m/s,
    // whose Schuler position amplitude v/ω_s ≈ 1e-5 m; the stored position does not move
    // at all (measured 0 m: every latitude and longitude step is below half an ulp). Bound:
    // 1 cm (issue: 1 m, aim: cm). Velocity and attitude are the sensitive checks: measured
    // 1.58e-8 m/s and 4.8e-6″ (body attitude from the encoder), bounds 5e-8 m/s and 1.5e-5″
    // (about 3×: the run is deterministic, the margin is for rounding changes in the
    // mechanisation), and losing the term costs 2e-3 m/s.
    let o = run(72.0, 2, TILTED, 5.0);
    println!("tilted 72 h: {o:?}");
    assert!(o.max_dpos_m < 0.01, "{o:?}");
    assert!(o.max_dv_horizontal_m_per_s < 5e-8, "{o:?}");
    assert!(o.max_attitude_arcsec < 1.5e-5, "{o:?}");
}

#[test]
fn every_sample_count_while_spinning() {
    // N = 1 … 5 over 6 h with the tilted spin. Only N = 2's velocity increment is exact to
    // T⁴ under constant-rate spin (its residual scales as h⁵); the cross-with-last sculling
    // weights of N = 1, 3, 4, 5 leave a T⁴ term (∝ h⁴, checked in 40-digit arithmetic):
    // 0.2, 1.0, 3.4, ~8 nm/s² at 100 Hz, a Schuler position amplitude ∇·R/g of 0.1 to 6 mm.
    // Measured peaks: 0.29, 0 (below one ulp of latitude), 1.6, 5.3, 11.9 mm. Bounds: twice
    // the measured peak, which is still 250× below the 3 m that the trap costs without the
    // second-order terms.
    //
    // N = 2's position is exactly 0 (its steps never reach the stored latitude), so its
    // position bound cannot fail; velocity and body attitude are the sensitive measures.
    // Measured peaks (m/s; arcsec): 1.74e-7, 4.8e-9, 8.7e-7, 2.83e-6, 6.39e-6;
    // 1.17e-5, 3.4e-7, 7.0e-5, 2.25e-4, 5.09e-4. Bounds: about 3× measured. The run is
    // deterministic, so the margin is for legitimate rounding changes in the mechanisation
    // (they move these algorithmic floors by far less than 3×), while a lost term moves them
    // by orders of magnitude (the trap: 2e-3 m/s).
    let bounds_m = [6e-4, 1e-3, 4e-3, 1.1e-2, 2.4e-2];
    let bounds_m_per_s = [5e-7, 1.5e-8, 2.5e-6, 8e-6, 2e-5];
    let bounds_arcsec = [3.5e-5, 1e-6, 2e-4, 7e-4, 1.5e-3];
    for n in 1..=5u8 {
        let o = run(6.0, n, TILTED, 5.0);
        let i = usize::from(n - 1);
        println!(
            "N = {n}: max δp {:e} m, δv {:e} m/s, attitude {:e}″",
            o.max_dpos_m, o.max_dv_horizontal_m_per_s, o.max_attitude_arcsec
        );
        assert!(o.max_dpos_m < bounds_m[i], "N = {n}: {o:?}");
        assert!(
            o.max_dv_horizontal_m_per_s < bounds_m_per_s[i],
            "N = {n}: {o:?}"
        );
        assert!(o.max_attitude_arcsec < bounds_arcsec[i], "N = {n}: {o:?}");
    }
}

#[test]
fn static_is_exact_for_every_sample_count() {
    // No rotation: with the n-frame terms to second order the update is exact to rounding
    // for N ≥ 2 (measured ≤ 1e-13 m/s); N = 1 estimates the force slope from the previous
    // interval and keeps a 5e-9 m/s Schuler ripple. Bounds 10× the measured values.
    // Position is exactly 0 for every N (steps below an ulp of latitude), so velocity and
    // attitude carry the test. Attitude measured: 1.55e-7″ (N = 1), 1.5e-17, 2.5e-11,
    // 4.6e-17, 3.8e-11″ (N = 2 … 5). Bounds: 5e-7″ (3×) for N = 1 and 1e-10″ for the rest
    // (3–4× the N = 3, 5 values; for N = 2, 4 the measured value is a few ulps of rounding,
    // too small to scale, and 1e-10″ is the same bound).
    let bounds = [5e-8, 1e-12, 1e-12, 1e-12, 1e-12];
    let bounds_arcsec = [5e-7, 1e-10, 1e-10, 1e-10, 1e-10];
    for ((n, bound), bound_arcsec) in (1..=5).zip(bounds).zip(bounds_arcsec) {
        let o = run(6.0, n, [0.0, 0.0, 1.0], 0.0);
        println!(
            "static N = {n}: max δp {:e} m, δv {:e} m/s, attitude {:e}″",
            o.max_dpos_m, o.max_dv_horizontal_m_per_s, o.max_attitude_arcsec
        );
        assert!(o.max_dpos_m < 0.01, "N = {n}: {o:?}");
        assert!(o.max_dv_horizontal_m_per_s < bound, "N = {n}: {o:?}");
        assert!(o.max_attitude_arcsec < bound_arcsec, "N = {n}: {o:?}");
    }
}
