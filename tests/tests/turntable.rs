//! The navigation loop with a turning table: body attitude from the encoder, and the
//! lever-arm compensation (issue 3 §5).
#![allow(missing_docs, clippy::unwrap_used)]

use rins_core::attitude::Euler;
use rins_core::ins::{InitialState, Ins, InsConfig, Step};
use rins_core::sensors::ImuSensor;
use rins_sim::errors::{StaticTruth, RAD_TO_ARCSEC};
use rins_sim::imu::StaticSpinImu;

const LAT_DEG: f64 = 39.9461;
const TILTED: [f64; 3] = [
    -std::f64::consts::FRAC_1_SQRT_2,
    0.0,
    std::f64::consts::FRAC_1_SQRT_2,
];

/// Runs `hours` of a static body with the table at 5 °/s about the tilted axis; calls `each`
/// with every solution.
fn spin(
    hours: f64,
    cfg: InsConfig,
    lever_s_m: [f64; 3],
    att: Euler,
    mut each: impl FnMut(&rins_core::ins::Solution),
) {
    let lat = LAT_DEG.to_radians();
    let init = InitialState {
        lat_rad: lat,
        lon_rad: 140f64.to_radians(),
        attitude_b: att,
        table_rate_rad_per_s: 5f64.to_radians(),
        ..InitialState::default()
    };
    let cfg = InsConfig {
        table_axis_b: TILTED,
        ..cfg
    };
    let mut ins = Ins::new(cfg, init).unwrap();
    let rate = 5f64.to_radians();
    let mut imu =
        StaticSpinImu::new(lat, 0.0, att, TILTED, rate, 0.0, 0.01).with_lever_arm(lever_s_m);
    for _ in 0..(hours * 360_000.0) as u64 {
        let s = imu.read_sample().unwrap();
        if let Step::Updated(sol) = ins.feed(&s, imu.table_angle_rad()).unwrap() {
            each(&sol);
        }
    }
}

#[test]
fn body_euler_angles_stay_constant_for_24h_while_the_table_spins() {
    // Issue bound 0.1″ on each Euler angle. The mechanisation floor of this case is ~5e-6″
    // (zero_error.rs), so a wrong C_b^s (sign of θ, axis in the wrong frame, stale encoder
    // angle: 5 °/s·10 ms = 180″) fails by orders of magnitude.
    let att = Euler {
        pitch_rad: 2f64.to_radians(),
        roll_rad: (-3f64).to_radians(),
        yaw_rad: 40f64.to_radians(),
    };
    let mut worst = [0.0f64; 3];
    spin(24.0, InsConfig::default(), [0.0; 3], att, |sol| {
        let e = sol.attitude_b();
        for (w, d) in worst.iter_mut().zip([
            e.pitch_rad - att.pitch_rad,
            e.roll_rad - att.roll_rad,
            e.yaw_rad - att.yaw_rad,
        ]) {
            *w = w.max(d.abs() * RAD_TO_ARCSEC);
        }
    });
    println!("max |Δ pitch, roll, yaw| over 24 h: {worst:?} arcsec");
    assert!(worst.iter().all(|w| *w < 0.1), "{worst:?}″");
}

#[test]
fn lever_arm_is_compensated_from_the_encoder_rate() {
    // Accelerometers at r = (0.1, 0.05, 0) m, |r⊥| = 0.087 m off the axis, at 5 °/s sense
    // θ̇²·r⊥ = 6.6e-4 m/s² (67 µg), constant in s and so rotating in b at the table rate.
    // Started in mid-spin its integral keeps a constant part a/θ̇ = 7.6 mm/s, a velocity
    // step that rings at Schuler: amplitude a/(θ̇·ω_s) ≈ 6 m (measured peak 5.6 m).
    // Compensated from the encoder rate it is removed exactly at constant rate and the run
    // falls back to the zero-error floor (< 1e-4 m). Bounds: > 3 m raw, < 1 mm compensated.
    let r = [0.1, 0.05, 0.0];
    let truth = StaticTruth::new(LAT_DEG.to_radians(), 140f64.to_radians(), &Euler::default());
    let peak = |cfg| {
        let mut m = 0.0f64;
        spin(6.0, cfg, r, Euler::default(), |sol| {
            m = m.max(truth.error(sol).dpos_m)
        });
        m
    };
    let raw = peak(InsConfig::default());
    let comp = peak(InsConfig {
        lever_arm_s_m: r,
        ..InsConfig::default()
    });
    println!("lever arm 0.11 m at 5 °/s, 6 h: {raw:.4} m uncompensated, {comp:.2e} m compensated");
    assert!(raw > 3.0, "uncompensated {raw} m");
    assert!(comp < 1e-3, "compensated {comp} m");
}
