//! A static navigation run on a two-axis table (docs/physics.md §6.7): the IMU of
//! [`DualStaticImu`] through the core's loop, the position and sensor-attitude errors
//! against the truth, and the longitude's secular rate.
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
use crate::static_run::RunError;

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

/// What came out.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct DualOutcome {
    /// δλ at the end (arcmin).
    pub final_dlon_arcmin: f64,
    /// Horizontal position error at the end (m).
    pub final_dpos_m: f64,
    /// Largest horizontal position error over every update (m).
    pub max_dpos_m: f64,
    /// Largest horizontal velocity error (m/s).
    pub max_dv_horizontal_m_per_s: f64,
    /// Largest sensor-attitude error `|rotvec(q_sn,true* ⊗ q_sn)|` (arcsec).
    pub max_attitude_arcsec: f64,
    /// The least-squares slope of δλ(t) over the run (rad/s): its secular rate, with the
    /// bounded oscillations averaged out.
    pub dlon_slope_rad_per_s: f64,
    /// Updates run.
    pub updates: u64,
}

/// Runs `run`.
pub fn run_dual_static(run: &DualRun) -> Result<DualOutcome, RunError> {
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
    let mut out = DualOutcome {
        final_dlon_arcmin: 0.0,
        final_dpos_m: 0.0,
        max_dpos_m: 0.0,
        max_dv_horizontal_m_per_s: 0.0,
        max_attitude_arcsec: 0.0,
        dlon_slope_rad_per_s: 0.0,
        updates: 0,
    };
    // Sums for the least-squares line δλ = a + b·t.
    let (mut n, mut st, mut stt, mut sy, mut sty) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for _ in 0..samples {
        let sample = imu.read_sample().unwrap_or_else(|e| match e {});
        if let Step::Updated(sol) = ins.feed(&sample, 0.0).map_err(RunError::Ins)? {
            let e = truth.error(&sol);
            let q_true = quat_from_dcm(&imu.c_sn_at(sol.time_s));
            let dq = q_true.conjugate() * sol.nav.quat();
            let att = 2.0 * dq.imag().norm().atan2(dq.w.abs()) * crate::errors::RAD_TO_ARCSEC;
            out.max_attitude_arcsec = out.max_attitude_arcsec.max(att);
            out.max_dpos_m = out.max_dpos_m.max(e.dpos_m);
            let [ve, vn, _] = e.dv_enu_m_per_s;
            out.max_dv_horizontal_m_per_s = out.max_dv_horizontal_m_per_s.max(ve.hypot(vn));
            out.final_dlon_arcmin = e.dlon_arcmin;
            out.final_dpos_m = e.dpos_m;
            out.updates = sol.updates;
            let (t, y) = (sol.time_s, e.dlon_arcmin / crate::errors::RAD_TO_ARCMIN);
            n += 1.0;
            st += t;
            stt += t * t;
            sy += y;
            sty += t * y;
        }
    }
    let den = n * stt - st * st;
    if den > 0.0 {
        out.dlon_slope_rad_per_s = (n * sty - st * sy) / den;
    }
    Ok(out)
}
