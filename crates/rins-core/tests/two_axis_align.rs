//! Alignment and the filter on a two-axis table (docs/physics.md §9.6, (6.14)): the static
//! aligner's turn into b is exact while either gimbal turns, drift and bias give §9's closed
//! form through the span-averaged `C_s^b`, the inertial aligner takes both end angles, every
//! wrong input is typed and changes nothing, and the navigator on two swinging gimbals
//! estimates every component of the drift and the bias, the one along the inner axis that a
//! single axis leaves at its prior included.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::align::{AlignError, AlignField, InertialAlign, StaticAlign};
use rins_core::earth::WGS84_OMEGA_IE_RAD_PER_S;
use rins_core::navigator::{Base, Mode, Navigator, NavigatorConfig, NavigatorError};
use rins_core::{Mat3, Vec3};
use synth::{misalignment, Truth, DEG, DEG_PER_H, UG};

mod synth;

const LAT: f64 = 39.95 * DEG;
const ARCSEC: f64 = DEG / 3600.0;
const ARCMIN: f64 = DEG / 60.0;

/// Inner axis z (in the outer gimbal's frame), outer axis 60° from it in the x–z plane of b:
/// not perpendicular, so the gimbal-rate terms do not separate by symmetry.
fn outer_axis() -> Vec3 {
    Vec3::new(60f64.to_radians().sin(), 0.0, 60f64.to_radians().cos())
}

/// A static body on a two-axis table at β0 = 0.7 rad, α0 = 1.9 rad, the gimbals at
/// the given constant rates (rad/s).
fn two_axis(inner_rate: f64, outer_rate: f64) -> Truth {
    Truth {
        table0_rad: 0.7,
        table_rate_rad_per_s: inner_rate,
        outer_axis_b: Some(outer_axis()),
        outer0_rad: 1.9,
        outer_rate_rad_per_s: outer_rate,
        ..Truth::static_at(LAT, [1.0, -2.0, 37.0])
    }
}

fn static_aligner(t: &Truth) -> StaticAlign {
    StaticAlign::new(t.lat_rad, t.height_m, &t.axis_b)
        .unwrap()
        .with_outer_axis(&t.outer_axis_b.unwrap())
        .unwrap()
}

/// `seconds` of `t` through a fresh two-axis static aligner.
fn align(t: &Truth, seconds: f64) -> (StaticAlign, Result<Mat3, AlignError>) {
    let mut a = static_aligner(t);
    let n = (seconds / t.dt_s).round() as u64;
    let mut start = [t.table_angle(0.0), t.outer_angle(0.0)];
    for k in 0..n {
        let (s, inner, outer) = t.sample_dual(k);
        a.add_dual(&s, start, [inner, outer]).unwrap();
        start = [inner, outer];
    }
    let r = a.solve();
    (a, r)
}

#[test]
fn perfect_sensors_give_the_truth_while_either_gimbal_turns() {
    let r = 10.0 * DEG;
    for (name, inner, outer) in [
        ("at rest", 0.0, 0.0),
        ("inner at 10 °/s", r, 0.0),
        ("outer at 10 °/s", 0.0, r),
        ("outer at −10 °/s", 0.0, -r),
    ] {
        let t = two_axis(inner, outer);
        let (a, c) = align(&t, 120.0);
        let phi = misalignment(&c.unwrap(), &t.c_bn(0.0));
        println!(
            "{name}: |φ| = {:.2e} rad, rate RMS {:.2e} rad/s",
            phi.norm(),
            a.rate_rms_rad_per_s()
        );
        // 1e-9 rad, as for one axis (align_static.rs): at constant gimbal rates (9.11) is
        // exact but for its quadrature (2e-18 relative); what is left is the rounding of
        // 12 000 sums and of removing a 1.7e-3 rad gimbal turn from each Δθ (1e-16 rad per
        // sample against the Earth's 7e-7 rad).
        assert!(phi.norm() < 1e-9, "{name}: φ = {phi:?}");
        // The gimbals' turn is removed: the mean body rate is the Earth's (a turn left in,
        // constant in b at a constant gimbal rate, would add 0.17 rad/s to it; the RMS would
        // not show it), and the per-sample rate scatters about it only by rounding.
        let (_, w_b) = a.means_b();
        let w_true = t.c_bn(0.0).transpose() * t.omega_ie_n();
        assert!(
            (w_b - w_true).norm() < 1e-12,
            "{name}: {w_b:?} vs {w_true:?}"
        );
        assert!(a.rate_rms_rad_per_s() < 1e-9, "{name}");
    }
}

#[test]
fn both_gimbals_turning_at_once_are_taken_out_exactly() {
    // Both gimbals turn in every sample: the s frame's turn over a sample is not about one
    // fixed axis, and removing the rotation vector of C_s^b(A)ᵀC_s^b(E) instead of ∫ω_bs^s dt
    // (tried once) leaves 75″ of heading, the commutator a_i·a_o/2 ≈ 1.5e-6 rad per sample
    // being twice the Earth's rate per sample. (9.11) integrates ω_bs^s itself: the same
    // 1e-9 rad as one gimbal.
    let t = two_axis(10.0 * DEG, -7.0 * DEG);
    let (a, c) = align(&t, 120.0);
    let phi = misalignment(&c.unwrap(), &t.c_bn(0.0));
    println!(
        "both turning: |φ| = {:.2e} rad, rate RMS {:.2e} rad/s",
        phi.norm(),
        a.rate_rms_rad_per_s()
    );
    assert!(phi.norm() < 1e-9, "{phi:?}");
    assert!(a.rate_rms_rad_per_s() < 1e-9);
}

#[test]
fn drift_and_bias_give_the_closed_form_through_the_mean_table_attitude() {
    let eps_s = Vec3::new(0.004, -0.006, 0.005) * DEG_PER_H;
    let bias_s = Vec3::new(40.0, -60.0, 50.0) * UG;
    let span = 120.0;
    let r = 10.0 * DEG;
    for (name, inner, outer) in [
        ("at rest", 0.0, 0.0),
        ("inner at 10 °/s", r, 0.0),
        ("outer at 10 °/s", 0.0, r),
    ] {
        let t = Truth {
            drift_s: eps_s,
            bias_s,
            ..two_axis(inner, outer)
        };
        let (_, c) = align(&t, span);
        let phi = misalignment(&c.unwrap(), &t.c_bn(0.0));
        // One gimbal turns at a time: the mean of R(U_o, α)·R(U_i, β) is the turning one's
        // mean times the other's fixed rotation.
        let m = synth::mean_rotation(&outer_axis(), 1.9, outer, span)
            * synth::mean_rotation(&t.axis_b, 0.7, inner, span);
        let want = t.coarse_closed_form(&(m * eps_s), &(m * bias_s));
        println!(
            "{name}: φ = {:?} ″, closed form {:?} ″",
            phi / ARCSEC,
            want / ARCSEC
        );
        // 1 % + 1e-8 rad, as for one axis: the closed forms are first order (products of
        // two error angles ≤ 5e-4 rad are 0.05 %), plus the perfect case's floor.
        for i in 0..3 {
            let tol = 0.01 * want[i].abs() + 1e-8;
            assert!(
                (phi[i] - want[i]).abs() < tol,
                "{name} axis {i}: {phi:?} vs {want:?}"
            );
        }
        // Not a comparison of zeros: the heading term ε_E/(ω cosL) is arcminutes.
        assert!(want.z.abs() > 10.0 * ARCSEC, "{name}: {want:?}");
    }
}

#[test]
fn the_inertial_aligner_takes_both_end_angles() {
    // A static body (the inertial-frame method works on one too) while the outer gimbal
    // turns; the solution is at the last sample, through C_s^b at both end angles.
    let t = two_axis(0.0, 10.0 * DEG);
    let span = 120.0;
    let mut a = InertialAlign::new(t.lat_rad, t.height_m, &t.axis_b, 0.5 * span)
        .unwrap()
        .with_outer_axis(&outer_axis())
        .unwrap();
    let n = (span / t.dt_s).round() as u64;
    let mut start = [t.table_angle(0.0), t.outer_angle(0.0)];
    for k in 0..n {
        let (s, inner, outer) = t.sample_dual(k);
        a.add_dual(&s, start, [inner, outer]).unwrap();
        start = [inner, outer];
    }
    let phi = misalignment(&a.solve().unwrap(), &t.c_bn(span));
    println!("inertial, outer at 10 °/s: φ = {:?} ″", phi / ARCSEC);
    // 1e-7 rad, align_inertial.rs's bound for perfect data (the one-sample coning and
    // sculling of the integration, the heading's amplification of rounding).
    assert!(phi.norm() < 1e-7, "{phi:?}");
    // With the inner angle alone at the end the body attitude is off by the outer turn.
    let mut single_end = a.clone();
    let (s, inner, _) = t.sample_dual(n);
    single_end.add_dual(&s, start, [inner, 0.0]).unwrap();
    let wrong = misalignment(&single_end.solve().unwrap(), &t.c_bn(span));
    assert!(wrong.norm() > 0.1, "{wrong:?}");
}

#[test]
fn wrong_inputs_are_typed_and_change_nothing() {
    let t = two_axis(0.0, 10.0 * DEG);
    let (s, inner, outer) = t.sample_dual(0);
    let (lat, h, z) = (t.lat_rad, t.height_m, t.axis_b);
    let out = |e| AlignError::OutOfRange { field: e };
    // The outer axis: not unit, not finite, parallel to the inner one within 1e-3 rad.
    let with = |o: Vec3| StaticAlign::new(lat, h, &z).unwrap().with_outer_axis(&o);
    assert_eq!(
        with(Vec3::new(1.0, 0.1, 0.0)).unwrap_err(),
        out(AlignField::OuterAxis)
    );
    assert_eq!(
        with(Vec3::new(f64::NAN, 0.0, 1.0)).unwrap_err(),
        AlignError::NonFinite {
            field: AlignField::OuterAxis
        }
    );
    let near = Vec3::new(0.9e-3, 0.0, 1.0).normalize();
    assert_eq!(with(near).unwrap_err(), out(AlignField::OuterAxis));
    // |U_o × U_i| = 1e-3 exactly (z × (1e-3, 0, c) = (0, 1e-3, 0), unit to the last bit):
    // "at least 1e-3 rad" includes the limit.
    let at_limit = Vec3::new(1e-3, 0.0, (1.0f64 - 1e-6).sqrt());
    assert_eq!(z.cross(&at_limit).norm(), 1e-3);
    assert!(with(at_limit).is_ok());
    // The outer axis is given before any sample, never to an aligner that holds one.
    let mut used = StaticAlign::new(lat, h, &z).unwrap();
    used.add(&s, 0.7, 0.7).unwrap();
    assert_eq!(
        used.with_outer_axis(&outer_axis()).unwrap_err(),
        out(AlignField::OuterAxis)
    );
    let mut used = InertialAlign::new(lat, h, &z, 60.0).unwrap();
    used.add(&s, 0.7, 0.7).unwrap();
    assert_eq!(
        used.with_outer_axis(&outer_axis()).unwrap_err(),
        out(AlignField::OuterAxis)
    );
    let ia = |o: Vec3| {
        InertialAlign::new(lat, h, &z, 60.0)
            .unwrap()
            .with_outer_axis(&o)
    };
    assert_eq!(ia(near).unwrap_err(), out(AlignField::OuterAxis));
    // The number of angles against the gimbals; a non-finite outer angle.
    let mut two = static_aligner(&t);
    let before = two.clone();
    let axes = |configured, fed| AlignError::TableAxes { configured, fed };
    assert_eq!(two.add(&s, 0.7, inner), Err(axes(2, 1)));
    let nan = AlignError::NonFinite {
        field: AlignField::OuterAngle,
    };
    assert_eq!(two.add_dual(&s, [0.7, f64::NAN], [inner, outer]), Err(nan));
    assert_eq!(
        two.add_dual(&s, [0.7, 1.9], [inner, f64::INFINITY]),
        Err(nan)
    );
    // A bad inner angle is named first, as by the loop.
    assert_eq!(
        two.add_dual(&s, [f64::NAN, f64::NAN], [inner, outer]),
        Err(AlignError::NonFinite {
            field: AlignField::TableAngle
        })
    );
    // Both gimbals turning by more than MAX_TURN_PER_SAMPLE_RAD together in one sample.
    let far = rins_core::align::MAX_TURN_PER_SAMPLE_RAD;
    assert_eq!(
        two.add_dual(&s, [0.7, 1.9], [0.7 + 0.5 * far, 1.9 - 0.51 * far]),
        Err(AlignError::OutOfRange {
            field: AlignField::OuterAngle
        })
    );
    // Exactly at the limit is taken (|a| + |b| = 0.5 rad to the bit).
    assert!(two
        .clone()
        .add_dual(&s, [0.0, 0.0], [0.5 * far, -0.5 * far])
        .is_ok());
    assert_eq!(two, before);
    let mut one = StaticAlign::new(lat, h, &z).unwrap();
    let one_before = one.clone();
    assert_eq!(
        one.add_dual(&s, [0.7, 1.9], [inner, outer]),
        Err(axes(1, 2))
    );
    assert_eq!(one, one_before);
    let mut ia2 = ia(outer_axis()).unwrap();
    let ia2_before = ia2.clone();
    assert_eq!(ia2.add(&s, 0.7, inner), Err(axes(2, 1)));
    assert_eq!(ia2.add_dual(&s, [0.7, 1.9], [inner, f64::NAN]), Err(nan));
    assert_eq!(ia2, ia2_before);
    let mut ia1 = InertialAlign::new(lat, h, &z, 60.0).unwrap();
    let ia1_before = ia1.clone();
    assert_eq!(
        ia1.add_dual(&s, [0.7, 1.9], [inner, outer]),
        Err(axes(1, 2))
    );
    assert_eq!(ia1, ia1_before);
    // The same samples, well formed, are taken.
    assert!(two.add_dual(&s, [0.7, 1.9], [inner, outer]).is_ok());
    assert_eq!(two.samples(), 1);
}

/// Feeds `t` to a navigator until it leaves fine alignment; φ (rad, n) of the loop's
/// `C_s^n` then, and the navigator.
fn navigate(t: &Truth, cfg: NavigatorConfig) -> (Vec3, Navigator) {
    let mut nav = Navigator::new(cfg).unwrap();
    let mut k = 0u64;
    loop {
        let (s, inner, outer) = t.sample_dual(k);
        k += 1;
        let step = match t.outer_axis_b {
            Some(_) => nav.feed_dual(&s, inner, outer).unwrap(),
            None => nav.feed(&s, inner).unwrap(),
        };
        if step.transition && step.mode == Mode::Navigate {
            break;
        }
        assert!(k < 10_000_000, "never reached Navigate");
    }
    let time = nav.ins().time_s();
    let c_sn = rins_core::attitude::dcm_from_quat(&nav.ins().nav().quat());
    (misalignment(&c_sn, &t.c_sn(time)), nav)
}

/// Both gimbals swing ±180° (inner period 120 s, outer 170 s): each reverses, and at every
/// instant both may turn.
fn swinging() -> Truth {
    Truth {
        table0_rad: 0.0,
        table_osc_amp_rad: 180.0 * DEG,
        table_osc_period_s: 120.0,
        outer_axis_b: Some(Vec3::x()),
        outer0_rad: 0.0,
        outer_osc_amp_rad: 180.0 * DEG,
        outer_osc_period_s: 170.0,
        ..Truth::static_at(LAT, [0.0, 0.0, 0.0])
    }
}

#[test]
fn the_navigator_aligns_on_two_axes_from_an_identity_guess() {
    let t = Truth {
        pitch: synth::Angle::fixed(1.0 * DEG),
        roll: synth::Angle::fixed(-2.0 * DEG),
        yaw: synth::Angle::fixed(37.0 * DEG),
        ..swinging()
    };
    let (phi, nav) = navigate(&t, t.navigator_config(120.0, 600.0));
    let r = nav.report();
    let coarse = misalignment(&nav.coarse_attitude_b().unwrap(), &t.c_bn(0.0));
    println!(
        "perfect, two axes swinging: coarse φ = {:?} ″, at the end of fine alignment {:?} ″",
        coarse / ARCSEC,
        phi / ARCSEC
    );
    assert_eq!(r.mode, Mode::Navigate);
    // The coarse solution through the navigator's angle plumbing equals the static aligner
    // fed the truth's own angles over the same samples (its first left out, 1 … 11 999 to the
    // update at 120 s) to rounding: a start or end angle off by one sample would move it by
    // 1.6e-3 rad.
    let direct = |t: &Truth| {
        let mut a = static_aligner(t);
        let mut start = [t.table_angle(0.0), t.outer_angle(0.0)];
        for k in 0..12_000 {
            let (s, inner, outer) = t.sample_dual(k);
            if k > 0 {
                a.add_dual(&s, start, [inner, outer]).unwrap();
            }
            start = [inner, outer];
        }
        misalignment(&a.solve().unwrap(), &t.c_bn(0.0))
    };
    assert!((coarse - direct(&t)).norm() < 1e-12, "{coarse:?}");
    // What it leaves is physics: (9.11) takes each gimbal's rate as constant within a
    // sample, and this swing changes it by up to 1e-3 of itself per sample (θ̇ ≤ 9.4 °/s,
    // θ̈ ≤ 0.49 rad/s²). Measured 2.1″ of heading (1.0e-5 rad); bound 2e-5 rad. The same
    // swing 10× slower leaves 0.0017″ (8e-9 rad; the term falls as the period cubed): bound
    // 1e-7 rad.
    assert!(coarse.norm() < 2e-5, "{coarse:?}");
    let slow = Truth {
        table_osc_period_s: 10.0 * t.table_osc_period_s,
        outer_osc_period_s: 10.0 * t.outer_osc_period_s,
        ..t
    };
    assert!(direct(&slow).norm() < 1e-7, "{:?}", direct(&slow));
    // 1e-7 rad, navigator.rs's bound for perfect data on one axis: the zero-velocity updates
    // correct what the coarse solution left.
    assert!(phi.norm() < 1e-7, "{phi:?}");
    // The reported body attitude uses both encoder angles (compared entry by entry: the
    // misalignment of a zero matrix would read as 0).
    let c_bn = nav.c_bn();
    let off = (c_bn - t.c_bn(nav.ins().time_s())).abs().max();
    assert!(off < 1e-7, "{c_bn}");
    assert_eq!(r.counters.zero_velocity_rejected, 0);
    // Fed one angle, the two-axis navigator refuses the sample (the loop's TableAxes).
    let mut nav = nav;
    let (s, inner, _) = t.sample_dual(0);
    assert!(matches!(
        nav.feed(&s, inner),
        Err(NavigatorError::Ins(rins_core::ins::InsError::TableAxes {
            configured: 2,
            fed: 1
        }))
    ));
}

/// navigator.rs's quiet IMU: Q 20× below the default, zero-velocity σ 0.1 mm/s, so the
/// 0.005 °/h drifts are resolvable within the test's half hour.
fn quiet(cfg: &mut NavigatorConfig) {
    for x in cfg.filter.arw_rad_per_sqrt_s.iter_mut() {
        *x /= 20.0;
    }
    for x in cfg.filter.vrw_m_per_s_per_sqrt_s.iter_mut() {
        *x /= 20.0;
    }
    cfg.base = Base::Static {
        zero_velocity_sigma_m_per_s: 1e-4,
    };
}

#[test]
fn two_axes_make_every_drift_and_bias_component_observable() {
    let with_errors = |t: Truth| Truth {
        drift_s: Vec3::new(0.003, 0.004, 0.005) * DEG_PER_H,
        bias_s: Vec3::repeat(50.0 * UG),
        ..t
    };
    let two = with_errors(swinging());
    // The control: the inner gimbal alone, the same swing (navigator.rs's reversing case).
    let one = Truth {
        outer_axis_b: None,
        ..two
    };
    let prior = 0.005 * DEG_PER_H;
    let mut results = Vec::new();
    for (name, t) in [("two axes", two), ("inner axis only", one)] {
        let mut cfg = t.navigator_config(120.0, 1800.0);
        quiet(&mut cfg);
        let (phi, nav) = navigate(&t, cfg);
        let r = nav.report();
        let d = Vec3::from(r.drift_s_rad_per_s);
        let b = Vec3::from(r.bias_s_m_per_s2);
        let sd = Vec3::from(r.sigma_drift_s_rad_per_s.unwrap());
        println!(
            "{name}: φ = ({:.3}″, {:.3}″, {:.4}′); ε̂ {:?} °/h (σ {:?}); ∇̂ {:?} µg",
            phi.x / ARCSEC,
            phi.y / ARCSEC,
            phi.z / ARCMIN,
            d / DEG_PER_H,
            sd / DEG_PER_H,
            b / UG
        );
        results.push((phi, d, b, sd, t));
    }
    let (phi2, d2, b2, sd2, t2) = results[0];
    let (_, d1, b1, sd1, _) = results[1];
    // Two axes: every component of ε and ∇ within 20 % (navigator.rs's bound for the
    // components a single reversing axis separates), and the heading 10× below the
    // unobservable limit ε_E/(ω cosL) of a table at rest.
    let limit = t2.drift_s.x / (WGS84_OMEGA_IE_RAD_PER_S * LAT.cos());
    assert!(phi2.z.abs() < 0.1 * limit.abs(), "{phi2:?}");
    for i in 0..3 {
        assert!((d2[i] / t2.drift_s[i] - 1.0).abs() < 0.2, "ε̂[{i}] {d2:?}");
        assert!((b2[i] / t2.bias_s[i] - 1.0).abs() < 0.2, "∇̂[{i}] {b2:?}");
    }
    // Along the inner axis (vertical here) one axis never moves the drift or the bias. The
    // vertical drift then shows only through the heading it builds, which tilts the level at
    // ω_ie·cosL·φ_U: weakly observable in half an hour (σ measured at 0.72 of the prior). The
    // vertical bias is the vertical channel's, which a held height absorbs: not estimated
    // at all (measured 0.00 µg). Two axes turn both into the horizontal: σ_εz measured at
    // 0.11 of the prior, ∇̂z at 50.00 µg.
    assert!(sd2.z < 0.2 * prior, "two axes σ_εz {}", sd2.z / DEG_PER_H);
    assert!(sd1.z > 0.5 * prior, "one axis σ_εz {}", sd1.z / DEG_PER_H);
    assert!(
        (d1.z - t2.drift_s.z).abs() > 0.2 * t2.drift_s.z,
        "one axis ε̂z {d1:?}"
    );
    assert!(b1.z.abs() < 0.2 * t2.bias_s.z, "one axis ∇̂z {b1:?}");
}

#[test]
fn a_moored_base_aligns_on_two_axes_through_the_inertial_frame() {
    // The navigator's inertial-frame coarse alignment (first vector at half the coarse
    // span) on two axes, the outer gimbal turning at 10 °/s and the inner at −7 °/s, a
    // static body (the method needs no sway). Its coarse solution: 1e-7 rad, the inertial
    // aligner's own bound for perfect data (align_inertial.rs; measured below). Known-
    // position updates then hold it.
    let t = Truth {
        pitch: synth::Angle::fixed(1.0 * DEG),
        roll: synth::Angle::fixed(-2.0 * DEG),
        yaw: synth::Angle::fixed(37.0 * DEG),
        ..two_axis(-7.0 * DEG, 10.0 * DEG)
    };
    let mut cfg = t.navigator_config(120.0, 300.0);
    cfg.base = Base::Moored {
        position_sigma_m: 1.0,
    };
    let (phi, nav) = navigate(&t, cfg);
    let coarse = misalignment(&nav.coarse_attitude_b().unwrap(), &t.c_bn(0.0));
    println!(
        "moored, two axes: coarse φ = {:?} ″, at the end of fine alignment {:?} ″",
        coarse / ARCSEC,
        phi / ARCSEC
    );
    assert!(coarse.norm() < 1e-7, "{coarse:?}");
    assert_eq!(nav.counters().coarse_refused, 0);
    assert_eq!(nav.mode(), Mode::Navigate);
}
