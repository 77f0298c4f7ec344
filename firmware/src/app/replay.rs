//! The scenario's navigation path run start to end without the real-time shell: the host's
//! reference for the target's numbers (`tests/same_numbers.rs`, `tests/telemetry_capture.rs`).
//! It calls exactly what the IMU task calls, in the same order, on the same simulated parts.

use rins_core::ins::Solution;

use super::nav::{NavCounters, NavLoop};
use super::scenario;
use crate::drivers::encoder::Encoder;
use crate::drivers::imu::Imu;
use crate::sim::encoder::SimEncoder;
use crate::sim::imu::SimImu;
use crate::sim::SimClock;

/// Runs every sample of the scenario; `None` if a configuration is refused (it is not).
/// `on_sample(k, solution)` is called after sample k with the solution at that point.
pub fn run(mut on_sample: impl FnMut(u32, &Solution)) -> Option<(Solution, NavCounters)> {
    let clock = SimClock::new();
    let truth = scenario::truth();
    let mut imu = Imu::new(
        SimImu::new(truth.clone(), &clock, &scenario::IMU_FAULTS),
        scenario::imu_config(),
    );
    imu.init(scenario::imu_config()).ok()?;
    let mut encoder = Encoder::new(SimEncoder::new(truth, &clock), scenario::encoder_config());
    let mut nav = NavLoop::new(scenario::ins()?, 0.0);
    for k in 0..scenario::TOTAL_SAMPLES {
        nav.on_sample(&mut imu, || encoder.read_angle_rad());
        on_sample(k, &nav.solution());
    }
    Some((nav.solution(), nav.counters()))
}
