//! Unit conversions used across the simulator, each defined once: multiply a value in the
//! named unit by the constant to get SI (rad, rad/s, m/s²).

use core::f64::consts::PI;

/// One degree (rad).
pub const DEG: f64 = PI / 180.0;
/// One arcsecond (rad).
pub const ARCSEC: f64 = DEG / 3600.0;
/// One degree per hour (rad/s).
pub const DEG_PER_H: f64 = DEG / 3600.0;
/// One µg (m/s²): 1e-6 of standard gravity, 9.80665 m/s² (the datasheet convention).
pub const UG: f64 = 9.80665e-6;
