//! Runs the N = 2 update in a loop (for profiling with callgrind or perf).
#![allow(missing_docs)]
use rins_core::strapdown::{Mechanisation, NavState, Subsamples, Vertical};
use rins_core::Vec3;
fn main() {
    let state = NavState {
        q_sn: [1.0, 0.0, 0.0, 0.0],
        v_n_m_per_s: [3.0, 4.0, 0.0],
        lat_rad: 0.697,
        lon_rad: 2.44,
        height_m: 10.0,
    };
    let mut mech = Mechanisation::new(state, Vertical::Hold);
    let mut subs = Subsamples::default();
    subs.push(
        Vec3::new(-6.17e-4, 3.9e-7, 6.17e-4),
        Vec3::new(0.0281, 1e-4, 0.0924),
        0.01,
    );
    subs.push(
        Vec3::new(-6.17e-4, 3.9e-7, 6.17e-4),
        Vec3::new(0.0281, 1e-4, 0.0924),
        0.01,
    );
    let n: u32 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    for _ in 0..n {
        let _ = mech.step(&subs.interval());
    }
    println!("{:?}", std::hint::black_box(mech.state.lat_rad));
}
