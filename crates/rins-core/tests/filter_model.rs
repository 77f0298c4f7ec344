//! The filter's error model (docs/physics.md §10) against the real loop: an `Ins` started
//! with a small error (attitude, velocity, position) or fed a constant drift or bias, run on
//! exact static increments, ends with the error that Φ…Φ·x0 predicts, to first order.
//! Every sign of F is exercised: each case excites different rows and columns. Also checks
//! the block propagation of P against the dense ΦPΦᵀ + Q.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::filter::model::{dynamics, noise, transition_matrix};
use rins_core::filter::{Eskf, FilterConfig, Mat15, Propagation, Vec15};
use rins_core::ins::{InitialState, Ins, InsConfig};
use rins_core::strapdown::Vertical;
use rins_core::{Mat3, Vec3};
use synth::{misalignment, Truth, DEG, DEG_PER_H, UG};

// The truth synthesis shared by these tests (tests/synth/mod.rs).
mod synth;

const LAT: f64 = 39.95 * DEG;
const ARCMIN: f64 = DEG / 60.0;

fn tilted() -> Vec3 {
    Vec3::new(-0.857, 0.0, 0.514).normalize()
}

struct Case {
    name: &'static str,
    x0: Vec15,
    axis: Vec3,
    rate: f64,
    vertical: Vertical,
}

fn case(name: &'static str, x0: &[(usize, f64)]) -> Case {
    let mut x = Vec15::zeros();
    for (i, v) in x0 {
        x[*i] = *v;
    }
    Case {
        name,
        x0: x,
        axis: Vec3::z(),
        rate: 0.0,
        vertical: Vertical::Hold,
    }
}

/// Runs the loop for `seconds` from the truth with the error x0 injected, and Φ…Φ·x0 with
/// 1 s filter steps; returns (actual, predicted) error states (the first nine components).
fn run(c: &Case, seconds: u64) -> (Vec15, Vec15) {
    let truth = Truth {
        axis_b: c.axis,
        table_rate_rad_per_s: c.rate,
        drift_s: Vec3::new(c.x0[9], c.x0[10], c.x0[11]),
        bias_s: Vec3::new(c.x0[12], c.x0[13], c.x0[14]),
        ..Truth::static_at(LAT, [1.0, -2.0, 37.0])
    };
    let cfg = InsConfig {
        table_axis_b: c.axis.into(),
        vertical: c.vertical,
        ..InsConfig::default()
    };
    let e = rins_core::attitude::euler_from_dcm(&truth.c_bn(0.0));
    let init = InitialState {
        lat_rad: truth.lat_rad,
        lon_rad: truth.lon_rad,
        height_m: truth.height_m,
        attitude_b: e,
        table_angle_rad: 0.0,
        table_rate_rad_per_s: c.rate,
        ..InitialState::default()
    };
    let mut ins = Ins::new(cfg, init).unwrap();
    // Inject computed − true errors: apply_correction removes δ, so give it −δ.
    let v3 = |i: usize| Vec3::new(c.x0[i], c.x0[i + 1], c.x0[i + 2]);
    ins.apply_correction(&-v3(0), &-v3(3), &-v3(6)).unwrap();
    let fcfg = FilterConfig {
        vertical_hold: c.vertical == Vertical::Hold,
        ..FilterConfig::default()
    };
    let mut x = c.x0;
    let n_per_s = (1.0 / truth.dt_s).round() as u64;
    for s in 0..seconds {
        let mut c_sum = Mat3::zeros();
        for j in 0..n_per_s {
            let k = s * n_per_s + j;
            let (sample, angle) = truth.sample(k);
            ins.feed_sample(&sample, angle).unwrap();
            c_sum += truth.c_sn((k as f64 + 0.5) * truth.dt_s);
        }
        let nav = ins.nav();
        let p = Propagation {
            dt_s: 1.0,
            c_sn_mean: c_sum / n_per_s as f64,
            f_n_mean_m_per_s2: Vec3::new(0.0, 0.0, truth.gravity()),
            v_n_m_per_s: nav.v_n(),
            lat_rad: nav.lat_rad,
            height_m: nav.height_m,
        };
        x = transition_matrix(&p, &fcfg) * x;
    }
    let t = seconds as f64;
    let nav = ins.nav();
    let c_sn = rins_core::attitude::dcm_from_quat(&nav.quat());
    let phi = misalignment(&c_sn, &truth.c_sn(t));
    let mut actual = c.x0;
    actual.fixed_rows_mut::<3>(0).copy_from(&phi);
    actual.fixed_rows_mut::<3>(3).copy_from(&nav.v_n());
    actual[6] = nav.lat_rad - truth.lat_rad;
    actual[7] = nav.lon_rad - truth.lon_rad;
    actual[8] = nav.height_m - truth.height_m;
    (actual, x)
}

#[test]
fn phi_predicts_the_loop_error_for_every_error_source() {
    let mut cases = vec![
        case("tilt about E, 1′", &[(0, ARCMIN)]),
        case("tilt about N, 1′", &[(1, ARCMIN)]),
        case("heading, 1′", &[(2, ARCMIN)]),
        case("east velocity 1 mm/s", &[(3, 1e-3)]),
        case("north velocity 1 mm/s", &[(4, 1e-3)]),
        case("latitude 1e-6 rad", &[(6, 1e-6)]),
        case("longitude 1e-6 rad", &[(7, 1e-6)]),
    ];
    let eps = 0.01 * DEG_PER_H;
    let nab = 100.0 * UG;
    let mut turning = vec![
        case("drift on x, y, z", &[(9, eps), (10, -eps), (11, 0.5 * eps)]),
        case("bias on x, y, z", &[(12, nab), (13, -0.5 * nab), (14, nab)]),
        case("heading 1′", &[(2, ARCMIN)]),
    ];
    for c in &mut turning {
        c.axis = tilted();
        c.rate = 6.0 * DEG;
        c.name = match c.name {
            "drift on x, y, z" => "drift, tilted axis at 6 °/s",
            "bias on x, y, z" => "bias, tilted axis at 6 °/s",
            _ => "heading 1′, tilted axis at 6 °/s",
        };
    }
    cases.extend(turning);
    let mut free = case(
        "free vertical: δh 1 m, δv_U 1 mm/s, bias",
        &[(8, 1.0), (5, 1e-3), (14, nab)],
    );
    free.vertical = Vertical::Free;
    cases.push(free);

    for c in &cases {
        let (actual, predicted) = run(c, 60);
        println!("{}:", c.name);
        // Each group (attitude rad, velocity m/s, position rad/rad/m) is compared with a
        // bound of 0.1 % of the group's largest predicted component plus an absolute floor.
        // 0.1 %: the neglected terms are second order in the errors (|φ| ≤ 3e-4 rad gives
        // ≤ 0.03 %), the discretisation (F T)³/6 with |F|·T ≤ 1e-3 is 1e-10, and the mean C
        // over a 1 s step at 6 °/s is exact for the ε, ∇ columns to (θ̇T)²/24 ≈ 5e-4.
        // Floors: the zero-error loop's own algorithmic error over 60 s (1e-10 rad,
        // 1e-8 m/s, 1e-12 rad, 1e-6 m).
        let groups = [
            ("φ rad", 0..3, 1e-10),
            ("δv m/s", 3..6, 1e-8),
            ("δL δλ rad", 6..8, 1e-12),
            ("δh m", 8..9, 1e-6),
        ];
        let mut nonzero = false;
        for (label, r, floor) in groups {
            let scale = r.clone().map(|i| predicted[i].abs()).fold(0.0, f64::max);
            nonzero |= scale > 100.0 * floor;
            for i in r {
                let tol = 1e-3 * scale + floor;
                let d = actual[i] - predicted[i];
                println!(
                    "  {label} [{i}] actual {:+.6e} predicted {:+.6e} diff {:+.1e} (tol {:.1e})",
                    actual[i], predicted[i], d, tol
                );
                assert!(
                    d.abs() <= tol,
                    "{}: component {i}: {} vs {}",
                    c.name,
                    actual[i],
                    predicted[i]
                );
            }
        }
        assert!(nonzero, "{}: nothing grew; the case tests nothing", c.name);
    }
}

#[test]
fn block_propagation_equals_the_dense_product() {
    for hold in [true, false] {
        let cfg = FilterConfig {
            vertical_hold: hold,
            drift_model: rins_core::filter::BiasModel::GaussMarkov {
                sigma: 1e-7,
                tau_s: 600.0,
            },
            ..FilterConfig::default()
        };
        let mut f = Eskf::new(&cfg, LAT, 10.0).unwrap();
        // A full, correlated, positive definite P (scaled to the states' units).
        let scale = Vec15::from_iterator([
            1e-3, 1e-3, 1e-2, 0.1, 0.1, 0.1, 1e-6, 1e-6, 5.0, 1e-7, 1e-7, 1e-7, 5e-4, 5e-4, 5e-4,
        ]);
        let mut a = Mat15::zeros();
        for i in 0..15 {
            for j in 0..15 {
                a[(i, j)] =
                    ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4 + if i == j { 2.0 } else { 0.0 };
            }
        }
        let s = Mat15::from_diagonal(&scale);
        let mut p0 = s * (a * a.transpose()) * s;
        if hold {
            for k in [5, 8] {
                p0.row_mut(k).fill(0.0);
                p0.column_mut(k).fill(0.0);
            }
        }
        f.set_covariance(&p0).unwrap();
        let x0 = scale * 0.3;
        f.set_state(&x0).unwrap();
        let step = Propagation {
            dt_s: 0.5,
            c_sn_mean: rins_core::attitude::rodrigues(&tilted(), 0.7) * 0.999,
            f_n_mean_m_per_s2: Vec3::new(0.3, -0.2, 9.81),
            v_n_m_per_s: Vec3::new(5.0, -3.0, if hold { 0.0 } else { 0.2 }),
            lat_rad: LAT,
            height_m: 10.0,
        };
        f.propagate(&step).unwrap();
        let phi = transition_matrix(&step, &cfg);
        let q = noise(&step, &cfg);
        let mut qd = Mat15::zeros();
        qd.fixed_view_mut::<3, 3>(0, 0).copy_from(&q.q_phi);
        qd.fixed_view_mut::<3, 3>(3, 3).copy_from(&q.q_vel);
        for i in 0..6 {
            qd[(9 + i, 9 + i)] = q.q_sensor[i];
        }
        let want = phi * p0 * phi.transpose() + qd;
        let mut want_x = phi * x0;
        if hold {
            want_x[5] = 0.0;
            want_x[8] = 0.0;
        }
        // Relative 1e-12 of each entry's scale (√(P_ii P_jj)): the block and dense forms
        // are the same sums in a different order.
        for i in 0..15 {
            for j in 0..15 {
                let sc = (want[(i, i)] * want[(j, j)]).sqrt().max(1e-300);
                let d = (f.covariance()[(i, j)] - want[(i, j)]).abs() / sc;
                assert!(
                    d < 1e-12,
                    "hold {hold}: P[{i},{j}] {} vs {}",
                    f.covariance()[(i, j)],
                    want[(i, j)]
                );
            }
            let d = (f.state()[i] - want_x[i]).abs();
            assert!(d <= 1e-12 * want_x[i].abs() + 1e-300, "x[{i}]");
        }
        // Φ is I + FT + (FT)²/2 in the navigation block (F from `dynamics`).
        let ft = dynamics(&step, &cfg) * step.dt_s;
        let series = Mat15::identity() + ft + ft * ft * 0.5;
        let nav = (phi.fixed_view::<9, 9>(0, 0) - series.fixed_view::<9, 9>(0, 0))
            .abs()
            .max();
        assert!(nav < 1e-15, "{nav}");
    }
}
