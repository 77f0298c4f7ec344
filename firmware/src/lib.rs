//! # rins-firmware — the Cortex-M7 turntable controller
//!
//! The library holds everything that is not wiring: the drivers ([`drivers`]), the QEMU
//! board's simulated plant ([`sim`]) and the application logic ([`app`]): the per-sample
//! navigation step, the controller tick, the self-check and the report lines. It builds for
//! `thumbv7em-none-eabihf` and, for its tests, on the host:
//!
//! ```text
//! cargo test --target x86_64-unknown-linux-gnu --lib --tests
//! ```
//!
//! The RTIC application (`src/main.rs`) and the bench (`src/bin/bench.rs`) are target-only;
//! the device support they need ([`pac`], [`board`]) is compiled for the target only.
//!
//! `unsafe` is denied everywhere and allowed only in the register-level modules ([`pac`]:
//! the vector table and the interrupt numbers; [`board`]: memory-mapped peripherals), each
//! use with its `// SAFETY:` line.
#![cfg_attr(not(test), no_std)]
#![deny(unsafe_code)]
#![deny(missing_docs)]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing,
        clippy::todo,
        clippy::unimplemented
    )
)]

pub mod app;
pub mod drivers;
#[cfg(feature = "plant")]
pub mod sim;

#[cfg(target_os = "none")]
pub mod board;
#[cfg(target_os = "none")]
pub mod pac;

pub use rins_core;
pub use rins_telemetry;

/// Size of the navigation loop object on the target, in bytes.
pub const INS_SIZE_BYTES: usize = core::mem::size_of::<rins_core::ins::Ins>();

/// One N = 2 update behind a non-inlined boundary, so its stack frame can be measured
/// (`-Z emit-stack-sizes`) and its instructions counted on the target (the bench).
#[inline(never)]
pub fn one_update(
    mech: &mut rins_core::strapdown::Mechanisation,
    interval: &rins_core::strapdown::Interval<'_>,
) -> Result<(), rins_core::strapdown::Diverged> {
    mech.step(interval)
}

/// One sample through the loop, behind a non-inlined boundary (as [`one_update`]).
#[inline(never)]
pub fn one_feed(
    ins: &mut rins_core::ins::Ins,
    sample: &rins_core::sensors::ImuSample,
    table_angle_rad: f64,
) -> Result<rins_core::ins::Step, rins_core::ins::InsError> {
    ins.feed(sample, table_angle_rad)
}
