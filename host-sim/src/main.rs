//! `rins-sim`: command-line front end of the host simulator.
#![forbid(unsafe_code)]

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use rins_core::ins::InsConfig;
use rins_sim::static_run::{run_static, StaticRun};
use rins_sim::{campaign, design, output, paper, run, scenario, telemetry};

/// Host simulator of the rins rotary INS: synthetic IMU and turntable around the same
/// navigation core the firmware runs.
///
/// Start with `rins-sim scenarios` to list the built-in cases, `rins-sim run NAME --out DIR`
/// to run one, or `rins-sim paper --out DIR` to reproduce the paper's §3.
#[derive(Parser, Debug)]
#[command(version, about, long_about)]
struct Cli {
    /// No progress bar.
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run one scenario (a TOML file or a built-in name); writes summary.json, errors.csv and
    /// PNG plots into DIR.
    Run {
        /// Scenario file, or the name of a built-in (see `rins-sim scenarios`).
        scenario: String,
        /// Output directory (created).
        #[arg(long)]
        out: PathBuf,
    },
    /// Run every experiment of the paper's §3 in parallel and compare with the paper and with
    /// the first-order predictions (paper.md, paper.json, comparison plots).
    Paper {
        /// Output directory (created).
        #[arg(long)]
        out: PathBuf,
        /// Simulated hours per case (the paper: 72).
        #[arg(long, default_value_t = 72.0)]
        hours: f64,
    },
    /// The optimal table axis for a drift and a bias, and the residual of every preset scheme.
    DesignAxis {
        /// Gyro drift x,y,z (deg/h).
        #[arg(
            long,
            value_delimiter = ',',
            allow_hyphen_values = true,
            required = true
        )]
        drift_deg_per_h: Vec<f64>,
        /// Accelerometer bias x,y,z (µg).
        #[arg(
            long,
            value_delimiter = ',',
            allow_hyphen_values = true,
            required = true
        )]
        bias_ug: Vec<f64>,
        /// Gyro scale-factor error x,y,z (ppm).
        #[arg(
            long,
            value_delimiter = ',',
            allow_hyphen_values = true,
            default_value = "0,0,0"
        )]
        scale_factor_ppm: Vec<f64>,
        /// Table rate (deg/s).
        #[arg(long, default_value_t = 5.0)]
        rate_deg_per_s: f64,
        /// JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Decode a captured firmware telemetry stream (a file, or - for stdin) into the same
    /// errors.csv and plots as `run`, plus telemetry.json (frames, losses, last status).
    Telemetry {
        /// Capture file, or `-` for standard input.
        input: String,
        /// Output directory (created).
        #[arg(long)]
        out: PathBuf,
        /// Scenario giving the static truth (site and attitude).
        #[arg(long, default_value = "zero-error-tilted")]
        scenario: String,
    },
    /// Monte-Carlo campaigns: many runs of one scenario with random constant errors.
    Campaign {
        #[command(subcommand)]
        action: CampaignAction,
    },
    /// List the built-in scenarios.
    Scenarios {
        /// JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Static navigation with perfect sensors (the algorithm's error floor); prints the
    /// final errors.
    Static {
        /// Duration in hours.
        #[arg(long, default_value_t = 72.0)]
        hours: f64,
        /// IMU sample rate in Hz.
        #[arg(long, default_value_t = 100.0)]
        rate_hz: f64,
        /// Sub-samples per navigation update (1–5).
        #[arg(long, default_value_t = 2)]
        samples_per_update: u8,
        /// Latitude in degrees.
        #[arg(long, default_value_t = 39.9461, allow_hyphen_values = true)]
        lat_deg: f64,
        /// Table axis in the body frame, "x,y,z": a unit vector (within 1e-6, then normalised).
        #[arg(
            long,
            value_delimiter = ',',
            default_value = "0,0,1",
            allow_hyphen_values = true
        )]
        axis: Vec<f64>,
        /// Table rate in deg/s (0: no rotation).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        table_rate_deg_per_s: f64,
    },
}

#[derive(Subcommand, Debug)]
enum CampaignAction {
    /// Run a campaign (or one shard of it) into DIR: one record per run in DIR/runs, skipping
    /// runs already recorded; without --shard, merge at the end.
    Run {
        /// Campaign file (TOML: base, duration_h, runs, seed, [sigma]).
        campaign: PathBuf,
        /// Campaign directory (created).
        #[arg(long)]
        out: PathBuf,
        /// Run only the indices i with i mod N = I.
        #[arg(long, requires = "of")]
        shard: Option<u64>,
        /// N, the number of shards.
        #[arg(long, requires = "shard")]
        of: Option<u64>,
    },
    /// Merge the records in DIR into DIR/campaign.json and campaign.md; lists missing runs
    /// and the shards holding them (exit code 3).
    Merge {
        /// Campaign directory.
        dir: PathBuf,
        /// N of the shards to name when runs are missing (default: DIR/slurm.json's, if any).
        #[arg(long)]
        of: Option<u64>,
    },
    /// Write DIR/slurm.sbatch, a Slurm job array with one task per shard (`campaign run
    /// --shard I --of N`); with --submit, submit it, wait for it and merge.
    Slurm {
        /// Campaign file (TOML: base, duration_h, runs, seed, [sigma]).
        campaign: PathBuf,
        /// Campaign directory (created; must be on a file system every node sees).
        #[arg(long)]
        out: PathBuf,
        /// N, the shards (array tasks) [default: 16, or the runs if fewer].
        #[arg(long)]
        shards: Option<u64>,
        /// Partition [default: the cluster's default].
        #[arg(long)]
        partition: Option<String>,
        /// Time limit per task, HH:MM:SS (or another Slurm form) [default: the partition's].
        #[arg(long)]
        time: Option<String>,
        /// CPUs per task, also its rayon threads [default: 1].
        #[arg(long)]
        cpus_per_task: Option<u32>,
        /// Submit with sbatch, wait until the array has left the queue, merge and report the
        /// shards that failed or are missing.
        #[arg(long)]
        submit: bool,
    },
}

fn bar(quiet: bool, msg: &str) -> Option<ProgressBar> {
    if quiet {
        return None;
    }
    let b = ProgressBar::new(0);
    b.set_style(
        ProgressStyle::with_template(
            "{msg} [{elapsed_precise}] {wide_bar} {percent:>3}% eta {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    b.set_message(msg.to_string());
    Some(b)
}

fn three(v: &[f64], what: &str) -> Result<[f64; 3], ExitCode> {
    match v {
        [x, y, z] => Ok([*x, *y, *z]),
        _ => {
            eprintln!("error: {what} takes three numbers x,y,z");
            Err(ExitCode::from(2))
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run { scenario, out } => {
            let sc = match scenario::load(&scenario) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let pb = bar(cli.quiet, &sc.file.name);
            let mut progress = |done: u64, total: u64| {
                if let Some(b) = &pb {
                    b.set_length(total);
                    b.set_position(done);
                }
            };
            let result = run::run(&sc, &mut progress);
            if let Some(b) = pb {
                b.finish_and_clear();
            }
            match result {
                Ok(o) => {
                    if let Err(e) = output::write_run(&out, &o) {
                        eprintln!("error: writing {}: {e}", out.display());
                        return ExitCode::FAILURE;
                    }
                    let s = &o.summary;
                    if s.steps < s.steps_expected {
                        eprintln!(
                            "warning: {} of {} updates ran ({} samples refused); see summary.json",
                            s.steps, s.steps_expected, s.counters.refused_samples
                        );
                    }
                    println!(
                        "{}: {} h, {} updates in {:.2} s; final dlat {:.4} arcmin, dlon {:.4} arcmin, dpos {:.1} m; max dpos {:.1} m -> {}",
                        s.name,
                        s.duration_s / 3600.0,
                        s.steps,
                        s.wall_s,
                        s.final_.dlat_arcmin,
                        s.final_.dlon_arcmin,
                        s.final_.dpos_m,
                        s.max_abs.dpos_m,
                        out.display()
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Command::Paper { out, hours } if !(hours.is_finite() && hours > 0.0 && hours <= 1000.0) => {
            let _ = out;
            eprintln!("error: --hours must be in (0, 1000]");
            ExitCode::from(2)
        }
        Command::Paper { out, hours } => match paper::run_paper(&out, hours, cli.quiet) {
            Ok(report) => {
                print!("{report}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        Command::DesignAxis {
            drift_deg_per_h,
            bias_ug,
            scale_factor_ppm,
            rate_deg_per_s,
            json,
        } => {
            let (d, b, k) = match (
                three(&drift_deg_per_h, "--drift-deg-per-h"),
                three(&bias_ug, "--bias-ug"),
                three(&scale_factor_ppm, "--scale-factor-ppm"),
            ) {
                (Ok(d), Ok(b), Ok(k)) => (d, b, k),
                (Err(e), _, _) | (_, Err(e), _) | (_, _, Err(e)) => return e,
            };
            match design::design_axis(d, b, k, rate_deg_per_s) {
                Ok(r) => {
                    if json {
                        println!("{}", serde_json::to_string_pretty(&r).unwrap_or_default());
                    } else {
                        print!("{}", design::table(&r));
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Command::Telemetry {
            input,
            out,
            scenario,
        } => {
            let sc = match scenario::load(&scenario) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let decoded = if input == "-" {
                telemetry::decode_stream(&mut std::io::stdin().lock(), &sc)
            } else {
                std::fs::File::open(&input).and_then(|mut f| telemetry::decode_stream(&mut f, &sc))
            };
            let (sum, rows) = match decoded {
                Ok(x) => x,
                Err(e) => {
                    eprintln!("error: {input}: {e}");
                    return ExitCode::from(2);
                }
            };
            if sum.frames == 0 {
                let refused: u64 = sum.bad_frames.iter().map(|(_, n)| n).sum();
                eprintln!(
                    "error: {input}: no telemetry frame decodes ({refused} refused: {:?}); \
                     expected the firmware's UART1 capture (COBS frames of rins-telemetry); \
                     nothing written",
                    sum.bad_frames
                );
                return ExitCode::from(3);
            }
            if let Err(e) = telemetry::write(&out, &sc.file.name, &sum, &rows) {
                eprintln!("error: writing {}: {e}", out.display());
                return ExitCode::FAILURE;
            }
            println!(
                "{input}: {} frames ({} solutions, {} status, {} alignment), {} refused, {} lost; max dpos {:.3} m -> {}",
                sum.frames,
                sum.solutions,
                sum.status_frames,
                sum.alignment_frames,
                sum.bad_frames.iter().map(|(_, n)| n).sum::<u64>(),
                sum.lost_frames,
                sum.max_abs.dpos_m,
                out.display()
            );
            ExitCode::SUCCESS
        }
        Command::Campaign { action } => match action {
            CampaignAction::Run {
                campaign,
                out,
                shard,
                of,
            } => campaign::run_command(&campaign, &out, shard, of, cli.quiet),
            CampaignAction::Merge { dir, of } => campaign::merge_command(&dir, of),
            CampaignAction::Slurm {
                campaign,
                out,
                shards,
                partition,
                time,
                cpus_per_task,
                submit,
            } => campaign::slurm_command(
                &campaign,
                &out,
                &campaign::slurm::SlurmOptions {
                    shards,
                    partition,
                    time,
                    cpus_per_task,
                },
                submit,
                cli.quiet,
            ),
        },
        Command::Scenarios { json } => {
            let list = scenario::builtin::list();
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&list).unwrap_or_default()
                );
            } else {
                for s in list {
                    println!("{:28} {}", s.name, s.description);
                }
            }
            ExitCode::SUCCESS
        }
        Command::Static {
            hours,
            rate_hz,
            samples_per_update,
            lat_deg,
            axis,
            table_rate_deg_per_s,
        } => {
            if !(hours.is_finite() && hours > 0.0 && hours <= 1000.0) {
                eprintln!("error: --hours must be in (0, 1000]");
                return ExitCode::from(2);
            }
            if !(rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= 10_000.0) {
                eprintln!("error: --rate-hz must be in (0, 10000]");
                return ExitCode::from(2);
            }
            let axis_b = match axis.as_slice() {
                [x, y, z] => [*x, *y, *z],
                _ => {
                    eprintln!("error: --axis takes three numbers x,y,z");
                    return ExitCode::from(2);
                }
            };
            let run = StaticRun {
                lat_deg,
                duration_h: hours,
                table_rate_deg_per_s,
                ins: InsConfig {
                    imu_rate_hz: rate_hz,
                    samples_per_update,
                    table_axis_b: axis_b,
                    ..InsConfig::default()
                },
                ..StaticRun::default()
            };
            let start = std::time::Instant::now();
            match run_static(&run) {
                Ok(o) => {
                    println!(
                        "static run, perfect sensors: {hours} h at {rate_hz} Hz, N = {samples_per_update}, \
                         lat {lat_deg}°, table {table_rate_deg_per_s} °/s about {axis_b:?}"
                    );
                    println!("updates              {}", o.updates);
                    println!("final dlat           {:.3e} arcmin", o.last.dlat_arcmin);
                    println!("final dlon           {:.3e} arcmin", o.last.dlon_arcmin);
                    println!(
                        "final dpos           {:.3e} m (max {:.3e} m)",
                        o.last.dpos_m, o.max_dpos_m
                    );
                    println!(
                        "max horizontal dv    {:.3e} m/s",
                        o.max_dv_horizontal_m_per_s
                    );
                    println!(
                        "final attitude error {:.3e} arcsec (max {:.3e} arcsec)",
                        o.last.attitude_arcsec, o.max_attitude_arcsec
                    );
                    println!(
                        "wall                 {:.2} s",
                        start.elapsed().as_secs_f64()
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e:?}");
                    ExitCode::from(2)
                }
            }
        }
    }
}
