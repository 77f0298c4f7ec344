//! Running a campaign, or one shard of it: every run without a record, on every core
//! (rayon), each through [`crate::run::run`], its record written atomically as it finishes.

use std::fs;
use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use super::draw::{draw, scenario_at};
use super::error::CampaignError;
use super::manifest;
use super::merge::{merge, CampaignJson, Invocation};
use super::record::{self, Record};
use super::spec::Campaign;
use crate::output::write_atomic;

/// Shard `index` of `count`: the jobs j (run i of grid point p is j = p·runs + i) with
/// j mod count = index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// I, 0 … count − 1.
    pub index: u64,
    /// N ≥ 1.
    pub count: u64,
}

/// What one invocation did.
#[derive(Clone, Debug, PartialEq)]
pub struct RunReport {
    /// Runs that belong to this invocation (the shard's, or all).
    pub assigned: u64,
    /// Runs simulated now.
    pub ran: u64,
    /// Runs skipped because their record was already there.
    pub skipped: u64,
    /// Wall time of this invocation (s).
    pub wall_s: f64,
    /// The merged statistics, when this invocation covered every run (no shard, or 1 of 1).
    pub merged: Option<CampaignJson>,
}

/// Whether run `index`'s record is there (and of this campaign).
fn done(dir: &Path, c: &Campaign, index: u64) -> Result<bool, CampaignError> {
    let p = record::path(dir, index);
    match fs::read(&p) {
        Ok(bytes) => match Record::decode(&bytes) {
            Some(r) if r.fingerprint == c.fingerprint && r.index == index => Ok(true),
            _ => Err(CampaignError::Foreign {
                path: p,
                why: "not a record of this campaign (delete it to rerun that run)".into(),
            }),
        },
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(false),
        Err(e) => Err(CampaignError::io(p, &e)),
    }
}

fn bar(quiet: bool, len: u64, label: &str) -> ProgressBar {
    let b = ProgressBar::new(len);
    if quiet {
        b.set_draw_target(ProgressDrawTarget::hidden());
    }
    b.set_style(
        ProgressStyle::with_template(
            "{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} runs, eta {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    b.set_message(label.to_string());
    b
}

/// Runs `c` (or its `shard`) into `dir`; merges at the end when it covered every run.
pub fn run(
    c: &Campaign,
    dir: &Path,
    shard: Option<Shard>,
    quiet: bool,
) -> Result<RunReport, CampaignError> {
    let start = Instant::now();
    let s = shard.unwrap_or(Shard { index: 0, count: 1 });
    if s.count == 0 || s.index >= s.count {
        return Err(CampaignError::Shard(format!(
            "--shard {} --of {}: need 0 ≤ I < N",
            s.index, s.count
        )));
    }
    let runs_dir = dir.join("runs");
    fs::create_dir_all(&runs_dir).map_err(|e| CampaignError::io(&runs_dir, &e))?;
    manifest::write(dir, c)?;
    if s.index == 0 {
        // The covariance prediction beside the runs (one shard makes it).
        super::predict::ensure(dir, c)?;
    }
    let mine: Vec<u64> = (0..c.jobs()).filter(|i| i % s.count == s.index).collect();
    let mut todo = Vec::with_capacity(mine.len());
    for &i in &mine {
        if !done(dir, c, i)? {
            todo.push(i);
        }
    }
    let pb = bar(quiet, todo.len() as u64, &c.label);
    todo.par_iter().try_for_each(|&i| {
        let (point, run) = c.job(i);
        let d = draw(c, run);
        let out = crate::run::run(&scenario_at(c, point, &d), &mut |_, _| {}).map_err(|e| {
            CampaignError::Run {
                index: i,
                message: e.to_string(),
            }
        })?;
        let f = &out.summary.final_;
        let rec = Record {
            fingerprint: c.fingerprint,
            index: i,
            draw: d,
            dlat_arcmin: f.dlat_arcmin,
            dlon_arcmin: f.dlon_arcmin,
            dpos_m: f.dpos_m,
            wall_s: out.summary.wall_s,
            rows: out.rows.iter().map(crate::run::Row::errors).collect(),
        };
        let p = record::path(dir, i);
        write_atomic(&p, &rec.encode()).map_err(|e| CampaignError::io(&p, &e))?;
        pb.inc(1);
        Ok::<(), CampaignError>(())
    })?;
    pb.finish_and_clear();
    let wall_s = start.elapsed().as_secs_f64();
    let ran = todo.len() as u64;
    let merged = if s.count == 1 {
        Some(merge(
            dir,
            Some(Invocation {
                wall_s,
                threads: rayon::current_num_threads(),
                ran,
            }),
        )?)
    } else {
        None
    };
    Ok(RunReport {
        assigned: mine.len() as u64,
        ran,
        skipped: mine.len() as u64 - ran,
        wall_s,
        merged,
    })
}
