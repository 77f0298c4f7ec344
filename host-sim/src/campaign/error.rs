//! Why a campaign command failed, and its exit code.

use std::fmt;
use std::path::{Path, PathBuf};

use crate::scenario::ScenarioError;

/// A refused or failed campaign.
#[derive(Clone, Debug, PartialEq)]
pub enum CampaignError {
    /// The campaign file or its base scenario is refused (file, line, key).
    Spec(ScenarioError),
    /// `--shard I --of N` out of range.
    Shard(String),
    /// A file could not be read or written.
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        message: String,
    },
    /// The directory holds a record or manifest of another campaign, or a damaged one.
    Foreign {
        /// The file.
        path: PathBuf,
        /// What does not match.
        why: String,
    },
    /// A run refused its configuration.
    Run {
        /// Run index.
        index: u64,
        /// The loop's message.
        message: String,
    },
    /// `merge` found runs without a record.
    Missing {
        /// The campaign directory.
        dir: PathBuf,
        /// Runs of the campaign.
        runs: u64,
        /// The missing indices, ascending.
        indices: Vec<u64>,
        /// The shards holding them, when the shard count is known (`merge --of N`, or the
        /// `slurm.json` that `campaign slurm` wrote).
        shards: Option<Box<MissingShards>>,
    },
    /// `campaign slurm`: an option or a path that cannot go into an sbatch script.
    SlurmOption(String),
    /// A Slurm command could not be started, or it failed.
    Slurm {
        /// The command line (or the tool's name).
        command: String,
        /// What went wrong: not found, its exit status and stderr, an unreadable answer.
        message: String,
    },
}

/// The shards of N that hold missing runs, and how to rerun only them.
#[derive(Clone, Debug, PartialEq)]
pub struct MissingShards {
    /// N, the shard count.
    pub of: u64,
    /// The incomplete shards I (those with a missing run i, i mod N = I), ascending.
    pub indices: Vec<u64>,
    /// The campaign file, for the rerun command.
    pub campaign: String,
    /// `DIR/slurm.sbatch`, when `campaign slurm` wrote it.
    pub script: Option<PathBuf>,
}

impl MissingShards {
    /// How to rerun only the incomplete shards into `dir`.
    pub fn rerun_hint(&self, dir: &Path) -> String {
        let list = ranges(&self.indices, usize::MAX).replace(", ", ",");
        let by_hand = format!(
            "`rins-sim campaign run {} --out {} --shard I --of {}` for each I",
            self.campaign,
            dir.display(),
            self.of
        );
        match &self.script {
            Some(s) => format!("`sbatch --array={list} {}`, or {by_hand}", s.display()),
            None => by_hand,
        }
    }
}

impl CampaignError {
    /// Process exit code: 2 for bad input, 3 for missing runs, 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Spec(_) | Self::Shard(_) | Self::SlurmOption(_) => 2,
            Self::Missing { .. } => 3,
            _ => 1,
        }
    }

    pub(crate) fn io(path: impl Into<PathBuf>, e: &std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            message: e.to_string(),
        }
    }
}

impl From<ScenarioError> for CampaignError {
    fn from(e: ScenarioError) -> Self {
        Self::Spec(e)
    }
}

/// Indices as ranges, `0, 2-5, 9`, at most `max` items (then `…`).
pub(crate) fn ranges(indices: &[u64], max: usize) -> String {
    let mut items: Vec<String> = Vec::new();
    let mut k = 0;
    while k < indices.len() {
        let start = indices[k];
        let mut end = start;
        while k + 1 < indices.len() && indices[k + 1] == end + 1 {
            k += 1;
            end = indices[k];
        }
        k += 1;
        if items.len() == max {
            items.push("…".into());
            break;
        }
        items.push(if end > start {
            format!("{start}-{end}")
        } else {
            start.to_string()
        });
    }
    items.join(", ")
}

impl fmt::Display for CampaignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Spec(e) => write!(f, "{e}"),
            Self::Shard(s) => write!(f, "{s}"),
            Self::Io { path, message } => write!(f, "{}: {message}", path.display()),
            Self::Foreign { path, why } => write!(f, "{}: {why}", path.display()),
            Self::Run { index, message } => write!(f, "run {index}: {message}"),
            Self::Missing {
                dir,
                runs,
                indices,
                shards,
            } => {
                write!(
                    f,
                    "{}: {} of {runs} runs have no record: {}",
                    dir.display(),
                    indices.len(),
                    ranges(indices, 40)
                )?;
                match shards {
                    Some(s) => write!(
                        f,
                        "; incomplete shards (of {}): {}; rerun only them: {}",
                        s.of,
                        ranges(&s.indices, 40),
                        s.rerun_hint(dir)
                    ),
                    None => write!(
                        f,
                        " (rerun the campaign, or the shards holding them, into the same \
                         directory; `merge --of N` names the shards)"
                    ),
                }
            }
            Self::SlurmOption(s) => write!(f, "{s}"),
            Self::Slurm { command, message } => write!(f, "{command}: {message}"),
        }
    }
}

impl std::error::Error for CampaignError {}
