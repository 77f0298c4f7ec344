//! The firmware application (target only): RTIC v2 on the selected board.
//!
//! On the host this is an empty program, so that `cargo test` (which builds every binary
//! for the integration tests) works.
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(all(target_os = "none", feature = "qemu"))]
mod rt_qemu;

#[cfg(all(target_os = "none", feature = "board-h743"))]
mod rt_h743;

#[cfg(not(target_os = "none"))]
fn main() {}
