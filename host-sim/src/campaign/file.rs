//! The campaign file as written (TOML, serde): the keys of the campaign's fixed interface
//! (README, "Campaigns") and the optional `[grid]`. Unknown keys are refused.

use serde::{Deserialize, Serialize};

use crate::scenario::file::SchemeName;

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
    /// Interval of the statistics over time (s): each run records its errors this often.
    /// Default: the base scenario's `csv_interval_s`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub csv_interval_s: Option<f64>,
    /// A bound on the horizontal position error (m): the statistics give the fraction of
    /// runs within it at each time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bound_m: Option<f64>,
    /// σ of the constant errors drawn per run.
    pub sigma: Sigma,
    /// Optional grid over the table's scheme, rate, dwell and axis: the Monte-Carlo block is
    /// run at every point of it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid: Option<Grid>,
}

/// `[grid]`: the points are every combination of the lists given (a list not given keeps the
/// base's value), in the order scheme, rate, dwell, axis, the last varying fastest. Run i
/// draws the same constants and noise seed at every point, so points differ by the table
/// alone (common random numbers: the differences between schemes are not buried under the
/// spread between draws).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// Rotation schemes (the scenario's `table.scheme` names).
    pub scheme: Option<Vec<SchemeName>>,
    /// Table rates (deg/s).
    pub rate_deg_per_s: Option<Vec<f64>>,
    /// Dwells at each indexed position (s).
    pub dwell_s: Option<Vec<f64>>,
    /// Table axes in b (each normalised, as `table.axis`).
    pub axis: Option<Vec<[f64; 3]>>,
    /// Instead of `axis`: this many axes spread near-uniformly over the upper hemisphere
    /// (z ≥ 0; an axis and its opposite modulate alike), see [`super::grid::hemisphere`].
    pub axis_count: Option<u32>,
    /// Most points the grid may expand to (default [`DEFAULT_MAX_POINTS`]).
    pub max_points: Option<u64>,
}

/// The grid's default limit on points.
pub const DEFAULT_MAX_POINTS: u64 = 1000;

/// `[sigma]`: each run's constants are the base's values + N(0, σ²), per axis (sensor frame s).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Sigma {
    /// σ of each gyro's constant drift (°/h).
    pub drift_deg_per_h: [f64; 3],
    /// σ of each accelerometer's constant bias (µg).
    pub bias_ug: [f64; 3],
    /// σ of each gyro's scale-factor error (ppm).
    #[serde(default, skip_serializing_if = "is_zero3")]
    pub gyro_scale_factor_ppm: [f64; 3],
    /// σ of the gyro triad's misalignments `[xy, xz, yx, yz, zx, zy]` (arcsec), as the
    /// scenario's `[gyro] misalignment_arcsec`.
    #[serde(default, skip_serializing_if = "is_zero6")]
    pub gyro_misalignment_arcsec: [f64; 6],
    /// σ of each accelerometer's scale-factor error (ppm).
    #[serde(default, skip_serializing_if = "is_zero3")]
    pub accel_scale_factor_ppm: [f64; 3],
    /// σ of the accelerometer triad's misalignments (arcsec).
    #[serde(default, skip_serializing_if = "is_zero6")]
    pub accel_misalignment_arcsec: [f64; 6],
    /// σ of the installation error about each axis of s (arcsec), as the scenario's `[imu]
    /// installation_arcsec`: the whole triad (gyros and accelerometers) rotated on the table.
    #[serde(default, skip_serializing_if = "is_zero3")]
    pub installation_arcsec: [f64; 3],
}

impl Sigma {
    /// Whether any scale-factor or misalignment σ is given.
    pub fn draws_matrices(&self) -> bool {
        !(is_zero3(&self.gyro_scale_factor_ppm)
            && is_zero6(&self.gyro_misalignment_arcsec)
            && is_zero3(&self.accel_scale_factor_ppm)
            && is_zero6(&self.accel_misalignment_arcsec))
    }

    /// Whether an installation-error σ is given.
    pub fn draws_installation(&self) -> bool {
        !is_zero3(&self.installation_arcsec)
    }
}

fn is_zero3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| *x == 0.0)
}

fn is_zero6(v: &[f64; 6]) -> bool {
    v.iter().all(|x| *x == 0.0)
}

/// Most runs in one campaign, over all its grid points: record names have six digits.
pub const MAX_RUNS: u64 = 1_000_000;
