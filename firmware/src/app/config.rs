//! The controller's configuration, board-independent (issue 17, item 4): the rates, the site,
//! the table axis and schedule, the navigator's and the drivers' settings. Both boards boot
//! from it; the QEMU board's simulated plant and self-check (`app::scenario`, under the
//! `qemu` feature) add the truth and the faults on top. A real board would take the site
//! from the uplink's `SetPosition` at its boot window and the rest from here.

use core::f64::consts::FRAC_1_SQRT_2;
use rins_core::attitude::Euler;
use rins_core::filter::FilterConfig;
use rins_core::ins::InsConfig;
use rins_core::navigator::{Base, NavigatorConfig};
use rins_core::strapdown::Vertical;
use rins_core::turntable::{ControllerConfig, Schedule, TableController};

use crate::drivers::encoder::EncoderConfig;
use crate::drivers::imu::ImuConfig;

/// IMU output rate (Hz). Set at build time with `RINS_IMU_RATE_HZ` (a divisor of 2000 up
/// to 1000; default 200).
pub const IMU_RATE_HZ: u32 = parse_rate(option_env!("RINS_IMU_RATE_HZ"));
/// Table control rate (Hz).
pub const CONTROL_RATE_HZ: u32 = 100;
/// Sub-samples per navigation update.
pub const SAMPLES_PER_UPDATE: u8 = 2;
/// A solution and a status frame every this many samples (1 s).
pub const TELEMETRY_EVERY_SAMPLES: u32 = IMU_RATE_HZ;
/// Latitude, longitude (deg) and height (m) of the site.
pub const SITE_DEG_DEG_M: (f64, f64, f64) = (39.9461, 140.0, 0.0);
/// Table rate (deg/s).
pub const TABLE_RATE_DEG_PER_S: f64 = 5.0;
/// The longest gap the loop bridges (`InsConfig::max_gap_fill`): 0.5 s of samples (100 at
/// 200 Hz), at most 100. The warm restart's gap (0.3 s: the checkpoint's age and the reboot)
/// is within it and is bridged from both sides.
pub const GAP_FILL: u8 = if IMU_RATE_HZ / 2 < 100 {
    (IMU_RATE_HZ / 2) as u8
} else {
    100
};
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

/// The navigator's yaw guess before the coarse solution (deg).
pub const YAW_GUESS_DEG: f64 = 0.0;
/// Coarse alignment span (s).
pub const COARSE_S: f64 = 120.0;
/// Fine alignment span (s); free navigation follows to the end of the run.
pub const FINE_S: f64 = 300.0;
/// Filter step (s): 2 Hz, 100 samples at 200 Hz.
pub const FILTER_PERIOD_S: f64 = 0.5;
/// σ of the zero-velocity measurement (m/s).
pub const ZERO_VELOCITY_SIGMA_M_PER_S: f64 = 1e-3;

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
