//! Statistics over time (docs/physics.md §11): at each of a point's row times, the mean and
//! σ (11.1) of every error across its runs, the CEP50 and CEP95 of the horizontal position
//! error, and the fraction of runs within the campaign's bound. Summed in run-index order,
//! like the final statistics, so the same records give the same bits.

use serde::{Deserialize, Serialize};

use super::record::Record;
use super::stats::{mean_sigma, quantile};

/// Mean and σ of one error at each time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// ē(t).
    pub mean: Vec<f64>,
    /// s(t).
    pub sigma: Vec<f64>,
}

/// The horizontal position error at each time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PositionSeries {
    /// Mean δp (m).
    pub mean: Vec<f64>,
    /// σ of δp (m).
    pub sigma: Vec<f64>,
    /// CEP50 (m), the empirical quantile of [`quantile`].
    pub cep50: Vec<f64>,
    /// CEP95 (m).
    pub cep95: Vec<f64>,
    /// The fraction of runs with δp ≤ the campaign's `bound_m`, when it has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inside_bound: Option<Vec<f64>>,
}

/// `over_time` of a point in `campaign.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OverTime {
    /// Row times (s): 0, every `csv_interval_s`, and the end.
    pub t_s: Vec<f64>,
    /// δL (arcmin).
    pub dlat_arcmin: Series,
    /// δλ (arcmin).
    pub dlon_arcmin: Series,
    /// δp (m).
    pub dpos_m: PositionSeries,
    /// δv east (m/s).
    pub dve_m_per_s: Series,
    /// δv north (m/s).
    pub dvn_m_per_s: Series,
    /// δv up (m/s).
    pub dvu_m_per_s: Series,
    /// Pitch error (arcsec).
    pub dpitch_arcsec: Series,
    /// Roll error (arcsec).
    pub droll_arcsec: Series,
    /// Yaw (heading) error (arcsec).
    pub dyaw_arcsec: Series,
    /// The bound of `inside_bound` (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bound_m: Option<f64>,
}

/// The statistics over time of `runs` (one point's records, in index order). `Err` names
/// the first run whose rows do not match the first run's times: records of one campaign
/// always match, so that is a damaged or foreign record.
pub fn over_time(runs: &[Record], bound_m: Option<f64>) -> Result<OverTime, u64> {
    let first = runs.first().map_or(&[][..], |r| r.rows.as_slice());
    let t_s: Vec<f64> = first.iter().map(|r| r[0]).collect();
    for r in runs {
        let same = r.rows.len() == t_s.len()
            && r.rows
                .iter()
                .zip(&t_s)
                .all(|(row, t)| row[0].to_bits() == t.to_bits());
        if !same {
            return Err(r.index);
        }
    }
    // column[k][field]: the field at time k across the runs.
    let column = |k: usize, field: usize| runs.iter().map(|r| r.rows[k][field]).collect::<Vec<_>>();
    let series = |field: usize| {
        let (mean, sigma) = (0..t_s.len())
            .map(|k| {
                let m = mean_sigma(&column(k, field));
                (m.mean, m.sigma)
            })
            .unzip();
        Series { mean, sigma }
    };
    let p = series(3);
    let at = |f: &dyn Fn(&[f64]) -> f64| (0..t_s.len()).map(|k| f(&column(k, 3))).collect();
    let inside = bound_m.map(|b| {
        at(&|x: &[f64]| x.iter().filter(|d| **d <= b).count() as f64 / x.len().max(1) as f64)
    });
    Ok(OverTime {
        dlat_arcmin: series(1),
        dlon_arcmin: series(2),
        dpos_m: PositionSeries {
            mean: p.mean,
            sigma: p.sigma,
            cep50: at(&|x: &[f64]| quantile(x, 0.5)),
            cep95: at(&|x: &[f64]| quantile(x, 0.95)),
            inside_bound: inside,
        },
        dve_m_per_s: series(4),
        dvn_m_per_s: series(5),
        dvu_m_per_s: series(6),
        dpitch_arcsec: series(7),
        droll_arcsec: series(8),
        dyaw_arcsec: series(9),
        t_s,
        bound_m,
    })
}
