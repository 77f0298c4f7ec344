//! The self-check at the end of the QEMU run: navigation errors against the truth, and the
//! real-time counters against what the scenario injected.

use rins_core::attitude::{dcm_from_euler, quat_from_dcm, rotvec_from_quat, Euler};
use rins_core::earth::radii_m;
use rins_core::ins::Solution;
use rins_core::navigator::NavigatorReport;
use rins_core::turntable::TableMode;
use rins_telemetry::{AlignMode, AlignmentReport, StatusReport};

use super::scenario;

// The bounds. The plant's sensors are perfect: the only errors are the IMU's LSBs (Δθ 2⁻³³ rad,
// Δv 2⁻²⁷ m/s, each with its remainder carried, so the sum over any span is off by at most one
// LSB) and the encoder's (2π/2²⁴, ≈ 0.08″, not accumulated). Over the 120 s coarse span one Δθ
// LSB is 1e-12 rad/s of mean Earth rate against its horizontal part Ω·cos L = 5.6e-5 rad/s: a
// heading error of 2e-8 rad (0.004″); one Δv LSB is 6e-11 m/s² against g: 6e-12 rad of level.
// The filter sees zero-velocity innovations at the level of the loop's own round-off, so it
// keeps that solution (its priors' bias and drift would permit the classical limits, 10″ of
// level and 1.3′ of heading, but nothing in the data pulls it there).

/// Bound on the heading error at the end of fine alignment (arcsec). Measured 0.020″ (pitch
/// −0.019″, roll 0.0003″): above the 0.004″ of the IMU LSBs, the rest being the encoder's
/// 0.08″ quantum in turning each sample into b and the loop's round-off. 1″ is 50× that,
/// and 5000× below the 1.3′ a 50 µg / 0.005 °/h sensor would allow.
pub const MAX_ALIGN_HEADING_ERROR_ARCSEC: f64 = 1.0;
/// Bound on the level (pitch, roll) errors at the end of fine alignment (arcsec).
pub const MAX_ALIGN_LEVEL_ERROR_ARCSEC: f64 = 1.0;
/// Bound on the final horizontal position error (m): 180 s of free navigation after the
/// alignment; a 1″ tilt would give g·φ·t²/2 = 0.8 m, so a bound of 1 m still fails a coarse
/// solution that is off by more than about 1″ of level.
pub const MAX_POSITION_ERROR_M: f64 = 1.0;
/// Bound on the velocity error (m/s): g·φ·t at 1″ over 180 s is 8.5e-3 m/s; 1e-3 m/s.
pub const MAX_VELOCITY_ERROR_M_PER_S: f64 = 1e-3;
/// Bound on the final body attitude error (arcsec): the alignment bounds plus what 180 s of
/// navigation on perfect sensors adds (nothing above round-off).
pub const MAX_ATTITUDE_ERROR_ARCSEC: f64 = 5.0;

const ARCSEC_PER_RAD: f64 = 180.0 / core::f64::consts::PI * 3600.0;

/// Alignment errors at the end of fine alignment, computed − true.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlignErrors {
    /// Navigator time at the transition to Navigate (s).
    pub time_s: f64,
    /// Heading (yaw) error, wrapped to ±180° (arcsec).
    pub heading_arcsec: f64,
    /// Pitch error (arcsec).
    pub pitch_arcsec: f64,
    /// Roll error (arcsec).
    pub roll_arcsec: f64,
    /// The filter's σ of the heading then (arcsec; 0 if it had none).
    pub sigma_heading_arcsec: f64,
}

use rins_core::turntable::angle::wrap_pi;

/// Errors of the body attitude in `report` against the scenario's truth.
pub fn align_errors(report: &NavigatorReport) -> AlignErrors {
    let t: Euler = scenario::attitude_b();
    let a = &report.attitude_b;
    AlignErrors {
        time_s: report.time_s,
        heading_arcsec: wrap_pi(a.yaw_rad - t.yaw_rad) * ARCSEC_PER_RAD,
        pitch_arcsec: (a.pitch_rad - t.pitch_rad) * ARCSEC_PER_RAD,
        roll_arcsec: (a.roll_rad - t.roll_rad) * ARCSEC_PER_RAD,
        sigma_heading_arcsec: report.sigma_heading_rad.unwrap_or(0.0) * ARCSEC_PER_RAD,
    }
}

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
        attitude_arcsec: rotvec_from_quat(&q_err).norm() * ARCSEC_PER_RAD,
    }
}

/// One failed condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CheckFailure {
    /// Not every sample was processed.
    Samples,
    /// The alignment did not end, a navigator step was refused, or the heading or level at
    /// the end of fine alignment is beyond its bound.
    Alignment,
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

/// Checks the alignment from the navigator's report at the end of the run (`end`) and the
/// errors at the end of fine alignment: it ended on time (in Navigate at the end), no coarse
/// solution or navigator step was refused, every zero-velocity update was taken, and the
/// attitude at the end of fine alignment is within its bounds.
pub fn check_alignment(
    end: &AlignmentReport,
    fine_end: Option<&AlignErrors>,
) -> Result<(), CheckFailure> {
    let Some(a) = fine_end else {
        return Err(CheckFailure::Alignment);
    };
    let expected_end_s = scenario::COARSE_S + scenario::FINE_S;
    // One zero-velocity update per filter step of fine alignment, none refused by the χ²
    // gate (perfect sensors: the innovations are round-off).
    let zv_steps = libm::round(scenario::FINE_S / scenario::FILTER_PERIOD_S) as u32;
    let c = &end.counters;
    // False for NaN: a non-finite error fails.
    let within = |x: f64, bound: f64| libm::fabs(x) < bound;
    if end.mode != AlignMode::Navigate
        || c.navigator_refused != 0
        || c.coarse_refused != 0
        // The filter task answers within the 5 ms to the next sample (its step is ~20,000
        // instructions): a lag would also break the bit-for-bit match with the host.
        || c.filter_lagged != 0
        || c.zero_velocity_accepted != zv_steps
        || c.zero_velocity_rejected != 0
        || libm::fabs(a.time_s - expected_end_s) > 1e-6
        || !within(a.heading_arcsec, MAX_ALIGN_HEADING_ERROR_ARCSEC)
        || !within(a.pitch_arcsec, MAX_ALIGN_LEVEL_ERROR_ARCSEC)
        || !within(a.roll_arcsec, MAX_ALIGN_LEVEL_ERROR_ARCSEC)
    {
        return Err(CheckFailure::Alignment);
    }
    Ok(())
}

/// Sample periods the self-check's reset leaves unseen: from the last checkpoint before it
/// to the reset, and the reboot.
pub const fn reset_gap_samples() -> u32 {
    let since_checkpoint = (scenario::RESET_AT_SAMPLE + scenario::IMU_RATE_HZ
        - crate::app::warm::CHECKPOINT_PHASE)
        % crate::app::warm::CHECKPOINT_EVERY_SAMPLES;
    since_checkpoint + scenario::REBOOT_SAMPLES
}

/// Sample periods the reset costs the loop's clock: none when its gap is bridged (within
/// [`scenario::GAP_FILL`], docs/physics.md §4.10); otherwise the gap and the first sample
/// after it (refused until the next confirms the count, §4.9).
pub const fn expected_lost_samples() -> u32 {
    lost_samples_for_gap(reset_gap_samples())
}

/// Sample periods a reset gap of `gap` samples costs the loop's clock (see
/// [`expected_lost_samples`]); the watchdog test's gap is known only at its warm boot.
pub const fn lost_samples_for_gap(gap: u32) -> u32 {
    if gap <= scenario::GAP_FILL as u32 {
        0
    } else {
        gap.saturating_add(1)
    }
}

/// Checks the run; the first failed condition, if any. `lost_samples`: periods the loop put
/// on its clock unintegrated (the reset's, [`expected_lost_samples`]).
pub fn check(
    sol: &Solution,
    e: &NavErrors,
    st: &StatusReport,
    lost_samples: u32,
) -> Result<(), CheckFailure> {
    let injected_crc = scenario::IMU_FAULTS
        .iter()
        .filter(|(_, f)| *f == crate::sim::imu::ImuFault::BitFlip)
        .count();
    let injected = |kind| {
        scenario::IMU_FAULTS
            .iter()
            .filter(|(_, f)| *f == kind)
            .count()
    };
    let injected_faults = injected(crate::sim::imu::ImuFault::GyroFault);
    let injected_hangs = injected(crate::sim::imu::ImuFault::BusHang);
    let expected_updates = u64::from(
        (scenario::TOTAL_SAMPLES - lost_samples) / u32::from(scenario::SAMPLES_PER_UPDATE),
    );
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
        || st.imu_spi_errors as usize != injected_hangs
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
