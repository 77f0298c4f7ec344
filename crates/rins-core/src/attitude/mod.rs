//! Attitude algebra, docs/physics.md §1.
//!
//! Conventions: a DCM `C_a^b` maps coordinates in frame a to frame b; the quaternion
//! `q_a^b` represents the same rotation (`v^b = q ⊗ v^a ⊗ q*`), Hamilton product.
//! Rotations are active and right-handed.

mod dcm;
mod euler;
mod rodrigues;
mod rotvec;

pub use dcm::{dcm_from_quat, quat_from_dcm, skew};
pub use euler::{dcm_from_euler, dcm_from_sines, euler_from_dcm, Euler};
pub use rodrigues::rodrigues;
pub use rotvec::{quat_from_rotvec, quat_from_small_rotvec, rotvec_from_quat};
