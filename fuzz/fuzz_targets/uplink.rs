//! `rins_telemetry::decode_uplink`, `UplinkSplitter::push` and `Uplink::validate` over
//! arbitrary bytes (body: `src/uplink.rs`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    rins_fuzz::uplink::check(data);
});
