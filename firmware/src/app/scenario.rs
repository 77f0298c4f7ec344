//! The QEMU scenario: 10 minutes at rest at the paper's site, the IMU turning at 5 °/s about
//! the tilted axis U = (−1, 0, 1)/√2, with a few faults injected to show the loop carries on.
//!
//! The navigation is **not** told the attitude: the navigator starts from a yaw guess of
//! 0 (the body is at yaw 37°), aligns coarsely for [`COARSE_S`] (static double vector, each
//! sample turned into b by the encoder), then finely for [`FINE_S`] (the 15-state filter with
//! zero-velocity updates at 2 Hz), then navigates freely for the rest of the run.

use core::f64::consts::FRAC_1_SQRT_2;
use rins_core::attitude::Euler;
use rins_core::filter::FilterConfig;
use rins_core::ins::{InitialState, Ins, InsConfig};
use rins_core::navigator::{Base, NavigatorConfig};
use rins_core::strapdown::Vertical;
use rins_core::turntable::{ControllerConfig, Schedule, TableController};

use crate::drivers::encoder::EncoderConfig;
use crate::drivers::imu::ImuConfig;
use crate::sim::imu::ImuFault;
use crate::sim::truth::StaticSpin;

/// IMU output rate (Hz). Set at build time with `RINS_IMU_RATE_HZ` (a divisor of 2000 up
/// to 1000; default 200).
pub const IMU_RATE_HZ: u32 = parse_rate(option_env!("RINS_IMU_RATE_HZ"));
/// Table control rate (Hz).
pub const CONTROL_RATE_HZ: u32 = 100;
/// Sub-samples per navigation update.
pub const SAMPLES_PER_UPDATE: u8 = 2;
/// Simulated duration (s).
pub const DURATION_S: u32 = 600;
/// IMU samples in the run.
pub const TOTAL_SAMPLES: u32 = DURATION_S * IMU_RATE_HZ;
/// A solution and a status frame every this many samples (1 s).
pub const TELEMETRY_EVERY_SAMPLES: u32 = IMU_RATE_HZ;
/// Latitude, longitude (deg) and height (m) of the site.
pub const SITE_DEG_DEG_M: (f64, f64, f64) = (39.9461, 140.0, 0.0);
/// Table rate (deg/s).
pub const TABLE_RATE_DEG_PER_S: f64 = 5.0;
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

/// The longest gap the loop bridges (`InsConfig::max_gap_fill`): 0.5 s of samples (100 at
/// 200 Hz), at most 100. The warm restart's gap (0.3 s: the checkpoint's age and the reboot)
/// is within it and is bridged from both sides.
pub const GAP_FILL: u8 = if IMU_RATE_HZ / 2 < 100 {
    (IMU_RATE_HZ / 2) as u8
} else {
    100
};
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

// Evaluated at compile time only: a bad value fails the build, never the target.
#[allow(clippy::indexing_slicing)]
const fn parse_rate(s: Option<&str>) -> u32 {
    let Some(s) = s else { return 200 };
    let b = s.as_bytes();
    let mut i = 0;
    let mut v: u32 = 0;
    while i < b.len() {
        let d = b[i];
        assert!(d.is_ascii_digit(), "RINS_IMU_RATE_HZ: not a number");
        v = v * 10 + (d - b'0') as u32;
        i += 1;
    }
    assert!(
        v >= 10 && v <= 1000 && 2000 % v == 0 && v % CONTROL_RATE_HZ == 0,
        "RINS_IMU_RATE_HZ: a divisor of 2000, a multiple of 100, at most 1000"
    );
    v
}

/// Table axis U in b.
pub const TABLE_AXIS_B: [f64; 3] = [-FRAC_1_SQRT_2, 0.0, FRAC_1_SQRT_2];

/// True body yaw (deg): the navigator is not told it.
pub const TRUE_YAW_DEG: f64 = 37.0;
/// The navigator's yaw guess before the coarse solution (deg).
pub const YAW_GUESS_DEG: f64 = 0.0;
/// Coarse alignment span (s).
pub const COARSE_S: f64 = 120.0;
/// Fine alignment span (s); free navigation follows until [`DURATION_S`].
pub const FINE_S: f64 = 300.0;
/// Filter step (s): 2 Hz, 100 samples at 200 Hz.
pub const FILTER_PERIOD_S: f64 = 0.5;
/// σ of the zero-velocity measurement (m/s).
pub const ZERO_VELOCITY_SIGMA_M_PER_S: f64 = 1e-3;

/// True body attitude (the simulated plant's): pitch 1°, roll −2°, yaw 37°.
pub fn attitude_b() -> Euler {
    Euler {
        pitch_rad: 1f64.to_radians(),
        roll_rad: (-2f64).to_radians(),
        yaw_rad: TRUE_YAW_DEG.to_radians(),
    }
}

/// Table rate (rad/s).
pub fn table_rate_rad_per_s() -> f64 {
    TABLE_RATE_DEG_PER_S.to_radians()
}

/// The loop's configuration.
pub fn ins_config() -> InsConfig {
    InsConfig {
        imu_rate_hz: f64::from(IMU_RATE_HZ),
        samples_per_update: SAMPLES_PER_UPDATE,
        table_axis_b: TABLE_AXIS_B,
        max_gap_fill: GAP_FILL,
        ..InsConfig::default()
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

/// The navigator's configuration: the known position (the site), the encoder angle at
/// power-on, a static base, and an attitude guess that is only the yaw [`YAW_GUESS_DEG`],
/// level: nothing of the true attitude. The filter's priors are the core's defaults (level
/// 1 mrad, heading 1°, drift 0.005 °/h, bias 50 µg, ARW 0.002 °/√h, VRW 20 µg/√Hz): the plant's
/// sensors are perfect, so these only set how much the filter would trust a correction.
pub fn navigator_config() -> NavigatorConfig {
    let (lat, lon, h) = SITE_DEG_DEG_M;
    let ins = ins_config();
    let mut cfg = NavigatorConfig::at(lat.to_radians(), lon.to_radians(), h);
    cfg.ins = ins;
    cfg.attitude_guess = Euler {
        yaw_rad: YAW_GUESS_DEG.to_radians(),
        ..Euler::default()
    };
    cfg.table_angle_rad = 0.0;
    cfg.base = Base::Static {
        zero_velocity_sigma_m_per_s: ZERO_VELOCITY_SIGMA_M_PER_S,
    };
    cfg.coarse_s = COARSE_S;
    cfg.fine_s = FINE_S;
    cfg.heading_sigma_done_rad = None;
    cfg.filter_period_s = FILTER_PERIOD_S;
    cfg.filter = FilterConfig {
        vertical_hold: matches!(ins.vertical, Vertical::Hold),
        ..FilterConfig::default()
    };
    cfg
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

/// IMU driver settings.
pub fn imu_config() -> ImuConfig {
    ImuConfig {
        rate_hz: IMU_RATE_HZ,
    }
}

/// Encoder driver settings.
pub fn encoder_config() -> EncoderConfig {
    EncoderConfig::default()
}

/// The table controller: continuous rotation, spun up within one tick.
pub fn controller() -> Option<TableController> {
    let schedule = Schedule::continuous(TABLE_AXIS_B, table_rate_rad_per_s(), 100.0).ok()?;
    let cfg = ControllerConfig {
        control_rate_hz: f64::from(CONTROL_RATE_HZ),
        ..ControllerConfig::default()
    };
    TableController::new(&schedule, cfg).ok()
}
