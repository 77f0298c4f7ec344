//! The application logic shared by the target and the host: the scenario, the per-sample
//! navigation step, the self-check and the report lines. The RTIC tasks in `main.rs` only
//! move data between these and the hardware, so a host run of this module reproduces the
//! target's numbers bit for bit.

pub mod checkpoint;
pub mod config;
pub mod control;
pub mod downlink;
pub mod liveness;
pub mod nav;
#[cfg(feature = "plant")]
pub mod replay;
#[cfg(feature = "plant")]
pub mod report;
#[cfg(feature = "plant")]
pub mod scenario;
#[cfg(feature = "plant")]
pub mod selfcheck;
pub mod uplink;
pub mod warm;
