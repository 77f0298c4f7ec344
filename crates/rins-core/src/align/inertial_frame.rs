//! Swaying-base coarse alignment by the inertial-frame method, docs/physics.md §9.
//!
//! Frames frozen in inertial space at the first sample: is0 (the s frame), ib0 (the b frame,
//! `C_{is0}^{ib0} = C_s^b(θ_0)`) and n0 (the n frame). With the position fixed and no
//! lever-arm motion the specific force is `f^n = [0, 0, g]` at every instant, so
//!
//! - `V^{n0}(t) = ∫₀ᵗ C_n^{n0}(τ)·[0, 0, g] dτ`, `C_n^{n0}(τ) = R(u, ω_ie τ)`,
//!   `u = [0, cosL, sinL]`, in closed form:
//!   `g·[cosL(1 − cos ωt)/ω, sinL cosL (t − sin ωt/ω), sin ωt/ω + sin²L (t − sin ωt/ω)]`;
//! - `V^{is0}(t) = ∫₀ᵗ C_s^{is0}(τ)·f^s dτ` from the data: `C_s^{is0}` integrated from Δθ_s
//!   with the one-sample coning term `(1/12)Δθ_{k−1}×Δθ_k`, and Δv_s with the rotation
//!   `½Δθ×Δv + (1/6)Δθ×(Δθ×Δv)` and sculling `(1/12)(Δθ_{k−1}×Δv_k + Δv_{k−1}×Δθ_k)` terms.
//!
//! `V^{n0}(t) = C_{is0}^{n0}·V^{is0}(t)` at every t; the double vector between the instants
//! t1 (the first sample end at or after the `t1_s` given to [`InertialAlign::new`]) and the
//! last sample end t2 gives `C_{is0}^{n0}` (the t2 pair is the primary vector). The body
//! attitude at t2 follows from the Earth's rotation and the integrated attitude:
//! `C_b^n(t2) = R(u, ω_ie t2)ᵀ·C_{is0}^{n0}·C_s^{is0}(t2)·R(U, θ(t2))ᵀ`; on a two-axis table
//! ([`InertialAlign::with_outer_axis`]) the last factor is `C_s^b(β(t2), α(t2))ᵀ` of (6.14).
//!
//! The table rotation is inside Δθ_s and is taken out by the encoder angle at t2 (the s→b
//! turn of [`super`]'s module doc done once, at the end). Refusals: non-finite data, bad
//! period, |L| > 89.9°, too little data (t2 < [`AlignLimits::min_time_s`], fewer than
//! [`AlignLimits::min_samples`], t1 not reached, or `t2 − t1 < t1/4`), parallel vectors.

use super::{AlignError, AlignField, AlignLimits};
use crate::attitude::{dcm_from_quat, quat_from_rotvec, rodrigues};
use crate::earth::normal_gravity_m_per_s2;
use crate::sensors::ImuSample;
use crate::{Mat3, Quat, Vec3};

/// Accumulates samples on a swaying base and solves `C_b^n` at the last sample.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct InertialAlign {
    axis_b: Vec3,
    /// The outer axis in b on a two-axis table (then `axis_b` is the inner one).
    outer_axis_b: Option<Vec3>,
    limits: AlignLimits,
    sin_lat: f64,
    cos_lat: f64,
    g_m_per_s2: f64,
    t1_target_s: f64,
    /// `q_s^{is0}` and `V^{is0}` (m/s) at the last sample end.
    q_s_is0: Quat,
    v_is0_m_per_s: Vec3,
    prev_dtheta_rad: Vec3,
    prev_dvel_m_per_s: Vec3,
    /// Encoder angle at the last sample end (rad).
    angle_end_rad: f64,
    /// The outer encoder angle at the last sample end (rad; 0 on one axis).
    outer_angle_end_rad: f64,
    time_s: f64,
    samples: u32,
    /// `(t1, V^{is0}(t1))` once t1 is passed.
    snapshot: Option<(f64, Vec3)>,
}

impl InertialAlign {
    /// An empty aligner at latitude `lat_rad`, height `height_m`, table axis `axis_b` (unit,
    /// in b), taking its first vector at `t1_s` (> 0; half the planned span is the usual
    /// choice), with the default [`AlignLimits`] (only the time and sample minima apply).
    pub fn new(lat_rad: f64, height_m: f64, axis_b: &Vec3, t1_s: f64) -> Result<Self, AlignError> {
        Self::with_limits(lat_rad, height_m, axis_b, t1_s, AlignLimits::default())
    }

    /// [`Self::new`] with explicit thresholds.
    pub fn with_limits(
        lat_rad: f64,
        height_m: f64,
        axis_b: &Vec3,
        t1_s: f64,
        limits: AlignLimits,
    ) -> Result<Self, AlignError> {
        super::check_position(lat_rad, height_m)?;
        let axis_b = super::check_axis(axis_b)?;
        limits.validate()?;
        if !t1_s.is_finite() {
            return Err(AlignError::NonFinite {
                field: AlignField::FirstInstant,
            });
        }
        if t1_s <= 0.0 {
            return Err(AlignError::OutOfRange {
                field: AlignField::FirstInstant,
            });
        }
        let (s, c) = (libm::sin(lat_rad), libm::cos(lat_rad));
        Ok(Self {
            axis_b,
            outer_axis_b: None,
            limits,
            sin_lat: s,
            cos_lat: c,
            g_m_per_s2: normal_gravity_m_per_s2(s, height_m),
            t1_target_s: t1_s,
            q_s_is0: Quat::identity(),
            v_is0_m_per_s: Vec3::zeros(),
            prev_dtheta_rad: Vec3::zeros(),
            prev_dvel_m_per_s: Vec3::zeros(),
            angle_end_rad: 0.0,
            outer_angle_end_rad: 0.0,
            time_s: 0.0,
            samples: 0,
            snapshot: None,
        })
    }

    /// The same aligner on a two-axis table whose outer axis in b is `outer_axis_b` (unit;
    /// the inner axis given to the constructor is then in the outer gimbal's frame,
    /// docs/physics.md (6.14)). It takes samples by [`Self::add_dual`] only. Refused
    /// (`OutOfRange` on [`AlignField::OuterAxis`]) once it holds a sample.
    pub fn with_outer_axis(self, outer_axis_b: &Vec3) -> Result<Self, AlignError> {
        let outer = super::check_outer_axis(&self.axis_b, outer_axis_b, self.samples)?;
        Ok(Self {
            outer_axis_b: Some(outer),
            ..self
        })
    }

    /// Adds one IMU sample on a two-axis table with both encoder angles, `[inner β, outer
    /// α]` (rad), at its start and its end. Only the end angles are used; all are checked.
    /// [`AlignError::TableAxes`] on a single-axis aligner. On `Err` nothing changed.
    pub fn add_dual(
        &mut self,
        sample: &ImuSample,
        start_rad: [f64; 2],
        end_rad: [f64; 2],
    ) -> Result<(), AlignError> {
        super::two_axes(&self.outer_axis_b)?;
        let (th, dv) = (
            Vec3::from(sample.dtheta_rad),
            Vec3::from(sample.dvel_m_per_s),
        );
        super::check_sample_dual(&th, &dv, sample.dt_s, start_rad, end_rad)?;
        self.integrate(&th, &dv, sample.dt_s, end_rad);
        Ok(())
    }

    /// Adds one IMU sample with the encoder angles at its start and end (rad).
    pub fn add(
        &mut self,
        sample: &ImuSample,
        angle_start_rad: f64,
        angle_end_rad: f64,
    ) -> Result<(), AlignError> {
        self.add_increments(
            &Vec3::from(sample.dtheta_rad),
            &Vec3::from(sample.dvel_m_per_s),
            sample.dt_s,
            angle_start_rad,
            angle_end_rad,
        )
    }

    /// Adds one sample given as increments in s: Δθ_s (rad), Δv_s (m/s) over `dt_s`.
    /// Only the end angle is used (the table's rotation is in Δθ_s); the start angle is
    /// checked. On `Err` nothing changed.
    pub fn add_increments(
        &mut self,
        dtheta_s_rad: &Vec3,
        dvel_s_m_per_s: &Vec3,
        dt_s: f64,
        angle_start_rad: f64,
        angle_end_rad: f64,
    ) -> Result<(), AlignError> {
        super::check_one_axis(&self.outer_axis_b)?;
        super::check_sample(
            dtheta_s_rad,
            dvel_s_m_per_s,
            dt_s,
            angle_start_rad,
            angle_end_rad,
        )?;
        self.integrate(dtheta_s_rad, dvel_s_m_per_s, dt_s, [angle_end_rad, 0.0]);
        Ok(())
    }

    /// One checked sample into `q_s^{is0}` and `V^{is0}`; `end_rad = [inner, outer]`.
    fn integrate(
        &mut self,
        dtheta_s_rad: &Vec3,
        dvel_s_m_per_s: &Vec3,
        dt_s: f64,
        end_rad: [f64; 2],
    ) {
        let (th, dv) = (dtheta_s_rad, dvel_s_m_per_s);
        let (th0, dv0) = (&self.prev_dtheta_rad, &self.prev_dvel_m_per_s);
        let dv_sf = dv
            + th.cross(dv) * 0.5
            + th.cross(&th.cross(dv)) * (1.0 / 6.0)
            + (th0.cross(dv) + dv0.cross(th)) * (1.0 / 12.0);
        let phi = th + th0.cross(th) * (1.0 / 12.0);
        let v = self.v_is0_m_per_s + dcm_from_quat(&self.q_s_is0) * dv_sf;
        let q = self.q_s_is0 * quat_from_rotvec(&phi);
        let q = q * (1.0 / q.norm());
        let t = self.time_s + dt_s;
        self.v_is0_m_per_s = v;
        self.q_s_is0 = q;
        self.prev_dtheta_rad = *th;
        self.prev_dvel_m_per_s = *dv;
        [self.angle_end_rad, self.outer_angle_end_rad] = end_rad;
        self.time_s = t;
        self.samples = self.samples.saturating_add(1);
        if self.snapshot.is_none() && t >= self.t1_target_s {
            self.snapshot = Some((t, v));
        }
    }

    /// Time collected (s).
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Samples collected.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// `V^{n0}(t)` (m/s), the closed form of the module doc.
    fn v_n0(&self, t_s: f64) -> Vec3 {
        let w = crate::earth::WGS84_OMEGA_IE_RAD_PER_S;
        let x = w * t_s;
        let sh = libm::sin(0.5 * x);
        let one_minus_cos = 2.0 * sh * sh;
        // t − sin(ωt)/ω = (x − sin x)/ω, by its series while x is small (no cancellation).
        let x2 = x * x;
        let x_minus_sin = if x2 < 1e-2 {
            x * x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0)))
        } else {
            x - libm::sin(x)
        };
        let a = x_minus_sin / w;
        let (s, c, g) = (self.sin_lat, self.cos_lat, self.g_m_per_s2);
        Vec3::new(
            g * c * one_minus_cos / w,
            g * s * c * a,
            g * (libm::sin(x) / w + s * s * a),
        )
    }

    /// Solves the body attitude `C_b^n` at the last sample end. Does not consume the data.
    pub fn solve(&self) -> Result<Mat3, AlignError> {
        let lim = &self.limits;
        let too_little = AlignError::TooLittleData {
            time_s: self.time_s,
            min_time_s: lim.min_time_s.max(self.t1_target_s * 1.25),
            samples: self.samples,
            min_samples: lim.min_samples,
        };
        if self.time_s < lim.min_time_s || self.samples < lim.min_samples {
            return Err(too_little);
        }
        let Some((t1, v1_is0)) = self.snapshot else {
            return Err(too_little);
        };
        let t2 = self.time_s;
        if t2 - t1 < 0.25 * t1 {
            return Err(too_little);
        }
        let c_is0_n0 =
            super::double_vector(&self.v_n0(t2), &self.v_n0(t1), &self.v_is0_m_per_s, &v1_is0)?;
        let u = Vec3::new(0.0, self.cos_lat, self.sin_lat);
        let c_n_n0 = rodrigues(&u, crate::earth::WGS84_OMEGA_IE_RAD_PER_S * t2);
        let c_sb = match &self.outer_axis_b {
            None => rodrigues(&self.axis_b, self.angle_end_rad),
            Some(outer) => super::c_sb_dual(
                &self.axis_b,
                outer,
                [self.angle_end_rad, self.outer_angle_end_rad],
            ),
        };
        let c_bn = c_n_n0.transpose() * c_is0_n0 * dcm_from_quat(&self.q_s_is0) * c_sb.transpose();
        Ok(super::orthonormalise(&c_bn))
    }
}
