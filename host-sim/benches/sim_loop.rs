//! Criterion benchmark of the whole simulated loop (issue 4's performance target): table
//! controller, servo, IMU synthesis, error model, `Ins` and the error of every update, on one
//! core, for one simulated hour of two §3 scenarios at 100 Hz (360 000 samples). The 72 h
//! figure of the README is the direct `rins-sim run` measurement; this is its per-hour
//! benchmark (times 72 it should agree, within the machine's drift).
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use criterion::{criterion_group, criterion_main, Criterion};
use rins_sim::run::run;
use rins_sim::scenario::{self, builtin};
use std::hint::black_box;

fn one_hour(name: &str) -> scenario::Scenario {
    let src = builtin::source(name)
        .expect("built-in scenario")
        .replace("duration_h = 72.0", "duration_h = 1.0");
    scenario::parse(&src, name).expect("valid scenario")
}

fn bench_loop(c: &mut Criterion) {
    let mut g = c.benchmark_group("sim_loop_1h_100hz");
    g.sample_size(20);
    for name in ["paper-3.1-no-rotation", "paper-3.2-z-axis"] {
        let sc = one_hour(name);
        g.bench_function(name, |b| {
            b.iter(|| black_box(run(black_box(&sc), &mut |_, _| {}).unwrap().summary.steps))
        });
    }
    g.finish();
}

criterion_group!(benches, bench_loop);
criterion_main!(benches);
