//! Cycle averages and residuals of a two-axis schedule (docs/physics.md §6.7).
//!
//! Only one gimbal moves at a time, so over a step of the inner gimbal (outer held at α)
//! `C_s^b = R(U_o, α)·R(U_i, β)·R(U_i, δ(t))`, and over a step of the outer one (inner held
//! at β) `C_s^b = R(U_o, α)·R(U_o, δ(t))·R(U_i, β)`, δ running from 0 over the step. The
//! step's integrals `J = ∫R(U, δ)dt` and `J_r = ∫δ̇ R(U, δ)dt` are the single-axis ones
//! ([`CycleAverage`] over that step, exact for dwells and cruises, quadrature on the ramps),
//! so
//!
//! ```text
//! ⟨C_s^b⟩ = (1/T) Σ_inner R_o R_i J  +  (1/T) Σ_outer R_o J R_i                       (6.15)
//! ⟨C_s^b M ω_bs^s⟩ = (1/T) Σ_inner R_o R_i J_r M U_i
//!                  + (1/T) Σ_outer R_o J_r R_i M R_iᵀ U_o                             (6.16)
//! ```
//!
//! (6.16) is the rate-driven drift: the table's own rate in s, `ω_bs^s`, is `δ̇U_i` on an
//! inner step and `δ̇R_iᵀU_o` on an outer one, and the gyro error matrix M turns it into a
//! drift. Dwells are steps with `J = T_k·I`, `J_r = 0`.

use super::average::CycleAverage;
use super::residual::SensorErrors;
use crate::attitude::rodrigues;
use crate::turntable::dual::{DualSchedule, Gimbal};
use crate::turntable::Segment;
use crate::{Mat3, Vec3};

/// The residuals of a two-axis schedule, in b.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DualResiduals {
    /// `⟨C_s^b⟩·ε` (rad/s).
    pub drift_b: Vec3,
    /// `⟨C_s^b⟩·∇` (m/s²).
    pub bias_b: Vec3,
    /// `⟨C_s^b M ω_bs^s⟩` (rad/s): scale factor and misalignment on the table's rates.
    pub rate_drift_b: Vec3,
    /// `⟨C_s^b⟩`.
    pub c_sb_mean: Mat3,
    /// The period (s): one cycle (the moves close by construction).
    pub period_s: f64,
}

impl DualResiduals {
    /// (6.15) and (6.16) over one cycle of `schedule`.
    pub fn of(schedule: &DualSchedule, errors: &SensorErrors) -> Self {
        let (ui, uo) = (schedule.inner_axis_g(), schedule.outer_axis_b());
        let m = errors.gyro_matrix_s;
        let mut c_sum = Mat3::zeros();
        let mut r_sum = Vec3::zeros();
        let mut total_s = 0.0;
        for ts in schedule.timed_steps() {
            let avg = CycleAverage::of_one_cycle(&ts.profile);
            let dt = avg.duration_s;
            let (r_o, r_i) = (rodrigues(&uo, ts.alpha0_rad), rodrigues(&ui, ts.beta0_rad));
            let moving = matches!(ts.step.segment, Segment::Rotate { .. });
            match (ts.step.gimbal, moving) {
                (Gimbal::Inner, true) => {
                    let j = avg.c_sb_mean(&ui) * dt;
                    let jr = avg.rate_c_sb_mean(&ui) * dt;
                    c_sum += r_o * r_i * j;
                    r_sum += r_o * r_i * jr * (m * ui);
                }
                (Gimbal::Outer, true) => {
                    let j = avg.c_sb_mean(&uo) * dt;
                    let jr = avg.rate_c_sb_mean(&uo) * dt;
                    c_sum += r_o * j * r_i;
                    r_sum += r_o * jr * r_i * m * r_i.transpose() * uo;
                }
                (_, false) => c_sum += r_o * r_i * dt,
            }
            total_s += dt;
        }
        let c_sb_mean = if total_s > 0.0 {
            c_sum / total_s
        } else {
            Mat3::identity()
        };
        let rate_drift_b = if total_s > 0.0 {
            r_sum / total_s
        } else {
            Vec3::zeros()
        };
        Self {
            drift_b: c_sb_mean * errors.drift_s,
            bias_b: c_sb_mean * errors.bias_s,
            rate_drift_b,
            c_sb_mean,
            period_s: total_s,
        }
    }
}
