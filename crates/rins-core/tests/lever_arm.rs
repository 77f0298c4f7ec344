//! The loop removes the size effect of an accelerometer off the table axis (docs/physics.md
//! §5): `θ̈U×r + θ̇²U×(U×r)`, from the encoder rate. A loop told the lever arm and fed the
//! samples with the size effect in them must navigate as a loop without lever arm fed the
//! clean samples.
#![allow(missing_docs, clippy::unwrap_used)]

use rins_core::ins::{InitialState, Ins, InsConfig};
use rins_core::sensors::{ImuSample, ImuStatus};
use rins_core::Vec3;

const DT_S: f64 = 0.01;
/// Table rate (rad/s): 30 °/s, so the centripetal term is 0.027 m/s² at 0.1 m.
const W: f64 = core::f64::consts::FRAC_PI_6;

fn clean(seq: u32) -> ImuSample {
    ImuSample {
        dtheta_rad: [0.0, 5.6e-7, 4.7e-7 + W * DT_S],
        dvel_m_per_s: [0.0, 0.0, 0.098],
        dt_s: DT_S,
        seq,
        status: ImuStatus::OK,
    }
}

fn ins(r_s_m: [f64; 3]) -> Ins {
    let init = InitialState {
        lat_rad: 0.7,
        table_rate_rad_per_s: W,
        ..InitialState::default()
    };
    let cfg = InsConfig {
        lever_arm_s_m: r_s_m,
        gyro_range_rad_per_s: 10.0,
        // The samples repeat bit for bit while the table turns: not frozen data here.
        detect_frozen: false,
        ..InsConfig::default()
    };
    Ins::new(cfg, init).unwrap()
}

#[test]
fn the_size_effect_is_removed_at_constant_table_rate() {
    let r = Vec3::new(0.1, -0.05, 0.02);
    let u = Vec3::z();
    // At constant rate only the centripetal term: θ̇²U×(U×r), constant in s.
    let size = u.cross(&u.cross(&r)) * (W * W);
    let (mut told, mut plain, mut blind) = (ins(r.into()), ins([0.0; 3]), ins([0.0; 3]));
    for k in 0..2000u32 {
        let angle = W * DT_S * f64::from(k + 1);
        let mut s = clean(k);
        for (i, d) in s.dvel_m_per_s.iter_mut().enumerate() {
            *d += size[i] * DT_S;
        }
        told.feed_sample(&s, angle).unwrap();
        blind.feed_sample(&s, angle).unwrap();
        plain.feed_sample(&clean(k), angle).unwrap();
    }
    let dv = |a: &Ins, b: &Ins| (a.nav().v_n() - b.nav().v_n()).norm();
    // Without the compensation the 0.027 m/s² turns into 0.1 m/s within 20 s (measured; it
    // rotates with the table, so it partly averages out); compensated, the difference is
    // rounding (measured 3e-16 m/s over 2000 samples; bound 1e-9).
    let (err_told, err_blind) = (dv(&told, &plain), dv(&blind, &plain));
    println!("told {err_told:.2e} m/s, not told {err_blind:.2e} m/s");
    assert!(err_told < 1e-9, "{err_told}");
    assert!(err_blind > 1e-3, "{err_blind}");
}

#[test]
fn the_tangential_term_follows_the_encoder_acceleration() {
    // The table speeds up at 1 rad/s² from rest: θ̈U×r appears, read from the change of the
    // encoder rate; the loop told the lever arm again matches the clean loop, to the half-
    // sample lag of the θ̈ estimate: the first sample's θ̈U×r·dt is 1e-3 m/s, of which half is
    // missed (measured 5.0e-4 m/s over 2 s; bound 2e-3).
    let r = Vec3::new(0.1, 0.0, 0.0);
    let u = Vec3::z();
    let acc = 1.0;
    let init = InitialState {
        lat_rad: 0.7,
        ..InitialState::default()
    };
    let cfg = |r_s_m: [f64; 3]| InsConfig {
        lever_arm_s_m: r_s_m,
        gyro_range_rad_per_s: 10.0,
        detect_frozen: false,
        ..InsConfig::default()
    };
    let mut told = Ins::new(cfg(r.into()), init).unwrap();
    let mut plain = Ins::new(cfg([0.0; 3]), init).unwrap();
    for k in 0..200u32 {
        let (t0, t1) = (f64::from(k) * DT_S, f64::from(k + 1) * DT_S);
        let angle = 0.5 * acc * t1 * t1;
        let rate_mid = acc * 0.5 * (t0 + t1);
        let size = u.cross(&r) * acc + u.cross(&u.cross(&r)) * (rate_mid * rate_mid);
        let mut s = clean(k);
        s.dtheta_rad[2] = 4.7e-7 + 0.5 * acc * (t1 * t1 - t0 * t0);
        let c = s;
        for (i, d) in s.dvel_m_per_s.iter_mut().enumerate() {
            *d += size[i] * DT_S;
        }
        told.feed_sample(&s, angle).unwrap();
        plain.feed_sample(&c, angle).unwrap();
    }
    let d = (told.nav().v_n() - plain.nav().v_n()).norm();
    println!("spin-up: velocity difference {d:.2e} m/s");
    assert!(d < 2e-3, "{d}");
}

#[test]
fn a_lost_span_does_not_inflate_the_table_rate() {
    // 60 samples lost (beyond max_gap_fill, 50): the encoder's turn across the rejoin spans
    // 61 periods, not one. Read as one, the rate would be 61× too high and its square would
    // leave a step of centimetres per second per lost span at 0.1 m and 5 °/s (3.7 mm/s for
    // 20 samples); the loop told the lever arm
    // must stay on the clean loop through the same gap.
    let r = Vec3::new(0.1, 0.0, 0.0);
    let u = Vec3::z();
    let size = u.cross(&u.cross(&r)) * (W * W);
    let (mut told, mut plain) = (ins(r.into()), ins([0.0; 3]));
    for k in 0..1000u32 {
        if (500..560).contains(&k) {
            continue;
        }
        let angle = W * DT_S * f64::from(k + 1);
        let mut s = clean(k);
        for (i, d) in s.dvel_m_per_s.iter_mut().enumerate() {
            *d += size[i] * DT_S;
        }
        let a = told.feed_sample(&s, angle);
        let b = plain.feed_sample(&clean(k), angle);
        assert_eq!(a.is_ok(), b.is_ok(), "sample {k}");
    }
    assert_eq!(told.status().lost_samples, 61);
    let d = (told.nav().v_n() - plain.nav().v_n()).norm();
    // Rounding only (measured below 1e-15 m/s); the bug gave 3.7e-3 m/s.
    assert!(d < 1e-9, "{d}");
}
