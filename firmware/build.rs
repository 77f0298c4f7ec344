//! Target builds: puts the selected board's memory.x and device.x on the linker path and
//! links with cortex-m-rt's and defmt's scripts. Host builds (tests) need none of it.
use std::{env, fs, path::PathBuf};

fn main() {
    println!("cargo:rerun-if-changed=boards");
    if env::var("CARGO_CFG_TARGET_OS").as_deref() != Ok("none") {
        return;
    }
    let board = if env::var_os("CARGO_FEATURE_BOARD_H743").is_some() {
        "h743"
    } else {
        "qemu"
    };
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    for f in ["memory.x", "device.x"] {
        fs::copy(format!("boards/{board}/{f}"), out.join(f)).expect("board linker file");
    }
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rustc-link-arg-bins=-Tlink.x");
    println!("cargo:rustc-link-arg-bins=-Tdefmt.x");
    // Keep the relocations in the ELF (no byte of flash): scripts/panic-check.py reads every
    // call into a panicking function from them, which a disassembly cannot do reliably
    // (data in code).
    println!("cargo:rustc-link-arg-bins=--emit-relocs");
}
