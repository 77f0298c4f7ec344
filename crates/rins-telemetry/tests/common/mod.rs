//! What both telemetry test files build their frames from.

use rins_core::ins::{InitialState, Ins, InsConfig, Solution};

/// The solution of a freshly started loop at a site with every field non-trivial
/// (latitude, longitude, height and table angle all non-zero).
pub fn solution() -> Solution {
    let init = InitialState {
        lat_rad: 0.697,
        lon_rad: 2.443,
        height_m: 12.5,
        table_angle_rad: 1.25,
        ..InitialState::default()
    };
    Ins::new(InsConfig::default(), init)
        .expect("default configuration")
        .solution()
}
