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

/// An alignment report with every option filled and every field non-trivial (the longest
/// one on the wire: large counters, all σ's present).
#[allow(dead_code)]
pub fn alignment(mode: rins_telemetry::AlignMode) -> rins_telemetry::AlignmentReport {
    use rins_telemetry::{AlignmentCounters, AlignmentReport};
    AlignmentReport {
        mode,
        time_s: 419.99999999969054,
        attitude_b: rins_core::attitude::Euler {
            pitch_rad: 0.0174,
            roll_rad: -0.0349,
            yaw_rad: 0.6458,
        },
        sigma_level_rad: Some([2.3e-5, 2.9e-5]),
        sigma_heading_rad: Some(7.4e-4),
        drift_s_rad_per_s: [-1.5e-13, 1.6e-15, 1.6e-13],
        bias_s_m_per_s2: [3.6e-10, -1.6e-10, -2.5e-10],
        sigma_drift_s_rad_per_s: Some([2.4e-8; 3]),
        sigma_bias_s_m_per_s2: Some([4.9e-4; 3]),
        counters: AlignmentCounters {
            zero_velocity_accepted: u32::MAX,
            zero_velocity_rejected: u32::MAX,
            position_accepted: u32::MAX,
            position_rejected: u32::MAX,
            filter_steps: u32::MAX,
            coarse_refused: u32::MAX,
            filter_lagged: u32::MAX,
            navigator_refused: u32::MAX,
        },
    }
}
