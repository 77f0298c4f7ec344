//! WGS-84 defining constants (NIMA TR8350.2), docs/physics.md §2.

/// Semi-major axis a (m).
pub const WGS84_A_M: f64 = 6_378_137.0;
/// Flattening f.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
/// First eccentricity squared e² = f(2 − f).
pub const WGS84_E2: f64 = WGS84_F * (2.0 - WGS84_F);
/// Earth rotation rate ω_ie (rad/s).
pub const WGS84_OMEGA_IE_RAD_PER_S: f64 = 7.292_115_146_7e-5;
