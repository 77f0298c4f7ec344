//! The gap bridge on a swaying body (docs/physics.md §4.10): the missing samples rebuilt from
//! both sides of the gap follow the body's motion, and the uncertainty the solution reports
//! for a gap is of the size of the error it caused. Beyond the bridge the body is held
//! (§4.9), and the reported uncertainty is the rotation the hold left out.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::attitude::dcm_from_quat;
use rins_core::ins::{InitialState, Ins, InsConfig};
use rins_core::Vec3;
use synth::{misalignment, Angle, Truth, DEG};

mod synth;

/// Rolling 5° at 9 s and pitching 2° at 7 s on the spot, on a table tilted 45° turning at
/// 5 °/s.
fn truth() -> Truth {
    Truth {
        axis_b: Vec3::new(-1.0, 0.0, 1.0).normalize(),
        table0_rad: 0.3,
        table_rate_rad_per_s: 5.0 * DEG,
        pitch: Angle {
            a0: 0.0,
            amp: 2.0 * DEG,
            period_s: 7.0,
            phase: 0.4,
        },
        roll: Angle {
            a0: 0.0,
            amp: 5.0 * DEG,
            period_s: 9.0,
            phase: 1.1,
        },
        ..Truth::static_at(39.9461 * DEG, [0.0, 0.0, 30.0])
    }
}

/// Perfect sensors and encoder, bridging up to 100 samples.
fn ins(t: &Truth) -> Ins {
    let cfg = InsConfig {
        table_axis_b: t.axis_b.into(),
        max_gap_fill: 100,
        gyro_arw_rad_per_sqrt_s: 0.0,
        accel_vrw_m_per_s_per_sqrt_s: 0.0,
        encoder_resolution_rad: 0.0,
        ..InsConfig::default()
    };
    let e = |a: &Angle| a.a0 + a.amp * a.phase.sin();
    let init = InitialState {
        lat_rad: t.lat_rad,
        lon_rad: t.lon_rad,
        height_m: t.height_m,
        attitude_b: rins_core::attitude::Euler {
            pitch_rad: e(&t.pitch),
            roll_rad: e(&t.roll),
            yaw_rad: e(&t.yaw),
        },
        table_angle_rad: t.table0_rad,
        table_rate_rad_per_s: t.table_rate_rad_per_s,
        ..InitialState::default()
    };
    Ins::new(cfg, init).unwrap()
}

/// Feeds samples 0 … `n`, leaving out `gap` from sample 1 000 on; the loop and the
/// misalignment φ (rad) of its `C_s^n` against the truth, at the update where the samples
/// after the gap were integrated and at the end.
fn run(t: &Truth, gap: u64, n: u64) -> (Ins, f64, Vec3) {
    let mut ins = ins(t);
    let mut at_gap = None;
    for k in 0..n {
        if (1_000..1_000 + gap).contains(&k) {
            continue;
        }
        let (s, angle) = t.sample(k);
        let _ = ins.feed_sample(&s, angle);
        if at_gap.is_none() && ins.solution().gap.periods > 0 && !ins.holds_a_sample() {
            let sol = ins.solution();
            let phi = misalignment(&dcm_from_quat(&sol.nav.quat()), &t.c_sn(sol.time_s));
            at_gap = Some(phi.norm());
        }
    }
    let sol = ins.solution();
    let phi = misalignment(&dcm_from_quat(&sol.nav.quat()), &t.c_sn(sol.time_s));
    (ins, at_gap.unwrap_or(0.0), phi)
}

#[test]
fn a_bridged_gap_follows_the_body_and_reports_its_error() {
    let t = truth();
    let (clean, _, phi_clean) = run(&t, 0, 1_400);
    assert!(phi_clean.norm() < 1e-10, "{phi_clean:?}");
    assert_eq!(clean.solution().gap, Default::default());
    for gap in [3u64, 10, 50, 100] {
        let (ins, phi_at_gap, phi) = run(&t, gap, 1_400);
        let r = ins.solution().gap;
        println!(
            "gap of {gap}: attitude error {phi_at_gap:.2e} rad after it, {:.2e} at the end; \
             reported σ {:.2e} rad",
            phi.norm(),
            r.attitude_sigma_rad
        );
        assert_eq!((r.periods, r.bridged), (gap as u32, true), "{r:?}");
        assert_eq!(ins.status().filled_samples, gap as u32);
        // The bridge: a degree-5 fit whose error grows steeply with the gap (measured
        // 1.1e-12 rad for 3 samples and 5.9e-12 for 10, both at the run's floor, 2.4e-8 for
        // 50 and 1.4e-6 for 100). Bound 3× the measured.
        let bound = match gap {
            0..=10 => 2e-11,
            11..=50 => 7.2e-8,
            _ => 4.3e-6,
        };
        assert!(phi.norm() < bound, "gap of {gap}: {phi:?}");
        // The reported σ is that error's size (the change from the fit one degree lower,
        // an upper bound when the degrees converge): within a factor of 10 either way, or the
        // error at the floor.
        let s = r.attitude_sigma_rad;
        assert!(s.is_finite() && s >= 0.0);
        if phi_at_gap > 1e-10 {
            assert!(
                s > phi_at_gap / 10.0 && s < phi_at_gap * 10.0,
                "gap of {gap}: σ {s:e} vs {phi_at_gap:e}"
            );
        }
        assert!((r.attitude_var_rad2 - s * s).abs() <= 1e-12 * s * s);
    }
}

#[test]
fn a_lost_span_reports_the_rotation_the_hold_left_out() {
    // 300 samples (3 s) past the 100 bridged: the body is held, and the ship-like sway
    // turns it by up to several degrees in that time. The trapezoid of the body rates at the
    // two ends estimates that rotation; the attitude error it caused is of that size
    // (within a factor of 3 either way here).
    let t = truth();
    let (ins, phi_at_gap, _) = run(&t, 300, 1_600);
    let r = ins.solution().gap;
    println!(
        "lost 3 s: attitude error {phi_at_gap:.3e} rad, reported σ {:.3e} rad",
        r.attitude_sigma_rad
    );
    assert_eq!((r.periods, r.bridged), (301, false), "{r:?}");
    let s = r.attitude_sigma_rad;
    assert!(
        s > phi_at_gap / 3.0 && s < phi_at_gap * 3.0,
        "σ {s} vs {phi_at_gap}"
    );
    // On a static body the hold is exact and the estimate says so (a millionth of the
    // swaying body's).
    let still = Truth {
        pitch: Angle::fixed(0.0),
        roll: Angle::fixed(0.0),
        ..truth()
    };
    let (ins, phi_at_gap, _) = run(&still, 300, 1_600);
    let r = ins.solution().gap;
    // (The estimate's floor: the Earth's rate in s taken at the update before, 9e-8 rad.)
    println!(
        "static, lost 3 s: attitude error {phi_at_gap:.2e} rad, σ {:.2e}",
        r.attitude_sigma_rad
    );
    assert!(phi_at_gap < 1e-9 && r.attitude_sigma_rad < 1e-6, "{r:?}");
}

#[test]
fn a_quantised_encoder_costs_its_resolution_not_more() {
    // A 24-bit encoder (3.7e-7 rad a count), declared in the configuration, on a static body
    // on the turning table: the table's turn over a gap is a difference of two readings, so
    // its error (σ ≈ LSB/√6 = 1.5e-7 rad, about U) is in any gap that takes the turn from the
    // encoder. The bridge sees no body rotation about U above that noise and holds it, and
    // where the gyro's own fit of the whole U rotation agrees with the encoder's turn within
    // that noise it takes the gyro's (docs/physics.md §4.10): measured 1.6e-13 rad for 10
    // samples and 6.7e-12 rad for 50, σ reported 1.0e-6 and 5.0e-6 (conservative). Without
    // the gyro's total (the encoder's turn) it is 5.3e-8 and 1.5e-7 rad; undeclared, the fit
    // took the encoder's noise for motion: 1.6e-4 and 5e-2 rad. Bound 1e-9 rad, between the
    // two, and σ above the error.
    let still = Truth {
        pitch: Angle::fixed(0.0),
        roll: Angle::fixed(0.0),
        ..truth()
    };
    let lsb = std::f64::consts::TAU / f64::from(1u32 << 24);
    for gap in [10u64, 50] {
        let base = ins(&still);
        let cfg = InsConfig {
            encoder_resolution_rad: lsb,
            ..*base.config()
        };
        let init = InitialState {
            lat_rad: still.lat_rad,
            lon_rad: still.lon_rad,
            attitude_b: rins_core::attitude::Euler {
                pitch_rad: 0.0,
                roll_rad: 0.0,
                yaw_rad: 30.0 * DEG,
            },
            table_angle_rad: still.table0_rad,
            table_rate_rad_per_s: still.table_rate_rad_per_s,
            ..InitialState::default()
        };
        let mut ins = Ins::new(cfg, init).unwrap();
        for k in 0..3_000u64 {
            if (1_000..1_000 + gap).contains(&k) {
                continue;
            }
            let (s, angle) = still.sample(k);
            let _ = ins.feed_sample(&s, (angle / lsb).round() * lsb);
        }
        let sol = ins.solution();
        let phi = misalignment(&dcm_from_quat(&sol.nav.quat()), &still.c_sn(sol.time_s)).norm();
        println!(
            "24-bit encoder, gap of {gap}: {phi:.2e} rad, σ {:.2e}",
            sol.gap.attitude_sigma_rad
        );
        assert!(phi < 1e-9, "gap of {gap}: {phi}");
        assert!(sol.gap.attitude_sigma_rad > phi, "{:?}", sol.gap);
    }
}
