//! Exact increments of a static body, IMU spinning about U at a constant rate (docs/physics.md §5).
//!
//! `ω_is^s(t) = C_b^s(t)·ω_ib^b + θ̇·U` and `f^s(t) = C_b^s(t)·f^b` with
//! `C_b^s = R(U, −θ) = cosθ·I + (1 − cosθ)·UUᵀ − sinθ·[U×]`, θ = θ0 + θ̇t. Over a sample
//! `[t1, t2]` the increments are exact closed forms:
//! `∫C_b^s dt = S_c·I + (t_s − S_c)·UUᵀ − S_s·[U×]`, with
//! `S_c = ∫cosθ dt = t_s·cosθ_m·sinc(Δ/2)`, `S_s = ∫sinθ dt = t_s·sinθ_m·sinc(Δ/2)`,
//! θ_m the mid-sample angle and Δ = θ̇·t_s (written so, no difference of nearly equal sines).

use core::convert::Infallible;
use nalgebra::Vector3;
use rins_core::attitude::{dcm_from_euler, Euler};
use rins_core::earth::{normal_gravity_m_per_s2, omega_ie_n};
use rins_core::sensors::{ImuSample, ImuSensor, ImuStatus};

type Vec3 = Vector3<f64>;

/// A perfect IMU on a perfect table, on a static body.
#[derive(Clone, Debug)]
pub struct StaticSpinImu {
    axis_b: Vec3,
    rate_rad_per_s: f64,
    theta0_rad: f64,
    omega_ib_b: Vec3,
    f_b: Vec3,
    dt_s: f64,
    k: u64,
    /// Constant centripetal Δv of accelerometers off the axis, per sample (s frame).
    dv_lever_s: Vec3,
}

impl StaticSpinImu {
    /// A body at `lat_rad`, `height_m` with attitude `attitude_b`; the table turns at
    /// `rate_rad_per_s` about the unit vector `axis_b` from angle `theta0_rad`; samples
    /// every `dt_s`.
    pub fn new(
        lat_rad: f64,
        height_m: f64,
        attitude_b: Euler,
        axis_b: [f64; 3],
        rate_rad_per_s: f64,
        theta0_rad: f64,
        dt_s: f64,
    ) -> Self {
        let c_nb = dcm_from_euler(&attitude_b).transpose();
        let (s, c) = lat_rad.sin_cos();
        let g = normal_gravity_m_per_s2(s, height_m);
        Self {
            axis_b: Vec3::from(axis_b).normalize(),
            rate_rad_per_s,
            theta0_rad,
            // Static on the Earth: ω_ib = ω_ie, and the accelerometers feel −g^n.
            omega_ib_b: c_nb * omega_ie_n(s, c),
            f_b: c_nb * Vec3::new(0.0, 0.0, g),
            dt_s,
            k: 0,
            dv_lever_s: Vec3::zeros(),
        }
    }

    /// Puts the accelerometers at `r_s_m` (in s, m) from the table axis: at constant rate they
    /// also sense the centripetal `θ̇²·U×(U×r)` (docs/physics.md §5), constant in s.
    pub fn with_lever_arm(mut self, r_s_m: [f64; 3]) -> Self {
        let u = &self.axis_b;
        let w = self.rate_rad_per_s;
        self.dv_lever_s = u.cross(&u.cross(&Vec3::from(r_s_m))) * (w * w * self.dt_s);
        self
    }

    /// True table angle θ (rad) at the end of the last sample read.
    pub fn table_angle_rad(&self) -> f64 {
        self.angle_at(self.k as f64 * self.dt_s)
    }

    fn angle_at(&self, t_s: f64) -> f64 {
        self.theta0_rad + self.rate_rad_per_s * t_s
    }

    /// `∫ C_b^s dt · w` over the sample whose mid-angle is `theta_m`.
    fn integrate(&self, w: &Vec3, theta_m: f64) -> Vec3 {
        let half = 0.5 * self.rate_rad_per_s * self.dt_s;
        let sinc = if half.abs() < 1e-4 {
            1.0 - half * half / 6.0 * (1.0 - half * half / 20.0)
        } else {
            half.sin() / half
        };
        let (sm, cm) = theta_m.sin_cos();
        let (s_c, s_s) = (self.dt_s * cm * sinc, self.dt_s * sm * sinc);
        let u = &self.axis_b;
        w * s_c + u * ((self.dt_s - s_c) * u.dot(w)) - u.cross(w) * s_s
    }
}

impl ImuSensor for StaticSpinImu {
    type Error = Infallible;

    fn read_sample(&mut self) -> Result<ImuSample, Infallible> {
        let theta_m = self.angle_at((self.k as f64 + 0.5) * self.dt_s);
        let dtheta = self.integrate(&self.omega_ib_b, theta_m)
            + self.axis_b * (self.rate_rad_per_s * self.dt_s);
        let dvel = self.integrate(&self.f_b, theta_m) + self.dv_lever_s;
        let seq = self.k as u32;
        self.k += 1;
        Ok(ImuSample {
            dtheta_rad: [dtheta.x, dtheta.y, dtheta.z],
            dvel_m_per_s: [dvel.x, dvel.y, dvel.z],
            dt_s: self.dt_s,
            seq,
            status: ImuStatus::OK,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn increments_match_fine_quadrature() {
        let u = [-1.0 / 2f64.sqrt(), 0.0, 1.0 / 2f64.sqrt()];
        let mut imu = StaticSpinImu::new(0.7, 0.0, Euler::default(), u, 0.3, 0.1, 0.01);
        for _ in 0..3 {
            let _ = imu.read_sample();
        }
        let s = imu.read_sample().unwrap_or_else(|e| match e {});
        // Simpson with 200 panels: error ~ (t_s/200)⁴·θ̇⁴ — far below 1e-15 relative.
        let (t1, n) = (3.0 * 0.01, 200);
        let h = 0.01 / f64::from(n);
        let axis = Vec3::from(u).normalize();
        let mut acc = Vec3::zeros();
        for i in 0..=n {
            let t = t1 + h * f64::from(i);
            let c = rins_core::attitude::rodrigues(&axis, -(0.1 + 0.3 * t));
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            acc += c * imu.f_b * w;
        }
        acc *= h / 3.0;
        assert!((Vec3::from(s.dvel_m_per_s) - acc).norm() < 1e-15);
    }
}
