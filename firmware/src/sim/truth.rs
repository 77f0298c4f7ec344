//! Exact increments of a static body with the IMU turning about U at a constant rate.
//!
//! With θ(t) = θ0 + θ̇t and `C_b^s = R(U, −θ) = cosθ·I + (1 − cosθ)·UUᵀ − sinθ·[U×]`
//! (docs/physics.md §1, §5), a constant vector w in b integrates over one sample to
//! `∫C_b^s w dt = S_c·w + (t_s − S_c)·U(U·w) − S_s·(U×w)`, where
//! `S_c = t_s·cosθ_m·sinc(θ̇t_s/2)`, `S_s = t_s·sinθ_m·sinc(θ̇t_s/2)` and θ_m is the angle at
//! mid-sample. Then `Δθ = ∫C_b^s ω_ib^b dt + θ̇t_s·U` and `Δv = ∫C_b^s f^b dt`.

use rins_core::attitude::{dcm_from_euler, Euler};
use rins_core::earth::{normal_gravity_m_per_s2, omega_ie_n};
use rins_core::Vec3;

/// The scenario's truth.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticSpin {
    axis_b: Vec3,
    rate_rad_per_s: f64,
    theta0_rad: f64,
    omega_ib_b: Vec3,
    f_b: Vec3,
    dt_s: f64,
    sinc_half: f64,
}

/// sin(x)/x, by its series where the quotient loses digits.
fn sinc(x: f64) -> f64 {
    if libm::fabs(x) < 1e-4 {
        let x2 = x * x;
        1.0 - x2 / 6.0 * (1.0 - x2 / 20.0)
    } else {
        libm::sin(x) / x
    }
}

impl StaticSpin {
    /// A body at rest at `lat_rad`, `height_m` with attitude `attitude_b`, the table turning
    /// at `rate_rad_per_s` about the unit `axis_b` from `theta0_rad`, sampled every `dt_s`.
    pub fn new(
        lat_rad: f64,
        height_m: f64,
        attitude_b: &Euler,
        axis_b: [f64; 3],
        rate_rad_per_s: f64,
        theta0_rad: f64,
        dt_s: f64,
    ) -> Self {
        let c_nb = dcm_from_euler(attitude_b).transpose();
        let (s, c) = libm::sincos(lat_rad);
        let g = normal_gravity_m_per_s2(s, height_m);
        Self {
            axis_b: Vec3::from(axis_b),
            rate_rad_per_s,
            theta0_rad,
            // At rest: ω_ib = ω_ie, and the accelerometers sense the reaction to gravity.
            omega_ib_b: c_nb * omega_ie_n(s, c),
            f_b: c_nb * Vec3::new(0.0, 0.0, g),
            dt_s,
            sinc_half: sinc(0.5 * rate_rad_per_s * dt_s),
        }
    }

    /// Table angle θ at `t_s` (rad, not wrapped).
    pub fn angle_rad(&self, t_s: f64) -> f64 {
        self.theta0_rad + self.rate_rad_per_s * t_s
    }

    /// Time at the start of sample `k` (s).
    pub fn time_s(&self, k: u32) -> f64 {
        f64::from(k) * self.dt_s
    }

    /// Exact (Δθ, Δv) of sample `k`, over `[k·t_s, (k+1)·t_s]`.
    pub fn increments(&self, k: u32) -> (Vec3, Vec3) {
        let theta_m = self.angle_rad((f64::from(k) + 0.5) * self.dt_s);
        let (sm, cm) = libm::sincos(theta_m);
        let s_c = self.dt_s * cm * self.sinc_half;
        let s_s = self.dt_s * sm * self.sinc_half;
        let u = &self.axis_b;
        let integrate = |w: &Vec3| w * s_c + u * ((self.dt_s - s_c) * u.dot(w)) - u.cross(w) * s_s;
        let dtheta = integrate(&self.omega_ib_b) + u * (self.rate_rad_per_s * self.dt_s);
        (dtheta, integrate(&self.f_b))
    }

    /// Sample period (s).
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }
}
