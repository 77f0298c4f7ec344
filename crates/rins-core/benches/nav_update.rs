//! Criterion benchmarks of the navigation hot path: one N = 2 update, and one IMU sample
//! through the validated loop (half of which run the update).
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use criterion::{criterion_group, criterion_main, Criterion};
use rins_core::ins::{InitialState, Ins, InsConfig, Step};
use rins_core::sensors::{ImuSample, ImuStatus};
use rins_core::strapdown::{Mechanisation, NavState, Subsamples, Vertical};
use rins_core::Vec3;
use std::hint::black_box;

fn spinning_samples() -> [ImuSample; 2] {
    // A tilted table at 5 °/s on a static body at 40° N (representative increments).
    let mk = |seq: u32, a: f64| ImuSample {
        dtheta_rad: [-6.17e-4 + 1e-9 * a, 3.9e-7, 6.17e-4],
        dvel_m_per_s: [0.0281 + 1e-5 * a, 1e-4, 0.0924],
        dt_s: 0.01,
        seq,
        status: ImuStatus::OK,
    };
    [mk(0, 0.0), mk(1, 1.0)]
}

fn bench_update(c: &mut Criterion) {
    let state = NavState {
        q_sn: [0.9, 0.1, -0.2, 0.37].map(|x| x / (0.81f64 + 0.01 + 0.04 + 0.1369).sqrt()),
        v_n_m_per_s: [3.0, 4.0, 0.0],
        lat_rad: 0.697,
        lon_rad: 2.44,
        height_m: 10.0,
    };
    let mut mech = Mechanisation::new(state, Vertical::Hold);
    let mut subs = Subsamples::default();
    for s in spinning_samples() {
        subs.push(Vec3::from(s.dtheta_rad), Vec3::from(s.dvel_m_per_s), s.dt_s);
    }
    c.bench_function("mechanisation_update_n2", |b| {
        // The state evolves from iteration to iteration, as in the loop.
        b.iter(|| black_box(mech.step(black_box(&subs.interval()))))
    });
}

fn bench_feed(c: &mut Criterion) {
    let cfg = InsConfig {
        table_axis_b: [
            -std::f64::consts::FRAC_1_SQRT_2,
            0.0,
            std::f64::consts::FRAC_1_SQRT_2,
        ],
        ..InsConfig::default()
    };
    let init = InitialState {
        lat_rad: 0.697,
        lon_rad: 2.44,
        ..InitialState::default()
    };
    let mut ins = Ins::new(cfg, init).expect("valid configuration");
    let [mut a, mut b2] = spinning_samples();
    let mut seq = 0u32;
    c.bench_function("ins_feed_one_sample", |b| {
        b.iter(|| {
            let s = if seq % 2 == 0 { &mut a } else { &mut b2 };
            s.seq = seq;
            seq = seq.wrapping_add(1);
            let r = ins.feed(black_box(s), black_box(0.1));
            black_box(matches!(r, Ok(Step::Updated(_))))
        })
    });
}

criterion_group!(benches, bench_update, bench_feed);
criterion_main!(benches);
