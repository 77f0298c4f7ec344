//! The scenario's navigation path run start to end without the real-time shell: the host's
//! reference for the target's numbers (`tests/same_numbers.rs`, `tests/telemetry_capture.rs`).
//! It calls exactly what the IMU and filter tasks call, in the same order, on the same
//! simulated parts: a filter job's outcome is applied at the start of the next sample.

use rins_core::ins::Solution;
use rins_core::navigator::NavigatorReport;
use rins_telemetry::AlignmentReport;

use super::nav::{NavCounters, NavLoop};
use super::scenario;
use crate::drivers::encoder::Encoder;
use crate::drivers::imu::Imu;
use crate::sim::encoder::SimEncoder;
use crate::sim::imu::SimImu;
use crate::sim::SimClock;

/// What the host run ends with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Replay {
    /// The final solution.
    pub solution: Solution,
    /// The navigation path's counters.
    pub counters: NavCounters,
    /// The navigator's report at the end (what the last alignment frame carries).
    pub alignment: AlignmentReport,
    /// The navigator's snapshot at the end of fine alignment.
    pub fine_end: Option<NavigatorReport>,
}

/// Runs every sample of the scenario; `None` if a configuration is refused (it is not).
/// `on_sample(k, nav)` is called after sample k with the navigation path at that point.
pub fn run(mut on_sample: impl FnMut(u32, &NavLoop)) -> Option<Replay> {
    let clock = SimClock::new();
    let truth = scenario::truth();
    let mut imu = Imu::new(
        SimImu::new(truth.clone(), &clock, &scenario::IMU_FAULTS),
        scenario::imu_config(),
    );
    imu.init(scenario::imu_config()).ok()?;
    let mut encoder = Encoder::new(SimEncoder::new(truth, &clock), scenario::encoder_config());
    let (mut nav, mut stage) = NavLoop::new(scenario::navigator_config()).ok()?;
    let mut answer = None;
    for k in 0..scenario::TOTAL_SAMPLES {
        if let Some(o) = answer.take() {
            let _ = nav.on_outcome(&o);
        }
        if let Some(job) = nav.next_fix_job() {
            answer = Some(stage.run(&job));
        }
        if let Some(job) = nav.on_sample(&mut imu, || encoder.read_angle_rad()).job() {
            answer = Some(stage.run(&job));
        }
        on_sample(k, &nav);
    }
    Some(Replay {
        solution: nav.solution(),
        counters: nav.counters(),
        alignment: nav.alignment_report(),
        fine_end: nav.fine_end(),
    })
}
