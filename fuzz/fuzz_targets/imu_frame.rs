//! The IMU driver's burst-frame decoder (`Imu::init`, `Imu::read_burst`) over arbitrary
//! bytes (body and input layout: `src/imu.rs`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    rins_fuzz::imu::check(data);
});
