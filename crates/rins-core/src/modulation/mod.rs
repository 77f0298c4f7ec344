//! Rotation modulation analysis, physics.md §6 (issue 3; so far: the optimal axis).

mod axis;

pub use axis::{constant_residual_b, optimal_axis, OptimalAxis};
