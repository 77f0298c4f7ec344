//! Synthetic IMUs implementing `rins_core::sensors::ImuSensor`.
//!
//! - [`StaticSpinImu`]: closed-form increments of a static body, table at constant rate;
//! - [`synth`]: increments of any trajectory with the table moving one servo tick at a time;
//! - [`errors`]: the sensor error model applied to them.

pub mod errors;
mod static_spin;
pub mod synth;

pub use errors::{ErrorModel, ImuErrors, TriadErrors};
pub use static_spin::StaticSpinImu;
pub use synth::Synth;
