//! Measurement updates of the filter (docs/physics.md §10): the Joseph update against the
//! closed form of a small linear-Gaussian example, symmetry and positivity under stress,
//! the χ² gate, typed refusals that change nothing, position σ in metres, feedback.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::earth::radii_m;
use rins_core::filter::{
    Eskf, FilterConfig, FilterConfigField, FilterError, FilterField, GeoPosition, Mat15,
    Propagation, Update, Vec15,
};
use rins_core::{Mat3, Vec3};

const LAT: f64 = 0.6972; // 39.95°

fn filter() -> Eskf {
    Eskf::new(&FilterConfig::default(), LAT, 0.0).unwrap()
}

fn step() -> Propagation {
    Propagation {
        dt_s: 0.5,
        c_sn_mean: rins_core::attitude::rodrigues(&Vec3::z(), 0.4),
        f_n_mean_m_per_s2: Vec3::new(0.0, 0.0, 9.80),
        v_n_m_per_s: Vec3::zeros(),
        lat_rad: LAT,
        height_m: 0.0,
    }
}

#[test]
fn joseph_update_matches_the_closed_form() {
    // Two correlated states, v_E (σ 0.2 m/s) and φ_N (σ 1 mrad), ρ = 0.5, and v_N
    // (σ 0.1 m/s) uncorrelated; zero-velocity z = (0.1, 0) m/s with σ 0.1 m/s.
    // Scalar closed form for the E channel: S = 0.04 + 0.01 = 0.05, K_vE = 0.8,
    // K_φN = P_φv/S = 1e-4/0.05 = 2e-3; x_vE = 0.08, x_φN = 2e-4;
    // P_vE = 0.04·0.01/0.05 = 0.008, P_φN = 1e-6 − (1e-4)²/0.05 = 8e-7,
    // P_φN,vE = 1e-4·(1 − 0.8) = 2e-5; N channel: S = 0.02, P_vN = 0.01·0.01/0.02 = 0.005.
    // NIS = 0.1²/0.05 = 0.2.
    let mut f = filter();
    let mut p = Mat15::zeros();
    p[(3, 3)] = 0.04;
    p[(1, 1)] = 1e-6;
    p[(1, 3)] = 1e-4;
    p[(3, 1)] = 1e-4;
    p[(4, 4)] = 0.01;
    f.set_covariance(&p).unwrap();
    let u = f.zero_velocity(&Vec3::new(0.1, 0.0, 0.0), 0.1).unwrap();
    let Update::Accepted { nis } = u else {
        panic!("{u:?}")
    };
    // 1e-14 relative: a handful of roundings in 2×2 products and one inversion.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs().max(1e-300);
    assert!(close(nis, 0.2), "{nis}");
    let x = f.state();
    let q = f.covariance();
    assert!(
        close(x[3], 0.08) && close(x[1], 2e-4) && x[4] == 0.0,
        "{x:?}"
    );
    assert!(close(q[(3, 3)], 0.008), "{}", q[(3, 3)]);
    assert!(close(q[(1, 1)], 8e-7), "{}", q[(1, 1)]);
    assert!(
        close(q[(1, 3)], 2e-5) && q[(1, 3)] == q[(3, 1)],
        "{}",
        q[(1, 3)]
    );
    assert!(close(q[(4, 4)], 0.005), "{}", q[(4, 4)]);
    // Everything else stays zero.
    for i in 0..15 {
        for j in 0..15 {
            if ![1, 3, 4].contains(&i) || ![1, 3, 4].contains(&j) {
                assert_eq!(q[(i, j)], 0.0, "P[{i},{j}]");
            }
        }
    }
}

#[test]
fn covariance_stays_symmetric_and_positive_under_stress() {
    // Very precise measurements (σ 1e-6 m/s against a prior of 0.1 m/s: the classical
    // P − KHP form loses positivity here) over 2000 propagations and updates.
    let mut f = filter();
    let mut min_eig = f64::INFINITY;
    for k in 0..2000 {
        let mut s = step();
        s.c_sn_mean = rins_core::attitude::rodrigues(
            &Vec3::new(0.3, -0.2, 0.93).normalize(),
            0.05 * k as f64,
        );
        f.propagate(&s).unwrap();
        let u = f.zero_velocity(&Vec3::zeros(), 1e-6).unwrap();
        assert!(u.is_accepted());
        let p = f.covariance();
        assert_eq!(*p, p.transpose(), "not symmetric at step {k}");
        let scale =
            Mat15::from_diagonal(
                &p.diagonal()
                    .map(|d| if d > 0.0 { 1.0 / d.sqrt() } else { 0.0 }),
            );
        let corr = scale * p * scale;
        let e = corr.symmetric_eigen().eigenvalues.min();
        min_eig = min_eig.min(e);
        assert!(p.diagonal().iter().all(|d| *d >= 0.0));
    }
    // The correlation matrix's eigenvalues ≥ −1e-9 (rounding of a matrix whose
    // conditioning is ~1e12): positive semi-definite.
    println!("smallest correlation eigenvalue {min_eig:e}");
    assert!(min_eig > -1e-9, "{min_eig}");
}

#[test]
fn a_hundred_sigma_outlier_is_rejected_and_changes_nothing() {
    let mut f = filter();
    for _ in 0..20 {
        f.propagate(&step()).unwrap();
        f.zero_velocity(&Vec3::new(1e-3, -1e-3, 0.0), 1e-2).unwrap();
    }
    let before = f.clone();
    // σ_S ≈ √(P_vv + R) ≈ 0.01 m/s: 1 m/s is ~100 σ, NIS ≈ 1e4 ≫ 13.82 (2 dof).
    let u = f.zero_velocity(&Vec3::new(1.0, 0.0, 0.0), 1e-2).unwrap();
    match u {
        Update::Rejected { nis, threshold } => {
            assert!(nis > 5e3, "{nis}");
            assert_eq!(threshold, 13.82);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(f, before, "a rejected measurement changed the filter");
    // A 3-σ measurement passes the same gate.
    assert!(f
        .zero_velocity(&Vec3::new(0.03, 0.0, 0.0), 1e-2)
        .unwrap()
        .is_accepted());
}

#[test]
fn non_finite_or_out_of_range_input_is_typed_and_changes_nothing() {
    let mut f = filter();
    f.propagate(&step()).unwrap();
    f.zero_velocity(&Vec3::new(0.01, 0.0, 0.0), 1e-2).unwrap();
    let before = f.clone();
    let nan = f64::NAN;
    assert_eq!(
        f.zero_velocity(&Vec3::new(nan, 0.0, 0.0), 1e-2),
        Err(FilterError::NonFinite {
            field: FilterField::Velocity
        })
    );
    assert_eq!(
        f.zero_velocity(&Vec3::zeros(), nan),
        Err(FilterError::NonFinite {
            field: FilterField::Sigma
        })
    );
    assert_eq!(
        f.zero_velocity(&Vec3::zeros(), 0.0),
        Err(FilterError::OutOfRange {
            field: FilterField::Sigma
        })
    );
    assert_eq!(
        f.velocity(&Vec3::zeros(), &Vec3::new(0.0, f64::INFINITY, 0.0), 0.1),
        Err(FilterError::NonFinite {
            field: FilterField::Measurement
        })
    );
    let est = GeoPosition {
        lat_rad: LAT,
        lon_rad: 2.4,
        height_m: 0.0,
    };
    let bad_fix = GeoPosition {
        lon_rad: nan,
        ..est
    };
    assert_eq!(
        f.position(&est, &bad_fix, 5.0, None),
        Err(FilterError::NonFinite {
            field: FilterField::Measurement
        })
    );
    let mut s = step();
    s.c_sn_mean[(1, 2)] = nan;
    assert_eq!(
        f.propagate(&s),
        Err(FilterError::NonFinite {
            field: FilterField::MeanCsn
        })
    );
    let mut s = step();
    s.dt_s = 0.0;
    assert_eq!(
        f.propagate(&s),
        Err(FilterError::OutOfRange {
            field: FilterField::StepLength
        })
    );
    let mut s = step();
    s.lat_rad = 1.57;
    assert_eq!(
        f.propagate(&s),
        Err(FilterError::OutOfRange {
            field: FilterField::Latitude
        })
    );
    // A block past the 15 states, or one whose end overflows `usize` (it wrapped to 2 and
    // panicked in nalgebra's view before), is refused.
    for start in [13, usize::MAX - 1, usize::MAX] {
        assert_eq!(
            f.update_block::<3>(start, rins_core::Vec3::zeros(), Vec3::new(1.0, 1.0, 1.0)),
            Err(FilterError::OutOfRange {
                field: FilterField::Sigma
            }),
            "start {start}"
        );
    }
    // The last block that fits, states 12..15 (the accelerometer biases), is taken.
    let mut last = f.clone();
    assert!(
        last.update_block::<3>(12, rins_core::Vec3::zeros(), Vec3::new(1.0, 1.0, 1.0))
            .is_ok(),
        "the block ending at the 15th state was refused"
    );
    let mut p = *f.covariance();
    p[(0, 1)] += 1.0;
    assert_eq!(
        f.set_covariance(&p),
        Err(FilterError::OutOfRange {
            field: FilterField::Covariance
        })
    );
    assert_eq!(f, before, "a refused input changed the filter");
}

#[test]
fn position_sigma_in_metres_and_longitude_wrap() {
    let cfg = FilterConfig {
        sigma0_horizontal_m: 10.0,
        ..FilterConfig::default()
    };
    let mut f = Eskf::new(&cfg, LAT, 0.0).unwrap();
    let r = radii_m(LAT.sin());
    let (rm, rn) = (r.meridian_m, r.prime_vertical_m * LAT.cos());
    // The estimate is 10 m north and 20 m east of the fix, which sits just across the
    // date line (λ wraps: the fix's −π + 1e-6 is 2e-6 rad east of π − 1e-6).
    let fix = GeoPosition {
        lat_rad: LAT,
        lon_rad: -std::f64::consts::PI + 1e-6,
        height_m: 0.0,
    };
    let est = GeoPosition {
        lat_rad: LAT + 10.0 / rm,
        lon_rad: std::f64::consts::PI - 1e-6 + 20.0 / rn + 2e-6,
        height_m: 0.0,
    };
    let u = f.position(&est, &fix, 1.0, None).unwrap();
    assert!(u.is_accepted(), "{u:?}");
    // Prior σ 10 m, fix σ 1 m: K = 100/101 in each channel (metres convert exactly).
    let x = f.state();
    let north_m = x[6] * rm;
    let east_m = x[7] * rn;
    let k = 100.0 / 101.0;
    assert!((north_m - 10.0 * k).abs() < 1e-6, "{north_m}");
    assert!((east_m - 20.0 * k).abs() < 1e-6, "{east_m}");
    // Posterior σ = 10·1/√101 m. 1e-7 relative: the update converts σ with the radius at
    // the estimate's latitude, 10 m (1.6e-6 rad) north of the prior's (ΔR_M/R_M ≈ 1e-8).
    let s_north = f.covariance()[(6, 6)].sqrt() * rm;
    assert!(
        (s_north / (10.0 / 101f64.sqrt()) - 1.0).abs() < 1e-7,
        "{s_north}"
    );
}

#[test]
fn take_correction_zeroes_the_state_and_accumulates_the_sensor_totals() {
    let mut f = filter();
    let mut x = Vec15::zeros();
    for i in 0..15 {
        x[i] = 1e-6 * (i as f64 + 1.0);
    }
    f.set_state(&x).unwrap();
    let p = *f.covariance();
    let c = f.take_correction();
    let v3 = |i: usize| Vec3::new(x[i], x[i + 1], x[i + 2]);
    assert_eq!(c.phi_n_rad, v3(0));
    assert_eq!(c.dv_n_m_per_s, Vec3::new(x[3], x[4], 0.0)); // held vertical: δv_U = 0
    assert_eq!(c.dpos_rad_rad_m, Vec3::new(x[6], x[7], 0.0));
    assert_eq!(c.d_drift_s_rad_per_s, v3(9));
    assert_eq!(c.d_bias_s_m_per_s2, v3(12));
    assert_eq!(*f.state(), Vec15::zeros());
    assert_eq!(*f.covariance(), p);
    f.set_state(&x).unwrap();
    f.take_correction();
    assert_eq!(f.drift_total_s_rad_per_s(), v3(9) * 2.0);
    assert_eq!(f.bias_total_s_m_per_s2(), v3(12) * 2.0);
    // σ accessors read P: the default priors.
    let cfg = FilterConfig::default();
    assert!((f.sigma_heading_rad() - cfg.sigma0_heading_rad).abs() < 1e-18);
    assert_eq!(f.sigma_attitude_rad().x, cfg.sigma0_level_rad);
    assert_eq!(
        f.sigma_drift_s_rad_per_s(),
        Vec3::repeat(cfg.sigma0_drift_rad_per_s)
    );
    let _ = Mat3::zeros();
}

#[test]
fn configuration_errors_name_the_field() {
    let bad = FilterConfig {
        sigma0_heading_rad: f64::NAN,
        ..FilterConfig::default()
    };
    assert_eq!(
        Eskf::new(&bad, LAT, 0.0).err().map(|e| e.field),
        Some(FilterConfigField::Sigma0Heading)
    );
    let bad = FilterConfig {
        arw_rad_per_sqrt_s: [0.0, -1.0, 0.0],
        ..FilterConfig::default()
    };
    assert_eq!(
        bad.validate().err().map(|e| e.field),
        Some(FilterConfigField::Arw)
    );
    let bad = FilterConfig {
        bias_model: rins_core::filter::BiasModel::GaussMarkov {
            sigma: 1e-4,
            tau_s: 0.0,
        },
        ..FilterConfig::default()
    };
    assert_eq!(
        bad.validate().err().map(|e| e.field),
        Some(FilterConfigField::BiasModel)
    );
    assert_eq!(
        Eskf::new(&FilterConfig::default(), 1.5695, 0.0)
            .err()
            .map(|e| e.field),
        Some(FilterConfigField::Latitude)
    );
}

#[test]
fn two_updates_in_turn_equal_one_of_their_mean() {
    // Two independent measurements z1, z2 of the velocity block (states 3..6, H = I), each
    // of variance r, carry the same information as one of their mean with variance r/2:
    // the linear-Gaussian update is the same done in turn or at once (the second's
    // innovation is taken against the state the first left). Round-off only: 1e-12
    // relative; a second innovation taken against the wrong states or without x would
    // differ by the first update's correction itself.
    let mut seq = filter();
    seq.propagate(&step()).unwrap();
    let mut batch = seq.clone();
    let (z1, z2) = (
        Vec3::new(0.003, -0.002, 0.001),
        Vec3::new(0.001, 0.002, -0.003),
    );
    let r = 1e-4;
    for z in [z1, z2] {
        let u = seq.update_block::<3>(3, z, Vec3::new(r, r, r)).unwrap();
        assert!(matches!(u, Update::Accepted { .. }), "{u:?}");
    }
    let h = r / 2.0;
    let u = batch
        .update_block::<3>(3, (z1 + z2) / 2.0, Vec3::new(h, h, h))
        .unwrap();
    assert!(matches!(u, Update::Accepted { .. }), "{u:?}");
    let (xs, xb) = (seq.state(), batch.state());
    let scale = xb.norm();
    assert!(scale > 1e-6, "the updates moved nothing: {xb:?}");
    assert!((xs - xb).norm() <= 1e-12 * scale, "{xs:?} vs {xb:?}");
    let (ps, pb) = (seq.covariance(), batch.covariance());
    assert!(
        (ps - pb).norm() <= 1e-12 * pb.norm(),
        "P differs by {}",
        (ps - pb).norm()
    );
    // And a zero variance is refused, not divided by.
    assert_eq!(
        seq.update_block::<3>(3, z1, Vec3::new(r, 0.0, r)),
        Err(FilterError::OutOfRange {
            field: FilterField::Sigma
        })
    );
}
