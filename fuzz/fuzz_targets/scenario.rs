//! `rins_sim::scenario::parse` over arbitrary UTF-8 (body: `src/scenario.rs`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(src) = std::str::from_utf8(data) {
        rins_fuzz::scenario::check(src);
    }
});
