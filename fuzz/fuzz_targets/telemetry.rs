//! `rins_telemetry::decode` and `FrameSplitter::push` over arbitrary bytes (body:
//! `src/telemetry.rs`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    rins_fuzz::telemetry::check(data);
});
