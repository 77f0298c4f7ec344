//! The application logic shared by the target and the host: the scenario, the per-sample
//! navigation step, the self-check and the report lines. The RTIC tasks in `main.rs` only
//! move data between these and the hardware, so a host run of this module reproduces the
//! target's numbers bit for bit.

pub mod checkpoint;
pub mod control;
pub mod downlink;
pub mod liveness;
pub mod nav;
pub mod replay;
pub mod report;
pub mod scenario;
pub mod selfcheck;
pub mod uplink;
pub mod warm;
