//! A static navigation run on a two-axis table (docs/physics.md §6.7): the IMU of
//! [`DualStaticImu`] through the core's loop, and the position and sensor-attitude errors
//! against the truth (the same outcome as `static_run`'s).
//!
//! The loop navigates in s and takes one table angle; given 0 (and its default axis) it
//! reports `C_s^n` as the body attitude, which is what is compared here. Position and
//! velocity do not depend on the table angle at all: the mechanisation runs in s. Turning
//! `C_s^n` into `C_b^n` with both encoder angles is the part of issue 15 that the loop does
//! not have yet.

use rins_core::attitude::{quat_from_dcm, Euler};
use rins_core::ins::{InitialState, Ins, InsConfig, Step};
use rins_core::sensors::ImuSensor;
use rins_core::turntable::dual::DualSchedule;

use crate::errors::StaticTruth;
use crate::imu::{ConstantErrors, DualStaticImu};
use crate::static_run::{RunError, StaticOutcome};

/// What to run.
#[derive(Clone, Debug, PartialEq)]
pub struct DualRun {
    /// Latitude (deg).
    pub lat_deg: f64,
    /// Longitude (deg).
    pub lon_deg: f64,
    /// Body attitude.
    pub attitude_b: Euler,
    /// Duration (h).
    pub duration_h: f64,
    /// IMU rate (Hz).
    pub imu_rate_hz: f64,
    /// The table.
    pub schedule: DualSchedule,
    /// Constant sensor errors.
    pub errors: ConstantErrors,
}

/// Runs `run`. The outcome is `static_run`'s, with the attitude error that of the sensor
/// frame, `|rotvec(q_sn,true* ⊗ q_sn)|` (arcsec).
pub fn run_dual_static(run: &DualRun) -> Result<StaticOutcome, RunError> {
    let lat = run.lat_deg.to_radians();
    let lon = run.lon_deg.to_radians();
    let dt = 1.0 / run.imu_rate_hz;
    let cfg = InsConfig {
        imu_rate_hz: run.imu_rate_hz,
        ..InsConfig::default()
    };
    let init = InitialState {
        lat_rad: lat,
        lon_rad: lon,
        height_m: 0.0,
        attitude_b: run.attitude_b,
        ..InitialState::default()
    };
    let mut ins = Ins::new(cfg, init).map_err(RunError::Config)?;
    let mut imu = DualStaticImu::new(lat, run.attitude_b, &run.schedule, run.errors, dt);
    let truth = StaticTruth::new(lat, lon, &run.attitude_b);
    let samples = (run.duration_h * 3600.0 * run.imu_rate_hz).round() as u64;
    let mut out = StaticOutcome::starting_at(truth.error(&ins.solution()));
    for _ in 0..samples {
        let sample = imu.read_sample().unwrap_or_else(|e| match e {});
        if let Step::Updated(sol) = ins.feed(&sample, 0.0).map_err(RunError::Ins)? {
            let mut e = truth.error(&sol);
            let q_true = quat_from_dcm(&imu.c_sn_at(sol.time_s));
            let dq = q_true.conjugate() * sol.nav.quat();
            e.attitude_arcsec =
                2.0 * dq.imag().norm().atan2(dq.w.abs()) * crate::errors::RAD_TO_ARCSEC;
            out.record(e, sol.updates);
        }
    }
    Ok(out)
}
