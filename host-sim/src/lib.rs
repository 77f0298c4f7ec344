//! # rins-sim — the host simulator of the rins rotary INS
//!
//! It feeds the very code that runs on the turntable controller (`rins-core`) with
//! synthetic IMU data on a PC. So far it has:
//! - [`imu::StaticSpinImu`]: exact increments (docs/physics.md §5) of a static body on the
//!   rotating Earth, the IMU turning at a constant rate about a table axis U;
//! - [`static_run`]: the whole loop over such a run, with its navigation errors.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod alignment;
pub mod calibration;
pub mod campaign;
pub mod delivery;
pub mod design;
pub mod dual_rig;
pub mod dual_run;
pub mod errors;
pub mod export;
pub mod imu;
pub mod log;
pub mod monitor;
pub mod output;
pub mod paper;
pub mod plot;
pub mod replay;
pub mod replay_output;
pub mod rig;
pub mod run;
pub mod scenario;
pub mod static_run;
pub mod table;
pub mod table_trace;
pub mod telemetry;
pub mod truth;
pub mod units;
