//! Sensor error compensation for a replay (docs/physics.md §12.5): a calibration file with
//! the same error terms as a scenario's `[gyro]` and `[accel]`, removed from every sample.
//!
//! The scenario's model is `x' = (I + M)·x + b·h` (M scale factor on the diagonal,
//! misalignment off it); the compensation inverts it exactly: `x = (I + M)⁻¹·(x' − b·h)`.
//!
//! ```toml
//! [gyro]
//! drift_deg_per_h = [0.005, 0.005, 0.005]
//! scale_factor_ppm = [5.0, 5.0, 5.0]
//! misalignment_arcsec = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]   # xy xz yx yz zx zy
//! [accel]
//! bias_ug = [50.0, 50.0, 50.0]
//! ```

use nalgebra::{Matrix3, Vector3};
use rins_core::sensors::ImuSample;
use serde::Deserialize;

use crate::scenario::resolve::{diag, off_diag};
use crate::scenario::ScenarioError;

use crate::units::{ARCSEC, DEG_PER_H, UG};

/// `[gyro]` of a calibration file.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GyroCalibration {
    /// Constant drift (deg/h).
    #[serde(default)]
    pub drift_deg_per_h: [f64; 3],
    /// Scale-factor error (ppm).
    #[serde(default)]
    pub scale_factor_ppm: [f64; 3],
    /// Misalignment `[xy, xz, yx, yz, zx, zy]` (arcsec).
    #[serde(default)]
    pub misalignment_arcsec: [f64; 6],
}

/// `[accel]` of a calibration file.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AccelCalibration {
    /// Constant bias (µg, 1 µg = 9.80665e-6 m/s²).
    #[serde(default)]
    pub bias_ug: [f64; 3],
    /// Scale-factor error (ppm).
    #[serde(default)]
    pub scale_factor_ppm: [f64; 3],
    /// Misalignment `[xy, xz, yx, yz, zx, zy]` (arcsec).
    #[serde(default)]
    pub misalignment_arcsec: [f64; 6],
}

/// A calibration file.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CalibrationFile {
    /// Gyro terms.
    #[serde(default)]
    pub gyro: GyroCalibration,
    /// Accelerometer terms.
    #[serde(default)]
    pub accel: AccelCalibration,
}

/// The compensation, ready to apply.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calibration {
    gyro_inv: Matrix3<f64>,
    drift_rad_per_s: Vector3<f64>,
    accel_inv: Matrix3<f64>,
    bias_m_per_s2: Vector3<f64>,
}

fn inverse(
    m: Matrix3<f64>,
    src: &str,
    file: &str,
    table: &str,
) -> Result<Matrix3<f64>, ScenarioError> {
    (Matrix3::identity() + m)
        .try_inverse()
        .ok_or_else(|| ScenarioError {
            file: file.into(),
            line: crate::scenario::error::line_of_key(src, Some(table), "scale_factor_ppm"),
            key: format!("{table}.scale_factor_ppm"),
            message: "I + M is singular".into(),
        })
}

impl Calibration {
    /// Parses calibration text `src` read from `file`; errors name the line and key.
    pub fn parse(src: &str, file: &str) -> Result<Self, ScenarioError> {
        let c: CalibrationFile =
            toml::from_str(src).map_err(|e| crate::scenario::toml_error(src, file, &e))?;
        let fields: [(&str, &str, &[f64]); 6] = [
            ("gyro", "drift_deg_per_h", &c.gyro.drift_deg_per_h),
            ("gyro", "scale_factor_ppm", &c.gyro.scale_factor_ppm),
            ("gyro", "misalignment_arcsec", &c.gyro.misalignment_arcsec),
            ("accel", "bias_ug", &c.accel.bias_ug),
            ("accel", "scale_factor_ppm", &c.accel.scale_factor_ppm),
            ("accel", "misalignment_arcsec", &c.accel.misalignment_arcsec),
        ];
        for (t, k, v) in fields {
            if !v.iter().all(|x| x.is_finite()) {
                return Err(ScenarioError {
                    file: file.into(),
                    line: crate::scenario::error::line_of_key(src, Some(t), k),
                    key: format!("{t}.{k}"),
                    message: "must be finite".into(),
                });
            }
        }
        let g = &c.gyro;
        let a = &c.accel;
        Ok(Self {
            gyro_inv: inverse(
                diag(g.scale_factor_ppm, 1e-6) + off_diag(g.misalignment_arcsec, ARCSEC),
                src,
                file,
                "gyro",
            )?,
            drift_rad_per_s: Vector3::from(g.drift_deg_per_h) * DEG_PER_H,
            accel_inv: inverse(
                diag(a.scale_factor_ppm, 1e-6) + off_diag(a.misalignment_arcsec, ARCSEC),
                src,
                file,
                "accel",
            )?,
            bias_m_per_s2: Vector3::from(a.bias_ug) * UG,
        })
    }

    /// Reads the file at `path`.
    pub fn load(path: &str) -> Result<Self, ScenarioError> {
        let src = std::fs::read_to_string(path).map_err(|e| ScenarioError {
            file: path.into(),
            line: 0,
            key: String::new(),
            message: format!("cannot read it ({e})"),
        })?;
        Self::parse(&src, path)
    }

    /// Removes the errors from `s`.
    pub fn apply(&self, s: &mut ImuSample) {
        let h = s.dt_s;
        let th = self.gyro_inv * (Vector3::from(s.dtheta_rad) - self.drift_rad_per_s * h);
        let dv = self.accel_inv * (Vector3::from(s.dvel_m_per_s) - self.bias_m_per_s2 * h);
        s.dtheta_rad = th.into();
        s.dvel_m_per_s = dv.into();
    }
}
