//! The QEMU scenario: 10 minutes at rest at the paper's site, the IMU turning at 5 °/s about
//! the tilted axis U = (−1, 0, 1)/√2, with a few faults injected to show the loop carries on.
//!
//! The navigation is **not** told the attitude: the navigator starts from a yaw guess of
//! 0 (the body is at yaw 37°), aligns coarsely for [`COARSE_S`] (static double vector, each
//! sample turned into b by the encoder), then finely for [`FINE_S`] (the 15-state filter with
//! zero-velocity updates at 2 Hz), then navigates freely for the rest of the run.

use rins_core::attitude::Euler;
use rins_core::ins::{InitialState, Ins};

use crate::sim::imu::ImuFault;
use crate::sim::truth::StaticSpin;

/// The configuration both boards boot from; the scenario adds the truth and the faults.
pub use super::config::*;

/// Simulated duration (s).
pub const DURATION_S: u32 = 600;
/// IMU samples in the run.
pub const TOTAL_SAMPLES: u32 = DURATION_S * IMU_RATE_HZ;
/// Samples whose IMU frame is corrupted in the run: a CRC error, a status fault, a hung bus
/// (a burst read that times out, [`BUS_HANG_AT_SAMPLE`]) and a 10-sample gap in free
/// navigation (ten frames in a row failing their CRC, from [`GAP_AT_SAMPLE`]): each is
/// bridged from both sides (docs/physics.md §4.10).
pub const IMU_FAULTS: [(u32, ImuFault); 3 + GAP_SAMPLES as usize] = imu_faults();
/// The sample whose burst read hangs the bus once (270 s, in fine alignment).
pub const BUS_HANG_AT_SAMPLE: u32 = 9 * TOTAL_SAMPLES / 20;
/// The first sample of the 10-sample gap (480 s, free navigation).
pub const GAP_AT_SAMPLE: u32 = 4 * TOTAL_SAMPLES / 5;
/// Its length (samples).
pub const GAP_SAMPLES: u32 = 10;

// Evaluated at compile time only (it builds a `const`): an index out of range fails the
// build, it cannot panic at run time.
#[allow(clippy::indexing_slicing)]
const fn imu_faults() -> [(u32, ImuFault); 3 + GAP_SAMPLES as usize] {
    let mut f = [(TOTAL_SAMPLES / 4, ImuFault::BitFlip); 3 + GAP_SAMPLES as usize];
    f[1] = (TOTAL_SAMPLES / 2, ImuFault::GyroFault);
    f[2] = (BUS_HANG_AT_SAMPLE, ImuFault::BusHang);
    let mut i = 0;
    while i < GAP_SAMPLES {
        f[3 + i as usize] = (GAP_AT_SAMPLE + i, ImuFault::BitFlip);
        i += 1;
    }
    f
}

/// The sample whose task is made to overrun its period once (busy for 1.5 periods).
pub const OVERRUN_AT_SAMPLE: u32 = 3 * TOTAL_SAMPLES / 4;
/// The self-check's system reset (AIRCR SYSRESETREQ) in mid-navigation: after this many
/// samples (500.5 s, half a second after the checkpoint at 500.25 s), on the first boot
/// only. The warm restart resumes from the checkpoint (`app::warm`).
pub const RESET_AT_SAMPLE: u32 = 5 * TOTAL_SAMPLES / 6 + IMU_RATE_HZ / 2;
/// Samples the simulated IMU produces while the controller reboots (50 ms, a model: the
/// reset, startup and `init`; the plant's clock counts samples, not time).
pub const REBOOT_SAMPLES: u32 = IMU_RATE_HZ / 20;
/// The reset test of this build (`RINS_RESET_TEST`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ResetTest {
    /// `resume` (the default): AIRCR SYSRESETREQ at [`RESET_AT_SAMPLE`]; the checkpoint is
    /// valid and navigation goes on.
    Resume,
    /// `corrupt`: the same reset also flips a bit in both checkpoint slots; the controller
    /// must refuse them and align again.
    Corrupt,
    /// `watchdog`: at [`RESET_AT_SAMPLE`] the IMU task hangs (a stuck task, no reset
    /// requested). The other tasks starve, nobody feeds the watchdog, and it resets the
    /// board. The checkpoint is then seconds old: beyond the bridge but within
    /// `app::nav::MAX_RESUME_GAP_SAMPLES`, so navigation resumes and holds through the gap.
    Watchdog,
}

/// This build's reset test.
pub const RESET_TEST: ResetTest = parse_reset_test(option_env!("RINS_RESET_TEST"));
/// Whether the reset also damages both checkpoint copies ([`ResetTest::Corrupt`]).
pub const RESET_CORRUPTS_CHECKPOINT: bool = matches!(RESET_TEST, ResetTest::Corrupt);
/// A recorded IMU log (a rins binary log at the board's rate, `rins-sim export … --format
/// rins-bin`) to feed the plant instead of the closed form: its absolute path on the host,
/// set at build time with `RINS_REPLAY_LOG` and read by semihosting (`sim::log`).
pub const REPLAY_LOG: Option<&str> = option_env!("RINS_REPLAY_LOG");

/// `RINS_RESET_TEST` at compile time: unset or `resume`, `corrupt`, `watchdog`; anything
/// else fails the build.
const fn parse_reset_test(s: Option<&str>) -> ResetTest {
    let Some(s) = s else {
        return ResetTest::Resume;
    };
    if same(s.as_bytes(), b"corrupt") {
        ResetTest::Corrupt
    } else if same(s.as_bytes(), b"watchdog") {
        ResetTest::Watchdog
    } else {
        assert!(
            same(s.as_bytes(), b"resume"),
            "RINS_RESET_TEST: `resume`, `corrupt` or `watchdog`"
        );
        ResetTest::Resume
    }
}

const fn same(mut a: &[u8], mut b: &[u8]) -> bool {
    loop {
        match (a.split_first(), b.split_first()) {
            (None, None) => return true,
            (Some((x, ra)), Some((y, rb))) if *x == *y => {
                a = ra;
                b = rb;
            }
            _ => return false,
        }
    }
}

/// True body yaw (deg): the navigator is not told it.
pub const TRUE_YAW_DEG: f64 = 37.0;
/// True body attitude (the simulated plant's): pitch 1°, roll −2°, yaw 37°.
pub fn attitude_b() -> Euler {
    Euler {
        pitch_rad: 1f64.to_radians(),
        roll_rad: (-2f64).to_radians(),
        yaw_rad: TRUE_YAW_DEG.to_radians(),
    }
}

/// The true (and initial) state; the table starts at angle 0 already turning.
pub fn initial_state() -> InitialState {
    let (lat, lon, h) = SITE_DEG_DEG_M;
    InitialState {
        lat_rad: lat.to_radians(),
        lon_rad: lon.to_radians(),
        height_m: h,
        attitude_b: attitude_b(),
        table_angle_rad: 0.0,
        table_rate_rad_per_s: table_rate_rad_per_s(),
        ..InitialState::default()
    }
}

/// A loop started from the true state (the bench's; the application aligns with
/// [`navigator`]), or `None` if the core refuses the configuration (it does not).
pub fn ins() -> Option<Ins> {
    Ins::new(ins_config(), initial_state()).ok()
}

/// The truth.
pub fn truth() -> StaticSpin {
    let init = initial_state();
    StaticSpin::new(
        init.lat_rad,
        init.height_m,
        &init.attitude_b,
        TABLE_AXIS_B,
        table_rate_rad_per_s(),
        init.table_angle_rad,
        1.0 / f64::from(IMU_RATE_HZ),
    )
}
