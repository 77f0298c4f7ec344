//! The discrete two-speed strapdown mechanisation, docs/physics.md §3–§4.
//!
//! - [`subsamples`]: the N incremental IMU samples of one update;
//! - [`coning`]: attitude increment φ with multi-sample coning compensation;
//! - [`sculling`]: specific-force velocity increment with rotation and sculling terms;
//! - [`frame_rotation`]: the n-frame rotation during the update, to second order;
//! - [`update`]: attitude, velocity and position at the update rate, with Earth and
//!   transport rates at the mid-interval;
//! - [`vertical`]: free, held or damped vertical channel.

pub mod coning;
pub mod frame_rotation;
pub mod sculling;
pub mod subsamples;
pub mod update;
pub mod vertical;

pub use coning::{coning_rotation_vector, MAX_SUBSAMPLES};
pub use sculling::velocity_increment_s;
pub use subsamples::{Interval, SubsampleMark, Subsamples};
pub use update::{Diverged, Mechanisation, NavState};
pub use vertical::Vertical;
