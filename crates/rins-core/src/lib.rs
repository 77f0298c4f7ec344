//! # rins-core — the navigation core of a rotary strapdown INS
//!
//! `#![no_std]`, no allocation, no panics on any input. The module tree follows
//! `docs/physics.md`:
//!
//! | module | docs/physics.md |
//! |---|---|
//! | [`attitude`] | §1 frames, quaternions, DCMs, Euler angles, Rodrigues |
//! | [`earth`] | §2 WGS-84 radii, rates and normal gravity |
//! | [`strapdown`] | §3–§4 the discrete two-speed mechanisation |
//! | [`sensors`], [`motor`] | the hardware seams: IMU and turntable |
//! | [`turntable`] | §5 rotation schedules, the trapezoidal profile, the table controller |
//! | [`modulation`] | §6 the optimal axis, cycle averages of C_s^b, residuals, scale factor |
//! | [`ins`] | the fixed-rate loop that validates input and runs §4 every N samples |
//! | [`align`] | §9 coarse alignment: static double vector, inertial-frame (swaying base) |
//! | [`filter`] | §10 the 15-state error-state Kalman filter: model, updates, feedback |
//! | [`navigator`] | §9–§10 the mode machine CoarseAlign → FineAlign → Navigate |
//!
//! Frames: n is ENU, b is RFU, s is the IMU frame riding on the table
//! (`C_s^b = R(U, θ)`). Errors are computed − true.
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
// No panic reachable from any input: these are errors in the library (tests may use them).
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing,
        clippy::todo,
        clippy::unimplemented,
        clippy::unreachable
    )
)]

pub mod align;
pub mod attitude;
pub mod earth;
pub mod filter;
pub mod ins;
pub mod modulation;
pub mod motor;
pub mod navigator;
pub mod sensors;
pub mod strapdown;
pub mod turntable;

/// The public face in one import.
pub mod prelude {
    pub use crate::attitude::{
        dcm_from_euler, dcm_from_quat, euler_from_dcm, quat_from_dcm, quat_from_rotvec, rodrigues,
        rotvec_from_quat, Euler,
    };
    pub use crate::earth::{Earth, WGS84_A_M, WGS84_E2, WGS84_OMEGA_IE_RAD_PER_S};
    pub use crate::ins::{
        ConfigError, ConfigField, InitialState, Ins, InsConfig, InsError, SampleField, Solution,
        SolutionStatus, Step,
    };
    pub use crate::motor::{MotorDriver, MotorFault, MotorStatus, TableCommand};
    pub use crate::sensors::{ImuSample, ImuSensor, ImuStatus};
    pub use crate::strapdown::{NavState, Vertical};
    pub use crate::turntable::{
        ControllerConfig, Schedule, Segment, TableController, TableFault, TableMode,
    };
}

/// Vector type used throughout the core (f64, 3 components).
pub type Vec3 = nalgebra::Vector3<f64>;
/// 3×3 matrix type (direction cosine matrices).
pub type Mat3 = nalgebra::Matrix3<f64>;
/// Quaternion type, `[w, x, y, z]` with Hamilton product.
pub type Quat = nalgebra::Quaternion<f64>;
