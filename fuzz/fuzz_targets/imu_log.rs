//! The IMU log readers over arbitrary bytes (body: `src/imu_log.rs`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    rins_fuzz::imu_log::check(data);
});
