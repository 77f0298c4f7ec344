//! Criterion benchmarks of the 15-state filter (docs/physics.md §10): one filter step of the
//! fine alignment (propagate + zero-velocity update + feedback) and the propagation alone,
//! with the default configuration (vertical hold) at 39.95° N, the table turning.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use criterion::{criterion_group, criterion_main, Criterion};
use rins_core::attitude::rodrigues;
use rins_core::filter::{Eskf, FilterConfig, Propagation};
use rins_core::Vec3;
use std::hint::black_box;

const LAT: f64 = 0.697_28; // 39.95°
const INPUTS: usize = 16;

/// Steps 0.5 s apart (the navigator's filter period): the table turning at 5 °/s about a
/// tilted axis, so `C_s^n` turns; the body at rest, f^n ≈ [0, 0, 9.8].
fn inputs() -> [Propagation; INPUTS] {
    let axis = Vec3::new(-1.0, 0.0, 1.0).normalize();
    let c_bn = rodrigues(&Vec3::z(), 0.52);
    std::array::from_fn(|k| Propagation {
        dt_s: 0.5,
        c_sn_mean: c_bn * rodrigues(&axis, 0.3 + 0.0436 * k as f64),
        f_n_mean_m_per_s2: Vec3::new(1e-4, -2e-4, 9.8),
        v_n_m_per_s: Vec3::zeros(),
        lat_rad: LAT,
        height_m: 10.0,
    })
}

fn bench_step(c: &mut Criterion) {
    let steps = inputs();
    let v = [Vec3::new(1e-4, -2e-4, 0.0), Vec3::new(-1e-4, 1e-4, 0.0)];
    let mut f = Eskf::new(&FilterConfig::default(), LAT, 10.0).unwrap();
    let mut k = 0usize;
    c.bench_function("filter_step_propagate_zupt_feedback", |b| {
        // P evolves from iteration to iteration, as in the loop.
        b.iter(|| {
            k = k.wrapping_add(1);
            f.propagate(black_box(&steps[k % INPUTS])).unwrap();
            let u = f.zero_velocity(black_box(&v[k % 2]), 1e-3).unwrap();
            black_box((u.is_accepted(), f.take_correction()))
        })
    });
    // Every update of the figure above must have been accepted (a rejected one is cheaper).
    assert!(f.zero_velocity(&v[0], 1e-3).unwrap().is_accepted());
}

fn bench_propagate(c: &mut Criterion) {
    let steps = inputs();
    let mut f = Eskf::new(&FilterConfig::default(), LAT, 10.0).unwrap();
    let mut k = 0usize;
    c.bench_function("filter_propagate", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            f.propagate(black_box(&steps[k % INPUTS])).unwrap();
        })
    });
}

criterion_group!(benches, bench_step, bench_propagate);
criterion_main!(benches);
