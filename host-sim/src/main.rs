//! `rins-sim`: command-line front end of the host simulator.
#![forbid(unsafe_code)]

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use rins_core::ins::InsConfig;
use rins_sim::calibration::Calibration;
use rins_sim::static_run::{run_static, StaticRun};
use rins_sim::{
    campaign, design, export, output, paper, replay, replay_output, run, scenario, telemetry,
};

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
            required_unless_present = "budget"
        )]
        drift_deg_per_h: Vec<f64>,
        /// Accelerometer bias x,y,z (µg).
        #[arg(
            long,
            value_delimiter = ',',
            allow_hyphen_values = true,
            required_unless_present = "budget"
        )]
        bias_ug: Vec<f64>,
        /// Instead: rank every grid point of this campaign file by its predicted CEP95 at the
        /// end (the covariance of docs/physics.md (11.4): its base's constants, `[sigma]` and
        /// noise; no Monte Carlo).
        #[arg(long, conflicts_with_all = ["drift_deg_per_h", "bias_ug", "axis"])]
        budget: Option<PathBuf>,
        /// With --budget: the propagation step (s, ≤ 10).
        #[arg(long, default_value_t = 1.0, requires = "budget")]
        step_s: f64,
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
        /// Also every scheme about this axis x,y,z (unit, in b).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        axis: Option<Vec<f64>>,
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
    /// Watch the firmware's telemetry live in a web page: SOURCE is `-` (stdin),
    /// `tcp:HOST:PORT` (QEMU's `-serial tcp:…`), `serial:PATH[@BAUD]` or a /dev/ path, or a
    /// file followed as it grows (`file:PATH` or PATH); with --replay, a finished capture
    /// played back at --speed. Serves http://127.0.0.1:8750/ by default (loopback only).
    Monitor {
        /// The source (see above).
        source: String,
        /// Address and port to serve the page on (port 0: any free one, printed).
        #[arg(long, default_value = "127.0.0.1:8750")]
        listen: String,
        /// Record the raw stream into FILE (never overwritten), with FILE.events.csv beside
        /// it (connects and disconnects by byte offset).
        #[arg(long)]
        record: Option<PathBuf>,
        /// Baud rate of a serial SOURCE given without @BAUD.
        #[arg(long, default_value_t = 115_200)]
        baud: u32,
        /// SOURCE is a finished capture: play it back, paced by the frames' sample counts.
        #[arg(long)]
        replay: bool,
        /// Replay speed, × real time (`max`: as fast as it can); the page can change it.
        #[arg(long, default_value = "1")]
        speed: String,
        /// The firmware's IMU rate (Hz), to date replayed frames by their sample counts.
        #[arg(long, default_value_t = 200.0)]
        imu_rate_hz: f64,
        /// Exit when the source ends or first disconnects (tests, scripts), instead of
        /// serving on.
        #[arg(long)]
        exit_at_end: bool,
        /// At exit, write the last snapshot (counters and values, JSON) to FILE.
        #[arg(long)]
        summary: Option<PathBuf>,
    },
    /// Replay a recorded IMU log through the same loop as `run`: rins-csv, rins-bin or a
    /// PSINS `.imu` file (recognised by its first bytes), or - for standard input. Writes
    /// solution.csv, solution.png and summary.json into DIR; with --truth also the errors.csv
    /// and plots `run` writes. Refused records are named by line or byte offset and the loop
    /// bridges or counts their gap; exit 3 when no record could be fed.
    Replay {
        /// The log file, or `-`.
        log: PathBuf,
        /// Output directory (created).
        #[arg(long)]
        out: PathBuf,
        /// The truth: a scenario (file or built-in) the log followed; its start replaces the
        /// header's initial state, as in `run`.
        #[arg(long)]
        truth: Option<String>,
        /// Align first instead of starting from the header's attitude: on a static base
        /// (zero-velocity updates) or a moored one (known-position updates).
        #[arg(long, value_enum)]
        align: Option<AlignBase>,
        /// Coarse alignment (s), with --align.
        #[arg(long, default_value_t = 120.0)]
        coarse_s: f64,
        /// Fine alignment (s), with --align.
        #[arg(long, default_value_t = 600.0)]
        fine_s: f64,
        /// Start of the window (s, log time): earlier samples are skipped.
        #[arg(long)]
        from_s: Option<f64>,
        /// End of the window (s, log time).
        #[arg(long)]
        to_s: Option<f64>,
        /// Calibration file (TOML: [gyro] drift_deg_per_h, scale_factor_ppm,
        /// misalignment_arcsec; [accel] bias_ug, ...), removed from every sample.
        #[arg(long)]
        calibration: Option<String>,
        /// Sub-samples per update N (1–5), instead of the log's.
        #[arg(long)]
        samples_per_update: Option<u8>,
        /// Interval of the CSV rows (s); default the truth's, else 60.
        #[arg(long)]
        csv_interval_s: Option<f64>,
    },
    /// Write a scenario's IMU stream (the samples as the loop receives them, and the encoder
    /// angle) as a log: rins-csv, rins-bin, or PSINS text SIMU (`.imu`, integer counts,
    /// the IMU's own increments without the table angle).
    Export {
        /// Scenario file, or the name of a built-in.
        scenario: String,
        /// The format.
        #[arg(long, value_enum)]
        format: rins_sim::log::LogFormat,
        /// Output file, or `-` for standard output.
        #[arg(long)]
        out: PathBuf,
        /// psins-imu: gyro count (arcsec).
        #[arg(long, default_value_t = 0.001)]
        gyro_lsb_arcsec: f64,
        /// psins-imu: accelerometer count (µg·s).
        #[arg(long, default_value_t = 0.01)]
        accel_lsb_ug_s: f64,
    },
    /// Monte-Carlo campaigns: many runs of one scenario with random constant errors.
    Campaign {
        #[command(subcommand)]
        action: CampaignAction,
    },
    /// List the built-in scenarios, or print one as TOML (a template to copy and edit).
    Scenarios {
        /// JSON instead of a table.
        #[arg(long)]
        json: bool,
        /// Print this built-in's TOML.
        #[arg(long, value_name = "NAME")]
        show: Option<String>,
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

/// `--align`.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum AlignBase {
    /// Static base.
    Static,
    /// Moored (swaying) base.
    Moored,
}

/// Loads a scenario, printing its plausibility warnings; on error prints it and gives exit 2.
fn load_scenario(name: &str) -> Result<scenario::Scenario, ExitCode> {
    match scenario::load(name) {
        Ok(s) => {
            for w in &s.warnings {
                eprintln!("warning: {w}");
            }
            Ok(s)
        }
        Err(e) => {
            eprintln!("error: {e}");
            Err(ExitCode::from(2))
        }
    }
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

/// `design-axis --budget CAMPAIGN`: the grid ranked by predicted CEP95.
fn design_budget(path: &std::path::Path, step_s: f64, json: bool) -> ExitCode {
    let c = match rins_sim::campaign::load(path) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    if !(step_s.is_finite() && step_s > 0.0 && step_s <= 10.0) {
        eprintln!("error: --step-s {step_s}: need 0 < S ≤ 10");
        return ExitCode::from(2);
    }
    match rins_sim::campaign::budget::budget(&c, step_s) {
        Ok(b) if json => {
            println!("{}", serde_json::to_string_pretty(&b).unwrap_or_default());
            ExitCode::SUCCESS
        }
        Ok(b) => {
            print!("{}", rins_sim::campaign::budget::table(&b));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run { scenario, out } => {
            let sc = match load_scenario(&scenario) {
                Ok(s) => s,
                Err(code) => return code,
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
            budget: Some(path),
            step_s,
            json,
            ..
        } => design_budget(&path, step_s, json),
        Command::DesignAxis {
            drift_deg_per_h,
            bias_ug,
            scale_factor_ppm,
            rate_deg_per_s,
            axis,
            json,
            ..
        } => {
            let user_axis = match axis.as_deref().map(|a| three(a, "--axis")).transpose() {
                Ok(a) => a,
                Err(e) => return e,
            };
            let (d, b, k) = match (
                three(&drift_deg_per_h, "--drift-deg-per-h"),
                three(&bias_ug, "--bias-ug"),
                three(&scale_factor_ppm, "--scale-factor-ppm"),
            ) {
                (Ok(d), Ok(b), Ok(k)) => (d, b, k),
                (Err(e), _, _) | (_, Err(e), _) | (_, _, Err(e)) => return e,
            };
            match design::design_axis(d, b, k, rate_deg_per_s, user_axis) {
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
        Command::Replay {
            log,
            out,
            truth,
            align,
            coarse_s,
            fine_s,
            from_s,
            to_s,
            calibration,
            samples_per_update,
            csv_interval_s,
        } => {
            let align = align.map(|b| replay::AlignOptions {
                moored: matches!(b, AlignBase::Moored),
                coarse_s,
                fine_s,
            });
            let truth = match truth.as_deref().map(load_scenario).transpose() {
                Ok(t) => t,
                Err(code) => return code,
            };
            let calibration = match calibration.as_deref().map(Calibration::load).transpose() {
                Ok(c) => c,
                Err(e) => {
                    eprintln!("error: --calibration: {e}");
                    return ExitCode::from(2);
                }
            };
            let opts = replay::ReplayOptions {
                samples_per_update,
                from_s,
                to_s,
                truth,
                calibration,
                align,
                csv_interval_s,
            };
            cmd_replay(&log, &out, &opts, cli.quiet)
        }
        Command::Export {
            scenario,
            format,
            out,
            gyro_lsb_arcsec,
            accel_lsb_ug_s,
        } => {
            let sc = match load_scenario(&scenario) {
                Ok(s) => s,
                Err(code) => return code,
            };
            if !(gyro_lsb_arcsec > 0.0 && accel_lsb_ug_s > 0.0) {
                eprintln!("error: --gyro-lsb-arcsec and --accel-lsb-ug-s must be > 0");
                return ExitCode::from(2);
            }
            let scales = rins_sim::log::psins::PsinsScales {
                gyro_arcsec: [gyro_lsb_arcsec; 3],
                accel_ug_s: [accel_lsb_ug_s; 3],
            };
            let pb = bar(cli.quiet || out.as_os_str() == "-", &sc.file.name);
            let mut progress = |done: u64, total: u64| {
                if let Some(b) = &pb {
                    b.set_length(total);
                    b.set_position(done);
                }
            };
            let r = export::export_to(&sc, format, scales, &out, &mut progress);
            if let Some(b) = pb {
                b.finish_and_clear();
            }
            match r {
                Ok(s) => {
                    eprintln!(
                        "{}: {} records ({} samples simulated) as {} -> {}",
                        sc.file.name,
                        s.records,
                        s.samples,
                        format.name(),
                        out.display()
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {}: {e}; nothing written", out.display());
                    ExitCode::FAILURE
                }
            }
        }
        Command::Monitor {
            source,
            listen,
            record,
            baud,
            replay,
            speed,
            imu_rate_hz,
            exit_at_end,
            summary,
        } => {
            let spec = match rins_sim::monitor::source::SourceSpec::parse(&source, baud, replay) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let speed = match speed.as_str() {
                "max" => None,
                s => match s.parse::<f64>() {
                    Ok(v) if v.is_finite() && v > 0.0 && v <= 1e6 => Some(v),
                    _ => {
                        eprintln!("error: --speed {s}: expected a number in (0, 1e6], or max");
                        return ExitCode::from(2);
                    }
                },
            };
            if !(imu_rate_hz.is_finite() && imu_rate_hz > 0.0) {
                eprintln!("error: --imu-rate-hz {imu_rate_hz}: expected a positive rate");
                return ExitCode::from(2);
            }
            let opts = rins_sim::monitor::Options {
                source: spec,
                listen,
                record,
                imu_rate_hz,
                speed,
                exit_at_end,
                summary,
            };
            match rins_sim::monitor::run(&opts) {
                Ok(s) => {
                    println!(
                        "monitor: {} frames, {} lost, {} out of order, {} counter restarts, \
                         {} CRC errors, {} junk, {} truncated, {} connects, {} disconnects, \
                         {} bytes",
                        s.link.frames,
                        s.link.lost,
                        s.link.out_of_order,
                        s.link.restarts,
                        s.link.crc_errors,
                        s.link.junk,
                        s.link.truncated,
                        s.link.connects,
                        s.link.disconnects,
                        s.link.bytes
                    );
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
            let sc = match load_scenario(&scenario) {
                Ok(s) => s,
                Err(code) => return code,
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
                "{input}: {} frames ({} solutions, {} status, {} alignment), {} refused, {} lost, {} counter restarts; max dpos {:.3} m -> {}",
                sum.frames,
                sum.solutions,
                sum.status_frames,
                sum.alignment_frames,
                sum.bad_frames.iter().map(|(_, n)| n).sum::<u64>(),
                sum.lost_frames,
                sum.counter_restarts,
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
        Command::Scenarios {
            show: Some(name), ..
        } => match scenario::builtin::source(&name) {
            Some(src) => {
                print!("{src}");
                ExitCode::SUCCESS
            }
            None => {
                // The same message as `run` gives for a name it cannot find.
                match scenario::load(&name) {
                    Err(e) => eprintln!("error: {e}"),
                    Ok(_) => eprintln!("error: {name}: not a built-in scenario (a file?)"),
                }
                ExitCode::from(2)
            }
        },
        Command::Scenarios { json, .. } => {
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
                    eprintln!("error: {e}");
                    ExitCode::from(2)
                }
            }
        }
    }
}

fn cmd_replay(
    log: &std::path::Path,
    out: &std::path::Path,
    opts: &replay::ReplayOptions,
    quiet: bool,
) -> ExitCode {
    let size = std::fs::metadata(log).map(|m| m.len()).unwrap_or(0);
    let pb = bar(quiet || size == 0, &log.display().to_string());
    let mut progress = |done: u64, _: u64| {
        if let Some(b) = &pb {
            b.set_length(size);
            b.set_position(done);
        }
    };
    let r = replay::replay(log, opts, &mut progress);
    if let Some(b) = pb {
        b.finish_and_clear();
    }
    let o = match r {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {}: {e}", log.display());
            return ExitCode::from(2);
        }
    };
    let s = &o.summary;
    for e in &s.log.errors {
        eprintln!("warning: {}: {e}: record refused", log.display());
    }
    let unlisted = s.log.refused_records - s.log.errors.len() as u64;
    if unlisted > 0 {
        eprintln!(
            "warning: {}: {unlisted} more records refused",
            log.display()
        );
    }
    if s.samples == 0 {
        eprintln!(
            "error: {}: no record to feed ({} read, {} refused, {} outside the window); nothing written",
            log.display(),
            s.log.records,
            s.log.refused_records,
            s.log.outside_window
        );
        return ExitCode::from(3);
    }
    if let Err(e) = replay_output::write_replay(out, &o) {
        eprintln!("error: writing {}: {e}", out.display());
        return ExitCode::FAILURE;
    }
    let fin = s.final_solution;
    let errors = s.final_.map_or(String::new(), |e| {
        format!("; final dpos {:.3} m against the truth", e.dpos_m)
    });
    println!(
        "{}: {} records, {} updates over {:.1} h in {:.2} s ({} refused by the reader, {} by the loop, {} bridged, {} lost){}; final lat {:.6} lon {:.6} deg -> {}",
        s.name,
        s.samples,
        s.steps,
        s.duration_s / 3600.0,
        s.wall_s,
        s.log.refused_records,
        s.counters.refused_samples,
        s.counters.filled_samples,
        s.counters.lost_samples,
        errors,
        fin.map_or(f64::NAN, |f| f.lat_deg),
        fin.map_or(f64::NAN, |f| f.lon_deg),
        out.display()
    );
    ExitCode::SUCCESS
}
