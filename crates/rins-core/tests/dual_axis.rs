//! Two-axis schedules and their cycle averages (docs/physics.md §6.7, issue 15 §3): the
//! 16-position sequence nulls every constant and rate-driven term, (6.15)–(6.16) agree with
//! a brute-force time average, and bad axes or sequences are refused.

use core::f64::consts::PI;

use rins_core::attitude::rodrigues;
use rins_core::modulation::{DualResiduals, Residuals, SensorErrors};
use rins_core::turntable::dual::{DualSchedule, DualScheduleError, DualStep, Gimbal};
use rins_core::turntable::{Schedule, ScheduleProblem, Segment};
use rins_core::{Mat3, Vec3};

const DEG: f64 = PI / 180.0;
const DEG_PER_H: f64 = DEG / 3600.0;
const UG: f64 = 9.80665e-6;
const Z: [f64; 3] = [0.0, 0.0, 1.0];
const X: [f64; 3] = [1.0, 0.0, 0.0];

fn sixteen() -> DualSchedule {
    DualSchedule::sixteen_position(Z, X, 10.0 * DEG, 5.0 * DEG, 60.0).unwrap()
}

fn errors(m: Mat3) -> SensorErrors {
    SensorErrors {
        drift_s: Vec3::new(0.003, 0.004, 0.005) * DEG_PER_H,
        bias_s: Vec3::new(50.0, 50.0, 50.0) * UG,
        gyro_matrix_s: m,
    }
}

#[test]
fn sixteen_positions_null_drift_and_bias_in_every_direction() {
    let r = DualResiduals::of(&sixteen(), &errors(Mat3::zeros()));
    let e = errors(Mat3::zeros());
    // The bound: below 1e-9 of the input (moves included, quadrature on the ramps).
    assert!(
        r.drift_b.norm() < 1e-9 * e.drift_s.norm(),
        "{:e}",
        r.drift_b.norm()
    );
    assert!(
        r.bias_b.norm() < 1e-9 * e.bias_s.norm(),
        "{:e}",
        r.bias_b.norm()
    );
    assert!(r.c_sb_mean.abs().max() < 1e-12, "{}", r.c_sb_mean);
    // The best single axis, eight-position-reversing about z, keeps ε_z and ∇_z whole: a
    // single axis cannot modulate what lies along it.
    let single = Schedule::eight_position_reversing(Z, 10.0 * DEG, 5.0 * DEG, 60.0).unwrap();
    let s = Residuals::of(&single, &e);
    assert!((s.drift_b.z - e.drift_s.z).abs() < 1e-12 * e.drift_s.z);
    assert!((s.bias_b.z - e.bias_s.z).abs() < 1e-12 * e.bias_s.z);
    assert!(s.drift_b.xy().norm() < 1e-9 * e.drift_s.norm());
}

#[test]
fn sixteen_positions_null_the_rate_driven_terms() {
    // Scale factor 5 ppm on every gyro, and a general misalignment (tens of arcsec).
    let w = 10.0 * DEG;
    let k = Mat3::from_diagonal_element(5e-6);
    let r = DualResiduals::of(&sixteen(), &errors(k));
    assert!(
        r.rate_drift_b.norm() < 1e-9 * 5e-6 * w,
        "{:e}",
        r.rate_drift_b.norm()
    );
    let e = Mat3::new(0.0, 1e-4, -2e-4, 3e-4, 0.0, 1e-4, -1e-4, 2e-4, 0.0);
    let r = DualResiduals::of(&sixteen(), &errors(e));
    assert!(
        r.rate_drift_b.norm() < 1e-9 * 4e-4 * w,
        "{:e}",
        r.rate_drift_b.norm()
    );
    // Continuous rotation about z leaves k·θ̇ along z: what the sequence removes.
    let cont = Schedule::continuous(Z, w, 5.0 * DEG).unwrap();
    let c = Residuals::of(&cont, &errors(k));
    assert!((c.rate_drift_b.z - 5e-6 * w).abs() < 1e-9 * 5e-6 * w);
}

#[test]
fn the_period_is_sixteen_dwells_and_sixteen_half_turns() {
    let (w, a, dwell) = (10.0 * DEG, 5.0 * DEG, 60.0);
    let s = sixteen();
    // A 180° rest-to-rest move that reaches θ̇ lasts Δ/θ̇ + θ̇/a.
    let want = 16.0 * (dwell + PI / w + w / a);
    let r = DualResiduals::of(&s, &errors(Mat3::zeros()));
    assert!(
        (r.period_s - want).abs() < 1e-9 * want,
        "{} vs {want}",
        r.period_s
    );
    assert!((s.cycle_s() - want).abs() < 1e-9 * want);
    // The angles: the first inner half-turn, then the outer one, and back to 0 at the end.
    let move_s = PI / w + w / a;
    let near = |(al, be): (f64, f64), (a0, b0): (f64, f64)| {
        let d = |x: f64| rins_core::turntable::angle::wrap_pi(x).abs();
        assert!(
            d(al - a0) < 1e-9 && d(be - b0) < 1e-9,
            "({al}, {be}) vs ({a0}, {b0})"
        );
        assert!((0.0..2.0 * PI).contains(&al) && (0.0..2.0 * PI).contains(&be));
    };
    near(s.angles_at(move_s + 1.0), (0.0, PI));
    near(s.angles_at(2.0 * move_s + dwell + 1.0), (PI, PI));
    near(s.angles_at(want - 1.0), (0.0, 0.0));
    // Exactly at the end of the first move (the step's own profile's length): the move is
    // done, β = 180°, not the next step's start read as the first step's wrap to 0.
    let (_, first) = s.step_schedules().next().unwrap();
    let end = rins_core::turntable::Profile::new(&first).cycle_s();
    near(s.angles_at(end), (0.0, PI));
    // Half-way through the first move (a symmetric trapezoid): 90°.
    near(s.angles_at(0.5 * move_s), (0.0, 0.5 * PI));
    assert_eq!(
        s.angles_at(want + move_s + 1.0),
        s.angles_at(move_s + 1.0),
        "periodic"
    );
}

/// A sequence that closes but does not balance: inner +90°, outer +90°, back, with unequal
/// dwells, about tilted axes. (6.15)–(6.16) against the midpoint rule over `angles_at`, the
/// rates by central differences.
#[test]
fn the_closed_forms_match_a_brute_force_average() {
    let (w, a) = (10.0 * DEG, 5.0 * DEG);
    let rot = |gimbal, deg: f64| DualStep {
        gimbal,
        segment: Segment::Rotate {
            angle_rad: deg * DEG,
            rate_rad_per_s: w,
            accel_rad_per_s2: a,
        },
    };
    let dwell = |t| DualStep {
        gimbal: Gimbal::Inner,
        segment: Segment::Dwell { time_s: t },
    };
    let inner = Vec3::new(0.0, 0.6, 0.8);
    let outer = Vec3::new(1.0, 0.0, 0.0);
    let s = DualSchedule::new(
        inner.into(),
        outer.into(),
        &[
            rot(Gimbal::Inner, 90.0),
            dwell(40.0),
            rot(Gimbal::Outer, 90.0),
            dwell(10.0),
            rot(Gimbal::Inner, -90.0),
            dwell(25.0),
            rot(Gimbal::Outer, -90.0),
            dwell(5.0),
        ],
    )
    .unwrap();
    let m = Mat3::new(5e-6, 1e-5, -2e-5, 3e-5, -4e-6, 1e-5, -1e-5, 2e-5, 7e-6);
    let r = DualResiduals::of(&s, &errors(m));
    let t_cycle = s.cycle_s();
    let n = 400_000;
    let h = t_cycle / f64::from(n);
    let (mut c, mut rate) = (Mat3::zeros(), Vec3::zeros());
    let d = 1e-4;
    for k in 0..n {
        let t = (f64::from(k) + 0.5) * h;
        let (al, be) = s.angles_at(t);
        let c_sb = rodrigues(&outer, al) * rodrigues(&inner, be);
        c += c_sb * h;
        let (a1, b1) = s.angles_at(t + d);
        let (a0, b0) = s.angles_at(t - d);
        let unwrap = |x: f64| rins_core::turntable::angle::wrap_pi(x);
        let (ad, bd) = (unwrap(a1 - a0) / (2.0 * d), unwrap(b1 - b0) / (2.0 * d));
        let w_s = inner * bd + rodrigues(&inner, be).transpose() * outer * ad;
        rate += c_sb * (m * w_s) * h;
    }
    c /= t_cycle;
    rate /= t_cycle;
    // Midpoint rule on a piecewise-smooth integrand with 400 000 steps: the kinks at the
    // piece joins leave O(h²·a) ≈ 1e-8; the means themselves are O(0.1).
    assert!(c.abs().max() > 0.05, "not trivially zero: {c}");
    assert!(
        (r.c_sb_mean - c).abs().max() < 1e-6,
        "{}\nvs\n{c}",
        r.c_sb_mean
    );
    // The rate term is O(|M|·θ̇·(move time)/T) ≈ 1e-6 rad/s; central differences of the
    // angles are exact on the cruises and off by O(a·d) only across the joins.
    assert!(rate.norm() > 1e-8, "{rate}");
    assert!(
        (r.rate_drift_b - rate).norm() < 1e-4 * rate.norm(),
        "{}\nvs\n{rate}",
        r.rate_drift_b
    );
}

#[test]
fn bad_axes_and_sequences_are_refused() {
    let (w, a) = (10.0 * DEG, 5.0 * DEG);
    let mk = |i: [f64; 3], o: [f64; 3]| DualSchedule::sixteen_position(i, o, w, a, 60.0);
    assert_eq!(mk(X, X).unwrap_err(), DualScheduleError::ParallelAxes);
    assert_eq!(
        mk(X, [-1.0, 0.0, 0.0]).unwrap_err(),
        DualScheduleError::ParallelAxes
    );
    let half_deg = [0.0, (0.5 * DEG).sin(), (0.5 * DEG).cos()];
    assert_eq!(
        mk(Z, half_deg).unwrap_err(),
        DualScheduleError::ParallelAxes
    );
    assert!(
        mk(Z, [0.0, (2.0 * DEG).sin(), (2.0 * DEG).cos()]).is_ok(),
        "2° apart: two axes"
    );
    assert!(matches!(
        mk([0.0, 0.0, 2.0], X),
        Err(DualScheduleError::Axis {
            gimbal: Gimbal::Inner,
            problem: ScheduleProblem::NotUnit
        })
    ));
    assert!(matches!(
        mk(Z, [f64::NAN, 0.0, 1.0]),
        Err(DualScheduleError::Axis {
            gimbal: Gimbal::Outer,
            problem: ScheduleProblem::NonFinite
        })
    ));
    let rot = |gimbal, deg: f64| DualStep {
        gimbal,
        segment: Segment::Rotate {
            angle_rad: deg * DEG,
            rate_rad_per_s: w,
            accel_rad_per_s2: a,
        },
    };
    // Moves that do not close: the inner gimbal ends 90° from its start.
    let open = DualSchedule::new(
        Z,
        X,
        &[rot(Gimbal::Inner, 180.0), rot(Gimbal::Inner, -90.0)],
    );
    assert_eq!(
        open.unwrap_err(),
        DualScheduleError::NotClosed(Gimbal::Inner)
    );
    let open = DualSchedule::new(Z, X, &[rot(Gimbal::Outer, 90.0)]);
    assert_eq!(
        open.unwrap_err(),
        DualScheduleError::NotClosed(Gimbal::Outer)
    );
    // A whole turn closes.
    assert!(DualSchedule::new(Z, X, &[rot(Gimbal::Outer, 360.0)]).is_ok());
    assert_eq!(
        DualSchedule::new(Z, X, &[]).unwrap_err(),
        DualScheduleError::Steps(ScheduleProblem::Empty)
    );
    let zero = DualStep {
        gimbal: Gimbal::Inner,
        segment: Segment::Dwell { time_s: 0.0 },
    };
    assert_eq!(
        DualSchedule::new(Z, X, &[zero]).unwrap_err(),
        DualScheduleError::ZeroCycle
    );
    let spin = DualStep {
        gimbal: Gimbal::Inner,
        segment: Segment::Continuous {
            rate_rad_per_s: w,
            accel_rad_per_s2: a,
        },
    };
    assert!(matches!(
        DualSchedule::new(Z, X, &[spin]),
        Err(DualScheduleError::Step(e)) if e.segment == Some(0)
    ));
    let bad_rate = DualStep {
        gimbal: Gimbal::Outer,
        segment: Segment::Rotate {
            angle_rad: PI,
            rate_rad_per_s: -1.0,
            accel_rad_per_s2: a,
        },
    };
    assert!(matches!(
        DualSchedule::new(Z, X, &[rot(Gimbal::Inner, 360.0), bad_rate]),
        Err(DualScheduleError::Step(e)) if e.segment == Some(1)
    ));
    assert!(matches!(
        DualSchedule::new(Z, X, &[zero; 49]),
        Err(DualScheduleError::Steps(ScheduleProblem::OverCapacity))
    ));
}

/// Axes 60° apart: the 16-position sequence leaves `⟨C_s^b⟩ = (U_o·U_i)·U_o U_iᵀ` (each of
/// the four attitudes held equally: `Σ R_o R_i = (2U_oU_oᵀ)(2U_iU_iᵀ)` over α, β ∈ {0, π}),
/// and still no rate-driven term. (So 2° apart, which is accepted, leaves nearly all of an
/// error along the axes; below 1° the schedule is refused.)
#[test]
fn sixteen_positions_about_axes_not_perpendicular_leave_the_projection() {
    let (w, a) = (10.0 * DEG, 5.0 * DEG);
    let inner = Vec3::new(0.0, 0.0, 1.0);
    let outer = Vec3::new((60.0 * DEG).sin(), 0.0, (60.0 * DEG).cos());
    let s = DualSchedule::sixteen_position(inner.into(), outer.into(), w, a, 60.0).unwrap();
    let m = Mat3::new(5e-6, 1e-4, -2e-4, 3e-4, 5e-6, 1e-4, -1e-4, 2e-4, 5e-6);
    let r = DualResiduals::of(&s, &errors(m));
    let want = outer * inner.transpose() * outer.dot(&inner);
    assert!(
        (r.c_sb_mean - want).abs().max() < 1e-12,
        "{}\nvs\n{want}",
        r.c_sb_mean
    );
    assert!(want.abs().max() > 0.4, "not trivially zero");
    assert!(
        r.rate_drift_b.norm() < 1e-9 * 4e-4 * w,
        "{:e}",
        r.rate_drift_b.norm()
    );
}
