//! `rins-sim design-axis --budget CAMPAIGN.toml`: every point of a campaign's grid ranked by
//! its predicted CEP95 at the end ([`super::predict`], docs/physics.md §11 (11.4)–(11.5)), with
//! no Monte Carlo: the fast axis and scheme sweep for a whole error specification (the
//! campaign's base constants and `[sigma]`, and its noise).

use std::fmt::Write as _;

use rayon::prelude::*;
use serde::Serialize;

use super::predict::predict;
use super::spec::Campaign;
use super::stats::PointTable;

/// One point's prediction at the end.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BudgetPoint {
    /// Rank by CEP95, from 1.
    pub rank: usize,
    /// The point's label.
    pub label: String,
    /// Its table.
    pub table: PointTable,
    /// Predicted CEP95 of the final horizontal position error (m).
    pub cep95_m: f64,
    /// Predicted mean horizontal position error, east and north (m).
    pub mean_en_m: [f64; 2],
    /// Predicted σ of δL (arcmin).
    pub sigma_dlat_arcmin: f64,
    /// Predicted σ of δλ (arcmin).
    pub sigma_dlon_arcmin: f64,
    /// Predicted σ of the heading error (arcsec).
    pub sigma_heading_arcsec: f64,
}

/// The ranking.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Budget {
    /// The campaign's label.
    pub label: String,
    /// Duration (h).
    pub duration_h: f64,
    /// The points, best first.
    pub points: Vec<BudgetPoint>,
}

/// Predicts every point of `c` at its end, in steps of `step_s`, on every core.
pub fn budget(c: &Campaign, step_s: f64) -> Result<Budget, String> {
    let mut points = c
        .points
        .par_iter()
        .map(|p| {
            let end = p.scenario.duration_s;
            let pr = predict(&p.scenario, &c.file.sigma, &[end], step_s)
                .map_err(|e| format!("{}: {e}", p.label))?;
            let last = |v: &Vec<f64>| v.last().copied().unwrap_or(f64::NAN);
            Ok(BudgetPoint {
                rank: 0,
                label: p.label.clone(),
                table: p.table(),
                cep95_m: last(&pr.cep95_m),
                mean_en_m: pr.mean_en_m.last().copied().unwrap_or([f64::NAN; 2]),
                sigma_dlat_arcmin: last(&pr.sigma_dlat_arcmin),
                sigma_dlon_arcmin: last(&pr.sigma_dlon_arcmin),
                sigma_heading_arcsec: last(&pr.sigma_heading_arcsec),
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    points.sort_by(|a, b| a.cep95_m.total_cmp(&b.cep95_m));
    for (k, p) in points.iter_mut().enumerate() {
        p.rank = k + 1;
    }
    Ok(Budget {
        label: c.label.clone(),
        duration_h: c.base.duration_s / 3600.0,
        points,
    })
}

/// The ranking as text.
pub fn table(b: &Budget) -> String {
    let mut s = format!(
        "Predicted error budget of `{}` over {} h (covariance of docs/physics.md (11.4), \
         scale factors and misalignments by (11.5), no Monte Carlo; a continuous scheme's \
         end can fall near a zero of its 24 h swing, where the linear model is least sure: \
         see the README):\n\n\
         rank  CEP95 (m)   mean E, N (m)        σ δL (′)  σ δλ (′)  σ heading (″)  point\n",
        b.label, b.duration_h
    );
    for p in &b.points {
        let _ = writeln!(
            s,
            "{:>4}  {:>9.1}   {:>8.1}, {:>8.1}   {:>8.4}  {:>8.4}  {:>13.2}  {}",
            p.rank,
            p.cep95_m,
            p.mean_en_m[0],
            p.mean_en_m[1],
            p.sigma_dlat_arcmin,
            p.sigma_dlon_arcmin,
            p.sigma_heading_arcsec,
            p.label
        );
    }
    s
}
