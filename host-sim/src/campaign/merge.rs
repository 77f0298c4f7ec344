//! `merge DIR`: every record of the campaign read in index order, the statistics of the final
//! errors into `DIR/campaign.json` and `DIR/campaign.md`; or, when runs have no record, their
//! list (in `campaign.md` and the error) and no `campaign.json` (a stale one is removed, so
//! that no tool reads statistics of an incomplete campaign). When the shard count is known
//! (`merge --of N`, or the `slurm.json` of `campaign slurm`), the incomplete shards are named
//! too, with the command that reruns only them.

use std::fmt::Write as _;
use std::fs;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::axis_map;
use super::error::{ranges, CampaignError, MissingShards};
use super::manifest::{self, Manifest};
use super::over_time::over_time;
use super::plots;
use super::record::{self, Record};
use super::slurm;
use super::stats::{final_stats, Point, PointTable};
use crate::output::write_atomic;

/// Wall-clock data: the only part of `campaign.json` that differs between equal campaigns.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    /// Σ over the runs of each run's wall time (s). A run is single-threaded, so on an
    /// otherwise idle machine this is the campaign's core time; on a shared one, more.
    pub run_wall_s_sum: f64,
    /// `run_wall_s_sum` / runs (s).
    pub run_wall_s_mean: f64,
    /// The `run` invocation that merged, if one did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub invocation: Option<Invocation>,
}

/// What the invocation that ran the last runs and merged did.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Invocation {
    /// Its wall time (s).
    pub wall_s: f64,
    /// Rayon threads.
    pub threads: usize,
    /// Runs it simulated (the others were already recorded).
    pub ran: u64,
}

/// `campaign.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CampaignJson {
    /// One point per grid point, in the grid's order (one without a grid).
    pub points: Vec<Point>,
    /// Wall-clock data.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timing: Option<Timing>,
}

/// Reads every record of the campaign in `dir`; `Ok(Err(missing))` when some have none.
fn records(dir: &Path, m: &Manifest) -> Result<Result<Vec<Record>, Vec<u64>>, CampaignError> {
    let mut found = Vec::with_capacity(m.jobs() as usize);
    let mut missing = Vec::new();
    for i in 0..m.jobs() {
        let p = record::path(dir, i);
        match fs::read(&p) {
            Ok(bytes) => match Record::decode(&bytes) {
                Some(r) if r.fingerprint == m.fingerprint && r.index == i => found.push(r),
                _ => {
                    return Err(CampaignError::Foreign {
                        path: p,
                        why: "not a record of this campaign (delete it and rerun)".into(),
                    })
                }
            },
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => missing.push(i),
            Err(e) => return Err(CampaignError::io(p, &e)),
        }
    }
    Ok(if missing.is_empty() {
        Ok(found)
    } else {
        Err(missing)
    })
}

fn header(m: &Manifest) -> String {
    let c = &m.campaign;
    let points = match m.points.len() {
        0 | 1 => String::new(),
        n => format!(" at each of {n} grid points"),
    };
    format!(
        "# Campaign: {}\n\n{} runs{points} of `{}` over {} h, seed {}; σ drift {:?} °/h, σ bias \
         {:?} µg per axis (from {}).\n\n",
        m.label,
        c.runs,
        c.base,
        m.duration_h,
        c.seed,
        c.sigma.drift_deg_per_h,
        c.sigma.bias_ug,
        m.source
    )
}

fn markdown(m: &Manifest, j: &CampaignJson) -> String {
    let mut s = header(m);
    match j.points.as_slice() {
        [p] => {
            let f = &p.final_;
            let _ = writeln!(
                s,
                "| final error | mean | σ | CEP50 | CEP95 |\n|---|---|---|---|---|\n\
                 | δL (arcmin) | {:.5} | {:.5} | | |\n| δλ (arcmin) | {:.5} | {:.5} | | |\n\
                 | δp (m) | {:.1} | {:.1} | {:.1} | {:.1} |",
                f.dlat_arcmin.mean,
                f.dlat_arcmin.sigma,
                f.dlon_arcmin.mean,
                f.dlon_arcmin.sigma,
                f.dpos_m.mean,
                f.dpos_m.sigma,
                f.dpos_m.cep50,
                f.dpos_m.cep95
            );
        }
        _ => grid_table(&mut s, j),
    }
    if let Some(t) = &j.timing {
        let _ = writeln!(
            s,
            "\nRun time (wall, one thread each): {:.3} s per run, {:.1} s in all.",
            t.run_wall_s_mean, t.run_wall_s_sum
        );
    }
    s
}

/// A grid's points, one row each, ranked by CEP95 (the order of the grid kept on ties).
fn grid_table(s: &mut String, j: &CampaignJson) {
    let mut rank: Vec<&Point> = j.points.iter().collect();
    rank.sort_by(|a, b| a.final_.dpos_m.cep95.total_cmp(&b.final_.dpos_m.cep95));
    s.push_str(
        "Points ranked by the CEP95 of the final horizontal position error.\n\n\
         | rank | point | δL mean ± σ (′) | δλ mean ± σ (′) | δp mean ± σ (m) | CEP50 (m) | \
         CEP95 (m) |\n|---|---|---|---|---|---|---|\n",
    );
    for (k, p) in rank.iter().enumerate() {
        let f = &p.final_;
        let _ = writeln!(
            s,
            "| {} | {} | {:.5} ± {:.5} | {:.5} ± {:.5} | {:.1} ± {:.1} | {:.1} | {:.1} |",
            k + 1,
            p.label,
            f.dlat_arcmin.mean,
            f.dlat_arcmin.sigma,
            f.dlon_arcmin.mean,
            f.dlon_arcmin.sigma,
            f.dpos_m.mean,
            f.dpos_m.sigma,
            f.dpos_m.cep50,
            f.dpos_m.cep95
        );
    }
}

fn write(dir: &Path, name: &str, text: &str) -> Result<(), CampaignError> {
    let p = dir.join(name);
    write_atomic(&p, text.as_bytes()).map_err(|e| CampaignError::io(&p, &e))
}

/// The shards of `of` (else of the `slurm.json` in `dir`) that hold the `missing` runs.
fn missing_shards(
    dir: &Path,
    m: &Manifest,
    missing: &[u64],
    of: Option<u64>,
) -> Option<Box<MissingShards>> {
    let job = slurm::layout(dir);
    let of = of.or(job.as_ref().map(|j| j.shards)).filter(|n| *n > 0)?;
    let mut indices: Vec<u64> = missing.iter().map(|i| i % of).collect();
    indices.sort_unstable();
    indices.dedup();
    let script = dir.join(slurm::SCRIPT);
    let same = job.as_ref().filter(|j| j.shards == of);
    Some(Box::new(MissingShards {
        of,
        indices,
        campaign: job
            .as_ref()
            .map_or(m.source.clone(), |j| j.campaign.display().to_string()),
        script: same.filter(|_| script.exists()).map(|_| script),
    }))
}

/// Merges the records in `dir`; `invocation` is the `run` that ends with this merge, if any.
/// Missing runs are named with their shards when `dir` holds a `slurm.json`.
pub fn merge(dir: &Path, invocation: Option<Invocation>) -> Result<CampaignJson, CampaignError> {
    merge_sharded(dir, invocation, None)
}

/// [`merge`], naming the incomplete shards of `of` (N of `--shard I --of N`) when runs are
/// missing; `None`: of the `slurm.json` in `dir`, if any.
pub fn merge_sharded(
    dir: &Path,
    invocation: Option<Invocation>,
    of: Option<u64>,
) -> Result<CampaignJson, CampaignError> {
    let m = manifest::read(dir)?;
    let recs = match records(dir, &m)? {
        Ok(r) => r,
        Err(missing) => {
            let mut md = header(&m);
            let _ = writeln!(
                md,
                "Incomplete: {} of {} runs have no record: {}.",
                missing.len(),
                m.jobs(),
                ranges(&missing, usize::MAX)
            );
            let shards = missing_shards(dir, &m, &missing, of);
            if let Some(s) = &shards {
                let _ = writeln!(
                    md,
                    "\nIncomplete shards (of {}): {}. Rerun only them: {}.",
                    s.of,
                    ranges(&s.indices, usize::MAX),
                    s.rerun_hint(dir)
                );
            }
            write(dir, "campaign.md", &md)?;
            let stale = dir.join("campaign.json");
            match fs::remove_file(&stale) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(CampaignError::io(stale, &e))
                }
                _ => {}
            }
            return Err(CampaignError::Missing {
                dir: dir.to_path_buf(),
                runs: m.jobs(),
                indices: missing,
                shards,
            });
        }
    };
    // Records in job order: point p's runs are the p-th block of `runs`.
    let runs = m.campaign.runs.max(1) as usize;
    let labels = m.point_labels();
    let bound = m.campaign.bound_m;
    let predicted = super::predict::read(dir, m.fingerprint);
    let mut points = Vec::with_capacity(labels.len());
    let mut final_dpos = Vec::with_capacity(labels.len());
    for (p, (block, label)) in recs.chunks(runs).zip(&labels).enumerate() {
        let col = |f: fn(&Record) -> f64| block.iter().map(f).collect::<Vec<f64>>();
        final_dpos.push(col(|r| r.dpos_m));
        let mut final_ = final_stats(
            &col(|r| r.dlat_arcmin),
            &col(|r| r.dlon_arcmin),
            &col(|r| r.dpos_m),
        );
        final_.dpos_m.inside_bound = bound.map(|b| {
            block.iter().filter(|r| r.dpos_m <= b).count() as f64 / block.len().max(1) as f64
        });
        let over_time = over_time(block, bound).map_err(|i| CampaignError::Foreign {
            path: record::path(dir, i),
            why: "its rows are not at the times of the point's other runs (delete it and rerun)"
                .into(),
        })?;
        points.push(Point {
            label: label.clone(),
            runs: block.len() as u64,
            final_,
            table: m.points.get(p).map(|t| PointTable {
                scheme: t.scheme.clone(),
                rate_deg_per_s: t.rate_deg_per_s,
                dwell_s: t.dwell_s,
                axis_b: t.axis_b,
            }),
            predicted: predicted
                .as_ref()
                .and_then(|f| f.points.get(p))
                .filter(|pr| pr.t_s == over_time.t_s)
                .cloned(),
            over_time: Some(over_time),
        });
    }
    let run_wall_s_sum = recs.iter().fold(0.0, |s, r| s + r.wall_s);
    let j = CampaignJson {
        points,
        timing: Some(Timing {
            run_wall_s_sum,
            run_wall_s_mean: run_wall_s_sum / recs.len() as f64,
            invocation,
        }),
    };
    let json = serde_json::to_string_pretty(&j).map_err(|e| CampaignError::Io {
        path: dir.join("campaign.json"),
        message: e.to_string(),
    })?;
    let plot_error = |p: std::path::PathBuf| {
        move |e: String| CampaignError::Io {
            path: p,
            message: e,
        }
    };
    let p = dir.join("over_time.png");
    let title = format!("{}: statistics over time across the runs", m.label);
    plots::over_time(&p, &title, &j.points).map_err(plot_error(p.clone()))?;
    let p = dir.join("final_histogram.png");
    let title = format!("{}: final horizontal position errors", m.label);
    plots::final_histogram(&p, &title, &j.points, &final_dpos).map_err(plot_error(p.clone()))?;
    if axis_map::is_axis_sweep(&j.points) {
        let p = dir.join("axis_map.png");
        let title = format!(
            "{}: CEP95 of the final position error against the table axis",
            m.label
        );
        axis_map::draw(&p, &title, &j.points).map_err(|e| CampaignError::Io {
            path: p.clone(),
            message: e,
        })?;
    }
    write(dir, "campaign.md", &markdown(&m, &j))?;
    write(dir, "campaign.json", &json)?;
    Ok(j)
}
