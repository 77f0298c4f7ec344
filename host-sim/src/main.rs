//! `rins-sim`: command-line front end of the host simulator.
#![forbid(unsafe_code)]

use clap::{Parser, Subcommand};
use rins_core::ins::InsConfig;
use rins_sim::static_run::{run_static, StaticRun};
use std::process::ExitCode;

/// Host simulator of the rins rotary INS.
#[derive(Parser, Debug)]
#[command(version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Static {
            hours,
            rate_hz,
            samples_per_update,
            lat_deg,
            axis,
            table_rate_deg_per_s,
        } => {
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
