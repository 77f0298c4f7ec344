//! Synthetic IMUs implementing `rins_core::sensors::ImuSensor`.

mod static_spin;

pub use static_spin::StaticSpinImu;
