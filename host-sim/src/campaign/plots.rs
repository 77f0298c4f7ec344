//! The campaign's plots beside `campaign.json`: `over_time.png` (σ envelopes and CEP against
//! time, the covariance prediction dashed when there is one) and `final_histogram.png` (the
//! final horizontal position errors). With a grid, the six points of lowest final CEP95 are
//! drawn.

use std::path::Path;

use super::over_time::OverTime;
use super::predict::Predicted;
use super::stats::Point;
use crate::plot::{self, Panel, Series, PREDICTION_SUFFIX};

/// Points drawn at most.
const MOST: usize = 6;

/// The points to draw: all of one, else the [`MOST`] best by final CEP95 (grid order on ties).
fn chosen(points: &[Point]) -> Vec<&Point> {
    let mut v: Vec<&Point> = points.iter().filter(|p| p.over_time.is_some()).collect();
    v.sort_by(|a, b| a.final_.dpos_m.cep95.total_cmp(&b.final_.dpos_m.cep95));
    v.truncate(MOST);
    v
}

/// A point's short name: its grid keys, or its label when it has none.
fn short(p: &Point) -> String {
    match (p.label.find('['), p.label.rfind(']')) {
        (Some(a), Some(b)) if b > a => p.label[a + 1..b].to_string(),
        _ => p.label.clone(),
    }
}

fn line(label: String, t_s: &[f64], y: impl Iterator<Item = f64>) -> Series {
    Series {
        label,
        points: t_s.iter().map(|t| t / 3600.0).zip(y).collect(),
    }
}

/// `over_time.png`: one point: δL, δλ and yaw as mean ± σ, δp as CEP50, CEP95 and mean;
/// several: the σ of each and the CEP95 of each.
pub fn over_time(path: &Path, title: &str, points: &[Point]) -> Result<(), String> {
    let chosen = chosen(points);
    let panels: Vec<Panel> = if let [p] = chosen.as_slice() {
        let Some(o) = &p.over_time else {
            return Ok(());
        };
        let pr = p.predicted.as_ref();
        // The prediction's σ about the Monte Carlo's mean, dashed in the colour of mean ± σ.
        let envelope = |name: &str, s: &super::over_time::Series, ps: Option<&Vec<f64>>| {
            let at = |k: f64| s.mean.iter().zip(&s.sigma).map(move |(m, sd)| m + k * sd);
            let mut series = vec![
                line("mean".into(), &o.t_s, at(0.0)),
                line("mean + σ".into(), &o.t_s, at(1.0)),
                line("mean − σ".into(), &o.t_s, at(-1.0)),
            ];
            if let Some(ps) = ps {
                for (k, name) in [(1.0, "mean + σ"), (-1.0, "mean − σ")] {
                    let y = s.mean.iter().zip(ps).map(move |(m, sd)| m + k * sd);
                    series.push(line(format!("{name}{PREDICTION_SUFFIX}"), &o.t_s, y));
                }
            }
            Panel {
                y_label: name.to_string(),
                series,
            }
        };
        let mut dp = vec![
            line("CEP50".into(), &o.t_s, o.dpos_m.cep50.iter().copied()),
            line("CEP95".into(), &o.t_s, o.dpos_m.cep95.iter().copied()),
            line("mean".into(), &o.t_s, o.dpos_m.mean.iter().copied()),
        ];
        if let Some(pr) = pr {
            let name = format!("CEP95{PREDICTION_SUFFIX}");
            dp.push(line(name, &o.t_s, pr.cep95_m.iter().copied()));
        }
        vec![
            envelope(
                "δL (arcmin)",
                &o.dlat_arcmin,
                pr.map(|p| &p.sigma_dlat_arcmin),
            ),
            envelope(
                "δλ (arcmin)",
                &o.dlon_arcmin,
                pr.map(|p| &p.sigma_dlon_arcmin),
            ),
            envelope(
                "yaw error (arcsec)",
                &o.dyaw_arcsec,
                pr.map(|p| &p.sigma_heading_arcsec),
            ),
            Panel {
                y_label: "δp (m)".into(),
                series: dp,
            },
        ]
    } else {
        type Pick<'a, T> = &'a dyn Fn(&T) -> &Vec<f64>;
        let per_point = |name: &str, f: Pick<'_, OverTime>, g: Pick<'_, Predicted>| {
            let mut series = Vec::new();
            for p in &chosen {
                let Some(o) = p.over_time.as_ref() else {
                    continue;
                };
                series.push(line(short(p), &o.t_s, f(o).iter().copied()));
                if let Some(pr) = &p.predicted {
                    let name = format!("{}{PREDICTION_SUFFIX}", short(p));
                    series.push(line(name, &o.t_s, g(pr).iter().copied()));
                }
            }
            Panel {
                y_label: name.to_string(),
                series,
            }
        };
        vec![
            per_point("σ of δL (arcmin)", &|o| &o.dlat_arcmin.sigma, &|p| {
                &p.sigma_dlat_arcmin
            }),
            per_point("σ of δλ (arcmin)", &|o| &o.dlon_arcmin.sigma, &|p| {
                &p.sigma_dlon_arcmin
            }),
            per_point(
                "σ of yaw error (arcsec)",
                &|o| &o.dyaw_arcsec.sigma,
                &|p| &p.sigma_heading_arcsec,
            ),
            per_point("CEP95 of δp (m)", &|o| &o.dpos_m.cep95, &|p| &p.cep95_m),
        ]
    };
    plot::draw(path, title, &panels)
}

/// The histogram of `x` as a step line over `bins` equal bins from its least to its largest
/// value (counts per bin).
pub fn histogram(x: &[f64], bins: usize) -> Vec<(f64, f64)> {
    let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !(lo.is_finite() && hi.is_finite()) || bins == 0 {
        return Vec::new();
    }
    let width = if hi > lo {
        (hi - lo) / bins as f64
    } else {
        1.0
    };
    let mut counts = vec![0u64; bins];
    for v in x {
        let k = (((v - lo) / width) as usize).min(bins - 1);
        counts[k] += 1;
    }
    let mut pts = vec![(lo, 0.0)];
    for (k, c) in counts.iter().enumerate() {
        let (a, b) = (lo + width * k as f64, lo + width * (k + 1) as f64);
        pts.extend([(a, *c as f64), (b, *c as f64)]);
    }
    pts.push((lo + width * bins as f64, 0.0));
    pts
}

/// `final_histogram.png`: the final δp of each drawn point's runs (`final_dpos` per point,
/// in the order of `points`), one panel each, √n bins (5 … 50).
pub fn final_histogram(
    path: &Path,
    title: &str,
    points: &[Point],
    final_dpos: &[Vec<f64>],
) -> Result<(), String> {
    let chosen = chosen(points);
    let panels: Vec<Panel> = chosen
        .iter()
        .filter_map(|p| {
            let k = points.iter().position(|q| std::ptr::eq(q, *p))?;
            let x = final_dpos.get(k)?;
            let bins = ((x.len() as f64).sqrt().ceil() as usize).clamp(5, 50);
            Some(Panel {
                y_label: "runs".into(),
                series: vec![Series {
                    label: format!("{} ({} runs)", short(p), x.len()),
                    points: histogram(x, bins),
                }],
            })
        })
        .collect();
    plot::draw_x(path, title, "final horizontal position error (m)", &panels)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_histogram_counts_every_run_once() {
        // Heights sum to n, the largest value falls in the last bin, not past it.
        let x = [0.0, 0.1, 0.2, 0.9, 1.0, 1.0, 0.5];
        let h = histogram(&x, 4);
        let total: f64 = h[1..h.len() - 1].iter().step_by(2).map(|p| p.1).sum();
        assert_eq!(total, 7.0, "{h:?}");
        assert_eq!(h[1].1, 3.0, "first bin: 0, 0.1, 0.2");
        assert_eq!(h[h.len() - 2].1, 3.0, "last bin: 0.9, 1.0, 1.0");
        assert_eq!(h.last(), Some(&(1.0, 0.0)));
    }
}
