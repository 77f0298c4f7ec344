//! `rins-sim campaign run|merge|slurm`: the commands' messages and exit codes.

use std::path::Path;
use std::process::ExitCode;

use super::error::CampaignError;
use super::exec::{run, Shard};
use super::merge::{merge_sharded, CampaignJson};
use super::slurm::{self, SlurmOptions, SlurmTools};
use super::spec::load;

fn fail(e: &CampaignError) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(e.exit_code())
}

fn summary(dir: &Path, j: &CampaignJson) {
    for p in &j.points {
        let f = &p.final_;
        println!(
            "{}: {} runs; final dlat {:.4} ± {:.4} arcmin, dlon {:.4} ± {:.4} arcmin, dpos \
             {:.1} ± {:.1} m, CEP50 {:.1} m, CEP95 {:.1} m -> {}",
            p.label,
            p.runs,
            f.dlat_arcmin.mean,
            f.dlat_arcmin.sigma,
            f.dlon_arcmin.mean,
            f.dlon_arcmin.sigma,
            f.dpos_m.mean,
            f.dpos_m.sigma,
            f.dpos_m.cep50,
            f.dpos_m.cep95,
            dir.join("campaign.json").display()
        );
    }
}

/// `rins-sim campaign run CAMPAIGN --out DIR [--shard I --of N]`.
pub fn run_command(
    campaign: &Path,
    out: &Path,
    shard: Option<u64>,
    of: Option<u64>,
    quiet: bool,
) -> ExitCode {
    let shard = match (shard, of) {
        (Some(index), Some(count)) => Some(Shard { index, count }),
        (None, None) => None,
        _ => return fail(&CampaignError::Shard("--shard and --of go together".into())),
    };
    let c = match load(campaign) {
        Ok(c) => c,
        Err(e) => return fail(&e.into()),
    };
    match run(&c, out, shard, quiet) {
        Ok(r) => {
            let which = shard.map_or("all".to_string(), |s| {
                format!("shard {} of {}", s.index, s.count)
            });
            println!(
                "{}: {which}: ran {} runs, skipped {} already recorded, of {} assigned, in {:.2} s",
                c.label, r.ran, r.skipped, r.assigned, r.wall_s
            );
            if let Some(j) = &r.merged {
                summary(out, j);
            }
            ExitCode::SUCCESS
        }
        Err(e) => fail(&e),
    }
}

/// `rins-sim campaign merge DIR [--of N]`.
pub fn merge_command(dir: &Path, of: Option<u64>) -> ExitCode {
    if of == Some(0) {
        return fail(&CampaignError::Shard("--of 0: need N ≥ 1".into()));
    }
    match merge_sharded(dir, None, of) {
        Ok(j) => {
            summary(dir, &j);
            ExitCode::SUCCESS
        }
        Err(e) => fail(&e),
    }
}

/// `rins-sim campaign slurm CAMPAIGN --out DIR [--shards N] [--partition P] [--time T]
/// [--cpus-per-task C] [--submit]`.
pub fn slurm_command(
    campaign: &Path,
    out: &Path,
    opts: &SlurmOptions,
    submit: bool,
    quiet: bool,
) -> ExitCode {
    let exe = match std::env::current_exe() {
        Ok(p) => p,
        Err(e) => {
            return fail(&CampaignError::SlurmOption(format!(
                "cannot find the running rins-sim executable: {e}"
            )))
        }
    };
    let job = match slurm::prepare(campaign, out, &exe, opts).and_then(|j| Ok((j.write()?, j))) {
        Ok((script, job)) => {
            println!(
                "{}: {} shards of {} runs, {} CPU(s) per task -> {}",
                job.label,
                job.shards,
                job.runs,
                job.cpus_per_task,
                script.display()
            );
            job
        }
        Err(e) => return fail(&e),
    };
    if !submit {
        println!(
            "submit it with `sbatch {}`, then merge with `rins-sim campaign merge {}`",
            job.script_path().display(),
            job.dir.display()
        );
        return ExitCode::SUCCESS;
    }
    let mut progress = |s: &str| {
        if !quiet {
            eprintln!("{s}");
        }
    };
    let report = match slurm::submit_and_merge(&job, &SlurmTools::default(), &mut progress) {
        Ok(r) => r,
        Err(e) => return fail(&e),
    };
    let bad: Vec<_> = report.outcomes.iter().filter(|o| !o.ok()).collect();
    println!(
        "job {}: {} of {} shards exited 0, {:.1} s from submission to the last task",
        report.job_id,
        report.outcomes.len() - bad.len(),
        report.outcomes.len(),
        report.wait_s
    );
    for o in &bad {
        eprintln!("warning: {}", o.describe());
    }
    match &report.merged {
        Ok(j) => {
            summary(&job.dir, j);
            ExitCode::SUCCESS
        }
        Err(e) => fail(e),
    }
}
