//! Recorded IMU data (docs/physics.md §12): a scenario exported as a log and replayed
//! through the same loop gives `run`'s answer, bit for bit for the rins formats and within
//! the counts' quantisation for the PSINS text format; a replay aligns from the log,
//! compensates a calibration, and keeps a window's time.
#![allow(missing_docs, clippy::unwrap_used)]

use std::io::Cursor;

use rayon::prelude::*;
use rins_sim::calibration::Calibration;
use rins_sim::export::export;
use rins_sim::log::psins::{PsinsScales, ARCSEC};
use rins_sim::log::{open_reader, LogFormat};
use rins_sim::replay::{replay_reader, AlignOptions, ReplayOptions, ReplayOutput};
use rins_sim::run::{run, RunOutput};
use rins_sim::scenario::{parse, Scenario};

const SHIP: &str = include_str!("../../host-sim/scenarios/ship-moored.toml");
const ZERO_SHIP: &str = include_str!("../../host-sim/scenarios/zero-error-ship-moored.toml");
const PAPER_31: &str = include_str!("../../host-sim/scenarios/paper-3.1-no-rotation.toml");
const ALIGN: &str = include_str!("../../host-sim/scenarios/align-static.toml");

fn hours(src: &str, h: f64) -> String {
    src.replace("duration_h = 72.0", &format!("duration_h = {h}"))
}

fn sc(src: &str) -> Scenario {
    parse(src, "test").unwrap()
}

fn log_of(sc: &Scenario, f: LogFormat, scales: PsinsScales) -> Vec<u8> {
    let mut bytes = Vec::new();
    export(sc, f, scales, &mut bytes, &mut |_, _| {}).unwrap();
    bytes
}

fn replay_bytes(bytes: Vec<u8>, opts: &ReplayOptions) -> ReplayOutput {
    let reader = open_reader(Cursor::new(bytes)).unwrap();
    replay_reader(reader, "test", "memory", opts, &mut |_, _| {}).unwrap()
}

fn against(truth: &Scenario) -> ReplayOptions {
    ReplayOptions {
        truth: Some(truth.clone()),
        ..ReplayOptions::default()
    }
}

fn quiet_run(sc: &Scenario) -> RunOutput {
    run(sc, &mut |_, _| {}).unwrap()
}

/// The moored ship with the paper's sensor errors for 2 h, and delivery faults: a 10-sample
/// drop, a NaN sample, a CRC-flagged one and a sequence bit flip. The exported log carries
/// what the loop received (the NaN too, which the reader refuses instead of the loop: the
/// same gap). Replayed against the same truth, every row of `errors.csv` is equal bit for
/// bit, in both rins formats.
#[test]
fn rins_logs_replay_bit_for_bit() {
    let faults = "\n[[imu.faults]]\nkind = \"drop\"\nat_s = 1800.0\nsamples = 10\n\
                  \n[[imu.faults]]\nkind = \"nan\"\nat_s = 2400.0\nsamples = 1\n\
                  \n[[imu.faults]]\nkind = \"crc\"\nat_s = 3000.0\nsamples = 1\n\
                  \n[[imu.faults]]\nkind = \"sequence-flip\"\nat_s = 3600.0\nsamples = 1\n";
    let s = sc(&(hours(SHIP, 2.0) + faults));
    let reference = quiet_run(&s);
    assert!(reference.summary.counters.filled_samples >= 10);
    [LogFormat::RinsBin, LogFormat::RinsCsv]
        .par_iter()
        .for_each(|&f| {
            let out = replay_bytes(log_of(&s, f, PsinsScales::default()), &against(&s));
            assert_eq!(out.rows, reference.rows, "{f:?}");
            assert_eq!(out.summary.final_, Some(reference.summary.final_), "{f:?}");
            assert_eq!(
                out.summary.max_abs,
                Some(reference.summary.max_abs),
                "{f:?}"
            );
            let (c, r) = (&out.summary.counters, &reference.summary.counters);
            assert_eq!(c.filled_samples, r.filled_samples, "{f:?}");
            // The NaN sample: refused by the reader instead of the loop.
            assert_eq!(out.summary.log.refused_records, 1, "{f:?}");
            assert_eq!(c.refused_samples + 1, r.refused_samples, "{f:?}");
        });
}

/// The PSINS text format quantises each column's cumulative sum to the nearest count, so
/// the attitude the loop integrates is off by at most ½ count on each axis at every sample
/// and nothing accumulates (docs/physics.md §12.4). A tilt δ excites a Schuler swing of
/// position error R·δ·(1 − cos ω_s t), peak 2·R·δ; with δ = √2·½ count over the two level
/// axes the bound is √2·R·LSB = 0.044 m for 0.001″ counts. The velocity's ½ count (4.9e-8
/// m/s) adds 4e-5 m (over ω_s). Measured: 0.016 m on the moored ship, 0 on a fixed IMU.
/// The format has no table angle: the replay navigates the IMU's own frame, whose position
/// is the body's.
#[test]
fn psins_logs_replay_within_their_quantisation() {
    let scales = PsinsScales::default();
    let bound_m = 2f64.sqrt() * 6.378e6 * scales.gyro_arcsec[0] * ARCSEC;
    [hours(ZERO_SHIP, 2.0), hours(PAPER_31, 2.0)]
        .par_iter()
        .for_each(|src| {
            let s = sc(src);
            let reference = quiet_run(&s);
            let out = replay_bytes(log_of(&s, LogFormat::PsinsImu, scales), &against(&s));
            assert_eq!(out.rows.len(), reference.rows.len());
            let worst = out
                .rows
                .iter()
                .zip(&reference.rows)
                .map(|(a, b)| {
                    let (dl, dm) = (a.dlat_arcmin - b.dlat_arcmin, a.dlon_arcmin - b.dlon_arcmin);
                    // arcmin → m (meridian and parallel at 40°, to 1 %).
                    (dl * 1852.0).hypot(dm * 1852.0 * 0.766)
                })
                .fold(0.0, f64::max);
            assert!(worst <= bound_m, "{}: {worst} m > {bound_m} m", s.file.name);
            println!(
                "{}: PSINS replay within {worst:.4} m of run (bound {bound_m:.3} m)",
                s.file.name
            );
        });
}

/// Alignment from the log: the static case of the simulator (yaw 37° never told), replayed
/// with `--align static` and the scenario's times. The replay's filter uses the log header's
/// noise figures (not the scenario's error specification), so it is not bit-identical to
/// `run`; it must be consistent: the true heading and level errors within 3σ of its own
/// σ's, and its heading σ the unobservable limit of a still table (docs/physics.md §9.3):
/// the east drift's prior σ_ε = 0.01 °/h over Ω cos L, 2.98′, to 10 % (what fine alignment
/// learns of the drift in 15 min is far smaller). Measured: error 0.25′, σ 2.99′.
#[test]
fn a_replay_aligns_from_the_log() {
    let s = sc(ALIGN);
    let bytes = log_of(&s, LogFormat::RinsBin, PsinsScales::default());
    let mut opts = against(&s);
    opts.align = Some(AlignOptions {
        moored: false,
        coarse_s: 120.0,
        fine_s: 900.0,
    });
    let out = replay_bytes(bytes, &opts);
    let a = out.summary.alignment.expect("aligned against the truth");
    let est = out.summary.alignment_estimate.expect("an estimate");
    let omega_ie_deg_per_h = 15.041_067;
    let limit_arcmin = (0.01 / (omega_ie_deg_per_h * 39.9461f64.to_radians().cos())) * 180.0
        / std::f64::consts::PI
        * 60.0;
    assert!(
        (a.heading_sigma_arcmin / limit_arcmin - 1.0).abs() < 0.1,
        "σ_heading {}′, limit {limit_arcmin}′",
        a.heading_sigma_arcmin
    );
    assert!(
        a.heading_error_arcmin.abs() <= 3.0 * a.heading_sigma_arcmin,
        "heading error {}′ beyond 3σ = {}′",
        a.heading_error_arcmin,
        3.0 * a.heading_sigma_arcmin
    );
    for i in 0..2 {
        assert!(a.level_error_arcsec[i].abs() <= 3.0 * a.level_sigma_arcsec[i] + 1e-9);
    }
    assert!(
        (est.attitude_deg[2] - 37.0).abs() < 0.1,
        "{:?}",
        est.attitude_deg
    );
    assert!(!out.align_rows.is_empty());
    println!(
        "aligned replay: heading error {:.3}′ (σ {:.3}′), level {:?}″ (σ {:?}″)",
        a.heading_error_arcmin, a.heading_sigma_arcmin, a.level_error_arcsec, a.level_sigma_arcsec
    );
}

/// A calibration with exactly the log's errors removes them: `x = (I + M)⁻¹(x' − b·h)`
/// inverts the simulator's model to rounding, so the paper's §3.1 case (no rotation,
/// 0.005 °/h and 50 µg on each axis, with scale factors and misalignments added) falls to the zero-error
/// floor of a static run (measured 1657 m uncompensated, 0 m compensated; asserted below
/// 1 mm).
#[test]
fn a_calibration_removes_the_errors() {
    let src = hours(PAPER_31, 2.0).replace(
        "scale_factor_ppm = [0.0, 0.0, 0.0]\n\n[accel]",
        "scale_factor_ppm = [20.0, -10.0, 5.0]\nmisalignment_arcsec = [3.0, -2.0, 1.0, 4.0, -5.0, 2.0]\n\n[accel]",
    );
    let s = sc(&src);
    let bytes = log_of(&s, LogFormat::RinsBin, PsinsScales::default());
    let raw = replay_bytes(bytes.clone(), &against(&s));
    let cal = Calibration::parse(
        "[gyro]\ndrift_deg_per_h = [0.005, 0.005, 0.005]\nscale_factor_ppm = [20.0, -10.0, 5.0]\n\
         misalignment_arcsec = [3.0, -2.0, 1.0, 4.0, -5.0, 2.0]\n[accel]\nbias_ug = [50.0, 50.0, 50.0]\n",
        "cal.toml",
    )
    .unwrap();
    let mut opts = against(&s);
    opts.calibration = Some(cal);
    let fixed = replay_bytes(bytes, &opts);
    let raw_m = raw.summary.max_abs.unwrap().dpos_m;
    let fixed_m = fixed.summary.max_abs.unwrap().dpos_m;
    println!("calibration: uncompensated {raw_m:.1} m, compensated {fixed_m:.2e} m");
    assert!(raw_m > 1000.0, "uncompensated {raw_m} m");
    assert!(fixed_m < 1e-3, "compensated {fixed_m} m");
}

/// A window: from 30 min to 1 h of the zero-error moored ship. The loop starts from the
/// truth at the window's start and its rows carry log time, so its errors stay at the
/// algorithm's floor: within twice what `run` shows over its own first 30 min (1.0 mm; the
/// factor covers the different phase of roll and table at the start). A start taken from
/// the wrong instant of a 5° roll would cost metres within minutes.
#[test]
fn a_window_starts_from_its_own_instant() {
    let s = sc(&hours(ZERO_SHIP, 1.0));
    let bytes = log_of(&s, LogFormat::RinsBin, PsinsScales::default());
    let mut opts = against(&s);
    opts.from_s = Some(1800.0);
    opts.to_s = Some(3600.0);
    let out = replay_bytes(bytes, &opts);
    let first = out.solution.first().unwrap().t_s;
    let last = out.solution.last().unwrap().t_s;
    assert!((first - 1800.0).abs() < 1e-6, "{first}");
    assert!((last - 3600.0).abs() < 1e-6, "{last}");
    assert_eq!(out.summary.samples, 180_000);
    let first_half = quiet_run(&sc(&hours(ZERO_SHIP, 0.5)))
        .summary
        .max_abs
        .dpos_m;
    let window = out.summary.max_abs.unwrap().dpos_m;
    assert!(
        window <= 2.0 * first_half,
        "window {window} m, run's first 30 min {first_half} m"
    );
}
