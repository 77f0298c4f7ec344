//! Inertial-frame coarse alignment on a swaying base (docs/physics.md §9): a body rolling
//! ±5° (rates ≈ 0.03 rad/s) on the spot, where the static double vector refuses, aligns to
//! the truth with perfect sensors (table at rest or turning) and to the §9 accuracy class
//! with drift and bias.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::align::{AlignError, AlignField, InertialAlign, StaticAlign};
use rins_core::earth::WGS84_OMEGA_IE_RAD_PER_S;
use rins_core::{Mat3, Vec3};
use synth::{misalignment, Angle, Truth, DEG, DEG_PER_H, UG};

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

/// Moored ship: roll ±5° over 18 s (peak rate 0.030 rad/s), pitch ±2° over 7 s
/// (0.031 rad/s), yaw 37° ± 1° over 25 s, about a 1°/−2° mean attitude.
fn swaying() -> Truth {
    Truth {
        pitch: Angle {
            a0: 1.0 * DEG,
            amp: 2.0 * DEG,
            period_s: 7.0,
            phase: 0.4,
        },
        roll: Angle {
            a0: -2.0 * DEG,
            amp: 5.0 * DEG,
            period_s: 18.0,
            phase: 1.1,
        },
        yaw: Angle {
            a0: 37.0 * DEG,
            amp: 1.0 * DEG,
            period_s: 25.0,
            phase: 0.0,
        },
        ..Truth::static_at(LAT, [0.0, 0.0, 0.0])
    }
}

/// Feeds `seconds` of `t` to an inertial aligner (t1 = half the span) and a static one.
fn run(t: &Truth, seconds: f64) -> (InertialAlign, StaticAlign) {
    let mut ia = InertialAlign::new(t.lat_rad, t.height_m, &t.axis_b, 0.5 * seconds).unwrap();
    let mut sa = StaticAlign::new(t.lat_rad, t.height_m, &t.axis_b).unwrap();
    let n = (seconds / t.dt_s).round() as u64;
    let mut angle = t.table_angle(0.0);
    for k in 0..n {
        let (s, end) = t.sample(k);
        ia.add(&s, angle, end).unwrap();
        sa.add(&s, angle, end).unwrap();
        angle = end;
    }
    (ia, sa)
}

fn error_at_end(t: &Truth, ia: &InertialAlign) -> Vec3 {
    let c: Mat3 = ia.solve().unwrap();
    misalignment(&c, &t.c_bn(ia.time_s()))
}

#[test]
fn swaying_base_aligns_where_the_static_method_refuses() {
    let cases = [
        ("table at rest", Vec3::z(), 0.0),
        ("z at 6 °/s", Vec3::z(), 6.0 * DEG),
        (
            "tilted axis at 6 °/s",
            Vec3::new(-0.857, 0.0, 0.514).normalize(),
            6.0 * DEG,
        ),
    ];
    for (name, axis, rate) in cases {
        let t = Truth {
            axis_b: axis,
            table_rate_rad_per_s: rate,
            ..swaying()
        };
        let (ia, sa) = run(&t, 120.0);
        assert!(
            matches!(sa.solve(), Err(AlignError::NotStatic { .. })),
            "{name}: {:?}",
            sa.solve()
        );
        let phi = error_at_end(&t, &ia);
        println!("{name}: φ = {:?} ″", phi / (DEG / 3600.0));
        // 1e-7 rad (0.02″): perfect data; what is left is the integration of C_s^{is0} and
        // V^{is0} (one-sample coning and sculling: the sway's coning rate ≈ ω²·dt²/12 gives
        // ≈ 1e-10 rad over 120 s) and the heading's amplification of rounding by
        // 1/(angle between the two vectors ≈ 1.7e-3 rad).
        assert!(phi.norm() < 1e-7, "{name}: {phi:?}");
    }
}

/// The span average of C_b^n (the sway moves the drift and bias between the n axes).
fn mean_c_bn(t: &Truth, seconds: f64) -> Mat3 {
    let n = (seconds / t.dt_s).round() as u64;
    (0..n)
        .map(|k| t.c_bn((k as f64 + 0.5) * t.dt_s))
        .sum::<Mat3>()
        / n as f64
}

/// §9's static closed form with the errors in b expressed in n by `c_bn`.
fn static_closed_form(t: &Truth, c_bn: &Mat3, eps_b: &Vec3, bias_b: &Vec3) -> Vec3 {
    let (e, b) = (c_bn * eps_b, c_bn * bias_b);
    let g = t.gravity();
    Vec3::new(
        -b.y / g,
        b.x / g,
        b.x / g * LAT.tan() - e.x / (WGS84_OMEGA_IE_RAD_PER_S * LAT.cos()),
    )
}

#[test]
fn drift_and_bias_stay_in_the_coarse_accuracy_class() {
    let drift = Vec3::new(0.005, 0.005, 0.005) * DEG_PER_H;
    let bias = Vec3::new(50.0, 50.0, 50.0) * UG;
    let c_mean = mean_c_bn(&swaying(), 120.0);
    let run_with = |d: Vec3, b: Vec3| {
        let t = Truth {
            drift_s: d,
            bias_s: b,
            ..swaying()
        };
        let (ia, _) = run(&t, 120.0);
        (
            error_at_end(&t, &ia),
            static_closed_form(&t, &c_mean, &d, &b),
        )
    };
    // Drift only. The computed attitude error grows as ε·t, so the measured V^{is0} gains
    // `−g t²/2·(ε^n × z)`: its north part against the Earth-rate sweep `g ω cosL t²/2`
    // (east) is a heading error ε_E/(ω cosL) at every t — the static closed form. 5 % (2 % measured):
    // the ε·T ≈ 3e-6 rad accumulated in the integrated attitude and the sway's modulation
    // of ε^n (±5° moves 9 % of ε_U into ε_E) are first-order corrections of that size.
    let (phi, cf) = run_with(drift, Vec3::zeros());
    println!(
        "drift only: φ = {:?}′, static closed form {:?}′",
        phi / ARCMIN,
        cf / ARCMIN
    );
    assert!((phi.z / cf.z - 1.0).abs() < 0.05, "{phi:?} vs {cf:?}");
    // Bias only. Level: the primary vector is tilted by ∇_h/g as in the static case (10 %
    // of the level magnitude). Heading: the sway turns ∇_U into an oscillating horizontal
    // bias (±4 µg) whose integral (≈ 1e-4 m/s) against the Earth-rate sweep (≈ 1 m/s at
    // t1) shifts the heading by ≈ 1e-4 rad, unlike the static case: bounded by 1′.
    let (phi, cf) = run_with(Vec3::zeros(), bias);
    println!(
        "bias only: φ = {:?}′, static closed form {:?}′",
        phi / ARCMIN,
        cf / ARCMIN
    );
    let level = cf.xy().norm();
    assert!(
        (phi.xy() - cf.xy()).norm() < 0.1 * level,
        "{phi:?} vs {cf:?}"
    );
    assert!(phi.z.abs() < ARCMIN, "{phi:?}");
    // Both: §9's accuracy class, level ≈ ∇/g (< 1′), heading arcminutes (< 2′).
    let (phi, cf) = run_with(drift, bias);
    println!(
        "drift + bias: φ = {:?}′, static closed form {:?}′",
        phi / ARCMIN,
        cf / ARCMIN
    );
    assert!(
        phi.xy().norm() < ARCMIN && phi.z.abs() < 2.0 * ARCMIN,
        "{phi:?}"
    );
}

#[test]
fn too_little_data_and_bad_input_are_typed() {
    let t = swaying();
    // Before t1 = 30 s: no first vector yet.
    let (ia, _) = run(&t, 20.0);
    let mut ia_short = InertialAlign::new(LAT, 0.0, &Vec3::z(), 30.0).unwrap();
    for k in 0..2000 {
        let (s, end) = t.sample(k);
        ia_short
            .add(&s, t.table_angle(k as f64 * 0.01), end)
            .unwrap();
    }
    assert!(matches!(
        ia_short.solve(),
        Err(AlignError::TooLittleData { .. })
    ));
    // t2 − t1 < t1/4: t1 = 16 s, t2 = 20 s.
    let _ = ia;
    let mut ia2 = InertialAlign::new(LAT, 0.0, &Vec3::z(), 17.0).unwrap();
    for k in 0..2000 {
        let (s, end) = t.sample(k);
        ia2.add(&s, 0.0, end).unwrap();
    }
    assert!(
        matches!(ia2.solve(), Err(AlignError::TooLittleData { .. })),
        "{:?}",
        ia2.solve()
    );
    // Below the minimum span (10 s) even with t1 passed.
    let mut ia3 = InertialAlign::new(LAT, 0.0, &Vec3::z(), 2.0).unwrap();
    for k in 0..800 {
        let (s, end) = t.sample(k);
        ia3.add(&s, 0.0, end).unwrap();
    }
    assert!(matches!(ia3.solve(), Err(AlignError::TooLittleData { .. })));

    // Non-finite input: typed, nothing changed.
    let before = ia2.clone();
    let (s, _) = t.sample(2000);
    let th = Vec3::from(s.dtheta_rad);
    let dv = Vec3::from(s.dvel_m_per_s);
    assert_eq!(
        ia2.add_increments(&Vec3::new(f64::NAN, 0.0, 0.0), &dv, 0.01, 0.0, 0.0),
        Err(AlignError::NonFinite {
            field: AlignField::Dtheta
        })
    );
    assert_eq!(
        ia2.add_increments(&th, &dv, 0.01, 0.0, f64::NEG_INFINITY),
        Err(AlignError::NonFinite {
            field: AlignField::TableAngle
        })
    );
    assert_eq!(
        ia2.add_increments(&th, &dv, 0.0, 0.0, 0.0),
        Err(AlignError::BadPeriod { dt_s: 0.0 })
    );
    assert_eq!(ia2, before);

    assert_eq!(
        InertialAlign::new(-89.95 * DEG, 0.0, &Vec3::z(), 30.0).err(),
        Some(AlignError::Latitude {
            lat_rad: -89.95 * DEG
        })
    );
    assert_eq!(
        InertialAlign::new(LAT, 0.0, &Vec3::z(), 0.0).err(),
        Some(AlignError::OutOfRange {
            field: AlignField::FirstInstant
        })
    );
    assert_eq!(
        InertialAlign::new(LAT, 0.0, &Vec3::z(), f64::NAN).err(),
        Some(AlignError::NonFinite {
            field: AlignField::FirstInstant
        })
    );
}
