//! Configuration of the [`super::Navigator`], validated when it is built.

use crate::align::{AlignError, AlignLimits};
use crate::attitude::Euler;
use crate::filter::{FilterConfig, FilterConfigError};
use crate::ins::{ConfigError, ConfigProblem, InsConfig};
use crate::strapdown::update::MAX_ABS_LAT_RAD;
use crate::strapdown::Vertical;

/// The base during alignment: decides the coarse method and the fine-alignment measurement.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Base {
    /// Static: static double-vector coarse alignment, zero-velocity updates.
    Static {
        /// σ of each zero-velocity component (m/s), > 0.
        zero_velocity_sigma_m_per_s: f64,
    },
    /// Moored (swaying, no drift off the quay): inertial-frame coarse alignment, updates
    /// with the known position.
    Moored {
        /// σ of the known (quay) position, horizontal (m), > 0.
        position_sigma_m: f64,
    },
}

/// Everything the navigator needs at power-on. The attitude is **not** known:
/// `attitude_guess` (identity is fine) only seeds the `Ins` until the coarse solution.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NavigatorConfig {
    /// The navigation loop (IMU rate, N, table axis, vertical channel …).
    pub ins: InsConfig,
    /// Known latitude (rad), |L| ≤ 89.9°.
    pub lat_rad: f64,
    /// Known longitude (rad), |λ| ≤ π.
    pub lon_rad: f64,
    /// Known height (m), |h| < 1e5.
    pub height_m: f64,
    /// Known velocity in n at the end of the coarse alignment (ENU, m/s; 0 on a quay).
    pub v_enu_m_per_s: [f64; 3],
    /// Attitude used before the coarse solution (any).
    pub attitude_guess: Euler,
    /// Encoder angle at power-on (rad); the inner gimbal's on a two-axis table. The
    /// navigator's first sample is left out of the coarse alignment, so an error here does
    /// not reach it.
    pub table_angle_rad: f64,
    /// The outer encoder angle at power-on on a two-axis table (`ins.outer_axis_b` set;
    /// rad). Not used on one axis, but still checked finite. Absent from a configuration in
    /// a self-describing format (JSON, TOML): 0.
    #[serde(default)]
    pub outer_angle_rad: f64,
    /// Static or moored base.
    pub base: Base,
    /// Coarse alignment span (s), ≥ `align_limits.min_time_s`, ≤ 3600.
    pub coarse_s: f64,
    /// Fine alignment span (s), > 0, ≤ 86 400.
    pub fine_s: f64,
    /// Leave fine alignment early once the heading σ from P falls below this (rad, > 0);
    /// `None`: after `fine_s` only.
    pub heading_sigma_done_rad: Option<f64>,
    /// Filter step (s), 0.1 … 1 (1–10 Hz), rounded to a whole number of navigation updates.
    pub filter_period_s: f64,
    /// The filter; its `vertical_hold` must match `ins.vertical == Vertical::Hold`.
    pub filter: FilterConfig,
    /// Coarse-alignment thresholds.
    pub align_limits: AlignLimits,
}

impl NavigatorConfig {
    /// Defaults at a known position: the default loop and filter, static base with a
    /// 1 mm/s zero-velocity σ, identity guess, coarse 120 s, fine 900 s, filter at 2 Hz.
    pub fn at(lat_rad: f64, lon_rad: f64, height_m: f64) -> Self {
        Self {
            ins: InsConfig::default(),
            lat_rad,
            lon_rad,
            height_m,
            v_enu_m_per_s: [0.0; 3],
            attitude_guess: Euler::default(),
            table_angle_rad: 0.0,
            outer_angle_rad: 0.0,
            base: Base::Static {
                zero_velocity_sigma_m_per_s: 1e-3,
            },
            coarse_s: 120.0,
            fine_s: 900.0,
            heading_sigma_done_rad: None,
            filter_period_s: 0.5,
            filter: FilterConfig::default(),
            align_limits: AlignLimits::default(),
        }
    }
}

/// Which navigator field is wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[allow(missing_docs)]
pub enum NavigatorField {
    Latitude,
    Longitude,
    Height,
    Velocity,
    AttitudeGuess,
    TableAngle,
    OuterAngle,
    CoarseTime,
    FineTime,
    HeadingSigmaDone,
    FilterPeriod,
    ZeroVelocitySigma,
    PositionSigma,
    /// `filter.vertical_hold` disagrees with `ins.vertical`.
    FilterVertical,
}

/// A refused navigator configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NavigatorConfigError {
    /// One of the navigator's own fields.
    Field {
        /// The field.
        field: NavigatorField,
        /// What is wrong.
        problem: ConfigProblem,
    },
    /// The loop configuration or initial state.
    Ins(ConfigError),
    /// The filter configuration.
    Filter(FilterConfigError),
    /// The coarse aligner refused its construction (limits, axis).
    Align(AlignError),
}

fn require(field: NavigatorField, value: f64, ok: bool) -> Result<(), NavigatorConfigError> {
    ConfigProblem::of(value, ok).map_or(Ok(()), |problem| {
        Err(NavigatorConfigError::Field { field, problem })
    })
}

impl NavigatorConfig {
    /// Checks the navigator's own fields and the filter configuration (the loop's are
    /// checked when the `Ins` is built).
    pub fn validate(&self) -> Result<(), NavigatorConfigError> {
        use NavigatorField as F;
        let pi = core::f64::consts::PI;
        require(
            F::Latitude,
            self.lat_rad,
            libm::fabs(self.lat_rad) <= MAX_ABS_LAT_RAD,
        )?;
        require(F::Longitude, self.lon_rad, libm::fabs(self.lon_rad) <= pi)?;
        require(F::Height, self.height_m, libm::fabs(self.height_m) < 1e5)?;
        for v in self.v_enu_m_per_s {
            require(F::Velocity, v, libm::fabs(v) < 1e3)?;
        }
        let e = self.attitude_guess;
        for a in [e.pitch_rad, e.roll_rad, e.yaw_rad] {
            require(F::AttitudeGuess, a, libm::fabs(a) <= 2.0 * pi)?;
        }
        require(F::TableAngle, self.table_angle_rad, true)?;
        require(F::OuterAngle, self.outer_angle_rad, true)?;
        require(
            F::CoarseTime,
            self.coarse_s,
            self.coarse_s >= self.align_limits.min_time_s && self.coarse_s <= 3600.0,
        )?;
        require(
            F::FineTime,
            self.fine_s,
            self.fine_s > 0.0 && self.fine_s <= 86_400.0,
        )?;
        if let Some(h) = self.heading_sigma_done_rad {
            require(F::HeadingSigmaDone, h, h > 0.0)?;
        }
        require(
            F::FilterPeriod,
            self.filter_period_s,
            (0.1..=1.0).contains(&self.filter_period_s),
        )?;
        match self.base {
            Base::Static {
                zero_velocity_sigma_m_per_s: s,
            } => require(F::ZeroVelocitySigma, s, s > 0.0)?,
            Base::Moored {
                position_sigma_m: s,
            } => require(F::PositionSigma, s, s > 0.0)?,
        }
        self.filter
            .validate()
            .map_err(NavigatorConfigError::Filter)?;
        if self.filter.vertical_hold != (self.ins.vertical == Vertical::Hold) {
            return Err(NavigatorConfigError::Field {
                field: F::FilterVertical,
                problem: ConfigProblem::OutOfRange,
            });
        }
        Ok(())
    }
}
