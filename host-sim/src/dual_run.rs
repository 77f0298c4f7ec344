//! A static navigation run on a two-axis table (docs/physics.md §6.7): the IMU of
//! [`DualStaticImu`] through the core's loop, and the position and sensor-attitude errors
//! against the truth (the same outcome as `static_run`'s).
//!
//! The loop navigates in s and takes one table angle; given 0 (and its default axis) it
//! reports `C_s^n` as the body attitude, which is what [`run_dual_static`] compares. Position
//! and velocity do not depend on the table angle at all: the mechanisation runs in s.
//! [`run_scenario`] (`rins-sim run` of a two-axis scenario) turns `C_s^n` into `C_b^n` on the
//! host with both scheduled angles; the core's `Ins` taking both encoder angles is the part of
//! issue 15 still to do.

use std::time::Instant;

use nalgebra::Vector3;
use rins_core::attitude::{quat_from_dcm, Euler};
use rins_core::ins::{InitialState, Ins, InsConfig, Step};
use rins_core::sensors::ImuSensor;
use rins_core::turntable::dual::DualSchedule;

use crate::errors::StaticTruth;
use crate::imu::errors::ErrorModel;
use crate::imu::{ConstantErrors, DualStaticImu};
use crate::run::{setup, Done, RunOutput, Setup, Tally};
use crate::scenario::Scenario;
use crate::static_run::{RunError, StaticOutcome};

type Vec3 = Vector3<f64>;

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

/// `rins-sim run` of a scenario with a two-axis table (`scheme = "dual-16-position"`): a
/// static body, the exact increments of [`DualStaticImu`] through the scenario's whole error
/// model ([`ErrorModel`]: drift, bias, matrices, noise, quantisation, installation), the
/// core's loop navigating in s with the table angle 0, and the recorder's rows with the body
/// attitude from both scheduled angles (docs/physics.md §6.7). What is not modelled for two
/// axes yet is refused: a moving body, `[align]`, a lever arm, IMU delivery faults or a first
/// sequence number, a site above height 0 (the scenario refuses the table's own single-axis
/// keys).
pub fn run_scenario(
    sc: &Scenario,
    dual: &DualSchedule,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<RunOutput, crate::run::RunError> {
    let refuse = |what: &str| {
        Err(crate::run::RunError::Config(format!(
            "a two-axis table runs on a static body with the IMU at its centre, from a \
             perfect start and without delivery faults, so far: {what}"
        )))
    };
    if !sc.trajectory.is_static() {
        return refuse("[trajectory] moves");
    }
    if sc.align.is_some() {
        return refuse("[align] is given");
    }
    if sc.lever_arm_s_m != [0.0; 3] {
        return refuse("[accel] lever_arm_m is not zero");
    }
    if !sc.file.imu.faults.is_empty() {
        return refuse("[[imu.faults]] are given");
    }
    if sc.file.imu.first_sequence != 0 {
        return refuse("[imu] first_sequence is not 0");
    }
    // DualStaticImu senses gravity at height 0.
    if sc.file.site.height_m != 0.0 {
        return refuse("[site] height_m is not 0");
    }
    let start = Instant::now();
    let f = &sc.file;
    let Setup {
        dt,
        total,
        truth0,
        init,
        cfg,
        ..
    } = setup(sc)?;
    let mut imu = DualStaticImu::new(
        sc.lat_rad,
        truth0.attitude,
        dual,
        ConstantErrors::default(),
        dt,
    );
    let mut errors = ErrorModel::new(sc.errors, f.seed);
    let mut ins =
        Ins::new(cfg, init).map_err(|e| crate::run::RunError::Config(format!("{e:?}")))?;
    let mut tally = Tally::default();
    let mut rec = tally.recorder(sc, dt).with_dual_table(dual);
    rec.first_row(&ins);
    for k in 0..total {
        let mut s = imu.read_sample().unwrap_or_else(|e| match e {});
        let (th, dv) = (Vec3::from(s.dtheta_rad), Vec3::from(s.dvel_m_per_s));
        (s.dtheta_rad, s.dvel_m_per_s) = errors.measure(&th, &dv, dt);
        rec.feed(&mut ins, &s, 0.0, k + 1 == total);
        if k % 65_536 == 0 {
            progress(k, total);
        }
    }
    progress(total, total);
    let _ = ins.flush();
    let done = Done {
        start,
        status: ins.solution().status,
        time_s: ins.time_s(),
        total,
        dt,
        alignment: None,
    };
    Ok(done.output(sc, tally, Vec::new(), Vec::new()))
}
