//! The campaign file as written (TOML, serde): exactly the keys of the campaign's fixed
//! interface (README, "Campaigns"). Unknown keys are refused.

use serde::{Deserialize, Serialize};

/// The whole file.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CampaignFile {
    /// A built-in scenario name, or a scenario file (relative paths: from the campaign file's
    /// directory).
    pub base: String,
    /// Overrides the base's `duration_h` (h).
    pub duration_h: Option<f64>,
    /// Number of Monte-Carlo runs (1 … [`MAX_RUNS`]).
    pub runs: u64,
    /// Campaign seed: run i's constants and noise seed come from (seed, i) only.
    pub seed: u64,
    /// σ of the constant errors drawn per run.
    pub sigma: Sigma,
}

/// `[sigma]`: each run's constants are the base's values + N(0, σ²), per axis (sensor frame s).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Sigma {
    /// σ of each gyro's constant drift (°/h).
    pub drift_deg_per_h: [f64; 3],
    /// σ of each accelerometer's constant bias (µg).
    pub bias_ug: [f64; 3],
}

/// Most runs in one campaign: record names have six digits.
pub const MAX_RUNS: u64 = 1_000_000;
