//! Static-base coarse alignment, docs/physics.md §9: the double vector on the mean specific
//! force f̄^b and the mean body rate ω̄^b.
//!
//! Each sample is turned into b and the table rotation is removed (see [`super`]); the means
//! are time-weighted (`Σ Δθ_b / Σ dt`, `Σ Δv_b / Σ dt`). The solution is
//! `C_b^n = [f^n, f^n×ω^n, (f^n×ω^n)×f^n]·[f̄, f̄×ω̄, (f̄×ω̄)×f̄]ᵀ` (columns normalised), with
//! `f^n = [0, 0, g]` and `ω_ie^n = [0, ω_ie cosL, ω_ie sinL]`, then orthonormalised.
//!
//! Refusals ([`AlignError`]): non-finite data, a bad period, |L| > 89.9°, less than
//! [`AlignLimits::min_time_s`] or [`AlignLimits::min_samples`], a base that is not static
//! (RMS of the per-sample rate `Δθ_b/dt` about its mean above
//! [`AlignLimits::max_rate_rms_rad_per_s`], default 20·ω_ie) and a mean specific force off
//! gravity by more than [`AlignLimits::max_gravity_misfit`] (default 1 %).

use super::{AlignError, AlignField, AlignLimits};
use crate::earth::{normal_gravity_m_per_s2, omega_ie_n};
use crate::sensors::ImuSample;
use crate::{Mat3, Vec3};

/// Accumulates samples on a static base and solves `C_b^n`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StaticAlign {
    axis_b: Vec3,
    /// The outer axis in b on a two-axis table (then `axis_b` is the inner one).
    outer_axis_b: Option<Vec3>,
    limits: AlignLimits,
    /// `[0, 0, g]` (m/s²) and `ω_ie^n` (rad/s) at the known position.
    f_n_m_per_s2: Vec3,
    omega_ie_n_rad_per_s: Vec3,
    sum_dtheta_b_rad: Vec3,
    sum_dvel_b_m_per_s: Vec3,
    time_s: f64,
    samples: u32,
    /// Welford mean and summed squared deviation of the per-sample body rate.
    rate_mean_b_rad_per_s: Vec3,
    rate_m2_rad2_per_s2: f64,
}

impl StaticAlign {
    /// An empty aligner at latitude `lat_rad` and height `height_m`, table axis `axis_b`
    /// (unit, in b), with the default [`AlignLimits`].
    pub fn new(lat_rad: f64, height_m: f64, axis_b: &Vec3) -> Result<Self, AlignError> {
        Self::with_limits(lat_rad, height_m, axis_b, AlignLimits::default())
    }

    /// [`Self::new`] with explicit thresholds.
    pub fn with_limits(
        lat_rad: f64,
        height_m: f64,
        axis_b: &Vec3,
        limits: AlignLimits,
    ) -> Result<Self, AlignError> {
        super::check_position(lat_rad, height_m)?;
        let axis_b = super::check_axis(axis_b)?;
        limits.validate()?;
        let (s, c) = (libm::sin(lat_rad), libm::cos(lat_rad));
        Ok(Self {
            axis_b,
            outer_axis_b: None,
            limits,
            f_n_m_per_s2: Vec3::new(0.0, 0.0, normal_gravity_m_per_s2(s, height_m)),
            omega_ie_n_rad_per_s: omega_ie_n(s, c),
            sum_dtheta_b_rad: Vec3::zeros(),
            sum_dvel_b_m_per_s: Vec3::zeros(),
            time_s: 0.0,
            samples: 0,
            rate_mean_b_rad_per_s: Vec3::zeros(),
            rate_m2_rad2_per_s2: 0.0,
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
    /// On `Err` nothing changed.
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
        let (dtheta_b, dvel_b) = super::to_body(
            &self.axis_b,
            dtheta_s_rad,
            dvel_s_m_per_s,
            angle_start_rad,
            angle_end_rad,
        );
        self.accumulate(&dtheta_b, &dvel_b, dt_s);
        Ok(())
    }

    /// Adds one IMU sample on a two-axis table with both encoder angles, `[inner β, outer
    /// α]` (rad), at its start and its end.
    pub fn add_dual(
        &mut self,
        sample: &ImuSample,
        start_rad: [f64; 2],
        end_rad: [f64; 2],
    ) -> Result<(), AlignError> {
        self.add_increments_dual(
            &Vec3::from(sample.dtheta_rad),
            &Vec3::from(sample.dvel_m_per_s),
            sample.dt_s,
            start_rad,
            end_rad,
        )
    }

    /// [`Self::add_increments`] on a two-axis table: the increments are turned into b by the
    /// rule of (9.11) ([`super`]'s module doc). [`AlignError::TableAxes`] on a single-axis
    /// aligner; `OutOfRange` on [`AlignField::OuterAngle`] if the gimbals turned by more than
    /// [`super::MAX_TURN_PER_SAMPLE_RAD`] together within the sample. On `Err` nothing
    /// changed.
    pub fn add_increments_dual(
        &mut self,
        dtheta_s_rad: &Vec3,
        dvel_s_m_per_s: &Vec3,
        dt_s: f64,
        start_rad: [f64; 2],
        end_rad: [f64; 2],
    ) -> Result<(), AlignError> {
        let outer = super::two_axes(&self.outer_axis_b)?;
        super::check_sample_dual(dtheta_s_rad, dvel_s_m_per_s, dt_s, start_rad, end_rad)?;
        let (dtheta_b, dvel_b) = super::to_body_dual(
            &self.axis_b,
            &outer,
            start_rad,
            end_rad,
            dtheta_s_rad,
            dvel_s_m_per_s,
        )
        .ok_or(AlignError::OutOfRange {
            field: AlignField::OuterAngle,
        })?;
        self.accumulate(&dtheta_b, &dvel_b, dt_s);
        Ok(())
    }

    /// Adds one sample's increments in b (the table's turn removed) to the means.
    fn accumulate(&mut self, dtheta_b: &Vec3, dvel_b: &Vec3, dt_s: f64) {
        self.sum_dtheta_b_rad += dtheta_b;
        self.sum_dvel_b_m_per_s += dvel_b;
        self.time_s += dt_s;
        self.samples = self.samples.saturating_add(1);
        // Welford: the mean and the squared deviations of ω_k = Δθ_b/dt.
        let rate = dtheta_b / dt_s;
        let d = rate - self.rate_mean_b_rad_per_s;
        self.rate_mean_b_rad_per_s += d / f64::from(self.samples);
        self.rate_m2_rad2_per_s2 += d.dot(&(rate - self.rate_mean_b_rad_per_s));
    }

    /// Time collected (s).
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Samples collected.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// RMS of the per-sample body rate about its mean (rad/s): the "static" statistic.
    pub fn rate_rms_rad_per_s(&self) -> f64 {
        if self.samples == 0 {
            return 0.0;
        }
        libm::sqrt(self.rate_m2_rad2_per_s2.max(0.0) / f64::from(self.samples))
    }

    /// Mean specific force f̄^b (m/s²) and body rate ω̄_ib^b (rad/s) so far.
    pub fn means_b(&self) -> (Vec3, Vec3) {
        if self.time_s > 0.0 {
            (
                self.sum_dvel_b_m_per_s / self.time_s,
                self.sum_dtheta_b_rad / self.time_s,
            )
        } else {
            (Vec3::zeros(), Vec3::zeros())
        }
    }

    /// Solves the body attitude `C_b^n` (constant on a static base). Does not consume the
    /// data; more samples may be added and the solution repeated.
    pub fn solve(&self) -> Result<Mat3, AlignError> {
        let lim = &self.limits;
        if self.time_s < lim.min_time_s || self.samples < lim.min_samples {
            return Err(AlignError::TooLittleData {
                time_s: self.time_s,
                min_time_s: lim.min_time_s,
                samples: self.samples,
                min_samples: lim.min_samples,
            });
        }
        let rms = self.rate_rms_rad_per_s();
        if rms > lim.max_rate_rms_rad_per_s {
            return Err(AlignError::NotStatic {
                rate_rms_rad_per_s: rms,
                limit_rad_per_s: lim.max_rate_rms_rad_per_s,
            });
        }
        let (f_b, w_b) = self.means_b();
        let g = self.f_n_m_per_s2.z;
        let fm = f_b.norm();
        if libm::fabs(fm - g) > lim.max_gravity_misfit * g {
            return Err(AlignError::SpecificForce {
                magnitude_m_per_s2: fm,
                gravity_m_per_s2: g,
            });
        }
        super::double_vector(&self.f_n_m_per_s2, &self.omega_ie_n_rad_per_s, &f_b, &w_b)
    }
}
