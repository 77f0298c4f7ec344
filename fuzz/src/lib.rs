//! Bodies of the cargo-fuzz targets (one module per target) and the deterministic mutator
//! of the stable smoke tests. Each body is also compiled into its crate's
//! `tests/fuzz_smoke.rs` with `#[path]`, so CI runs exactly what the fuzzer runs.

pub mod imu;
pub mod imu_log;
pub mod mutate;
pub mod scenario;
pub mod telemetry;
pub mod uplink;
