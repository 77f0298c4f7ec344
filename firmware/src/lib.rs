//! rins-firmware: the Cortex-M7 turntable controller.
//!
//! Today this crate only proves that the navigation core builds, with defmt, for
//! `thumbv7em-none-eabihf` and `target-cpu=cortex-m7` (double-precision FPU). The RTIC
//! application, the embedded-hal drivers, telemetry and the QEMU self-check are issue 5 and
//! are not here yet.
#![no_std]
#![forbid(unsafe_code)]

pub use rins_core;

/// Size of the navigation loop object on the target, in bytes (checked by the footprint
/// report once the application lands).
pub const INS_SIZE_BYTES: usize = core::mem::size_of::<rins_core::ins::Ins>();
