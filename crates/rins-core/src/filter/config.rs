//! Filter configuration: priors, sensor noise, sensor-error models, χ² gates
//! (docs/physics.md §10).

use serde::{Deserialize, Serialize};

/// How a sensor error (gyro drift ε or accelerometer bias ∇, per axis in s) evolves.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum BiasModel {
    /// Constant, optionally with a random walk `ẋ = w`, PSD `random_walk²`
    /// (units per √s: rad/s/√s for ε, m/s²/√s for ∇; 0 for a true constant).
    Constant {
        /// Random-walk density (units/√s), ≥ 0.
        random_walk_per_sqrt_s: f64,
    },
    /// First-order Gauss–Markov `ẋ = −x/τ + w` with steady-state σ (bias instability):
    /// over a step T, `x ← e^{−T/τ}x`, `Q_d = σ²(1 − e^{−2T/τ})`.
    GaussMarkov {
        /// Steady-state σ (rad/s or m/s²), ≥ 0.
        sigma: f64,
        /// Correlation time τ (s), > 0.
        tau_s: f64,
    },
}

/// Configuration of the 15-state filter. [`Default`] is a navigation-grade IMU
/// (ARW 0.002 °/√h, VRW 20 µg/√Hz, ε 0.005 °/h, ∇ 50 µg, constant) after a coarse alignment
/// (level 1 mrad, heading 1°).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FilterConfig {
    /// Initial σ of the level misalignments φ_E, φ_N (rad), > 0.
    pub sigma0_level_rad: f64,
    /// Initial σ of the heading misalignment φ_U (rad), > 0.
    pub sigma0_heading_rad: f64,
    /// Initial σ of each velocity error (m/s), > 0.
    pub sigma0_velocity_m_per_s: f64,
    /// Initial σ of the horizontal position error (m), > 0 (converted to δL, δλ).
    pub sigma0_horizontal_m: f64,
    /// Initial σ of the height error (m), > 0 (ignored with `vertical_hold`).
    pub sigma0_height_m: f64,
    /// Initial σ of each gyro drift component ε^s (rad/s), > 0.
    pub sigma0_drift_rad_per_s: f64,
    /// Initial σ of each accelerometer bias component ∇^s (m/s²), > 0.
    pub sigma0_bias_m_per_s2: f64,
    /// Gyro angle random walk per axis of s (rad/√s), ≥ 0.
    pub arw_rad_per_sqrt_s: [f64; 3],
    /// Accelerometer velocity random walk per axis of s (m/s/√s), ≥ 0.
    pub vrw_m_per_s_per_sqrt_s: [f64; 3],
    /// Evolution of the gyro drift states.
    pub drift_model: BiasModel,
    /// Evolution of the accelerometer bias states.
    pub bias_model: BiasModel,
    /// Held vertical channel (`Vertical::Hold` of the loop): δv_U and δh are kept at zero —
    /// no dynamics, no noise, zero covariance — and measurements use E/N only.
    pub vertical_hold: bool,
    /// χ² gate on the normalised innovation squared for 1, 2 and 3 dimensions, each > 0
    /// (default 99.9 %: 10.83, 13.82, 16.27). `f64::INFINITY` disables a gate.
    pub chi2_gate: [f64; 3],
}

/// One degree per hour in rad/s.
const DEG_PER_H: f64 = core::f64::consts::PI / 180.0 / 3600.0;
/// Standard gravity (m/s²) for µg.
const G0: f64 = 9.806_65;

impl Default for FilterConfig {
    fn default() -> Self {
        let arw = 0.002 * core::f64::consts::PI / 180.0 / 60.0;
        let vrw = 20e-6 * G0;
        Self {
            sigma0_level_rad: 1e-3,
            sigma0_heading_rad: 1.0_f64.to_radians(),
            sigma0_velocity_m_per_s: 0.1,
            sigma0_horizontal_m: 10.0,
            sigma0_height_m: 10.0,
            sigma0_drift_rad_per_s: 0.005 * DEG_PER_H,
            sigma0_bias_m_per_s2: 50e-6 * G0,
            arw_rad_per_sqrt_s: [arw; 3],
            vrw_m_per_s_per_sqrt_s: [vrw; 3],
            drift_model: BiasModel::Constant {
                random_walk_per_sqrt_s: 0.0,
            },
            bias_model: BiasModel::Constant {
                random_walk_per_sqrt_s: 0.0,
            },
            vertical_hold: true,
            chi2_gate: [10.83, 13.82, 16.27],
        }
    }
}

/// Which configuration field is wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[allow(missing_docs)]
pub enum FilterConfigField {
    Sigma0Level,
    Sigma0Heading,
    Sigma0Velocity,
    Sigma0Horizontal,
    Sigma0Height,
    Sigma0Drift,
    Sigma0Bias,
    Arw,
    Vrw,
    DriftModel,
    BiasModel,
    Chi2Gate,
    /// The latitude given to [`super::Eskf::new`] (finite, |L| ≤ 89.9°).
    Latitude,
    /// The height given to [`super::Eskf::new`] (finite, |h| < 1e5 m).
    Height,
}

/// A refused filter configuration: the field (NaN, infinite where not allowed, or out of
/// range).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FilterConfigError {
    /// The field.
    pub field: FilterConfigField,
}

fn positive(field: FilterConfigField, x: f64) -> Result<(), FilterConfigError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(FilterConfigError { field })
    }
}

fn non_negative(field: FilterConfigField, x: f64) -> Result<(), FilterConfigError> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(FilterConfigError { field })
    }
}

impl BiasModel {
    fn validate(&self, field: FilterConfigField) -> Result<(), FilterConfigError> {
        match *self {
            Self::Constant {
                random_walk_per_sqrt_s,
            } => non_negative(field, random_walk_per_sqrt_s),
            Self::GaussMarkov { sigma, tau_s } => {
                non_negative(field, sigma)?;
                positive(field, tau_s)
            }
        }
    }

    /// `(e^{−T/τ}, Q_d)` over a step of `dt_s` (1 and `rw²·T` for the constant model).
    pub(crate) fn discrete(&self, dt_s: f64) -> (f64, f64) {
        match *self {
            Self::Constant {
                random_walk_per_sqrt_s: rw,
            } => (1.0, rw * rw * dt_s),
            Self::GaussMarkov { sigma, tau_s } => {
                let d = libm::exp(-dt_s / tau_s);
                (d, sigma * sigma * (1.0 - d * d))
            }
        }
    }

    /// The continuous decay rate `1/τ` (0 for the constant model).
    pub(crate) fn decay_per_s(&self) -> f64 {
        match *self {
            Self::Constant { .. } => 0.0,
            Self::GaussMarkov { tau_s, .. } => 1.0 / tau_s,
        }
    }
}

impl FilterConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), FilterConfigError> {
        use FilterConfigField as F;
        positive(F::Sigma0Level, self.sigma0_level_rad)?;
        positive(F::Sigma0Heading, self.sigma0_heading_rad)?;
        positive(F::Sigma0Velocity, self.sigma0_velocity_m_per_s)?;
        positive(F::Sigma0Horizontal, self.sigma0_horizontal_m)?;
        positive(F::Sigma0Height, self.sigma0_height_m)?;
        positive(F::Sigma0Drift, self.sigma0_drift_rad_per_s)?;
        positive(F::Sigma0Bias, self.sigma0_bias_m_per_s2)?;
        for x in self.arw_rad_per_sqrt_s {
            non_negative(F::Arw, x)?;
        }
        for x in self.vrw_m_per_s_per_sqrt_s {
            non_negative(F::Vrw, x)?;
        }
        self.drift_model.validate(F::DriftModel)?;
        self.bias_model.validate(F::BiasModel)?;
        for x in self.chi2_gate {
            if x.is_nan() || x <= 0.0 {
                return Err(FilterConfigError { field: F::Chi2Gate });
            }
        }
        Ok(())
    }
}
