//! `rins-sim campaign run|merge`: the commands' messages and exit codes.

use std::path::Path;
use std::process::ExitCode;

use super::error::CampaignError;
use super::exec::{run, Shard};
use super::merge::{merge, CampaignJson};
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

/// `rins-sim campaign merge DIR`.
pub fn merge_command(dir: &Path) -> ExitCode {
    match merge(dir, None) {
        Ok(j) => {
            summary(dir, &j);
            ExitCode::SUCCESS
        }
        Err(e) => fail(&e),
    }
}
