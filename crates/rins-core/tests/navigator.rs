//! The alignment mode machine (docs/physics.md §9, §10) on exact synthetic data: from an
//! identity attitude guess it aligns a static body; with drift and bias and the table at
//! rest it ends at §9's unobservable limit (and its P says so); with the table turning it
//! beats the limit and estimates the drift and bias perpendicular to the axis.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::earth::WGS84_OMEGA_IE_RAD_PER_S;
use rins_core::filter::Update;
use rins_core::ins::ConfigProblem;
use rins_core::navigator::{
    Base, Mode, Navigator, NavigatorConfig, NavigatorConfigError, NavigatorError, NavigatorField,
};
use rins_core::Vec3;
use synth::{misalignment, Angle, Truth, DEG, DEG_PER_H, UG};

// The truth synthesis shared by these tests (tests/synth/mod.rs).
mod synth;

const LAT: f64 = 39.9461 * DEG;
const ARCMIN: f64 = DEG / 60.0;
const ARCSEC: f64 = DEG / 3600.0;

fn config(t: &Truth, coarse_s: f64, fine_s: f64) -> NavigatorConfig {
    t.navigator_config(coarse_s, fine_s)
}

struct End {
    /// φ (rad, n) of the loop at the end of fine alignment.
    phi: Vec3,
    nav: Navigator,
    fine_end_s: f64,
}

/// Feeds `t` until the navigator leaves fine alignment; returns the error at that instant.
fn align(t: &Truth, cfg: NavigatorConfig) -> End {
    let mut nav = Navigator::new(cfg).unwrap();
    let mut k = 0u64;
    loop {
        let (s, angle) = t.sample(k);
        k += 1;
        let step = nav.feed(&s, angle).unwrap();
        if step.transition && step.mode == Mode::Navigate {
            break;
        }
        assert!(k < 10_000_000, "never reached Navigate");
    }
    let time = nav.ins().time_s();
    let c_sn = rins_core::attitude::dcm_from_quat(&nav.ins().nav().quat());
    End {
        phi: misalignment(&c_sn, &t.c_sn(time)),
        nav,
        fine_end_s: time,
    }
}

#[test]
fn perfect_data_aligns_from_an_identity_guess() {
    let t = Truth::static_at(LAT, [1.0, -2.0, 37.0]);
    let end = align(&t, config(&t, 120.0, 900.0));
    let r = end.nav.report();
    println!("perfect: φ = {:?}″, report {r:?}", end.phi / ARCSEC);
    assert_eq!(r.mode, Mode::Navigate);
    // 1020 s ± one filter step.
    assert!((end.fine_end_s - 1020.0).abs() < 0.6, "{}", end.fine_end_s);
    // 1e-7 rad (0.02″): the coarse solution is exact to 1e-13 rad and the filter sees
    // nothing but the loop's algorithmic floor (≈ 1e-9 m/s of velocity over 15 min).
    assert!(end.phi.norm() < 1e-7, "{:?}", end.phi);
    // Nothing to estimate: drift below 1e-4 of 0.005 °/h, bias below 1e-3 µg.
    let d = Vec3::from(r.drift_s_rad_per_s).norm();
    let b = Vec3::from(r.bias_s_m_per_s2).norm();
    assert!(d < 1e-4 * 0.005 * DEG_PER_H && b < 1e-3 * UG, "{d} {b}");
    assert!(r.counters.zero_velocity_accepted > 1700 && r.counters.zero_velocity_rejected == 0);
}

fn errors() -> Truth {
    Truth {
        drift_s: Vec3::repeat(0.005 * DEG_PER_H),
        bias_s: Vec3::repeat(50.0 * UG),
        ..Truth::static_at(LAT, [0.0, 0.0, 0.0])
    }
}

#[test]
fn table_at_rest_ends_at_the_unobservable_limit_and_says_so() {
    let t = errors();
    let cfg = config(&t, 120.0, 900.0);
    let end = align(&t, cfg);
    let r = end.nav.report();
    let g = t.gravity();
    // §9 closed forms (yaw 0, level: n = b = s): φ_E = −∇_N/g, φ_N = ∇_E/g,
    // φ_U = φ_N tanL − ε_E/(ω_ie cosL) = 0.144′ − 1.491′ = −1.35′.
    let want = Vec3::new(
        -t.bias_s.y / g,
        t.bias_s.x / g,
        t.bias_s.x / g * LAT.tan() - t.drift_s.x / (WGS84_OMEGA_IE_RAD_PER_S * LAT.cos()),
    );
    println!(
        "at rest: φ = ({:.2}″, {:.2}″, {:.4}′), closed form ({:.2}″, {:.2}″, {:.4}′)",
        end.phi.x / ARCSEC,
        end.phi.y / ARCSEC,
        end.phi.z / ARCMIN,
        want.x / ARCSEC,
        want.y / ARCSEC,
        want.z / ARCMIN
    );
    assert!(
        (want.z / ARCMIN + 1.35).abs() < 0.01,
        "closed form {}",
        want.z / ARCMIN
    );
    // 15 %: the brief's bound. The fine filter cannot move the unobservable combinations,
    // so the coarse solution's errors (which are exactly these closed forms) persist; what
    // moves is the observable part (ε_N, ε_U drive φ_N and φ_U, which the filter tracks).
    for i in 0..3 {
        assert!(
            (end.phi[i] / want[i] - 1.0).abs() < 0.15,
            "axis {i}: {:?} vs {want:?}",
            end.phi
        );
    }
    // Honest P. The unobservable heading error is ε_E/(ω cosL) − φ_N tanL, so P cannot get
    // below the priors' floor σ_floor = √((σ_ε/(ω cosL))² + (tanL·σ_∇/g)²) (1.50′ for the
    // default priors 0.005 °/h and 50 µg). Assert (a) σ_heading in [0.95, 1.5]× that floor
    // (it approaches it from above — gyrocompassing from the 1° prior with the default ARW
    // is not finished after 900 s — and must not collapse below it; 0.95 allows for the
    // ω_en and δL couplings the formula leaves out) and (b) σ_heading ≥ 0.5·|φ_U|: the
    // truth here is a 1-σ draw of the priors, so a σ below half of the actual error would
    // be a filter claiming to beat the unobservable limit.
    let fc = rins_core::filter::FilterConfig::default();
    let floor = ((fc.sigma0_drift_rad_per_s / (WGS84_OMEGA_IE_RAD_PER_S * LAT.cos())).powi(2)
        + (LAT.tan() * fc.sigma0_bias_m_per_s2 / g).powi(2))
    .sqrt();
    let sh = r.sigma_heading_rad.unwrap();
    let sl = r.sigma_level_rad.unwrap();
    println!(
        "σ_heading {:.3}′ (floor {:.3}′), σ_level ({:.2}″, {:.2}″), ε̂ {:?} °/h, ∇̂ {:?} µg",
        sh / ARCMIN,
        floor / ARCMIN,
        sl[0] / ARCSEC,
        sl[1] / ARCSEC,
        Vec3::from(r.drift_s_rad_per_s) / DEG_PER_H,
        Vec3::from(r.bias_s_m_per_s2) / UG
    );
    assert!(
        sh > 0.95 * floor && sh < 1.5 * floor,
        "σ_heading {sh} vs floor {floor}"
    );
    assert!(sh >= 0.5 * end.phi.z.abs());
    // Level: σ cannot beat σ_∇/g (10.3″) either.
    assert!(
        sl[0] >= 0.5 * end.phi.x.abs() && sl[1] >= 0.5 * end.phi.y.abs(),
        "{sl:?}"
    );
}

/// The filter told the truth about the data: noise-free increments on a quay with no
/// vibration. ARW and VRW 1/20 of the defaults (1e-4 °/√h, 1 µg/√Hz) and a 0.1 mm/s
/// zero-velocity σ. With the default VRW (20 µg/√Hz) the velocity random walk over one
/// table revolution (2e-4 m/s/√s·√60 s ≈ 1.5e-3 m/s) would swamp the drift's signature,
/// a tilt oscillation of amplitude ε_h/θ̇ (3.4e-8/0.105 ≈ 3e-7 rad, i.e. 3e-5 m/s of
/// velocity at 6 °/s): the filter would (correctly) learn nothing about ε_x, ε_y.
fn quiet_imu(cfg: &mut NavigatorConfig) {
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

fn report_line(name: &str, end: &End, limit: f64) {
    let r = end.nav.report();
    println!(
        "{name}: φ = ({:.3}″, {:.3}″, {:.4}′), limit {:.3}′; ε̂ {:?} °/h; ∇̂ {:?} µg; σ_heading {:.4}′; σ_ε {:?} °/h; σ_∇ {:?} µg",
        end.phi.x / ARCSEC,
        end.phi.y / ARCSEC,
        end.phi.z / ARCMIN,
        limit / ARCMIN,
        Vec3::from(r.drift_s_rad_per_s) / DEG_PER_H,
        Vec3::from(r.bias_s_m_per_s2) / UG,
        r.sigma_heading_rad.unwrap() / ARCMIN,
        Vec3::from(r.sigma_drift_s_rad_per_s.unwrap()) / DEG_PER_H,
        Vec3::from(r.sigma_bias_s_m_per_s2.unwrap()) / UG,
    );
}

#[test]
fn turning_table_beats_the_limit_and_estimates_the_bias() {
    let rate = 6.0 * DEG;
    let t = Truth {
        table_rate_rad_per_s: rate,
        ..errors()
    };
    let mut cfg = config(&t, 120.0, 1800.0);
    quiet_imu(&mut cfg);
    let end = align(&t, cfg);
    let r = end.nav.report();
    let limit = t.drift_s.x / (WGS84_OMEGA_IE_RAD_PER_S * LAT.cos());
    report_line("z at 6 °/s", &end, limit);
    // Heading ≥ 10× below ε_E/(ω cosL) (the brief's bound).
    assert!(end.phi.z.abs() < 0.1 * limit.abs(), "{:?}", end.phi);
    // At a constant rate about the vertical, the drift perpendicular to the axis is NOT
    // separable from the bias: it tilts the platform by (1/θ̇)[z×]R_z(θ̇t)ε, i.e. a specific
    // force error −(g/θ̇)·R_z(θ̇t)·ε — exactly the signature of a bias −(g/θ̇)ε in s. The
    // filter explains the data with ∇̂_⊥ = ∇_⊥ − (g/θ̇)ε_⊥ (0.23 µg here; its ∇ prior is
    // 200× its ε prior in these units) and leaves ε_⊥ at its prior. Check both: ∇̂ against
    // that closed form within 0.05 µg (the equivalence is first order; Earth-rate and
    // transport couplings are 1e-3 of it), and σ_ε,⊥ ≥ 0.9 of the prior (no false claim).
    let b = Vec3::from(r.bias_s_m_per_s2);
    let g = t.gravity();
    let sd = Vec3::from(r.sigma_drift_s_rad_per_s.unwrap());
    for i in 0..2 {
        let want = t.bias_s[i] - g / rate * t.drift_s[i];
        assert!(
            (b[i] - want).abs() < 0.05 * UG,
            "∇̂[{i}] {} µg vs {} µg",
            b[i] / UG,
            want / UG
        );
        assert!((b[i] / t.bias_s[i] - 1.0).abs() < 0.2, "∇̂[{i}] within 20 %");
        assert!(
            sd[i] > 0.9 * 0.005 * DEG_PER_H,
            "σ_ε[{i}] {}",
            sd[i] / DEG_PER_H
        );
    }
}

#[test]
fn reversing_table_also_separates_the_drift() {
    // A varying table rate breaks the equivalence above (the factor g/θ̇ changes): the
    // table swings ±180° with a 120 s period (peak 9.4 °/s, reversing every 60 s).
    let t = Truth {
        table_osc_amp_rad: 180.0 * DEG,
        table_osc_period_s: 120.0,
        ..errors()
    };
    let mut cfg = config(&t, 120.0, 1800.0);
    quiet_imu(&mut cfg);
    let end = align(&t, cfg);
    let r = end.nav.report();
    let limit = t.drift_s.x / (WGS84_OMEGA_IE_RAD_PER_S * LAT.cos());
    report_line("z reversing ±180°", &end, limit);
    assert!(end.phi.z.abs() < 0.1 * limit.abs(), "{:?}", end.phi);
    // The brief's bound: drift and bias perpendicular to the axis within 20 %.
    let d = Vec3::from(r.drift_s_rad_per_s);
    let b = Vec3::from(r.bias_s_m_per_s2);
    for i in 0..2 {
        assert!((d[i] / t.drift_s[i] - 1.0).abs() < 0.2, "ε̂[{i}] {d:?}");
        assert!((b[i] / t.bias_s[i] - 1.0).abs() < 0.2, "∇̂[{i}] {b:?}");
    }
}

#[test]
fn configuration_and_call_errors_are_typed() {
    let t = Truth::static_at(LAT, [0.0, 0.0, 0.0]);
    let mut cfg = config(&t, 120.0, 900.0);
    cfg.filter_period_s = 5.0;
    assert_eq!(
        Navigator::new(cfg).err(),
        Some(NavigatorConfigError::Field {
            field: NavigatorField::FilterPeriod,
            problem: ConfigProblem::OutOfRange
        })
    );
    let mut cfg = config(&t, 120.0, 900.0);
    cfg.coarse_s = f64::NAN;
    assert_eq!(
        Navigator::new(cfg).err(),
        Some(NavigatorConfigError::Field {
            field: NavigatorField::CoarseTime,
            problem: ConfigProblem::NonFinite
        })
    );
    let mut cfg = config(&t, 120.0, 900.0);
    cfg.base = Base::Moored {
        position_sigma_m: 0.0,
    };
    assert!(matches!(
        Navigator::new(cfg).err(),
        Some(NavigatorConfigError::Field {
            field: NavigatorField::PositionSigma,
            ..
        })
    ));
    let mut cfg = config(&t, 120.0, 900.0);
    cfg.filter.vertical_hold = false;
    assert!(matches!(
        Navigator::new(cfg).err(),
        Some(NavigatorConfigError::Field {
            field: NavigatorField::FilterVertical,
            ..
        })
    ));
    let mut cfg = config(&t, 120.0, 900.0);
    cfg.ins.imu_rate_hz = -1.0;
    assert!(matches!(
        Navigator::new(cfg).err(),
        Some(NavigatorConfigError::Ins(_))
    ));

    // A fix before the filter runs; a bad sample; a swaying base refused at the end of
    // coarse (the span restarts).
    let mut nav = Navigator::new(config(&t, 20.0, 900.0)).unwrap();
    assert_eq!(
        nav.position_fix(LAT, 0.1, 0.0, 5.0),
        Err(NavigatorError::FilterNotRunning)
    );
    let (mut s, a) = t.sample(0);
    s.dtheta_rad[0] = f64::NAN;
    assert!(matches!(nav.feed(&s, a), Err(NavigatorError::Ins(_))));
    let sway = Truth {
        roll: Angle {
            a0: 0.0,
            amp: 5.0 * DEG,
            period_s: 10.0,
            phase: 0.0,
        },
        ..t
    };
    let mut refused = None;
    for k in 0..2100 {
        let (s, a) = sway.sample(k);
        if let Err(e) = nav.feed(&s, a) {
            refused = Some((k, e));
            break;
        }
    }
    let (k, e) = refused.expect("the static coarse alignment must refuse a swaying base");
    assert!(
        matches!(
            e,
            NavigatorError::Align(rins_core::align::AlignError::NotStatic { .. })
        ),
        "{e:?}"
    );
    assert_eq!(k, 1999, "refused at the first update after 20 s");
    assert_eq!(nav.mode(), Mode::CoarseAlign);
    assert_eq!(nav.counters().coarse_refused, 1);
}

#[test]
fn navigate_mode_takes_gated_position_fixes() {
    let t = Truth::static_at(LAT, [0.5, 0.3, -20.0]);
    let mut nav = Navigator::new(config(&t, 30.0, 60.0)).unwrap();
    let mut k = 0u64;
    while nav.mode() != Mode::Navigate {
        let (s, a) = t.sample(k);
        nav.feed(&s, a).unwrap();
        k += 1;
    }
    for _ in 0..500 {
        let (s, a) = t.sample(k);
        nav.feed(&s, a).unwrap();
        k += 1;
    }
    // The truth: accepted. 1 km off with σ 5 m: rejected, nothing fed back.
    let u = nav.position_fix(t.lat_rad, t.lon_rad, 0.0, 5.0).unwrap();
    assert!(u.is_accepted(), "{u:?}");
    let before = *nav.ins().nav();
    let u = nav
        .position_fix(t.lat_rad + 1000.0 / 6.36e6, t.lon_rad, 0.0, 5.0)
        .unwrap();
    assert!(matches!(u, Update::Rejected { .. }), "{u:?}");
    assert_eq!(*nav.ins().nav(), before);
    assert!(nav.position_fix(f64::NAN, 0.0, 0.0, 5.0).is_err());
    let c = nav.counters();
    assert_eq!((c.position_accepted, c.position_rejected), (1, 1));
}

#[test]
fn samples_lost_during_coarse_alignment_do_not_bias_it() {
    // A turning table (tilted axis, 5 °/s) and dropped samples in the coarse span: one
    // (bridged), two (bridged) and sixty (beyond the bridge's 50: lost, the counter
    // rejoined). The sample after each gap spans more than one period of encoder turn and is
    // left out of the static means;
    // the coarse solution must stay exact (perfect data) and must not be refused.
    let t = Truth {
        axis_b: Vec3::new(-0.857, 0.0, 0.514).normalize(),
        table_rate_rad_per_s: 5.0 * DEG,
        table0_rad: 0.3,
        ..Truth::static_at(LAT, [1.0, -2.0, 37.0])
    };
    let mut nav = Navigator::new(config(&t, 60.0, 30.0)).unwrap();
    let dropped = |k: u64| matches!(k, 1000 | 2000 | 2001 | 3000..=3059);
    let mut k = 0u64;
    while nav.mode() == Mode::CoarseAlign {
        let (s, angle) = t.sample(k);
        if !dropped(k) {
            // The sample after the 60-sample gap is refused once (candidate), as documented.
            match nav.feed(&s, angle) {
                Ok(_) | Err(NavigatorError::Ins(_)) => {}
                Err(e) => panic!("sample {k}: {e:?}"),
            }
        }
        k += 1;
        assert!(k < 100_000);
    }
    assert_eq!(nav.counters().coarse_refused, 0);
    let c = nav.coarse_attitude_b().unwrap();
    let phi = misalignment(&c, &t.c_bn(0.0));
    // Perfect data: 1e-9 rad as without the gaps (the dropped samples only shorten the
    // averages; before the fix the mis-spanned samples gave a 0.087 rad/s "rate" each).
    assert!(phi.norm() < 1e-9, "{phi:?}");
    let st = nav.ins().status();
    assert_eq!((st.filled_samples, st.lost_samples), (3, 61), "{st:?}");
}
