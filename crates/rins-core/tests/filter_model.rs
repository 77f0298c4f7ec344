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

// ---- Truth synthesis (the same block in each of these test files) -------------------
// A body at a fixed position with an analytic attitude C_b^n(t) = Rz(ψ)Rx(θp)Ry(γ)
// (docs/physics.md §1), each angle `a0 + A·sin(2πt/P + ϕ)`, on a table turning at a constant
// rate (θ = θ0 + θ̇t). ω_ib^b = ω_nb^b(Euler rates) + C_n^b ω_ie^n, f^b = C_n^b·[0, 0, g]
// (zero lever arm: the IMU stays on the spot), ω_is^s = C_b^s ω_ib^b + θ̇U, f^s = C_b^s f^b
// (§5). Increments are the plain integrals over each sample by 5-point Gauss–Legendre:
// for these smooth signals (periods ≥ 5 s, table ≤ 10 °/s, samples of 10 ms) the
// quadrature error is below f64 rounding ((ω·dt)^10 ≈ 1e-30).
#[allow(dead_code)]
mod synth {
    use rins_core::attitude::{dcm_from_euler, rodrigues, Euler};
    use rins_core::earth::{normal_gravity_m_per_s2, omega_ie_n};
    use rins_core::sensors::{ImuSample, ImuStatus};
    use rins_core::{Mat3, Vec3};
    use std::f64::consts::PI;

    pub const DEG: f64 = PI / 180.0;
    pub const DEG_PER_H: f64 = DEG / 3600.0;
    pub const UG: f64 = 9.806_65e-6;

    /// One Euler angle `a0 + amp·sin(2πt/period + phase)` (rad, s).
    #[derive(Clone, Copy, Debug, Default)]
    pub struct Angle {
        pub a0: f64,
        pub amp: f64,
        pub period_s: f64,
        pub phase: f64,
    }

    impl Angle {
        pub fn fixed(a0: f64) -> Self {
            Self {
                a0,
                ..Self::default()
            }
        }
        fn at(&self, t: f64) -> (f64, f64) {
            if self.amp == 0.0 {
                return (self.a0, 0.0);
            }
            let w = 2.0 * PI / self.period_s;
            (
                self.a0 + self.amp * (w * t + self.phase).sin(),
                self.amp * w * (w * t + self.phase).cos(),
            )
        }
    }

    #[derive(Clone, Copy, Debug)]
    pub struct Truth {
        pub lat_rad: f64,
        pub lon_rad: f64,
        pub height_m: f64,
        pub pitch: Angle,
        pub roll: Angle,
        pub yaw: Angle,
        pub axis_b: Vec3,
        pub table0_rad: f64,
        pub table_rate_rad_per_s: f64,
        /// Optional table oscillation `amp·sin(2πt/period)` added to the angle (rad, s).
        pub table_osc_amp_rad: f64,
        pub table_osc_period_s: f64,
        /// Sensor errors in s: gyro drift (rad/s), accelerometer bias (m/s²).
        pub drift_s: Vec3,
        pub bias_s: Vec3,
        pub dt_s: f64,
    }

    impl Truth {
        pub fn static_at(lat_rad: f64, euler_deg: [f64; 3]) -> Self {
            Self {
                lat_rad,
                lon_rad: 140.0 * DEG,
                height_m: 0.0,
                pitch: Angle::fixed(euler_deg[0] * DEG),
                roll: Angle::fixed(euler_deg[1] * DEG),
                yaw: Angle::fixed(euler_deg[2] * DEG),
                axis_b: Vec3::z(),
                table0_rad: 0.0,
                table_rate_rad_per_s: 0.0,
                table_osc_amp_rad: 0.0,
                table_osc_period_s: 1.0,
                drift_s: Vec3::zeros(),
                bias_s: Vec3::zeros(),
                dt_s: 0.01,
            }
        }

        pub fn gravity(&self) -> f64 {
            normal_gravity_m_per_s2(self.lat_rad.sin(), self.height_m)
        }

        pub fn omega_ie_n(&self) -> Vec3 {
            omega_ie_n(self.lat_rad.sin(), self.lat_rad.cos())
        }

        /// C_b^n and ω_nb^b at t.
        pub fn body(&self, t: f64) -> (Mat3, Vec3) {
            let (p, pd) = self.pitch.at(t);
            let (r, rd) = self.roll.at(t);
            let (y, yd) = self.yaw.at(t);
            let c = dcm_from_euler(&Euler {
                pitch_rad: p,
                roll_rad: r,
                yaw_rad: y,
            });
            let ry = rodrigues(&Vec3::y(), r);
            let rx = rodrigues(&Vec3::x(), p);
            let w = ry.transpose() * rx.transpose() * Vec3::new(0.0, 0.0, yd)
                + ry.transpose() * Vec3::new(pd, 0.0, 0.0)
                + Vec3::new(0.0, rd, 0.0);
            (c, w)
        }

        pub fn c_bn(&self, t: f64) -> Mat3 {
            self.body(t).0
        }

        pub fn table_angle(&self, t: f64) -> f64 {
            let w = 2.0 * PI / self.table_osc_period_s;
            self.table0_rad + self.table_rate_rad_per_s * t + self.table_osc_amp_rad * (w * t).sin()
        }

        pub fn table_rate(&self, t: f64) -> f64 {
            let w = 2.0 * PI / self.table_osc_period_s;
            self.table_rate_rad_per_s + self.table_osc_amp_rad * w * (w * t).cos()
        }

        /// C_s^n at t.
        pub fn c_sn(&self, t: f64) -> Mat3 {
            self.c_bn(t) * rodrigues(&self.axis_b, self.table_angle(t))
        }

        /// Error-free ω_is^s and f^s at t.
        pub fn rates_s(&self, t: f64) -> (Vec3, Vec3) {
            let (c, w_nb) = self.body(t);
            let w_ib = w_nb + c.transpose() * self.omega_ie_n();
            let f_b = c.transpose() * Vec3::new(0.0, 0.0, self.gravity());
            let c_bs = rodrigues(&self.axis_b, self.table_angle(t)).transpose();
            (c_bs * w_ib + self.axis_b * self.table_rate(t), c_bs * f_b)
        }

        /// Sample k (covering [k·dt, (k+1)·dt]) and the encoder angle at its end.
        pub fn sample(&self, k: u64) -> (ImuSample, f64) {
            const X: [f64; 5] = [
                -0.906_179_845_938_664,
                -0.538_469_310_105_683,
                0.0,
                0.538_469_310_105_683,
                0.906_179_845_938_664,
            ];
            const W: [f64; 5] = [
                0.236_926_885_056_189_1,
                0.478_628_670_499_366_5,
                0.568_888_888_888_888_9,
                0.478_628_670_499_366_5,
                0.236_926_885_056_189_1,
            ];
            let dt = self.dt_s;
            let t0 = k as f64 * dt;
            let (mut th, mut dv) = (Vec3::zeros(), Vec3::zeros());
            for (x, w) in X.iter().zip(W) {
                let (a, f) = self.rates_s(t0 + 0.5 * dt * (1.0 + x));
                th += a * (0.5 * dt * w);
                dv += f * (0.5 * dt * w);
            }
            th += self.drift_s * dt;
            dv += self.bias_s * dt;
            (
                ImuSample {
                    dtheta_rad: th.into(),
                    dvel_m_per_s: dv.into(),
                    dt_s: dt,
                    seq: k as u32,
                    status: ImuStatus::OK,
                },
                self.table_angle(t0 + dt),
            )
        }
    }

    /// φ (rad, n) of a computed C̃ against the true C: C̃ = (I − [φ×])C ⇒ φ = −rotvec(C̃Cᵀ).
    pub fn misalignment(c_computed: &Mat3, c_true: &Mat3) -> Vec3 {
        let q = rins_core::attitude::quat_from_dcm(&(c_computed * c_true.transpose()));
        -rins_core::attitude::rotvec_from_quat(&q)
    }
}
// ---- end of the truth synthesis ----------------------------------------------------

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
