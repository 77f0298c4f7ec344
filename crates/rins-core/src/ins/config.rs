//! Configuration and initial state of the loop, validated when the loop is built.

use crate::attitude::Euler;
use crate::strapdown::update::MAX_ABS_LAT_RAD;
use crate::strapdown::{Vertical, MAX_SUBSAMPLES};
use crate::Vec3;
use serde::{Deserialize, Serialize};

/// Loop configuration. [`Default`] is a 100 Hz navigation IMU, N = 2, table axis z.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct InsConfig {
    /// Nominal IMU sample rate (Hz), > 0.
    pub imu_rate_hz: f64,
    /// Sub-samples per navigation update N, 1 … 5.
    pub samples_per_update: u8,
    /// Largest relative deviation of a sample period from nominal, in (0, 0.5].
    pub period_tolerance: f64,
    /// Gyro range per axis (rad/s); a larger increment is refused.
    pub gyro_range_rad_per_s: f64,
    /// Accelerometer range per axis (m/s²); a larger increment is refused.
    pub accel_range_m_per_s2: f64,
    /// Longest sequence gap bridged, 0 … 100 samples: the missing samples are rebuilt from
    /// both sides of the gap (docs/physics.md §4.10; the default, 50, is 0.5 s at 100 Hz);
    /// longer gaps are refused: their periods go on the clock with the body's motion held and
    /// the table's rotation taken from the encoder (docs/physics.md (4.18a)).
    pub max_gap_fill: u8,
    /// Gyro angle random walk (rad/√s), ≥ 0: the noise the gap bridge weighs against the
    /// motion when it chooses its degree (docs/physics.md §4.10). 0 is a perfect gyro.
    #[serde(default = "nav_grade_arw")]
    pub gyro_arw_rad_per_sqrt_s: f64,
    /// Accelerometer velocity random walk (m/s/√s), ≥ 0, likewise.
    #[serde(default = "nav_grade_vrw")]
    pub accel_vrw_m_per_s_per_sqrt_s: f64,
    /// Encoder resolution (rad per count), ≥ 0: the table's turn over a sample is a
    /// difference of two readings, and the bridge separates it from the gyro's (0 is an ideal
    /// encoder; f64 rounding of the angle is always counted).
    #[serde(default = "encoder_24_bit")]
    pub encoder_resolution_rad: f64,
    /// Refuse a sample identical bit for bit to the last accepted one while the encoder shows
    /// the table turned by more than 1e-7 rad ([`super::InsError::FrozenData`]).
    #[serde(default = "yes")]
    pub detect_frozen: bool,
    /// Table axis U in b (unit within 1e-6; normalised).
    pub table_axis_b: [f64; 3],
    /// Vertical channel.
    pub vertical: Vertical,
    /// Lever arm r of the accelerometers from the table axis, in s (m), |r| ≤ 10 m. When
    /// non-zero its size effect is compensated from the encoder rate ([`super::lever_arm`]).
    #[serde(default)]
    pub lever_arm_s_m: [f64; 3],
    /// The outer axis `U_o` of a two-axis table, in b (unit within 1e-6; normalised), or
    /// `None` for a single-axis table. It carries the inner axis, `table_axis_b`, which is then
    /// given in the outer gimbal frame (equal to b at outer angle 0): `C_s^b = R(U_o, α)·R(U,
    /// β)`, docs/physics.md (6.14). The loop is then fed both encoder angles
    /// ([`super::Ins::feed_dual`]). Two axes need `lever_arm_s_m` zero and `max_gap_fill` 0
    /// (the size effect and the gap bridge separate one axis's turn; a gap's periods go on the
    /// clock with the body held and both gimbals' turns from their encoders, docs/physics.md
    /// (4.18b)), and axes at least 1e-3 rad from parallel ([`InsConfig::validate_outer`]).
    #[serde(default)]
    pub outer_axis_b: Option<[f64; 3]>,
}

impl Default for InsConfig {
    fn default() -> Self {
        Self {
            imu_rate_hz: 100.0,
            samples_per_update: 2,
            period_tolerance: 0.01,
            gyro_range_rad_per_s: 7.0,
            accel_range_m_per_s2: 160.0,
            max_gap_fill: 50,
            gyro_arw_rad_per_sqrt_s: nav_grade_arw(),
            accel_vrw_m_per_s_per_sqrt_s: nav_grade_vrw(),
            encoder_resolution_rad: encoder_24_bit(),
            detect_frozen: true,
            table_axis_b: [0.0, 0.0, 1.0],
            vertical: Vertical::Hold,
            lever_arm_s_m: [0.0; 3],
            outer_axis_b: None,
        }
    }
}

fn yes() -> bool {
    true
}

/// 0.002 °/√h, a navigation-grade gyro.
fn nav_grade_arw() -> f64 {
    0.002 * core::f64::consts::PI / 180.0 / 60.0
}

/// 10 µg/√Hz, a navigation-grade accelerometer.
fn nav_grade_vrw() -> f64 {
    10e-6 * 9.80665
}

/// A 24-bit absolute encoder.
fn encoder_24_bit() -> f64 {
    core::f64::consts::TAU / f64::from(1u32 << 24)
}

/// The initial (true or aligned) state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct InitialState {
    /// Latitude (rad), |L| ≤ 89.9°.
    pub lat_rad: f64,
    /// Longitude (rad).
    pub lon_rad: f64,
    /// Height (m).
    pub height_m: f64,
    /// Velocity in n, ENU (m/s).
    pub v_enu_m_per_s: [f64; 3],
    /// Body attitude, docs/physics.md §1.
    pub attitude_b: Euler,
    /// Table angle θ at start (rad).
    pub table_angle_rad: f64,
    /// Table rate θ̇ at start (rad/s): 0 when the table starts from rest. Only the lever-arm
    /// compensation uses it (its θ̈ term needs the rate before the first sample).
    #[serde(default)]
    pub table_rate_rad_per_s: f64,
    /// Outer gimbal angle α at start (rad), with `InsConfig::outer_axis_b` (0 for one axis).
    #[serde(default)]
    pub outer_angle_rad: f64,
}

/// Which configuration or initial-state field is wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[allow(missing_docs)]
pub enum ConfigField {
    ImuRateHz,
    SamplesPerUpdate,
    PeriodTolerance,
    GyroRange,
    AccelRange,
    MaxGapFill,
    GyroNoise,
    AccelNoise,
    EncoderResolution,
    TableAxis,
    VerticalTimeConstant,
    LeverArm,
    Latitude,
    Longitude,
    Height,
    Velocity,
    Attitude,
    TableAngle,
    TableRate,
    OuterAxis,
    OuterAngle,
}

/// What is wrong with it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ConfigProblem {
    /// NaN or infinite.
    NonFinite,
    /// Outside its documented range.
    OutOfRange,
    /// A direction whose length is not 1 within 1e-6 (or zero).
    NotUnit,
    /// The outer axis within 1e-3 rad of the inner one: the pair spans no plane.
    Parallel,
    /// Not modelled for a two-axis table (a lever arm, a bridged gap).
    NotForTwoAxes,
}

/// A refused configuration: the field and the problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ConfigError {
    /// The field.
    pub field: ConfigField,
    /// The problem.
    pub problem: ConfigProblem,
}

impl ConfigProblem {
    /// What is wrong with `value` whose range check gave `in_range`: non-finite first, then
    /// out of range; `None` when it is fine.
    pub fn of(value: f64, in_range: bool) -> Option<Self> {
        if !value.is_finite() {
            Some(Self::NonFinite)
        } else if !in_range {
            Some(Self::OutOfRange)
        } else {
            None
        }
    }
}

fn require(field: ConfigField, value: f64, ok: bool) -> Result<(), ConfigError> {
    ConfigProblem::of(value, ok).map_or(Ok(()), |problem| Err(ConfigError { field, problem }))
}

/// A unit vector from `v`, or why not: within 1e-6 of unit length it is normalised.
pub(crate) fn unit_axis(v: [f64; 3], field: ConfigField) -> Result<Vec3, ConfigError> {
    if !v.iter().all(|x| x.is_finite()) {
        return Err(ConfigError {
            field,
            problem: ConfigProblem::NonFinite,
        });
    }
    let u = Vec3::from(v);
    let n = u.norm();
    if libm::fabs(n - 1.0) > 1e-6 {
        return Err(ConfigError {
            field,
            problem: ConfigProblem::NotUnit,
        });
    }
    Ok(u / n)
}

impl InsConfig {
    /// Checks every field but the outer axis ([`Self::validate_outer`], which needs the inner
    /// one); returns the normalised table axis.
    pub fn validate(&self) -> Result<Vec3, ConfigError> {
        use ConfigField as F;
        require(
            F::ImuRateHz,
            self.imu_rate_hz,
            self.imu_rate_hz > 0.0 && self.imu_rate_hz <= 1e5,
        )?;
        let n = self.samples_per_update;
        if n == 0 || usize::from(n) > MAX_SUBSAMPLES {
            return Err(ConfigError {
                field: F::SamplesPerUpdate,
                problem: ConfigProblem::OutOfRange,
            });
        }
        let tol = self.period_tolerance;
        require(F::PeriodTolerance, tol, tol > 0.0 && tol <= 0.5)?;
        let g = self.gyro_range_rad_per_s;
        require(F::GyroRange, g, g > 0.0)?;
        let a = self.accel_range_m_per_s2;
        require(F::AccelRange, a, a > 0.0)?;
        if self.max_gap_fill > 100 {
            return Err(ConfigError {
                field: F::MaxGapFill,
                problem: ConfigProblem::OutOfRange,
            });
        }
        let (arw, vrw) = (
            self.gyro_arw_rad_per_sqrt_s,
            self.accel_vrw_m_per_s_per_sqrt_s,
        );
        require(F::GyroNoise, arw, arw >= 0.0)?;
        require(F::AccelNoise, vrw, vrw >= 0.0)?;
        let res = self.encoder_resolution_rad;
        require(F::EncoderResolution, res, res >= 0.0)?;
        if let Vertical::Damped { time_constant_s } = self.vertical {
            require(
                F::VerticalTimeConstant,
                time_constant_s,
                time_constant_s > 0.0,
            )?;
        }
        let r = self.lever_arm_s_m;
        let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        require(F::LeverArm, r2, r2 <= 100.0)?;
        unit_axis(self.table_axis_b, F::TableAxis)
    }

    /// The normalised outer axis of a two-axis table (`None` for one axis), checked against
    /// the normalised inner axis `inner` and against what two axes do not model.
    pub fn validate_outer(&self, inner: &Vec3) -> Result<Option<Vec3>, ConfigError> {
        use ConfigField as F;
        let Some(a) = self.outer_axis_b else {
            return Ok(None);
        };
        let outer = unit_axis(a, F::OuterAxis)?;
        let fail = |field, problem| Err(ConfigError { field, problem });
        // |U_o × U_i| = sin of the angle between them.
        if outer.cross(inner).norm() < 1e-3 {
            return fail(F::OuterAxis, ConfigProblem::Parallel);
        }
        if self.lever_arm_s_m != [0.0; 3] {
            return fail(F::LeverArm, ConfigProblem::NotForTwoAxes);
        }
        if self.max_gap_fill != 0 {
            return fail(F::MaxGapFill, ConfigProblem::NotForTwoAxes);
        }
        Ok(Some(outer))
    }

    /// The table's orientation `C_s^b` at inner (or only) angle `inner_rad` and outer angle
    /// `outer_rad`: `R(U, θ)` for one axis (docs/physics.md §1), `R(U_o, α)·R(U_i, β)` for two
    /// ((6.14)); the outer angle is not used for one axis. With the axes as given: a built
    /// loop's ([`super::Ins::config`]) are normalised.
    pub fn c_sb(&self, inner_rad: f64, outer_rad: f64) -> crate::Mat3 {
        let inner = crate::attitude::rodrigues(&Vec3::from(self.table_axis_b), inner_rad);
        match self.outer_axis_b {
            None => inner,
            Some(a) => crate::attitude::rodrigues(&Vec3::from(a), outer_rad) * inner,
        }
    }
}

impl InitialState {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        use ConfigField as F;
        require(
            F::Latitude,
            self.lat_rad,
            libm::fabs(self.lat_rad) <= MAX_ABS_LAT_RAD,
        )?;
        let pi = core::f64::consts::PI;
        require(F::Longitude, self.lon_rad, libm::fabs(self.lon_rad) <= pi)?;
        require(F::Height, self.height_m, libm::fabs(self.height_m) < 1e5)?;
        for v in self.v_enu_m_per_s {
            require(F::Velocity, v, libm::fabs(v) < 1e4)?;
        }
        let e = self.attitude_b;
        for x in [e.pitch_rad, e.roll_rad, e.yaw_rad] {
            require(F::Attitude, x, libm::fabs(x) <= 2.0 * pi)?;
        }
        let w = self.table_rate_rad_per_s;
        require(F::TableRate, w, libm::fabs(w) <= 100.0)?;
        require(F::TableAngle, self.table_angle_rad, true)?;
        require(F::OuterAngle, self.outer_angle_rad, true)
    }
}
