//! The vertical channel against closed forms (docs/physics.md §3).
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use rins_core::attitude::Euler;
use rins_core::earth::FREE_AIR_GRADIENT_PER_S2;
use rins_core::ins::{InitialState, Ins, InsConfig};
use rins_core::sensors::ImuSensor;
use rins_core::strapdown::Vertical;
use rins_sim::imu::StaticSpinImu;

/// Height error (m) every `every_s` seconds over `seconds`, starting 1 m … high.
fn height_error(vertical: Vertical, dh0_m: f64, seconds: f64) -> Vec<(f64, f64)> {
    let lat = 39.9461_f64.to_radians();
    let cfg = InsConfig {
        vertical,
        ..InsConfig::default()
    };
    let init = InitialState {
        lat_rad: lat,
        height_m: dh0_m,
        ..InitialState::default()
    };
    let mut ins = Ins::new(cfg, init).unwrap();
    // Damped: the external reference says the truth, 0 m.
    ins.set_height_reference(0.0).unwrap();
    let mut imu = StaticSpinImu::new(lat, 0.0, Euler::default(), [0.0, 0.0, 1.0], 0.0, 0.0, 0.01);
    let mut out = Vec::new();
    for k in 1..=(seconds * 100.0) as u64 {
        let s = imu.read_sample().unwrap();
        ins.feed(&s, 0.0).unwrap();
        if k % 100 == 0 {
            out.push((k as f64 / 100.0, ins.solution().nav.height_m));
        }
    }
    out
}

#[test]
fn free_channel_diverges_as_cosh() {
    // δḧ = −(dg/dh)·δh: a 1 m error grows as cosh(√k·t), k = 3.086e-6 s⁻² (the model's
    // free-air gradient). Over 1200 s that is ×4.18. Tolerance 0.5 %: the trapezoid's
    // O((√k·T)²) phase error is 1e-9, and the transport-rate/radius terms of a 1 m height
    // change gravity by ~1e-12 relative; 0.5 % still catches a wrong sign or a missing term.
    let k = -FREE_AIR_GRADIENT_PER_S2;
    for (t, h) in height_error(Vertical::Free, 1.0, 1200.0) {
        let want = (k.sqrt() * t).cosh();
        assert!((h / want - 1.0).abs() < 5e-3, "t = {t}: {h} vs {want}");
    }
}

#[test]
fn damped_channel_converges_on_the_reference() {
    // Triple pole at −1/τ: from a 10 m error the envelope is 10·(1 + t/τ + t²/2τ²)e^{−t/τ},
    // 4e-4 m at 15τ. With τ = 100 s the error must be < 1 cm after 1500 s, and stay so for
    // 6 h (a wrong gain sign diverges within minutes).
    let tau = 100.0;
    let errs = height_error(
        Vertical::Damped {
            time_constant_s: tau,
        },
        10.0,
        6.0 * 3600.0,
    );
    for (t, h) in &errs {
        let envelope = 10.0 * (1.0 + t / tau + t * t / (2.0 * tau * tau)) * (-t / tau).exp();
        assert!(h.abs() < envelope.max(1e-2) * 1.5 + 1e-3, "t = {t}: {h}");
    }
    assert!(errs
        .iter()
        .filter(|(t, _)| *t >= 1500.0)
        .all(|(_, h)| h.abs() < 1e-2));
}

#[test]
fn held_channel_stays_at_the_reference() {
    for (_, h) in height_error(Vertical::Hold, 5.0, 600.0) {
        assert_eq!(h, 0.0);
    }
}

#[test]
fn loop_object_stays_small() {
    // Pinned footprint: 1 368 bytes measured on x86-64 (the same on thumbv7em, f64-aligned):
    // 608 for the loop, +32 for the lever arm and table rate, +56 for the last sample kept
    // (frozen-data check, lost periods' turn), +24 for its raw Δv, +56 for the filter's
    // sensor compensation (ε̂, ∇̂), +8 for the sequence tracker's candidate, +16 for the clock
    // and table angle at the last update (the instant the solution is of), and for the gap
    // bridge from both sides (docs/physics.md §4.10) +488: the four samples before a gap
    // with their encoder angles (240), the sample after it held with what withdrawing it
    // restores (184), the gap report (40) and the noise the fit weighs (24); +16 for the two
    // clocks counting whole periods apart from the periods' deviations (`ins::clock`); +56
    // for a two-axis table: the outer axis in the configuration (32), the outer gimbal's last
    // angle and its angle at the last update (16), and the held sample's (8).
    assert!(
        std::mem::size_of::<Ins>() <= 1_368,
        "{}",
        std::mem::size_of::<Ins>()
    );
}
