//! The self-check at the end of the QEMU run: navigation errors against the truth, and the
//! real-time counters against what the scenario injected.

use rins_core::attitude::{dcm_from_euler, quat_from_dcm, rotvec_from_quat};
use rins_core::earth::radii_m;
use rins_core::ins::Solution;
use rins_core::turntable::TableMode;
use rins_telemetry::StatusReport;

use super::scenario;

/// Bounds (perfect sensors, 10 minutes; the IMU and encoder LSBs are the only errors).
pub const MAX_POSITION_ERROR_M: f64 = 1.0;
/// Bound on the velocity error (m/s).
pub const MAX_VELOCITY_ERROR_M_PER_S: f64 = 1e-3;
/// Bound on the body attitude error (arcsec).
pub const MAX_ATTITUDE_ERROR_ARCSEC: f64 = 5.0;

/// Final errors, computed − true.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavErrors {
    /// Horizontal position error (m).
    pub position_m: f64,
    /// Velocity error magnitude (m/s).
    pub velocity_m_per_s: f64,
    /// Body attitude error angle (arcsec).
    pub attitude_arcsec: f64,
}

/// Errors of `sol` against the scenario's truth (at rest at the initial state).
pub fn nav_errors(sol: &Solution) -> NavErrors {
    let init = scenario::initial_state();
    let s = &sol.nav;
    let r = radii_m(libm::sin(init.lat_rad));
    let dn = (s.lat_rad - init.lat_rad) * (r.meridian_m + init.height_m);
    let de =
        (s.lon_rad - init.lon_rad) * (r.prime_vertical_m + init.height_m) * libm::cos(init.lat_rad);
    let [ve, vn, vu] = s.v_n_m_per_s;
    let q_true = quat_from_dcm(&dcm_from_euler(&init.attitude_b));
    let q_err = q_true.conjugate() * sol.q_bn();
    NavErrors {
        position_m: libm::sqrt(dn * dn + de * de),
        velocity_m_per_s: libm::sqrt(ve * ve + vn * vn + vu * vu),
        attitude_arcsec: rotvec_from_quat(&q_err).norm() * (180.0 / core::f64::consts::PI * 3600.0),
    }
}

/// One failed condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CheckFailure {
    /// Not every sample was processed.
    Samples,
    /// Position, velocity or attitude beyond its bound.
    Navigation,
    /// The injected IMU faults were not each counted once.
    ImuFaults,
    /// The injected overrun was not counted exactly once (or the control task overran).
    Overruns,
    /// Telemetry frames were dropped.
    Telemetry,
    /// The table controller left its schedule.
    Table,
}

/// Checks the run; the first failed condition, if any.
pub fn check(sol: &Solution, e: &NavErrors, st: &StatusReport) -> Result<(), CheckFailure> {
    let injected_crc = scenario::IMU_FAULTS
        .iter()
        .filter(|(_, f)| *f == crate::sim::imu::ImuFault::BitFlip)
        .count();
    let injected_faults = scenario::IMU_FAULTS.len() - injected_crc;
    let expected_updates =
        u64::from(scenario::TOTAL_SAMPLES / u32::from(scenario::SAMPLES_PER_UPDATE));
    if sol.updates != expected_updates {
        return Err(CheckFailure::Samples);
    }
    if !(e.position_m < MAX_POSITION_ERROR_M
        && e.velocity_m_per_s < MAX_VELOCITY_ERROR_M_PER_S
        && e.attitude_arcsec < MAX_ATTITUDE_ERROR_ARCSEC)
    {
        return Err(CheckFailure::Navigation);
    }
    if st.imu_crc_errors as usize != injected_crc
        || st.imu_faults as usize != injected_faults
        || st.imu_spi_errors != 0
    {
        return Err(CheckFailure::ImuFaults);
    }
    if st.imu_overruns != 1 || st.control_overruns != 0 {
        return Err(CheckFailure::Overruns);
    }
    if st.telemetry_dropped != 0 {
        return Err(CheckFailure::Telemetry);
    }
    if st.table_mode != Some(TableMode::Running) || st.table_faults != 0 {
        return Err(CheckFailure::Table);
    }
    Ok(())
}
