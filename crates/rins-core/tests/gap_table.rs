//! A gap too long to bridge keeps the table (docs/physics.md (4.18a)): its periods go on the
//! clock, the body's motion is held, and the sensor attitude is turned by the encoder's
//! rotation over them. For a static body on a table at a constant rate this is exact: after
//! the gap the loop's `C_s^n` matches the truth as closely as a clean run's. Without the
//! turn it would be off by the table's rotation over the gap (degrees).
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::attitude::dcm_from_quat;
use rins_core::ins::{InitialState, Ins, InsConfig};
use rins_core::Vec3;
use synth::{misalignment, Truth, DEG};

mod synth;

/// A static body (pitch 1°, roll −2°, yaw 37°) on a table tilted 45° in the x–z plane,
/// turning at `rate_deg_per_s`.
fn truth(rate_deg_per_s: f64) -> Truth {
    Truth {
        axis_b: Vec3::new(-1.0, 0.0, 1.0).normalize(),
        table0_rad: 0.3,
        table_rate_rad_per_s: rate_deg_per_s * DEG,
        ..Truth::static_at(39.9461 * DEG, [1.0, -2.0, 37.0])
    }
}

/// Feeds `n` samples of `t`, leaving out `gap` samples from `from` on; the loop and the
/// misalignment φ (rad, n) of its `C_s^n` at the end against the truth.
fn run(t: &Truth, n: u64, from: u64, gap: u64) -> (Ins, Vec3) {
    let cfg = InsConfig {
        table_axis_b: t.axis_b.into(),
        max_gap_fill: 2,
        ..InsConfig::default()
    };
    let init = InitialState {
        lat_rad: t.lat_rad,
        lon_rad: t.lon_rad,
        height_m: t.height_m,
        attitude_b: rins_core::attitude::Euler {
            pitch_rad: t.pitch.a0,
            roll_rad: t.roll.a0,
            yaw_rad: t.yaw.a0,
        },
        table_angle_rad: t.table0_rad,
        table_rate_rad_per_s: t.table_rate_rad_per_s,
        ..InitialState::default()
    };
    let mut ins = Ins::new(cfg, init).unwrap();
    for k in 0..n {
        if (from..from + gap).contains(&k) {
            continue;
        }
        let (s, angle) = t.sample(k);
        // The first sample after the gap is refused until the next confirms the count.
        let _ = ins.feed_sample(&s, angle);
    }
    let sol = ins.solution();
    let c_sn = dcm_from_quat(&sol.nav.quat());
    let phi = misalignment(&c_sn, &t.c_sn(sol.time_s));
    (ins, phi)
}

#[test]
fn a_long_gap_keeps_the_table_and_the_clock() {
    // 5 °/s: 150 samples lost (1.5 s, 7.5° of table); 30 °/s: 800 samples (8 s, 240°, more
    // than half a turn, so the encoder's wrapped difference alone (−120°) would be wrong:
    // the last sample's table rate picks the right turn).
    // Each gap starting after an even and an odd number of samples: with N = 2 the odd one
    // leaves a sample pending in the buffer across the gap.
    for (rate, gap, from) in [
        (5.0, 150u64, 3_000u64),
        (5.0, 150, 3_001),
        (30.0, 800, 3_000),
        (30.0, 800, 3_001),
    ] {
        let t = truth(rate);
        let n = 6_000;
        let (clean, phi_clean) = run(&t, n, 0, 0);
        let (ins, phi) = run(&t, n, from, gap);
        let st = ins.solution().status;
        println!(
            "{rate} °/s, gap {gap} from {from}: φ {:?} rad (clean {:?}), {st:?}",
            phi, phi_clean
        );
        // The gap and the refused first sample after it, on the clock.
        assert_eq!(st.lost_samples, gap as u32 + 1, "{st:?}");
        assert!((ins.time_s() - clean.time_s()).abs() < 1e-9);
        // The gap's table turn is exact here (the synthetic encoder has no quantisation) and
        // the body is static, so what is left is the clean run's floor, 1e-12 rad. Bound
        // 1e-11 rad: a lost turn would leave 0.13 rad (7.5°) or 4.2 rad (240°), and a
        // pending sample integrated in the wrong frame (its body rate composed after the
        // turn instead of before) 8e-8 rad at 5 °/s, as measured before it was re-expressed.
        assert!((phi - phi_clean).norm() < 1e-11, "{phi:?} vs {phi_clean:?}");
        let v = Vec3::from(ins.solution().nav.v_n_m_per_s);
        assert!(v.norm() < 1e-6, "{v:?}");
    }
}
