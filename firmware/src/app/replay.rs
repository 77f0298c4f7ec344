//! The scenario's navigation path run start to end without the real-time shell: the host's
//! reference for the target's numbers (`tests/same_numbers.rs`, `tests/telemetry_capture.rs`).
//! It calls exactly what the IMU and filter tasks call, in the same order, on the same
//! simulated parts: a filter job's outcome is applied at the start of the next sample, a
//! checkpoint is written after every [`warm::due`] sample, and (with [`Reset::At`]) the
//! self-check's reset is modelled as the target does it: the plant goes on
//! ([`scenario::REBOOT_SAMPLES`] unread), the IMU driver starts afresh, and the navigation
//! side and the filter come back from the checkpoint's bytes.

use rins_core::ins::Solution;
use rins_core::navigator::NavigatorReport;
use rins_telemetry::AlignmentReport;

use super::checkpoint::{Slots, CHECKPOINT_PAYLOAD_BYTES};
use super::nav::{NavCounters, NavLoop};
use super::{scenario, warm};
use crate::drivers::encoder::Encoder;
use crate::drivers::imu::Imu;
use crate::sim::encoder::SimEncoder;
use crate::sim::imu::SimImu;
use crate::sim::log::{LogAngle, LogFeed, LogFile};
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
    /// The checkpoint sequence number resumed from, if the run was reset.
    pub resumed_seq: Option<u32>,
    /// The plant's sample count at the end (the truth's clock).
    pub plant_samples: u32,
}

/// Whether the run is reset.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reset {
    /// Never.
    Never,
    /// After this many samples (the target's [`scenario::RESET_AT_SAMPLE`]).
    At(u32),
}

/// Runs the scenario as the target does, reset at [`scenario::RESET_AT_SAMPLE`] (the
/// default build); `None` if a configuration is refused (it is not).
pub fn run(on_sample: impl FnMut(u32, &NavLoop)) -> Option<Replay> {
    run_with(Reset::At(scenario::RESET_AT_SAMPLE), on_sample)
}

/// Runs every sample of the scenario. `on_sample(k, nav)` is called after sample k (the
/// plant's count before it) with the navigation path at that point.
pub fn run_with(reset: Reset, on_sample: impl FnMut(u32, &NavLoop)) -> Option<Replay> {
    run_plant(reset, None, on_sample)
}

/// The host reference of a log-fed QEMU run (`RINS_REPLAY_LOG`, `crate::sim::log`): the
/// plant's samples from the rins binary log `log` (its whole bytes), reset as the target
/// is; `None` if the log or a configuration is refused.
pub fn run_log(log: &'static [u8], on_sample: impl FnMut(u32, &NavLoop)) -> Option<Replay> {
    run_plant(Reset::At(scenario::RESET_AT_SAMPLE), Some(log), on_sample)
}

/// The log-fed plant's encoder angle in a host run (one run at a time).
static HOST_LOG_ANGLE: LogAngle = LogAngle::new();

fn run_plant(
    reset: Reset,
    log: Option<&'static [u8]>,
    mut on_sample: impl FnMut(u32, &NavLoop),
) -> Option<Replay> {
    let clock = SimClock::new();
    let truth = scenario::truth();
    let new_encoder = |clock| match log {
        None => SimEncoder::new(truth.clone(), clock),
        Some(_) => SimEncoder::from_log(truth.clone(), clock, &HOST_LOG_ANGLE),
    };
    let new_imu = |rem: Option<[f64; 6]>| {
        let mut sim = match log {
            None => SimImu::new(truth.clone(), &clock, &scenario::IMU_FAULTS),
            Some(bytes) => {
                let feed = LogFeed::open(
                    LogFile::Memory(bytes),
                    scenario::IMU_RATE_HZ,
                    &HOST_LOG_ANGLE,
                )
                .ok()?;
                SimImu::from_log(truth.clone(), feed, &clock, &scenario::IMU_FAULTS)
            }
        };
        if let Some(r) = rem {
            sim.restore_remainders(r);
        }
        Imu::new(sim).init(scenario::imu_config()).ok()
    };
    let mut imu = new_imu(None)?;
    let mut encoder = Encoder::new(new_encoder(&clock), scenario::encoder_config());
    let cfg = scenario::navigator_config();
    let fp = warm::fingerprint(&cfg);
    let (mut nav, mut stage) = NavLoop::new(cfg).ok()?;
    let mut slots = Slots::<CHECKPOINT_PAYLOAD_BYTES>::zeroed();
    let mut buf = [0u8; CHECKPOINT_PAYLOAD_BYTES];
    let mut answer = None;
    let mut resumed_seq = None;
    while clock.samples() < scenario::TOTAL_SAMPLES {
        let k = clock.samples();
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
        let n = clock.samples();
        if warm::due(n) {
            let _ = warm::save(
                &mut slots,
                &mut buf,
                fp,
                &nav,
                &stage,
                &warm::Health::default(),
            );
        }
        if reset == Reset::At(n) && resumed_seq.is_none() {
            // The reset: the part keeps sampling while the controller reboots.
            let rem = imu.release().remainders();
            clock.set(n + scenario::REBOOT_SAMPLES);
            imu = new_imu(Some(rem))?;
            encoder = Encoder::new(new_encoder(&clock), scenario::encoder_config());
            answer = None;
            let (snap, seq) = warm::resume(&slots, fp).ok()?;
            (nav, stage) = (snap.nav, snap.stage);
            if let Some(s) = nav.last_imu_seq() {
                imu.resume_sequence(s);
            }
            resumed_seq = Some(seq);
        }
    }
    Some(Replay {
        solution: nav.solution(),
        counters: nav.counters(),
        alignment: nav.alignment_report(),
        fine_end: nav.fine_end(),
        resumed_seq,
        plant_samples: clock.samples(),
    })
}
