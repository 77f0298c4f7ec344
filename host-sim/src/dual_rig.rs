//! The simulated two-axis hardware: two servo-driven gimbals ([`SimTable`] each, with its own
//! encoder and scripted faults) and the IMU riding on them, on a static body
//! (docs/physics.md §6.7).
//!
//! As in [`crate::rig::Rig`], the controller ticks (both gimbals commanded for the next
//! tick), then the IMU delivers that tick's samples and both encoders are read at each
//! sample's end. Over a tick each gimbal's true motion is exactly quadratic in time (the
//! servo's constant acceleration), so within a sample `β(τ)` and `α(τ)` are quadratics and
//!
//! ```text
//! ω_is^s = C_b^s ω_ib^b + β̇·U_i + α̇·R(U_i, β)ᵀU_o,    f^s = C_b^s f^b,    C_s^b = R(U_o, α)R(U_i, β)
//! ```
//!
//! is integrated by 5-point Gauss–Legendre: a smooth function of angles quadratic in time, so
//! the rule's error is `O((θ̇h)^10)`, below f64 rounding at table rates. The increments then
//! go through the scenario's [`ErrorModel`].

use nalgebra::Vector3;
use rins_core::attitude::{dcm_from_euler, Euler};
use rins_core::earth::{normal_gravity_m_per_s2, omega_ie_n};
use rins_core::modulation::average::GL5;
use rins_core::sensors::{ImuSample, ImuStatus};

use crate::imu::sensed_s;
use crate::imu::ErrorModel;
use crate::table::{SimTable, TickMotion};

type Vec3 = Vector3<f64>;

/// Both gimbals and the IMU on a static body.
#[derive(Clone, Debug)]
pub struct DualRig {
    inner: SimTable,
    outer: SimTable,
    inner_axis_g: Vec3,
    outer_axis_b: Vec3,
    omega_ib_b: Vec3,
    f_b: Vec3,
    errors: ErrorModel,
    dt_s: f64,
    samples_per_tick: u32,
    k: u64,
    /// Sample index within the servo tick.
    j: u32,
    sample: ImuSample,
}

/// Where a gimbal is `s` into a sample that starts with motion `m`: angle and rate.
fn at(m: &TickMotion, s: f64) -> (f64, f64) {
    let a = m.accel_rad_per_s2;
    (
        m.theta0_rad + s * (m.rate0_rad_per_s + 0.5 * a * s),
        m.rate0_rad_per_s + a * s,
    )
}

impl DualRig {
    /// A static body at `lat_rad` (height 0) with attitude `att`, the inner gimbal turning
    /// about `inner_axis_g` (in the outer gimbal's frame) and the outer about `outer_axis_b`,
    /// `samples_per_tick` samples of `dt_s` per servo tick.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        lat_rad: f64,
        att: Euler,
        (inner, outer): (SimTable, SimTable),
        (inner_axis_g, outer_axis_b): (Vec3, Vec3),
        errors: ErrorModel,
        dt_s: f64,
        samples_per_tick: u32,
    ) -> Self {
        let c_nb = dcm_from_euler(&att).transpose();
        let g = normal_gravity_m_per_s2(lat_rad.sin(), 0.0);
        Self {
            inner,
            outer,
            inner_axis_g,
            outer_axis_b,
            omega_ib_b: c_nb * omega_ie_n(lat_rad.sin(), lat_rad.cos()),
            f_b: c_nb * Vec3::new(0.0, 0.0, g),
            errors,
            dt_s,
            samples_per_tick: samples_per_tick.max(1),
            k: 0,
            j: 0,
            sample: ImuSample {
                dtheta_rad: [0.0; 3],
                dvel_m_per_s: [0.0; 3],
                dt_s,
                seq: 0,
                status: ImuStatus::OK,
            },
        }
    }

    /// Both gimbals, as `MotorDriver`s: (inner, outer).
    pub fn tables_mut(&mut self) -> (&mut SimTable, &mut SimTable) {
        (&mut self.inner, &mut self.outer)
    }

    /// Time at the end of the last sample (s).
    pub fn time_s(&self) -> f64 {
        self.k as f64 * self.dt_s
    }

    /// The next sample is the first of a servo tick.
    pub fn at_tick_start(&self) -> bool {
        self.j == 0
    }

    /// `∫ω_is^s dt`, `∫f^s dt` over one sample whose gimbals start with `mi`, `mo`.
    fn integrate(&self, mi: &TickMotion, mo: &TickMotion) -> (Vec3, Vec3) {
        let half = 0.5 * self.dt_s;
        let (mut w, mut f) = (Vec3::zeros(), Vec3::zeros());
        for (x, wt) in GL5 {
            let s = half * (1.0 + x);
            let ((b, db), (a, da)) = (at(mi, s), at(mo, s));
            let axes = (&self.inner_axis_g, &self.outer_axis_b);
            let (dw, df) = sensed_s(axes, &self.omega_ib_b, &self.f_b, (a, b), (da, db));
            w += dw * wt;
            f += df * wt;
        }
        (w * half, f * half)
    }

    /// The next sample (both gimbals move on; the encoders then read its end).
    pub fn next_sample(&mut self) -> &ImuSample {
        let tau = f64::from(self.j) * self.dt_s;
        let (mi, mo) = if self.j == 0 {
            (*self.inner.motion_ref(), *self.outer.motion_ref())
        } else {
            (self.inner.motion_at(tau), self.outer.motion_at(tau))
        };
        let (dth, dv) = self.integrate(&mi, &mo);
        let (dtheta_rad, dvel_m_per_s) = self.errors.measure(&dth, &dv, self.dt_s);
        self.sample = ImuSample {
            dtheta_rad,
            dvel_m_per_s,
            dt_s: self.dt_s,
            seq: self.k as u32,
            status: ImuStatus::OK,
        };
        self.k += 1;
        self.j += 1;
        if self.j == self.samples_per_tick {
            self.j = 0;
            self.inner.advance();
            self.outer.advance();
        } else {
            let tau = f64::from(self.j) * self.dt_s;
            self.inner.set_time_in_tick(tau);
            self.outer.set_time_in_tick(tau);
        }
        &self.sample
    }
}
