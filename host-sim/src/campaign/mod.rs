//! Monte-Carlo campaigns: one base scenario run many times, each run with its own constant
//! drift and bias drawn from the campaign's σ's and its own noise seed, at every point of an
//! optional grid over the table's scheme, rate, dwell and axis ([`grid`]), with the σ's the
//! linear error model predicts beside them ([`predict`], [`budget`]).
//!
//! - [`load`] reads and checks a campaign file ([`CampaignFile`]: exactly the fixed
//!   keys; refusals name file, line and key like the scenario loader's);
//! - [`run`] runs the campaign's runs (or one shard of them) on every core through the same
//!   [`crate::run::run`] as `rins-sim run`, one fixed-size [`Record`] per run, skipping the
//!   runs whose record exists (resume);
//! - [`merge`] reads every record of a directory, in index order, and writes `campaign.json`
//!   and `campaign.md` (or names the missing runs, and their shards when it knows N);
//! - [`slurm`] writes the campaign as an `sbatch --array` script, one task per shard, and
//!   with `--submit` submits it, waits for it and merges.
//!
//! Run i depends on (campaign seed, i) and the base scenario only ([`draw()`]), and the
//! statistics are summed in index order, so the same campaign gives the same bits whatever
//! the threads, the shards or the order in which the runs finished.

pub mod axis_map;
pub mod budget;
mod cli;
mod draw;
mod error;
mod exec;
mod file;
pub mod grid;
mod locate;
mod manifest;
pub mod matrix_terms;
mod merge;
pub mod over_time;
mod plots;
pub mod predict;
mod record;
pub mod slurm;
mod spec;
mod stats;

pub use cli::{merge_command, run_command, slurm_command};
pub use draw::{draw, scenario, scenario_at, Draw};
pub use error::{CampaignError, MissingShards};
pub use exec::{run, RunReport, Shard};
pub use file::{CampaignFile, Grid, Sigma, DEFAULT_MAX_POINTS, MAX_RUNS};
pub use manifest::{Manifest, PointInfo};
pub use merge::{merge, merge_sharded, CampaignJson, Invocation, Timing};
pub use record::{ErrorRow, Record, RECORD_BYTES, ROW_BYTES};
pub use spec::{load, parse, Campaign};
pub use stats::{
    final_stats, mean_sigma, quantile, FinalStats, MeanSigma, Point, PointTable, PositionStats,
};
