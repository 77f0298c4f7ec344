//! Statistics of the final errors across runs (docs/physics.md §11), computed in run-index
//! order so that the same records give the same bits however they were produced.

use serde::{Deserialize, Serialize};

use super::over_time::OverTime;
use super::predict::Predicted;

/// Mean and sample σ of one error.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeanSigma {
    /// ē = Σe_j / n.
    pub mean: f64,
    /// s = √(Σ(e_j − ē)² / (n − 1)); 0 for a single run.
    pub sigma: f64,
}

/// Horizontal position error: mean, σ and the circular error probables.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PositionStats {
    /// Mean of δp (m).
    pub mean: f64,
    /// Sample σ of δp (m).
    pub sigma: f64,
    /// Empirical 50 % quantile of δp (m), see [`quantile`].
    pub cep50: f64,
    /// Empirical 95 % quantile of δp (m).
    pub cep95: f64,
    /// The fraction of runs with δp ≤ the campaign's `bound_m`, when it has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inside_bound: Option<f64>,
}

/// `final` of a point: statistics of the errors at the end of the runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FinalStats {
    /// δL (arcmin).
    pub dlat_arcmin: MeanSigma,
    /// δλ (arcmin).
    pub dlon_arcmin: MeanSigma,
    /// δp (m).
    pub dpos_m: PositionStats,
}

/// One point of `campaign.json` (one per grid point; a campaign without a grid has one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// The base scenario's name, and with a grid the point's keys: `base [scheme=… axis=(…)]`.
    pub label: String,
    /// Runs in the statistics.
    pub runs: u64,
    /// Final errors.
    #[serde(rename = "final")]
    pub final_: FinalStats,
    /// The point's table: scheme, rate (deg/s), dwell (s) and axis in b.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<PointTable>,
    /// The statistics at every row time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub over_time: Option<OverTime>,
    /// The covariance prediction at the same times (docs/physics.md (11.4)), when
    /// `predicted.json` holds one for this campaign.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub predicted: Option<Predicted>,
}

/// The table a point runs (from the manifest).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointTable {
    /// Scheme name.
    pub scheme: String,
    /// Rate (deg/s).
    pub rate_deg_per_s: f64,
    /// Dwell (s).
    pub dwell_s: f64,
    /// Axis in b (unit).
    pub axis_b: [f64; 3],
}

/// Mean and σ of `x`, summed in the order given.
pub fn mean_sigma(x: &[f64]) -> MeanSigma {
    let n = x.len() as f64;
    let mean = x.iter().fold(0.0, |s, v| s + v) / n;
    let ss = x.iter().fold(0.0, |s, v| s + (v - mean) * (v - mean));
    let sigma = if x.len() > 1 {
        (ss / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    MeanSigma { mean, sigma }
}

/// The empirical p-quantile of `x` (0 < p ≤ 1): the smallest sample value with at least a
/// fraction p of the samples at or below it, i.e. the k-th smallest with k = ⌈p·n⌉ (the
/// inverse of the empirical distribution function; Hyndman–Fan type 1). For 200 runs CEP50
/// is the 100th smallest δp and CEP95 the 190th. Ties and order do not matter: the sort is
/// total (`f64::total_cmp`).
pub fn quantile(x: &[f64], p: f64) -> f64 {
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    let k = ((p * s.len() as f64).ceil() as usize).clamp(1, s.len().max(1));
    s.get(k - 1).copied().unwrap_or(f64::NAN)
}

/// The statistics of the final errors (each slice in run-index order).
pub fn final_stats(dlat_arcmin: &[f64], dlon_arcmin: &[f64], dpos_m: &[f64]) -> FinalStats {
    let p = mean_sigma(dpos_m);
    FinalStats {
        dlat_arcmin: mean_sigma(dlat_arcmin),
        dlon_arcmin: mean_sigma(dlon_arcmin),
        dpos_m: PositionStats {
            mean: p.mean,
            sigma: p.sigma,
            cep50: quantile(dpos_m, 0.5),
            cep95: quantile(dpos_m, 0.95),
            inside_bound: None,
        },
    }
}
