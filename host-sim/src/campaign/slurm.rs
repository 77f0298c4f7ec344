//! `rins-sim campaign slurm`: a campaign as a Slurm job array, one task per shard.
//!
//! - [`prepare`] checks the campaign and the flags and makes the directory (its manifest
//!   written, so that a directory of another campaign is refused before anything is
//!   submitted);
//! - [`SlurmJob::write`] writes `DIR/slurm.sbatch` (the `sbatch --array=0-(N−1)` script whose
//!   task I runs `rins-sim campaign run CAMPAIGN --out DIR --shard I --of N`), `DIR/slurm.json`
//!   (the job as JSON, which `merge` reads to name incomplete shards) and `DIR/slurm/`, where
//!   the tasks' logs and exit statuses go;
//! - [`submit_and_merge`] submits the script with `sbatch --parsable`, polls `squeue` until
//!   no task of the array is left in the queue, reads each shard's exit status and merges.
//!
//! Only `std::process::Command`: the Slurm client commands are the interface.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use super::error::CampaignError;
use super::manifest;
use super::merge::{merge, CampaignJson};
use super::spec::load;
use crate::output::write_atomic;

/// The script's name in the campaign directory.
pub const SCRIPT: &str = "slurm.sbatch";
/// The job's description (JSON) in the campaign directory.
pub const LAYOUT: &str = "slurm.json";
/// The directory of the tasks' logs (`JOBID_I.out`, `JOBID_I.err`) and exit statuses.
pub const LOG_DIR: &str = "slurm";
/// Shards when `--shards` is not given (or the campaign's runs, if fewer).
pub const DEFAULT_SHARDS: u64 = 16;

/// The flags of `campaign slurm`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SlurmOptions {
    /// `--shards N` (default: [`DEFAULT_SHARDS`], at most the campaign's runs).
    pub shards: Option<u64>,
    /// `--partition P` (default: the cluster's default partition).
    pub partition: Option<String>,
    /// `--time` in one of Slurm's forms, e.g. `HH:MM:SS` (default: the partition's).
    pub time: Option<String>,
    /// `--cpus-per-task C` (default 1): also the task's rayon threads.
    pub cpus_per_task: Option<u32>,
}

/// A job array ready to write: every path absolute.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SlurmJob {
    /// The `rins-sim` executable the tasks run.
    pub exe: PathBuf,
    /// The campaign file.
    pub campaign: PathBuf,
    /// The campaign directory.
    pub dir: PathBuf,
    /// The campaign's label (the base scenario's name), in the job name.
    pub label: String,
    /// The campaign's runs.
    pub runs: u64,
    /// N: shards, one array task each.
    pub shards: u64,
    /// Partition, if not the default one.
    pub partition: Option<String>,
    /// Time limit per task, if not the partition's.
    pub time: Option<String>,
    /// CPUs per task.
    pub cpus_per_task: u32,
}

fn refuse(why: String) -> CampaignError {
    CampaignError::SlurmOption(why)
}

/// Whether `t` is one of Slurm's time forms: `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M`, `D-H:M:S`.
pub fn valid_time(t: &str) -> bool {
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let (days, clock) = match t.split_once('-') {
        Some((d, rest)) => (Some(d), rest),
        None => (None, t),
    };
    let fields: Vec<&str> = clock.split(':').collect();
    days.is_none_or(digits) && (1..=3).contains(&fields.len()) && fields.iter().all(|f| digits(f))
}

/// Whether `p` can be a partition (or a comma-separated list of them).
fn valid_partition(p: &str) -> bool {
    !p.is_empty()
        && p.bytes()
            .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'_' | b'-' | b'.' | b','))
}

/// `path` as UTF-8 that can go into an `#SBATCH` line: no white space, quotes, backslashes
/// or `%` (Slurm's file-name patterns).
fn sbatch_path<'a>(path: &'a Path, what: &str) -> Result<&'a str, CampaignError> {
    let s = path
        .to_str()
        .ok_or_else(|| refuse(format!("{what} {}: not UTF-8", path.display())))?;
    if s.chars()
        .any(|c| c.is_whitespace() || c.is_control() || "%\"'\\".contains(c))
    {
        return Err(refuse(format!(
            "{what} {s}: white space, quotes, backslashes and % cannot go into an #SBATCH \
             line; choose another --out"
        )));
    }
    Ok(s)
}

/// `s` single-quoted for the shell.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn absolute(path: &Path, what: &str) -> Result<PathBuf, CampaignError> {
    fs::canonicalize(path).map_err(|e| CampaignError::Io {
        path: path.to_path_buf(),
        message: format!("{what}: {e}"),
    })
}

/// Checks the campaign file and the flags, makes `dir` with the campaign's manifest, and
/// returns the job that `exe` will run.
pub fn prepare(
    campaign: &Path,
    dir: &Path,
    exe: &Path,
    opts: &SlurmOptions,
) -> Result<SlurmJob, CampaignError> {
    let c = load(campaign)?;
    let runs = c.jobs();
    let shards = opts.shards.unwrap_or(DEFAULT_SHARDS.min(runs));
    if shards == 0 || shards > runs {
        return Err(refuse(format!(
            "--shards {shards}: need 1 … {runs} (the campaign's runs; a shard with no run \
             would be a task that does nothing)"
        )));
    }
    let cpus_per_task = opts.cpus_per_task.unwrap_or(1);
    if cpus_per_task == 0 {
        return Err(refuse("--cpus-per-task 0: need at least 1".into()));
    }
    if let Some(p) = opts.partition.as_deref().filter(|p| !valid_partition(p)) {
        return Err(refuse(format!(
            "--partition {p:?}: letters, digits, `_-.` and commas only"
        )));
    }
    if let Some(t) = opts.time.as_deref().filter(|t| !valid_time(t)) {
        return Err(refuse(format!(
            "--time {t:?}: not a Slurm time (HH:MM:SS, MM:SS, M, D-HH, D-HH:MM, D-HH:MM:SS)"
        )));
    }
    // The directory must go into #SBATCH lines: checked before it is made, and again once
    // its links are resolved.
    let lexical = std::path::absolute(dir).map_err(|e| CampaignError::io(dir, &e))?;
    sbatch_path(&lexical, "--out")?;
    fs::create_dir_all(dir).map_err(|e| CampaignError::io(dir, &e))?;
    manifest::write(dir, &c)?;
    let job = SlurmJob {
        exe: absolute(exe, "the rins-sim executable")?,
        campaign: absolute(campaign, "the campaign file")?,
        dir: absolute(dir, "the campaign directory")?,
        label: c.label.clone(),
        runs,
        shards,
        partition: opts.partition.clone(),
        time: opts.time.clone(),
        cpus_per_task,
    };
    sbatch_path(&job.dir, "--out")?;
    job.exe
        .to_str()
        .ok_or_else(|| refuse(format!("{}: not UTF-8", job.exe.display())))?;
    job.campaign
        .to_str()
        .ok_or_else(|| refuse(format!("{}: not UTF-8", job.campaign.display())))?;
    Ok(job)
}

impl SlurmJob {
    /// `DIR/slurm.sbatch`.
    pub fn script_path(&self) -> PathBuf {
        self.dir.join(SCRIPT)
    }

    /// `DIR/slurm/`.
    pub fn log_dir(&self) -> PathBuf {
        self.dir.join(LOG_DIR)
    }

    /// `DIR/slurm/status/`: one file per shard, `JOBID STATUS`, written when its task ends.
    pub fn status_dir(&self) -> PathBuf {
        self.log_dir().join("status")
    }

    /// Task `shard`'s standard error under array job `job_id`.
    pub fn log(&self, job_id: u64, shard: u64) -> PathBuf {
        self.log_dir().join(format!("{job_id}_{shard}.err"))
    }

    /// The job name: `rins-` and the label, in the characters Slurm shows unchanged.
    pub fn job_name(&self) -> String {
        let label: String = self
            .label
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || "._-".contains(c) {
                    c
                } else {
                    '-'
                }
            })
            .collect();
        format!("rins-{label}")
    }

    /// The sbatch script's text.
    pub fn script(&self) -> String {
        let s = |p: &Path| p.to_string_lossy().into_owned();
        let (dir, script, logs) = (s(&self.dir), s(&self.script_path()), s(&self.log_dir()));
        let n = self.shards;
        let mut t = String::from("#!/bin/bash\n");
        let _ = write!(
            t,
            "# Campaign `{}` ({} runs) as a Slurm job array, one task per shard, written by\n\
             # `rins-sim campaign slurm`. rins-sim, the campaign file and the campaign directory\n\
             # must be at these paths on every node.\n\
             #   submit:           sbatch {script}\n\
             #   some shards only: sbatch --array=1,3 {script}\n\
             #   then:             rins-sim campaign merge {dir}\n",
            self.label.replace(char::is_control, " "),
            self.runs
        );
        let _ = writeln!(t, "#SBATCH --job-name={}", self.job_name());
        let _ = writeln!(t, "#SBATCH --array=0-{}", n - 1);
        let _ = writeln!(t, "#SBATCH --ntasks=1");
        let _ = writeln!(t, "#SBATCH --cpus-per-task={}", self.cpus_per_task);
        if let Some(p) = &self.partition {
            let _ = writeln!(t, "#SBATCH --partition={p}");
        }
        if let Some(time) = &self.time {
            let _ = writeln!(t, "#SBATCH --time={time}");
        }
        let _ = writeln!(t, "#SBATCH --output={logs}/%A_%a.out");
        let _ = writeln!(t, "#SBATCH --error={logs}/%A_%a.err");
        let _ = write!(
            t,
            "set -u\n\
             # One rayon thread per CPU that Slurm gave the task.\n\
             export RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-{cpus}}}\"\n\
             {exe} --quiet campaign run {campaign} --out {qdir} --shard \"$SLURM_ARRAY_TASK_ID\" --of {n}\n\
             rc=$?\n\
             # The shard's exit status, for `campaign slurm --submit` (none: the task was killed).\n\
             status={status}\n\
             printf '%s %s\\n' \"$SLURM_ARRAY_JOB_ID\" \"$rc\" > \"$status/$SLURM_ARRAY_TASK_ID.tmp\" &&\n\
             \x20 mv -f \"$status/$SLURM_ARRAY_TASK_ID.tmp\" \"$status/$SLURM_ARRAY_TASK_ID\"\n\
             exit \"$rc\"\n",
            cpus = self.cpus_per_task,
            exe = quote(&s(&self.exe)),
            campaign = quote(&s(&self.campaign)),
            qdir = quote(&dir),
            status = quote(&s(&self.status_dir())),
        );
        t
    }

    /// Writes `DIR/slurm.sbatch` (executable), `DIR/slurm.json` and `DIR/slurm/status/`;
    /// returns the script's path.
    pub fn write(&self) -> Result<PathBuf, CampaignError> {
        let status = self.status_dir();
        fs::create_dir_all(&status).map_err(|e| CampaignError::io(&status, &e))?;
        let script = self.script_path();
        write_atomic(&script, self.script().as_bytes())
            .map_err(|e| CampaignError::io(&script, &e))?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            fs::set_permissions(&script, fs::Permissions::from_mode(0o755))
                .map_err(|e| CampaignError::io(&script, &e))?;
        }
        let layout = self.dir.join(LAYOUT);
        let json = serde_json::to_string_pretty(self).map_err(|e| CampaignError::Io {
            path: layout.clone(),
            message: e.to_string(),
        })?;
        write_atomic(&layout, json.as_bytes()).map_err(|e| CampaignError::io(&layout, &e))?;
        Ok(script)
    }
}

/// The job that `campaign slurm` described in `dir`, if it did (and `slurm.json` reads).
pub fn layout(dir: &Path) -> Option<SlurmJob> {
    let text = fs::read_to_string(dir.join(LAYOUT)).ok()?;
    serde_json::from_str(&text).ok()
}

/// The Slurm client commands and how often to poll.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SlurmTools {
    /// `sbatch`.
    pub sbatch: PathBuf,
    /// `squeue`.
    pub squeue: PathBuf,
    /// First wait between two `squeue` calls; each next one is 1.5× longer …
    pub poll: Duration,
    /// … up to this.
    pub poll_max: Duration,
}

impl Default for SlurmTools {
    fn default() -> Self {
        Self {
            sbatch: "sbatch".into(),
            squeue: "squeue".into(),
            poll: Duration::from_secs(1),
            poll_max: Duration::from_secs(15),
        }
    }
}

/// Consecutive failed `squeue` calls tolerated (a controller restarting) before giving up.
const SQUEUE_RETRIES: u32 = 10;

fn command_line(program: &Path, args: &[String]) -> String {
    let mut s = program.display().to_string();
    for a in args {
        s.push(' ');
        s.push_str(a);
    }
    s
}

/// Runs `program args`; an error only when it cannot be started.
fn tool(program: &Path, args: &[String]) -> Result<Output, CampaignError> {
    Command::new(program)
        .args(args)
        .output()
        .map_err(|e| CampaignError::Slurm {
            command: command_line(program, args),
            message: if e.kind() == std::io::ErrorKind::NotFound {
                format!(
                    "`{}` not found (are Slurm's client commands installed and on PATH? \
                     without --submit, only the script is written)",
                    program.display()
                )
            } else {
                format!("cannot be started: {e}")
            },
        })
}

/// The error for a command that ran and failed: its exit status and stderr.
fn failed(program: &Path, args: &[String], out: &Output) -> CampaignError {
    CampaignError::Slurm {
        command: command_line(program, args),
        message: format!(
            "{}: {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ),
    }
}

/// Submits the script with `sbatch --parsable [extra…] DIR/slurm.sbatch`; returns the job id.
pub fn submit(job: &SlurmJob, tools: &SlurmTools, extra: &[String]) -> Result<u64, CampaignError> {
    let mut args = vec!["--parsable".to_string()];
    args.extend_from_slice(extra);
    args.push(job.script_path().to_string_lossy().into_owned());
    let out = tool(&tools.sbatch, &args)?;
    if !out.status.success() {
        return Err(failed(&tools.sbatch, &args, &out));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    // `--parsable`: `JOBID` or `JOBID;CLUSTER`.
    let id = text.trim().split(';').next().unwrap_or("");
    id.parse().map_err(|_| CampaignError::Slurm {
        command: command_line(&tools.sbatch, &args),
        message: format!("expected a job id on stdout, got {:?}", text.trim()),
    })
}

/// States in which a job (or array task) has left the queue for good.
fn terminal(state: &str) -> bool {
    matches!(
        state,
        "BOOT_FAIL"
            | "CANCELLED"
            | "COMPLETED"
            | "DEADLINE"
            | "FAILED"
            | "NODE_FAIL"
            | "OUT_OF_MEMORY"
            | "PREEMPTED"
            | "REVOKED"
            | "TIMEOUT"
    )
}

/// Array tasks in an `squeue` job id: `42_3` one, `42_[0-3,7%2]` five, `42` one.
pub fn tasks_in(id: &str) -> u64 {
    let Some((_, tail)) = id.split_once('_') else {
        return 1;
    };
    let Some(list) = tail.strip_prefix('[') else {
        return 1;
    };
    let list = list.trim_end_matches(']');
    let list = list.split('%').next().unwrap_or("");
    list.split(',')
        .map(|item| match item.split_once('-') {
            Some((a, b)) => match (a.parse::<u64>(), b.parse::<u64>()) {
                (Ok(a), Ok(b)) if b >= a => b - a + 1,
                _ => 1,
            },
            None => 1,
        })
        .sum()
}

/// One `squeue --format=%i|%T` poll: the tasks still queued (counted per state), and the
/// last state of each task that has its own line.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct QueueView {
    /// Tasks not yet in a final state, per state.
    pub active: BTreeMap<String, u64>,
    /// State of task I, from a `JOBID_I` line.
    pub tasks: BTreeMap<u64, String>,
}

/// Reads the output of `squeue --noheader --format=%i|%T` for array `job_id`.
pub fn parse_queue(job_id: u64, text: &str) -> QueueView {
    let mut v = QueueView::default();
    let prefix = format!("{job_id}_");
    for line in text.lines() {
        let Some((id, state)) = line.trim().split_once('|') else {
            continue;
        };
        let state = state.trim().to_string();
        if let Some(task) = id.strip_prefix(&prefix).and_then(|t| t.parse().ok()) {
            v.tasks.insert(task, state.clone());
        }
        if !terminal(&state) {
            *v.active.entry(state).or_insert(0) += tasks_in(id);
        }
    }
    v
}

/// Polls `squeue` until no task of array `job_id` is left in the queue (it lists none, or
/// no longer knows the job); `progress` hears each change of the counts. Returns the last
/// state seen of each task.
pub fn wait(
    job_id: u64,
    tools: &SlurmTools,
    progress: &mut dyn FnMut(&str),
) -> Result<BTreeMap<u64, String>, CampaignError> {
    let args: Vec<String> = [
        "--noheader".to_string(),
        format!("--jobs={job_id}"),
        "--states=all".into(),
        "--format=%i|%T".into(),
    ]
    .into();
    let mut tasks = BTreeMap::new();
    let mut delay = tools.poll;
    let mut errors = 0;
    let mut last = String::new();
    loop {
        let out = tool(&tools.squeue, &args)?;
        if out.status.success() {
            errors = 0;
            let v = parse_queue(job_id, &String::from_utf8_lossy(&out.stdout));
            tasks.extend(v.tasks);
            if v.active.is_empty() {
                return Ok(tasks);
            }
            let counts: Vec<String> = v.active.iter().map(|(s, n)| format!("{n} {s}")).collect();
            let now = format!("job {job_id}: {}", counts.join(", "));
            if now != last {
                progress(&now);
                last = now;
            }
        } else if String::from_utf8_lossy(&out.stderr).contains("Invalid job id") {
            // Finished long enough ago that the controller forgot it.
            return Ok(tasks);
        } else {
            errors += 1;
            if errors > SQUEUE_RETRIES {
                return Err(failed(&tools.squeue, &args, &out));
            }
        }
        std::thread::sleep(delay);
        delay = (delay * 3 / 2).min(tools.poll_max);
    }
}

/// How one shard's task ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ShardStatus {
    /// `rins-sim campaign run` exited with this status.
    Exited(i32),
    /// No exit status was written: the task was killed, timed out, cancelled or never ran.
    Unfinished,
}

/// One shard of a submitted array.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShardOutcome {
    /// I.
    pub shard: u64,
    /// How it ended.
    pub status: ShardStatus,
    /// Slurm's last word on the task, if `squeue` showed it on its own line.
    pub slurm_state: Option<String>,
    /// Its standard error.
    pub log: PathBuf,
}

impl ShardOutcome {
    /// Whether the task ran to the end with status 0.
    pub fn ok(&self) -> bool {
        self.status == ShardStatus::Exited(0)
    }

    /// `shard 2: exit status 1 (FAILED; log …)`.
    pub fn describe(&self) -> String {
        let what = match self.status {
            ShardStatus::Exited(rc) => format!("exit status {rc}"),
            ShardStatus::Unfinished => {
                "no exit status (killed, timed out, cancelled or never started)".into()
            }
        };
        let state = self
            .slurm_state
            .as_deref()
            .map_or(String::new(), |s| format!("{s}; "));
        format!(
            "shard {}: {what} ({state}log {})",
            self.shard,
            self.log.display()
        )
    }
}

/// Each shard's outcome under array `job_id`, from the status files its tasks wrote and the
/// states `squeue` showed.
pub fn outcomes(job: &SlurmJob, job_id: u64, states: &BTreeMap<u64, String>) -> Vec<ShardOutcome> {
    (0..job.shards)
        .map(|shard| {
            let text = fs::read_to_string(job.status_dir().join(shard.to_string()));
            let status = text
                .ok()
                .and_then(|t| {
                    let mut w = t.split_whitespace();
                    let id: u64 = w.next()?.parse().ok()?;
                    let rc: i32 = w.next()?.parse().ok()?;
                    (id == job_id).then_some(rc)
                })
                .map_or(ShardStatus::Unfinished, ShardStatus::Exited);
            ShardOutcome {
                shard,
                status,
                slurm_state: states.get(&shard).cloned(),
                log: job.log(job_id, shard),
            }
        })
        .collect()
}

/// What `--submit` did.
#[derive(Debug)]
pub struct SubmitReport {
    /// The array's job id.
    pub job_id: u64,
    /// From submission to the last task leaving the queue (s).
    pub wait_s: f64,
    /// Every shard's outcome.
    pub outcomes: Vec<ShardOutcome>,
    /// The merge that followed (with the incomplete shards named if runs are missing).
    pub merged: Result<CampaignJson, CampaignError>,
}

/// Submits `job` (its script written), waits for the array to leave the queue and merges.
pub fn submit_and_merge(
    job: &SlurmJob,
    tools: &SlurmTools,
    progress: &mut dyn FnMut(&str),
) -> Result<SubmitReport, CampaignError> {
    let start = Instant::now();
    let job_id = submit(job, tools, &[])?;
    progress(&format!(
        "submitted job {job_id}: {} array tasks",
        job.shards
    ));
    let states = wait(job_id, tools, progress)?;
    let wait_s = start.elapsed().as_secs_f64();
    Ok(SubmitReport {
        job_id,
        wait_s,
        outcomes: outcomes(job, job_id, &states),
        merged: merge(&job.dir, None),
    })
}
