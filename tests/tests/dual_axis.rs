//! 72 h static runs at 100 Hz on a two-axis table (docs/physics.md §6.7, issue 15), the
//! increments exact (`DualStaticImu`): the zero-error floor of the 16-position sequence;
//! constant drift and bias that leave no secular longitude error where the best single axis
//! keeps the vertical drift; a 5 ppm scale factor whose only secular term is the Earth
//! rate's.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};
use rins_core::attitude::Euler;
use rins_core::turntable::dual::{DualSchedule, DualStep, Gimbal};
use rins_core::turntable::Segment;
use rins_sim::dual_run::{run_dual_static, DualRun};
use rins_sim::imu::ConstantErrors;
use rins_sim::static_run::StaticOutcome;

const DEG: f64 = PI / 180.0;
const DEG_PER_H: f64 = DEG / 3600.0;
const UG: f64 = 9.80665e-6;
const LAT_DEG: f64 = 39.9461;
const OMEGA_IE: f64 = 7.292_115e-5;
const HOURS: f64 = 72.0;
const Z: [f64; 3] = [0.0, 0.0, 1.0];
const X: [f64; 3] = [1.0, 0.0, 0.0];

/// Inner z, outer x, 10 °/s, 10 °/s², 60 s dwells: a 1,264 s cycle.
fn sixteen() -> DualSchedule {
    DualSchedule::sixteen_position(Z, X, 10.0 * DEG, 10.0 * DEG, 60.0).unwrap()
}

/// `eight-position-reversing` about z (±45° eight times each way, a 60 s dwell before each
/// move): the best single-axis sequence, whose moves cancel too (§6.6), as a two-axis
/// sequence whose outer gimbal never moves.
fn eight_reversing_about_z() -> DualSchedule {
    let mut steps = Vec::new();
    for sign in [1.0, -1.0] {
        for _ in 0..8 {
            steps.push(DualStep {
                gimbal: Gimbal::Inner,
                segment: Segment::Dwell { time_s: 60.0 },
            });
            steps.push(DualStep {
                gimbal: Gimbal::Inner,
                segment: Segment::Rotate {
                    angle_rad: sign * 45.0 * DEG,
                    rate_rad_per_s: 10.0 * DEG,
                    accel_rad_per_s2: 10.0 * DEG,
                },
            });
        }
    }
    DualSchedule::new(Z, X, &steps).unwrap()
}

/// A level body heading 37° (level: the core's tilted-body floor, 4e-4 m in 6 h with
/// `static_run` too, would hide the table's own floor).
fn run(schedule: DualSchedule, errors: ConstantErrors) -> StaticOutcome {
    let out = run_dual_static(&DualRun {
        lat_deg: LAT_DEG,
        lon_deg: 140.0,
        attitude_b: Euler {
            yaw_rad: 37.0 * DEG,
            ..Euler::default()
        },
        duration_h: HOURS,
        imu_rate_hz: 100.0,
        schedule,
        errors,
    })
    .unwrap();
    println!("{out:?}");
    out
}

/// δλ at the end (rad).
fn final_dlon_rad(o: &StaticOutcome) -> f64 {
    o.last.dlon_arcmin / 60.0 * DEG
}

#[test]
fn zero_error_floor_of_the_sixteen_position_sequence() {
    let o = run(sixteen(), ConstantErrors::default());
    // Measured: position 7.8e-4 m, velocity 5.1e-8 m/s, attitude 2.3e-5″; bounds about 3×
    // measured, as for the single-axis floors (README). It was 0.097 m, 2.4e-5 m/s and 0.0031″
    // until two defects of `DualStaticImu` went (docs/physics.md §6.7): its sample ends
    // taken as `t1 + dt` (slivers of time between samples) and its dwell samples repeating
    // the first one's increments (that sample's span, off dt by the times' rounding, scaling
    // the Earth's rate by up to 2.9e-9). What is left grows with the sample rate (2.8e-4 m at
    // 50 Hz, 2.2e-3 m at 200 Hz), which points to rounding: the algorithm's truncation would
    // fall (not proven: no test changes the arithmetic).
    assert!(o.max_dpos_m < 2.5e-3, "{o:?}");
    assert!(o.max_dv_horizontal_m_per_s < 1.5e-7, "{o:?}");
    assert!(o.max_attitude_arcsec < 7e-5, "{o:?}");
    // The best single-axis sequence through the same exact IMU, its outer gimbal still,
    // measured 0 m (no bit of position moved), 6.4e-6″. It does not separate the second
    // axis from gravity turning in s (the body is level and the axis vertical, so gravity
    // stays on it). Bounds: 1 mm, the servo-table floors' position bound (README), and 3×
    // the attitude.
    let one = run(eight_reversing_about_z(), ConstantErrors::default());
    assert!(one.max_dpos_m < 1e-3, "{one:?}");
    assert!(one.max_attitude_arcsec < 2e-5, "{one:?}");
}

#[test]
fn drift_and_bias_on_two_axes_leave_no_secular_error_where_one_axis_keeps_the_vertical() {
    let e = ConstantErrors {
        drift_s: Vector3::new(0.003, 0.004, 0.005) * DEG_PER_H,
        bias_s: Vector3::new(50.0, 50.0, 50.0) * UG,
        gyro_matrix_s: Matrix3::zeros(),
    };
    let dual = run(sixteen(), e);
    let single = run(eight_reversing_about_z(), e);
    let t = HOURS * 3600.0;
    let lat = LAT_DEG * DEG;
    // First order (7.1)–(7.2): about z the single axis leaves ⟨C_s^b⟩ε = ε_z·z, vertical in
    // n for a level body, so δλ grows as ε_z·sinL·t (13.87′). The bounded terms (the
    // Earth-rate and Schuler responses, §7.2) take 0.3 % off at 72 h (13.83′, the paper's
    // §3.2 case): 2 % leaves room for them and for nothing else.
    let predicted = 0.005 * DEG_PER_H * lat.sin() * t;
    let s = final_dlon_rad(&single);
    assert!(
        (s / predicted - 1.0).abs() < 0.02,
        "{s:e} vs {predicted:e} rad"
    );
    // Two axes: (6.15) leaves nothing, so (7.1) predicts no secular growth and what is left
    // is bounded. Measured: final δλ −0.0021′ (3.0 m along the parallel) against the single
    // axis's 13.8′ (19.7 km); peak 34 m against 19.7 km. Bounds: 1 % of the single axis's
    // δλ (a secular 0.01·ε_z·sinL would reach it), and 100 m for the peak (3× measured: the
    // modulated bias and drift at the 1,264 s cycle, below the Schuler period, have no closed
    // form here).
    let d = final_dlon_rad(&dual);
    assert!(d.abs() < 0.01 * s.abs(), "{d:e} vs single {s:e} rad");
    assert!(dual.max_dpos_m < 100.0, "{dual:?}");
    println!(
        "72 h: two axes δλ {:.4}′, peak {:.1} m; best single axis (eight-position-reversing \
         about z) δλ {:.3}′, peak {:.0} m",
        dual.last.dlon_arcmin, dual.max_dpos_m, single.last.dlon_arcmin, single.max_dpos_m
    );
}

#[test]
fn a_scale_factor_on_two_axes_leaves_only_the_earth_rate_term() {
    let k = 5e-6;
    let e = ConstantErrors {
        gyro_matrix_s: Matrix3::from_diagonal_element(k),
        ..ConstantErrors::default()
    };
    let dual = run(sixteen(), e);
    // (7.2) with ⟨C_s^b M ω_bs^s⟩ = 0 (6.16): what is left is ⟨C_s^b M C_b^s⟩ω_ie^b = k·ω_ie,
    // along the Earth's axis, so δλ grows at k·ω_ie.
    let predicted = k * OMEGA_IE * HOURS * 3600.0;
    let d = final_dlon_rad(&dual);
    // The paper's §3.4 cases give this term alone (0.325′ first order, 0.324′ simulated);
    // a rate term left by the sequence would add k·θ̇ times the moving share (0.24), about 570× more.
    assert!(
        (d / predicted - 1.0).abs() < 0.02,
        "{d:e} vs {predicted:e} rad"
    );
}

/// The built-in two-axis scenario through `rins-sim run`'s loop (the fixed `[table]` keys of
/// issue 15: scheme, inner_axis, outer_axis, rate_deg_per_s, dwell_s).
fn run_builtin(name: &str) -> rins_sim::run::RunOutput {
    let sc = rins_sim::scenario::parse(rins_sim::scenario::builtin::source(name).unwrap(), name)
        .unwrap();
    rins_sim::run::run(&sc, &mut |_, _| {}).unwrap()
}

/// Largest |horizontal velocity error| (m/s) and |body attitude error| (″) over the rows.
fn worst_rows(out: &rins_sim::run::RunOutput) -> (f64, f64) {
    out.rows.iter().fold((0.0f64, 0.0f64), |(v, a), r| {
        (
            v.max(r.dve_m_per_s.hypot(r.dvn_m_per_s)),
            a.max(r.dpitch_arcsec.abs())
                .max(r.droll_arcsec.abs())
                .max(r.dyaw_arcsec.abs()),
        )
    })
}

#[test]
fn a_two_axis_scenario_runs_through_rins_sim_run() {
    // `dual-16-position`: the drift and bias of the test above, given as a scenario file. The
    // samples go through the scenario's error model instead of ConstantErrors (the same
    // constants, added in the other order: rounding apart), the same loop: the same final δλ
    // within 1e-4′ (0.15 m; measured −0.0021′ both ways). The rows' body attitude is the loop's,
    // turned by both encoder angles: a wrong order of the gimbals or a transposed C_s^b would
    // put the table's 180° turns into it. Measured at most 1.3″ (the level errors of the
    // modulated bias, whose unmodulated tilt would be ∇/g = 10″); bound 5″.
    let out = run_builtin("dual-16-position");
    let direct = run(
        sixteen(),
        ConstantErrors {
            drift_s: Vector3::new(0.003, 0.004, 0.005) * DEG_PER_H,
            bias_s: Vector3::new(50.0, 50.0, 50.0) * UG,
            gyro_matrix_s: Matrix3::zeros(),
        },
    );
    let s = &out.summary;
    assert_eq!(s.steps, s.steps_expected);
    assert_eq!(s.counters.refused_samples, 0);
    assert!(
        (s.final_.dlon_arcmin - direct.last.dlon_arcmin).abs() < 1e-4,
        "{} vs {}",
        s.final_.dlon_arcmin,
        direct.last.dlon_arcmin
    );
    let (_, att) = worst_rows(&out);
    assert!(att < 5.0, "body attitude error {att}″");
    assert_eq!(out.rows.len(), 72 * 60 + 1);
}

#[test]
fn zero_error_floor_of_a_two_axis_scenario() {
    // Perfect sensors through `rins-sim run`: the floor of `zero_error_floor_of_the_sixteen_
    // position_sequence` (7.8e-4 m, 5.1e-8 m/s), with the body attitude of the rows (every
    // minute; the floor's 2.3e-5″ is over every update): 2.3e-5″. Bounds as there.
    let out = run_builtin("zero-error-dual-16-position");
    let (v, att) = worst_rows(&out);
    assert!(
        out.summary.max_abs.dpos_m < 2.5e-3,
        "{:?}",
        out.summary.max_abs
    );
    assert!(v < 1.5e-7, "{v}");
    assert!(att < 7e-5, "{att}");
    println!(
        "two-axis zero-error floor through rins-sim run: {:.4} m, {v:.2e} m/s, {att:.2e}″",
        out.summary.max_abs.dpos_m
    );
}

#[test]
fn bad_two_axis_tables_are_refused_at_their_key() {
    // Parallel axes, a non-unit axis, a missing axis, `axis` beside the two, single-axis
    // table keys the two-axis table does not model, servo keys without `control_rate_hz`, a
    // bad outer fault, and a two-axis key on a single-axis scheme: each refused with the
    // file, line and key named.
    let base = rins_sim::scenario::builtin::source("dual-16-position").unwrap();
    let cases: &[(&str, &str, &str, &str)] = &[
        (
            "outer_axis = [1.0, 0.0, 0.0]",
            "outer_axis = [0.0, 0.0, 1.0]",
            "table.outer_axis",
            "parallel",
        ),
        (
            "inner_axis = [0.0, 0.0, 1.0]",
            "inner_axis = [0.0, 0.0, 1.1]",
            "table.inner_axis",
            "unit",
        ),
        (
            "outer_axis = [1.0, 0.0, 0.0]",
            "",
            "table.outer_axis",
            "missing",
        ),
        (
            "dwell_s = 60.0",
            "dwell_s = 60.0\naxis = [0.0, 0.0, 1.0]",
            "table.axis",
            "single-axis",
        ),
        (
            "dwell_s = 60.0",
            "dwell_s = 60.0\nencoder_bits = 16",
            "table.encoder_bits",
            "needs `control_rate_hz`",
        ),
        (
            "dwell_s = 60.0",
            "dwell_s = 60.0\n[[table.outer_faults]]\nkind = \"stall\"\nat_s = 10.0",
            "table.outer_faults",
            "needs `control_rate_hz`",
        ),
        (
            "dwell_s = 60.0",
            "dwell_s = 60.0\ncontrol_rate_hz = 50.0\n[[table.faults]]\nkind = \"stall\"\nat_s = 5.0\n[[table.outer_faults]]\nkind = \"stall\"\nat_s = -1.0",
            "table.outer_faults",
            "fault 1: at_s",
        ),
        (
            "dwell_s = 60.0",
            "dwell_s = 60.0\n[[table.faults]]\nkind = \"stall\"\nat_s = 5.0",
            "table.faults",
            "needs `control_rate_hz`",
        ),
        (
            "dwell_s = 60.0",
            "dwell_s = 60.0\nencoder_error_arcsec = 3.0",
            "table.encoder_error_arcsec",
            "needs `control_rate_hz`",
        ),
        (
            "dwell_s = 60.0",
            "dwell_s = 60.0\nservo_bandwidth_hz = 2.0",
            "table.servo_bandwidth_hz",
            "needs `control_rate_hz`",
        ),
        ("dwell_s = 60.0", "dwell_s = -1.0", "table.dwell_s", "≥ 0"),
        (
            "scheme = \"dual-16-position\"",
            "scheme = \"continuous\"\naxis = [0.0, 0.0, 1.0]",
            "table.inner_axis",
            "two-axis",
        ),
        (
            "dwell_s = 60.0",
            "dwell_s = 60.0\nstart_angle_deg = 10.0",
            "table.start_angle_deg",
            "not modelled",
        ),
        (
            "dwell_s = 60.0",
            "dwell_s = 60.0\ncontrol_rate_hz = 30.0",
            "table.control_rate_hz",
            "must divide",
        ),
        (
            "rate_deg_per_s = 10.0",
            "rate_deg_per_s = 500.0",
            "table.rate_deg_per_s",
            "gyro range",
        ),
    ];
    for &(from, to, key, why) in cases {
        let text = base.replacen(from, to, 1);
        assert_ne!(text, base, "{from}");
        let e = rins_sim::scenario::parse(&text, "dual.toml").unwrap_err();
        let msg = e.to_string();
        assert_eq!(e.key, key, "{msg}");
        assert!(msg.contains(why) && msg.starts_with("dual.toml:"), "{msg}");
        // The line named is the key's own (`key = …` or its `[[table.key]]` entry), except
        // for a missing key, which has none: then the `[table]` header.
        let line = text.lines().nth(e.line - 1).unwrap_or("");
        let name = key.rsplit('.').next().unwrap_or(key);
        let want = if why == "missing" { "[table]" } else { name };
        assert!(line.contains(want), "{msg}: line {} is {line:?}", e.line);
    }
    // The outer gimbal's faults on a single-axis table.
    let one = rins_sim::scenario::builtin::source("align-static")
        .unwrap()
        .replacen(
            "rate_deg_per_s = 0.0",
            "rate_deg_per_s = 0.0\n[[table.outer_faults]]\nkind = \"stall\"\nat_s = 10.0",
            1,
        );
    let e = rins_sim::scenario::parse(&one, "one.toml").unwrap_err();
    assert_eq!(e.key, "table.outer_faults", "{e}");
    assert!(e.to_string().contains("is for a two-axis table"), "{e}");
    // A campaign of a two-axis base is refused at `base` (its prediction is single-axis).
    let c = "base = \"dual-16-position\"\nruns = 2\nseed = 1\n[sigma]\n\
             drift_deg_per_h = [0.0, 0.0, 0.0]\nbias_ug = [0.0, 0.0, 0.0]\n";
    let e = rins_sim::campaign::parse(c, "c.toml", std::path::Path::new(".")).unwrap_err();
    assert_eq!(e.key, "base", "{e}");
    // A moving body on two axes is refused by the run, not run wrongly.
    let ship = base.replacen(
        "[table]",
        "[trajectory]\nkind = \"ship\"\nroll = [5.0, 9.0]\n\n[table]",
        1,
    );
    let sc = rins_sim::scenario::parse(&ship, "dual.toml").unwrap();
    let e = rins_sim::run::run(&sc, &mut |_, _| {}).unwrap_err();
    assert!(e.to_string().contains("static body"), "{e}");
    // So is a site above height 0 (the two-axis IMU senses gravity at 0).
    let high = base.replacen("height_m = 0.0", "height_m = 100.0", 1);
    let sc = rins_sim::scenario::parse(&high, "dual.toml").unwrap();
    let e = rins_sim::run::run(&sc, &mut |_, _| {}).unwrap_err();
    assert!(e.to_string().contains("height_m"), "{e}");
}

/// What a run of [`gap_run`] ends with.
#[derive(Debug)]
struct GapOutcome {
    /// The error at the last update.
    end: rins_sim::errors::NavError,
    /// The largest body-attitude error of the solution after every sample fed (″): right
    /// after a lost span too, before the next update.
    max_attitude_arcsec: f64,
    lost: u32,
    rejected: u32,
    /// The attitude uncertainty the loop says the gaps added (rad).
    gap_sigma_rad: f64,
}

/// Runs `schedule` on a perfect two-axis IMU (inner axis `inner`, outer `outer`) through the
/// core's two-axis loop for `secs`, the samples in `drops` read but never delivered (their
/// numbers skipped, as a lost stretch of the stream).
fn gap_run(schedule: &DualSchedule, drops: &[std::ops::Range<u64>], secs: f64) -> GapOutcome {
    use rins_core::ins::{InitialState, Ins, InsConfig, InsError};
    use rins_core::sensors::ImuSensor;
    let lat = LAT_DEG * DEG;
    let att = Euler {
        yaw_rad: 37.0 * DEG,
        ..Euler::default()
    };
    let cfg = InsConfig {
        table_axis_b: schedule.inner_axis_g().into(),
        outer_axis_b: Some(schedule.outer_axis_b().into()),
        max_gap_fill: 0,
        ..InsConfig::default()
    };
    let init = InitialState {
        lat_rad: lat,
        lon_rad: 140.0 * DEG,
        attitude_b: att,
        ..InitialState::default()
    };
    let mut ins = Ins::new(cfg, init).unwrap();
    let dt = 0.01;
    let mut imu =
        rins_sim::imu::DualStaticImu::new(lat, att, schedule, ConstantErrors::default(), dt);
    let truth = rins_sim::errors::StaticTruth::new(lat, 140.0 * DEG, &att);
    let n = (secs / dt).round() as u64;
    let mut max_attitude_arcsec = 0.0f64;
    for k in 0..n {
        let s = imu.read_sample().unwrap();
        if drops.iter().any(|r| r.contains(&k)) {
            continue;
        }
        let (alpha, beta) = imu.angles_at((k + 1) as f64 * dt);
        match ins.feed_dual(&s, beta, alpha) {
            // The first sample after a stretch is refused (a candidate number); the next
            // rejoins.
            Ok(_) | Err(InsError::SequenceGap { .. }) => {}
            Err(e) => panic!("sample {k}: {e:?}"),
        }
        max_attitude_arcsec = max_attitude_arcsec.max(truth.error(&ins.solution()).attitude_arcsec);
    }
    let sol = ins.solution();
    GapOutcome {
        end: truth.error(&sol),
        max_attitude_arcsec,
        lost: sol.status.lost_samples,
        rejected: sol.status.rejected_samples,
        gap_sigma_rad: sol.gap.attitude_var_rad2.sqrt(),
    }
}

#[test]
fn a_lost_stretch_on_a_turning_two_axis_table_is_held_through_both_encoders() {
    // Two 3 s stretches lost mid-cruise at 10 °/s: 85–88 s, the outer gimbal turning with the
    // inner at 180° (its axis in s is then −x: a turn about the inner axis, or about +x, would
    // leave 30° or 60° of error), and 165–168 s, the inner gimbal turning with the outer at
    // 180° (the gimbals composed in the wrong order would turn it the wrong way, 60°). For a
    // static body the hold (4.18b) is exact, both gimbals' turns from their encoders: the
    // error at 250 s is the gapless run's to within the rounding of the hold's rotations, and
    // so is the solution's right after each stretch (its state held and turned, one sample
    // pending after the second: the update's angles are the hold's). Measured: 2.7e-7″ at the
    // end both ways and at most over every sample; position 0 both. Bounds 1e-4″ and
    // 1e-6 m: far above that rounding, and 1e-9 of what a wrong axis leaves (with the
    // single-axis hold in its place, measured once: 1.1e5″ and 63 km).
    let clean = gap_run(&sixteen(), &[], 250.0);
    let gappy = gap_run(&sixteen(), &[8500..8800, 16_500..16_800], 250.0);
    println!("gapless {clean:?}\nwith two lost stretches {gappy:?}");
    // 300 samples each plus the refused candidate after each.
    assert_eq!((gappy.lost, gappy.rejected), (2 * 301, 2));
    assert_eq!((clean.lost, clean.rejected), (0, 0));
    assert!(
        (gappy.end.attitude_arcsec - clean.end.attitude_arcsec).abs() < 1e-4,
        "{gappy:?} vs {clean:?}"
    );
    assert!(gappy.max_attitude_arcsec < 1e-4, "{gappy:?}");
    assert!(
        (gappy.end.dpos_m - clean.end.dpos_m).abs() < 1e-6,
        "{gappy:?} vs {clean:?}"
    );
    // The hold's uncertainty (§4.9's trapezoid of the body rate, the table's part removed by
    // both gimbals' mean rates): a static body's is the Earth-rate residue of the gyro
    // against the table's mean rate, measured 2.2e-7 rad over both stretches; a wrong outer
    // axis in s would leave the table's 10 °/s in it, 0.5 rad.
    assert!(gappy.gap_sigma_rad < 1e-6, "{gappy:?}");
}

#[test]
fn a_lost_stretch_longer_than_half_a_turn_is_resolved_by_both_gimbal_rates() {
    // Axes 60° apart (the outer (sin 60°, 0, cos 60°) carrying the inner z), the inner at
    // 90°, the outer turning two whole turns at 20 °/s, and 20 s (400°) of it lost mid-cruise:
    // the encoders' turns are known only modulo 2π, so each gimbal's turn over the stretch is
    // its rate in the last sample times 20 s plus the wrapped rest (4.18a). The gyro's Δθ along
    // the inner axis holds half the outer rate (U_i·U_o = 0.5): read as the inner gimbal's
    // rate it predicts a 200° inner turn and adds a whole one, which the hold's share of it
    // (2000 of 2001 periods) turns into 0.18° of error. The Gram split of (6.14) gives both
    // rates: the error at 120 s is the gapless run's. Measured: 1.5e-7″ against 2.2e-7″
    // gapless (with Δθ's projections taken as the rates, once: 645″, the 0.18°); bound 1e-4″
    // as above.
    let tilted = [60f64.to_radians().sin(), 0.0, 60f64.to_radians().cos()];
    let (w, a) = (20.0 * DEG, 20.0 * DEG);
    let rot = |gimbal, deg: f64, rate| DualStep {
        gimbal,
        segment: Segment::Rotate {
            angle_rad: deg * DEG,
            rate_rad_per_s: rate,
            accel_rad_per_s2: a,
        },
    };
    let dwell = DualStep {
        gimbal: Gimbal::Inner,
        segment: Segment::Dwell { time_s: 10.0 },
    };
    // Inner +90° (5.5 s), dwell, outer +720° (37 s: cruise 16.5–51.5 s), dwell, back.
    let steps = [
        rot(Gimbal::Inner, 90.0, w),
        dwell,
        rot(Gimbal::Outer, 720.0, w),
        dwell,
        rot(Gimbal::Outer, -720.0, w),
        dwell,
        rot(Gimbal::Inner, -90.0, w),
        dwell,
    ];
    let schedule = DualSchedule::new(Z, tilted, &steps).unwrap();
    let clean = gap_run(&schedule, &[], 120.0);
    let gappy = gap_run(&schedule, std::slice::from_ref(&(2500..4500)), 120.0);
    println!("gapless {clean:?}\nwith 20 s lost {gappy:?}");
    assert_eq!((gappy.lost, gappy.rejected), (2001, 1));
    assert!(
        (gappy.end.attitude_arcsec - clean.end.attitude_arcsec).abs() < 1e-4,
        "{gappy:?} vs {clean:?}"
    );
    assert!(gappy.max_attitude_arcsec < 1e-4, "{gappy:?}");
}

/// `dual-16-position` for `hours`, and with `servo` its gimbals servo-driven by the two-axis
/// controller at 50 Hz (`control_rate_hz` given), with `extra` TOML after the `[table]` keys
/// (`[[table.faults]]` entries fit there: `[nav]` follows).
fn dual_scenario(hours: f64, servo: bool, extra: &str) -> rins_sim::run::RunOutput {
    let base = rins_sim::scenario::builtin::source("dual-16-position").unwrap();
    let mut table = String::from("dwell_s = 60.0");
    if servo {
        table.push_str("\ncontrol_rate_hz = 50.0");
    }
    table.push_str(extra);
    let text = base
        .replacen("duration_h = 72.0", &format!("duration_h = {hours}"), 1)
        .replacen("dwell_s = 60.0", &table, 1);
    let sc = rins_sim::scenario::parse(&text, "dual.toml").unwrap_or_else(|e| panic!("{e}"));
    rins_sim::run::run(&sc, &mut |_, _| {}).unwrap()
}

#[test]
fn a_servo_driven_two_axis_table_navigates_as_the_exact_profile_does() {
    // Both gimbals through the servo model (50 Hz ticks, 5 Hz bandwidth, rate feed-forward)
    // and the two-axis controller, the loop fed both encoders: the gimbals lag their profile
    // by the servo's tracking error, but the loop takes the angles the encoders read, so the
    // navigation is that of the exact profile. 6 h, the drift and bias: final
    // position within 1 cm of the exact run's 27 m (printed; at 72 h 17.7819 m against
    // 17.7822 m, 3e-4 m apart), rows' body attitude within 5″ (the exact run's bound above).
    let (exact, servo) = rayon::join(
        || dual_scenario(6.0, false, ""),
        || dual_scenario(6.0, true, "\nencoder_bits = 24"),
    );
    let (e, s) = (&exact.summary, &servo.summary);
    println!(
        "6 h, exact profile {:.3} m (max {:.3} m); servo-driven {:.3} m (max {:.3} m)",
        e.final_.dpos_m, e.max_abs.dpos_m, s.final_.dpos_m, s.max_abs.dpos_m
    );
    assert!(
        e.final_.dpos_m > 1.0,
        "not a comparison of zeros: {:?}",
        e.final_
    );
    println!("difference {:.2e} m", s.final_.dpos_m - e.final_.dpos_m);
    assert!((s.final_.dpos_m - e.final_.dpos_m).abs() < 0.01);
    assert_eq!(s.counters.refused_samples, 0);
    assert!(
        s.counters.table_faults.is_empty(),
        "{:?}",
        s.counters.table_faults
    );
    assert_eq!(
        s.counters.final_table_mode,
        Some(rins_core::turntable::TableMode::Running)
    );
    assert_eq!(e.counters.final_table_mode, None);
    let (_, att) = worst_rows(&servo);
    assert!(att < 5.0, "body attitude error {att}″");
}

#[test]
fn an_outer_gimbal_stalled_mid_move_latches_both_and_navigation_goes_on() {
    // Issue 15's bad input: one axis stalled while the other turns. The outer gimbal jams
    // half-way through its first half-turn, at 10 °/s. Its controller sees the setpoint run
    // away from the encoder (the tracking check trips before the stall window ends:
    // measured 0.2 s after the jam, `Tracking`) and latches both: the outer axis in its
    // fault, the inner `Safe(Partner)`, in the same tick. The loop goes on with the encoders' angles: no sample is refused and the rows'
    // body attitude stays right (a loop that took the scheduled angles would be off by the
    // remaining 90° of the move).
    use rins_core::turntable::{TableFault, TableMode};
    let outer_move = sixteen()
        .timed_steps()
        .find(|ts| {
            ts.step.gimbal == Gimbal::Outer && matches!(ts.step.segment, Segment::Rotate { .. })
        })
        .unwrap();
    let stall_s = outer_move.start_s + 0.5 * outer_move.profile.cycle_s();
    let extra = format!("\n[[table.outer_faults]]\nkind = \"stall\"\nat_s = {stall_s}");
    let out = dual_scenario(2.0, true, &extra);
    let c = &out.summary.counters;
    println!(
        "stalled at {stall_s:.2} s: {:?}, final {:?}",
        c.table_faults, c.final_table_mode
    );
    let faults: Vec<TableFault> = c.table_faults.iter().map(|(_, f)| *f).collect();
    assert_eq!(faults.len(), 2, "{faults:?}");
    let own = faults[0];
    assert!(
        matches!(own, TableFault::Stall | TableFault::Tracking),
        "{faults:?}"
    );
    assert_eq!(faults[1], TableFault::Partner);
    // Latched together, within a second of the jam (the stall window is a few ticks).
    let (t0, t1) = (c.table_faults[0].0, c.table_faults[1].0);
    assert_eq!(t0, t1);
    assert!(t0 >= stall_s && t0 < stall_s + 1.0, "{t0} vs {stall_s}");
    assert_eq!(c.final_table_mode, Some(TableMode::Safe(own)));
    assert_eq!(c.refused_samples, 0);
    // Both gimbals then hold, so nothing modulates the errors any more: the bias tilts the
    // level by ∇/g ≈ 10″ and the drift, |ε| = 0.0071 °/h, turns the attitude by at most
    // |ε|·t = 51″ in 2 h. Bound their sum, 61″, over every row (measured 21.8″).
    let eps = (0.003f64.powi(2) + 0.004f64.powi(2) + 0.005f64.powi(2)).sqrt();
    // 50 µg over g is 5e-5 rad.
    let bound = eps * 2.0 * 3600.0 + 50e-6 * 180.0 / PI * 3600.0;
    let (_, att) = worst_rows(&out);
    println!("worst body attitude error {att:.2}″ (bound {bound:.1}″)");
    assert!(att < bound, "body attitude error {att}″");
    assert_eq!(out.summary.steps, out.summary.steps_expected);
}
