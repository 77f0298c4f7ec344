//! Synthetic IMUs implementing `rins_core::sensors::ImuSensor`.
//!
//! - [`StaticSpinImu`]: closed-form increments of a static body, table at constant rate;
//! - [`DualStaticImu`]: a static body on a two-axis table (docs/physics.md §6.7);
//! - [`synth`]: increments of any trajectory with the table moving one servo tick at a time;
//! - [`errors`]: the sensor error model applied to them.

mod dual_static;
pub mod errors;
mod static_spin;
pub mod synth;

pub(crate) use dual_static::sensed_s;
pub use dual_static::{ConstantErrors, DualStaticImu};
pub use errors::{ErrorModel, ImuErrors, TriadErrors};
pub use static_spin::StaticSpinImu;
pub use synth::Synth;
