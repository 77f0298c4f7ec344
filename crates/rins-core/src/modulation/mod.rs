//! Rotation modulation analysis, docs/physics.md §6.
//!
//! - [`axis`]: the optimal axis `±(ε×∇)/|ε×∇|` (or its family) and the closed-form residual
//!   `U(Uᵀx)` of continuous rotation;
//! - [`scale_factor`]: the rate-driven terms `U(UᵀMU)θ̇` and their attitude integral;
//! - [`average`]: numerical cycle averages of `C_s^b` over any profile (dwell and
//!   acceleration phases included);
//! - [`residual`]: the residual of each sensor error for an axis and a schedule;
//! - [`dual`]: the same for a two-axis schedule (§6.7).

pub mod average;
pub mod axis;
pub mod dual;
pub mod residual;
pub mod scale_factor;

pub use average::CycleAverage;
pub use axis::{constant_residual_b, optimal_axis, OptimalAxis};
pub use dual::DualResiduals;
pub use residual::{Residuals, SensorErrors};
pub use scale_factor::{scale_factor_attitude_b, scale_factor_drift_b};
