//! Truth synthesis shared by the alignment, filter and navigator tests.
//!
//! A body at a fixed position with an analytic attitude C_b^n(t) = Rz(ψ)Rx(θp)Ry(γ)
//! (docs/physics.md §1), each angle `a0 + A·sin(2πt/P + ϕ)`, on a table turning at a constant
//! rate (θ = θ0 + θ̇t). ω_ib^b = ω_nb^b(Euler rates) + C_n^b ω_ie^n, f^b = C_n^b·[0, 0, g]
//! (zero lever arm: the IMU stays on the spot), ω_is^s = C_b^s ω_ib^b + θ̇U, f^s = C_b^s f^b
//! (§5); with an outer gimbal (6.14), C_s^b = R(U_o, α)R(U_i, β) and the gimbals add
//! ω_bs^s = β̇U_i + α̇R(U_i, β)ᵀU_o (§9.6). Increments are the plain integrals over each sample by 5-point Gauss–Legendre:
//! for these smooth signals (periods ≥ 5 s, table ≤ 10 °/s, samples of 10 ms) the
//! quadrature error is below f64 rounding ((ω·dt)^10 ≈ 1e-30).
#![allow(dead_code)]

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
    /// A second, outer gimbal (docs/physics.md (6.14)): its axis in b (then `axis_b` is the
    /// inner axis, in the outer gimbal's frame), its angle at 0, its constant rate and an
    /// oscillation `amp·sin(2πt/period)` added to it (rad, s).
    pub outer_axis_b: Option<Vec3>,
    pub outer0_rad: f64,
    pub outer_rate_rad_per_s: f64,
    pub outer_osc_amp_rad: f64,
    pub outer_osc_period_s: f64,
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
            outer_axis_b: None,
            outer0_rad: 0.0,
            outer_rate_rad_per_s: 0.0,
            outer_osc_amp_rad: 0.0,
            outer_osc_period_s: 1.0,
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

    /// The outer gimbal's angle at t (0 without one).
    pub fn outer_angle(&self, t: f64) -> f64 {
        let w = 2.0 * PI / self.outer_osc_period_s;
        match self.outer_axis_b {
            None => 0.0,
            Some(_) => {
                self.outer0_rad
                    + self.outer_rate_rad_per_s * t
                    + self.outer_osc_amp_rad * (w * t).sin()
            }
        }
    }

    /// The outer gimbal's rate at t.
    pub fn outer_rate(&self, t: f64) -> f64 {
        let w = 2.0 * PI / self.outer_osc_period_s;
        self.outer_rate_rad_per_s + self.outer_osc_amp_rad * w * (w * t).cos()
    }

    /// C_s^b at t: R(U, θ), or R(U_o, α)·R(U_i, β) with an outer gimbal (6.14).
    pub fn c_sb(&self, t: f64) -> Mat3 {
        let inner = rodrigues(&self.axis_b, self.table_angle(t));
        match self.outer_axis_b {
            None => inner,
            Some(o) => rodrigues(&o, self.outer_angle(t)) * inner,
        }
    }

    /// C_s^n at t.
    pub fn c_sn(&self, t: f64) -> Mat3 {
        self.c_bn(t) * self.c_sb(t)
    }

    /// Error-free ω_is^s and f^s at t. The gimbals add ω_bs^s = U_i·β̇ + R(U_i, β)ᵀU_o·α̇.
    pub fn rates_s(&self, t: f64) -> (Vec3, Vec3) {
        let (c, w_nb) = self.body(t);
        let w_ib = w_nb + c.transpose() * self.omega_ie_n();
        let f_b = c.transpose() * Vec3::new(0.0, 0.0, self.gravity());
        let c_bs = self.c_sb(t).transpose();
        let mut w_bs = self.axis_b * self.table_rate(t);
        if let Some(o) = self.outer_axis_b {
            let r_i = rodrigues(&self.axis_b, self.table_angle(t));
            w_bs += r_i.transpose() * o * self.outer_rate(t);
        }
        (c_bs * w_ib + w_bs, c_bs * f_b)
    }

    /// Sample k, the inner and the outer encoder angle at its end.
    pub fn sample_dual(&self, k: u64) -> (ImuSample, f64, f64) {
        let (s, inner) = self.sample(k);
        (s, inner, self.outer_angle((k + 1) as f64 * self.dt_s))
    }

    /// A navigator told this truth's site, table axis and power-on table angle (never the
    /// attitude), with the given coarse and fine alignment spans (s).
    pub fn navigator_config(
        &self,
        coarse_s: f64,
        fine_s: f64,
    ) -> rins_core::navigator::NavigatorConfig {
        rins_core::navigator::NavigatorConfig {
            ins: rins_core::ins::InsConfig {
                table_axis_b: self.axis_b.into(),
                outer_axis_b: self.outer_axis_b.map(Into::into),
                // Two axes bridge no gap (the loop refuses a fill).
                max_gap_fill: match self.outer_axis_b {
                    Some(_) => 0,
                    None => rins_core::ins::InsConfig::default().max_gap_fill,
                },
                ..rins_core::ins::InsConfig::default()
            },
            coarse_s,
            fine_s,
            table_angle_rad: self.table0_rad,
            outer_angle_rad: self.outer_angle(0.0),
            ..rins_core::navigator::NavigatorConfig::at(self.lat_rad, self.lon_rad, self.height_m)
        }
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

/// `(1/T)∫₀ᵀ R(U, θ0 + θ̇t) dt`, the exact span average of one table rotation.
pub fn mean_rotation(axis: &Vec3, theta0: f64, rate: f64, span_s: f64) -> Mat3 {
    if rate == 0.0 {
        return rodrigues(axis, theta0);
    }
    let uu = axis * axis.transpose();
    let t1 = theta0 + rate * span_s;
    let (ic, is) = (
        (t1.sin() - theta0.sin()) / rate,
        (theta0.cos() - t1.cos()) / rate,
    );
    (uu * span_s + (Mat3::identity() - uu) * ic + rins_core::attitude::skew(axis) * is) / span_s
}

impl Truth {
    /// §9's closed forms of a static coarse alignment (docs/physics.md (9.7)–(9.8)) with the
    /// errors as seen in b (`eps_b`, `bias_b`, averaged over the span) expressed in n by the
    /// attitude at 0: level `φ_E = −∇_N/g`, `φ_N = ∇_E/g`, heading
    /// `φ_U = φ_N tanL − ε_E/(ω_ie cosL)`.
    pub fn coarse_closed_form(&self, eps_b: &Vec3, bias_b: &Vec3) -> Vec3 {
        let c = self.c_bn(0.0);
        let (e, b) = (c * eps_b, c * bias_b);
        let g = self.gravity();
        let phi_n = b.x / g;
        let w = rins_core::earth::WGS84_OMEGA_IE_RAD_PER_S;
        Vec3::new(
            -b.y / g,
            phi_n,
            phi_n * self.lat_rad.tan() - e.x / (w * self.lat_rad.cos()),
        )
    }
}

/// φ (rad, n) of a computed C̃ against the true C: C̃ = (I − [φ×])C ⇒ φ = −rotvec(C̃Cᵀ).
pub fn misalignment(c_computed: &Mat3, c_true: &Mat3) -> Vec3 {
    let q = rins_core::attitude::quat_from_dcm(&(c_computed * c_true.transpose()));
    -rins_core::attitude::rotvec_from_quat(&q)
}
