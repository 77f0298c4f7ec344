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

/// One N = 2 update behind a non-inlined boundary, so its stack frame can be measured
/// (`-Z emit-stack-sizes`) and its instructions counted on the target.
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
