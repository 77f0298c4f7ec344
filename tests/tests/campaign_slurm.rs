//! `rins-sim campaign slurm` (issue 14, Slurm) without a cluster: the sbatch script's text,
//! the refused flags, the parsing of `squeue`, and `--submit` end to end against stand-in
//! `sbatch` and `squeue` scripts (a failed shard and a killed one reported, their shards
//! named by `merge`, rerunning only them completing the campaign). `scripts/slurm-check`
//! runs the same against a real one-node cluster.
#![cfg(unix)]
#![allow(missing_docs, clippy::unwrap_used)]

use std::collections::BTreeMap;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::time::Duration;

use rins_sim::campaign::slurm::{
    self, parse_queue, prepare, submit_and_merge, tasks_in, valid_time, ShardStatus, SlurmJob,
    SlurmOptions, SlurmTools,
};
use rins_sim::campaign::{self, CampaignError, Shard};

/// A fresh, empty directory for one test.
fn fresh_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rins-slurm-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// An executable file `name` in `dir` with `text`.
fn executable(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
    p
}

/// A campaign file of `runs` short runs in `dir`.
fn campaign_file(dir: &Path, runs: u64) -> PathBuf {
    let p = dir.join("c.toml");
    std::fs::write(
        &p,
        format!(
            "base = \"paper-3.1-no-rotation\"\nduration_h = 0.02\nruns = {runs}\nseed = 5\n\
             [sigma]\ndrift_deg_per_h = [0.01, 0.01, 0.01]\nbias_ug = [20.0, 20.0, 20.0]\n"
        ),
    )
    .unwrap();
    p
}

fn job(partition: Option<&str>, time: Option<&str>) -> SlurmJob {
    SlurmJob {
        exe: "/opt/rins/bin/rins-sim".into(),
        campaign: "/home/it's/c.toml".into(),
        dir: "/scratch/mc".into(),
        label: "paper 3.1/x".into(),
        runs: 200,
        shards: 8,
        partition: partition.map(String::from),
        time: time.map(String::from),
        cpus_per_task: 4,
    }
}

fn sbatch_lines(script: &str) -> Vec<&str> {
    script
        .lines()
        .filter(|l| l.starts_with("#SBATCH "))
        .collect()
}

#[test]
fn script_has_the_array_the_flags_and_absolute_paths() {
    let j = job(Some("long"), Some("12:00:00"));
    let s = j.script();
    assert!(s.starts_with("#!/bin/bash\n"), "{s}");
    assert_eq!(
        sbatch_lines(&s),
        [
            "#SBATCH --job-name=rins-paper-3.1-x",
            "#SBATCH --array=0-7",
            "#SBATCH --ntasks=1",
            "#SBATCH --cpus-per-task=4",
            "#SBATCH --partition=long",
            "#SBATCH --time=12:00:00",
            "#SBATCH --output=/scratch/mc/slurm/%A_%a.out",
            "#SBATCH --error=/scratch/mc/slurm/%A_%a.err",
        ]
    );
    // sbatch reads directives only before the first command.
    let lines: Vec<&str> = s.lines().collect();
    let first_command = lines
        .iter()
        .position(|l| !l.starts_with('#') && !l.trim().is_empty())
        .unwrap();
    let last_directive = lines
        .iter()
        .rposition(|l| l.starts_with("#SBATCH"))
        .unwrap();
    assert!(last_directive < first_command, "{s}");
    // The task: this shard of 8, everything absolute and quoted (the ' in the path too).
    assert!(
        s.contains(
            "'/opt/rins/bin/rins-sim' --quiet campaign run '/home/it'\\''s/c.toml' --out \
             '/scratch/mc' --shard \"$SLURM_ARRAY_TASK_ID\" --of 8\n"
        ),
        "{s}"
    );
    assert!(s.contains("export RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-4}\""));
    assert!(s.contains("status='/scratch/mc/slurm/status'"));
    assert!(s.ends_with("exit \"$rc\"\n"));
    assert_eq!(j.script_path(), Path::new("/scratch/mc/slurm.sbatch"));
    assert_eq!(j.log(42, 3), Path::new("/scratch/mc/slurm/42_3.err"));
}

#[test]
fn script_without_partition_or_time_leaves_them_to_the_cluster() {
    let s = job(None, None).script();
    let lines = sbatch_lines(&s);
    assert!(!lines.iter().any(|l| l.contains("--partition")), "{s}");
    assert!(!lines.iter().any(|l| l.contains("--time")), "{s}");
    assert!(lines.contains(&"#SBATCH --array=0-7"));
}

#[test]
fn prepare_writes_the_script_and_the_layout_with_absolute_paths() {
    let d = fresh_dir("prepare");
    let c = campaign_file(&d, 5);
    let exe = executable(&d, "rins-sim", "#!/bin/sh\n");
    // Relative paths in (from the temporary directory, which no test removes), absolute out.
    let tmp = std::env::temp_dir();
    std::env::set_current_dir(&tmp).unwrap();
    let rel = d.strip_prefix(&tmp).unwrap();
    let j = prepare(
        &rel.join("c.toml"),
        &rel.join("out"),
        &rel.join("rins-sim"),
        &SlurmOptions::default(),
    )
    .unwrap();
    let d = d.canonicalize().unwrap();
    assert_eq!(
        (j.shards, j.cpus_per_task, j.runs),
        (5, 1, 5),
        "default: 16 shards, or the runs if fewer"
    );
    assert_eq!(
        (&j.exe, &j.campaign),
        (&d.join("rins-sim"), &d.join("c.toml"))
    );
    assert_eq!(j.dir, d.join("out"));
    let script = j.write().unwrap();
    assert_eq!(script, d.join("out").join("slurm.sbatch"));
    let text = std::fs::read_to_string(&script).unwrap();
    assert_eq!(text, j.script());
    assert!(text.contains("#SBATCH --array=0-4\n"));
    let mode = std::fs::metadata(&script).unwrap().permissions().mode();
    assert_eq!(mode & 0o111, 0o111, "executable");
    assert!(d.join("out/slurm/status").is_dir());
    assert!(d.join("out/manifest.json").is_file());
    assert_eq!(slurm::layout(&d.join("out")), Some(j.clone()));
    // Sixteen by default when the campaign has more runs.
    let many = campaign_file(&d, 100);
    let j = prepare(&many, &d.join("many"), &exe, &SlurmOptions::default()).unwrap();
    assert_eq!(j.shards, 16);
    assert!(c.is_file());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn prepare_refuses_flags_and_paths_that_cannot_work() {
    let d = fresh_dir("refuse");
    let c = campaign_file(&d, 4);
    let exe = executable(&d, "rins-sim", "#!/bin/sh\n");
    let out = d.join("out");
    let opts = |f: fn(&mut SlurmOptions)| {
        let mut o = SlurmOptions::default();
        f(&mut o);
        o
    };
    let cases: [(SlurmOptions, &str); 6] = [
        (opts(|o| o.shards = Some(0)), "--shards 0"),
        (opts(|o| o.shards = Some(5)), "--shards 5: need 1 … 4"),
        (opts(|o| o.cpus_per_task = Some(0)), "--cpus-per-task 0"),
        (opts(|o| o.time = Some("1:2:3:4".into())), "--time"),
        (opts(|o| o.time = Some("12:00\n#X".into())), "--time"),
        (opts(|o| o.partition = Some("a b".into())), "--partition"),
    ];
    for (o, what) in cases {
        let e = prepare(&c, &out, &exe, &o).unwrap_err();
        assert!(
            matches!(e, CampaignError::SlurmOption(_)) && e.exit_code() == 2,
            "{what}: {e:?}"
        );
        assert!(e.to_string().contains(what), "{what}: {e}");
    }
    // A directory that cannot go into an #SBATCH line.
    let e = prepare(&c, &d.join("with space"), &exe, &SlurmOptions::default()).unwrap_err();
    assert!(e.to_string().contains("--out"), "{e}");
    // A directory of another campaign, before anything is submitted.
    prepare(&c, &out, &exe, &SlurmOptions::default()).unwrap();
    std::fs::write(
        &c,
        std::fs::read_to_string(&c)
            .unwrap()
            .replace("seed = 5", "seed = 6"),
    )
    .unwrap();
    let e = prepare(&c, &out, &exe, &SlurmOptions::default()).unwrap_err();
    assert!(matches!(e, CampaignError::Foreign { .. }), "{e}");
    // A missing campaign file is the loader's refusal.
    let e = prepare(&d.join("none.toml"), &out, &exe, &SlurmOptions::default()).unwrap_err();
    assert!(matches!(e, CampaignError::Spec(_)), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn slurm_time_forms() {
    for t in ["30", "30:00", "12:00:00", "2-0", "2-12:00", "2-12:00:00"] {
        assert!(valid_time(t), "{t}");
    }
    for t in ["", "1:2:3:4", "12h", "-1", "1-", "a-1", "1:2 ", "1::2"] {
        assert!(!valid_time(t), "{t}");
    }
}

#[test]
fn squeue_lines_count_the_tasks_left() {
    assert_eq!(
        [tasks_in("42"), tasks_in("42_3"), tasks_in("42_[0-3,7%2]")],
        [1, 1, 5]
    );
    let v = parse_queue(
        42,
        "42_[4-7]|PENDING\n42_2|RUNNING\n42_3|COMPLETING\n42_0|COMPLETED\n42_1|FAILED\n",
    );
    assert_eq!(
        v.active,
        BTreeMap::from([
            ("PENDING".to_string(), 4),
            ("RUNNING".to_string(), 1),
            ("COMPLETING".to_string(), 1)
        ])
    );
    assert_eq!(v.tasks.get(&1).map(String::as_str), Some("FAILED"));
    assert_eq!(v.tasks.len(), 4);
    assert!(parse_queue(42, "42_0|COMPLETED\n42_1|TIMEOUT\n")
        .active
        .is_empty());
}

/// Stand-in `sbatch --parsable SCRIPT`: job 77; runs every task of the script's array but
/// task 3 (as if killed before it started), with Slurm's variables and log files.
const FAKE_SBATCH: &str = r#"#!/bin/bash
set -u
script="${@: -1}"
last=$(sed -n 's/^#SBATCH --array=0-\([0-9]*\)$/\1/p' "$script")
logs=$(sed -n 's|^#SBATCH --output=\(.*\)/%A_%a.out$|\1|p' "$script")
for i in $(seq 0 "$last"); do
  [ "$i" -eq 3 ] && continue
  SLURM_ARRAY_JOB_ID=77 SLURM_ARRAY_TASK_ID=$i SLURM_CPUS_PER_TASK=1 \
    bash "$script" >"$logs/77_$i.out" 2>"$logs/77_$i.err"
done
echo "77;fake"
"#;

/// Stand-in `squeue`: task 3 running at the first call, cancelled at the next.
const FAKE_SQUEUE: &str = r#"#!/bin/bash
calls="$(dirname "$0")/squeue.calls"
echo x >>"$calls"
if [ "$(wc -l <"$calls")" -eq 1 ]; then
  printf '77_3|RUNNING\n77_1|FAILED\n'
else
  printf '77_3|CANCELLED\n77_1|FAILED\n77_0|COMPLETED\n'
fi
"#;

/// Stand-in `rins-sim`: shard 1 fails with status 7, the others succeed (the test ran them).
const FAKE_RINS_SIM: &str = r#"#!/bin/bash
while [ $# -gt 0 ]; do
  [ "$1" = --shard ] && shard=$2
  shift
done
[ "$shard" = 1 ] && { echo "shard 1 broke" >&2; exit 7; }
exit 0
"#;

fn tools(dir: &Path) -> SlurmTools {
    SlurmTools {
        sbatch: executable(dir, "sbatch", FAKE_SBATCH),
        squeue: executable(dir, "squeue", FAKE_SQUEUE),
        poll: Duration::from_millis(10),
        poll_max: Duration::from_millis(20),
    }
}

#[test]
fn submit_reports_failed_and_killed_shards_and_merge_names_them() {
    let d = fresh_dir("submit");
    let c = campaign_file(&d, 8);
    let exe = executable(&d, "rins-sim", FAKE_RINS_SIM);
    let out = d.join("out");
    let opts = SlurmOptions {
        shards: Some(4),
        ..SlurmOptions::default()
    };
    let j = prepare(&c, &out, &exe, &opts).unwrap();
    j.write().unwrap();
    // What the stand-in tasks 0 and 2 "ran".
    let camp = campaign::load(&c).unwrap();
    for index in [0, 2] {
        campaign::run(&camp, &out, Some(Shard { index, count: 4 }), true).unwrap();
    }
    let mut heard = Vec::new();
    let r = submit_and_merge(&j, &tools(&d), &mut |s: &str| heard.push(s.to_string())).unwrap();
    assert_eq!(r.job_id, 77);
    assert_eq!(
        heard,
        ["submitted job 77: 4 array tasks", "job 77: 1 RUNNING"]
    );
    let status: Vec<ShardStatus> = r.outcomes.iter().map(|o| o.status.clone()).collect();
    assert_eq!(
        status,
        [
            ShardStatus::Exited(0),
            ShardStatus::Exited(7),
            ShardStatus::Exited(0),
            ShardStatus::Unfinished
        ]
    );
    assert_eq!(r.outcomes[3].slurm_state.as_deref(), Some("CANCELLED"));
    let failed = r.outcomes[1].describe();
    assert!(
        failed.contains("shard 1: exit status 7 (FAILED; log ") && failed.contains("77_1.err"),
        "{failed}"
    );
    let log = std::fs::read_to_string(&r.outcomes[1].log).unwrap();
    assert_eq!(log, "shard 1 broke\n");
    // The merge names shards 1 and 3 of 4 and how to rerun only them.
    let e = r.merged.unwrap_err();
    let CampaignError::Missing {
        indices, shards, ..
    } = &e
    else {
        panic!("{e:?}")
    };
    assert_eq!(indices, &[1, 3, 5, 7]);
    let s = shards.as_ref().unwrap();
    assert_eq!((s.of, s.indices.as_slice()), (4, &[1, 3][..]));
    let text = e.to_string();
    let script = out.canonicalize().unwrap().join("slurm.sbatch");
    assert!(
        text.contains("incomplete shards (of 4): 1, 3;")
            && text.contains(&format!("`sbatch --array=1,3 {}`", script.display())),
        "{text}"
    );
    let md = std::fs::read_to_string(out.join("campaign.md")).unwrap();
    assert!(md.contains("Incomplete shards (of 4): 1, 3."), "{md}");
    // Rerunning only those shards completes the campaign.
    for index in [1, 3] {
        campaign::run(&camp, &out, Some(Shard { index, count: 4 }), true).unwrap();
    }
    let merged = campaign::merge(&out, None).unwrap();
    assert_eq!(merged.points[0].runs, 8);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn merge_of_n_names_shards_without_a_slurm_layout() {
    let d = fresh_dir("merge-of");
    let camp = campaign::load(&campaign_file(&d, 6)).unwrap();
    let out = d.join("out");
    campaign::run(&camp, &out, Some(Shard { index: 0, count: 3 }), true).unwrap();
    let e = campaign::merge(&out, None).unwrap_err();
    assert!(
        matches!(&e, CampaignError::Missing { shards: None, .. }),
        "{e:?}"
    );
    let e = campaign::merge_sharded(&out, None, Some(3)).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("incomplete shards (of 3): 1-2;")
            && text.contains("--shard I --of 3` for each I")
            && !text.contains("sbatch"),
        "{text}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn sbatch_missing_failing_or_unreadable_is_named() {
    let d = fresh_dir("sbatch-errors");
    let c = campaign_file(&d, 2);
    let exe = executable(&d, "rins-sim", "#!/bin/sh\n");
    let j = prepare(&c, &d.join("out"), &exe, &SlurmOptions::default()).unwrap();
    j.write().unwrap();
    // Every stand-in is written before any is run.
    let fake = tools(&d);
    let forgot = executable(
        &d,
        "squeue-forgot",
        "#!/bin/sh\necho 'slurm_load_jobs error: Invalid job id specified' >&2\nexit 1\n",
    );
    let broken = executable(&d, "squeue-broken", "#!/bin/sh\necho 'down' >&2\nexit 2\n");
    let with = |sbatch: PathBuf| SlurmTools {
        sbatch,
        ..fake.clone()
    };
    let cases = [
        (d.join("no-such-sbatch"), vec!["not found", "--parsable"]),
        (
            executable(
                &d,
                "sbatch-fails",
                "#!/bin/sh\necho 'sbatch: error: invalid partition specified: nope' >&2\nexit 1\n",
            ),
            vec!["exit status: 1", "invalid partition specified: nope"],
        ),
        (
            executable(
                &d,
                "sbatch-garbage",
                "#!/bin/sh\necho 'Submitted batch job'\n",
            ),
            vec!["expected a job id", "Submitted batch job"],
        ),
    ];
    for (sbatch, words) in cases {
        let e = submit_and_merge(&j, &with(sbatch.clone()), &mut |_: &str| {}).unwrap_err();
        assert!(
            matches!(&e, CampaignError::Slurm { command, .. } if command.starts_with(&*sbatch.to_string_lossy())),
            "{e:?}"
        );
        assert_eq!(e.exit_code(), 1);
        for w in words {
            assert!(e.to_string().contains(w), "{w}: {e}");
        }
    }
    // A job the controller has forgotten counts as finished; a failing squeue is named.
    let t = SlurmTools {
        squeue: forgot,
        ..fake.clone()
    };
    assert!(slurm::wait(5, &t, &mut |_: &str| {}).unwrap().is_empty());
    let t = SlurmTools {
        squeue: broken,
        poll: Duration::from_millis(1),
        poll_max: Duration::from_millis(1),
        ..fake.clone()
    };
    let e = slurm::wait(5, &t, &mut |_: &str| {}).unwrap_err();
    assert!(
        e.to_string().contains("exit status: 2") && e.to_string().contains("down"),
        "{e}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}
