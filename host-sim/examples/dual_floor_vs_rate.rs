//! The zero-error floor of the two-axis 16-position sequence (inner z, outer x, 10 °/s,
//! 10 °/s², 60 s dwells) against the IMU rate, on the exact two-axis IMU (docs/physics.md
//! §6.7): a floor that grows with the rate is rounding, one that falls is truncation.
//!
//! `cargo run --release -p rins-sim --example dual_floor_vs_rate -- [HOURS] [RATE_HZ ...]`
//! (defaults: 72 h at 50, 100 and 200 Hz; about 10 s per 72 h at 100 Hz).

use rins_core::attitude::Euler;
use rins_core::turntable::dual::DualSchedule;
use rins_sim::dual_run::{run_dual_static, DualRun};
use rins_sim::imu::ConstantErrors;

fn main() -> Result<(), String> {
    let deg = std::f64::consts::PI / 180.0;
    let mut args = std::env::args().skip(1).map(|a| {
        a.parse::<f64>()
            .map_err(|e| format!("{a:?} is not a number ({e}); usage: [HOURS] [RATE_HZ ...]"))
    });
    let hours = args.next().transpose()?.unwrap_or(72.0);
    let mut rates = args.collect::<Result<Vec<f64>, String>>()?;
    if rates.is_empty() {
        rates = vec![50.0, 100.0, 200.0];
    }
    let schedule = DualSchedule::sixteen_position(
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0],
        10.0 * deg,
        10.0 * deg,
        60.0,
    )
    .map_err(|e| format!("{e:?}"))?;
    println!("rate_hz,max_dpos_m,final_dpos_m,max_dv_m_per_s,max_attitude_arcsec");
    for imu_rate_hz in rates {
        let o = run_dual_static(&DualRun {
            lat_deg: 39.9461,
            lon_deg: 140.0,
            attitude_b: Euler {
                yaw_rad: 37.0 * deg,
                ..Euler::default()
            },
            duration_h: hours,
            imu_rate_hz,
            schedule: schedule.clone(),
            errors: ConstantErrors::default(),
        })
        .map_err(|e| format!("{imu_rate_hz} Hz: {e}"))?;
        println!(
            "{imu_rate_hz},{:.3e},{:.3e},{:.3e},{:.3e}",
            o.max_dpos_m, o.last.dpos_m, o.max_dv_horizontal_m_per_s, o.max_attitude_arcsec
        );
    }
    Ok(())
}
