//! Register-level peripherals of each board (target only). The only `unsafe` outside
//! [`crate::pac`]: volatile accesses to memory-mapped registers.
#![allow(unsafe_code)]

#[cfg(feature = "qemu")]
pub mod mps2;
pub mod noinit;
#[cfg(feature = "qemu")]
pub mod semihost;
#[cfg(feature = "board-h743")]
pub mod stm32h743;

/// A 32-bit memory-mapped register.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Reg(pub usize);

impl Reg {
    pub(crate) fn read(self) -> u32 {
        // SAFETY: `Reg`s are only built from the board's documented register addresses
        // (4-byte aligned device memory, never a Rust object), and each peripheral struct that
        // holds them is handed out once (`take`), so no other code writes them concurrently.
        unsafe { core::ptr::read_volatile(self.0 as *const u32) }
    }

    pub(crate) fn write(self, v: u32) {
        // SAFETY: as in `read`.
        unsafe { core::ptr::write_volatile(self.0 as *mut u32, v) }
    }

    pub(crate) fn modify(self, f: impl FnOnce(u32) -> u32) {
        self.write(f(self.read()));
    }
}

/// Bytes of the main stack ever used: cortex-m-rt (`paint-stack`) fills the stack region
/// with [`cortex_m_rt::STACK_PAINT_VALUE`] before `main`; the lowest overwritten word is
/// the high-water mark. Every task and interrupt runs on this one stack (RTIC), so this is
/// the worst case of everything the run exercised.
pub fn stack_high_water_bytes() -> u32 {
    extern "C" {
        static _stack_end: u32;
        static _stack_start: u32;
    }
    let bottom = core::ptr::addr_of!(_stack_end) as usize;
    let top = core::ptr::addr_of!(_stack_start) as usize;
    let mut p = bottom;
    while p < top {
        // SAFETY: [bottom, top) is the stack region the linker script reserves; every word in
        // it is initialised (painted) RAM, 4-byte aligned, and reading it races with nothing
        // (the words below the stack pointer are not in use by anyone).
        let w = unsafe { core::ptr::read_volatile(p as *const u32) };
        if w != cortex_m_rt::STACK_PAINT_VALUE {
            break;
        }
        p += 4;
    }
    (top - p) as u32
}

/// Paints the free part of the stack again (below the caller's frame), so a later
/// [`stack_high_water_bytes`] measures only what runs from now on. Call with interrupts
/// disabled, so no handler's frame lives below the stack pointer.
pub fn repaint_stack() {
    extern "C" {
        static _stack_end: u32;
    }
    let bottom = core::ptr::addr_of!(_stack_end) as usize;
    // Leave 64 bytes below this function's own stack pointer untouched.
    let limit = (cortex_m::register::msp::read() as usize).saturating_sub(64) & !3;
    let mut p = bottom;
    while p < limit {
        // SAFETY: [bottom, limit) lies below the live stack (interrupts are disabled, so
        // nothing else runs on it) and inside the linker's stack region: writing it clobbers
        // no live object.
        unsafe { core::ptr::write_volatile(p as *mut u32, cortex_m_rt::STACK_PAINT_VALUE) };
        p += 4;
    }
}
