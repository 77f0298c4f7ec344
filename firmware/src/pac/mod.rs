//! Minimal device support for RTIC: the interrupt numbers, `NVIC_PRIO_BITS` and the vector
//! table (cortex-m-rt's `device` feature links `boards/<board>/device.x`, which defaults
//! every handler named here to `DefaultHandler`). Neither board has a PAC on crates.io that
//! fits (mps2-an500 has none; an STM32H7 PAC would be megabytes of registers for five
//! peripherals), so each board lists only the vectors it uses.
#![allow(unsafe_code)]

#[cfg(feature = "board-h743")]
mod stm32h743;
#[cfg(feature = "board-h743")]
pub use stm32h743::*;

#[cfg(feature = "qemu")]
mod mps2_an500;
#[cfg(feature = "qemu")]
pub use mps2_an500::*;

#[cfg(all(feature = "qemu", feature = "board-h743"))]
compile_error!("features `qemu` and `board-h743` are exclusive: use --no-default-features --features board-h743");
#[cfg(not(any(feature = "qemu", feature = "board-h743")))]
compile_error!("select a board: feature `qemu` (default) or `board-h743`");

/// One vector table entry.
#[derive(Clone, Copy)]
#[repr(C)]
pub union Vector {
    /// An interrupt handler.
    pub handler: unsafe extern "C" fn(),
    /// A reserved entry.
    pub reserved: usize,
}

/// Declares the `Interrupt` enum, its `InterruptNumber` impl and the vector table.
macro_rules! device {
    ($prio_bits:expr, $len:expr, { $($name:ident = $n:expr),* $(,)? }) => {
        /// Priority bits implemented by the NVIC.
        pub const NVIC_PRIO_BITS: u8 = $prio_bits;

        /// The interrupts this firmware uses (device numbering).
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[allow(non_camel_case_types, missing_docs)]
        #[repr(u16)]
        pub enum Interrupt {
            $($name = $n,)*
        }

        /// svd2rust's spelling, which RTIC expects.
        pub use self::Interrupt as interrupt;

        // SAFETY: every discriminant is the device's interrupt number, below the vector
        // table length, as `InterruptNumber` requires.
        unsafe impl cortex_m::interrupt::InterruptNumber for Interrupt {
            #[inline(always)]
            fn number(self) -> u16 {
                self as u16
            }
        }

        extern "C" {
            $(fn $name();)*
            fn DefaultHandler();
        }

        const fn table() -> [super::Vector; $len] {
            let mut t = [super::Vector { handler: DefaultHandler }; $len];
            $(t[$n] = super::Vector { handler: $name };)*
            t
        }

        /// The device's part of the vector table, after the 16 system exceptions.
        #[link_section = ".vector_table.interrupts"]
        #[no_mangle]
        pub static __INTERRUPTS: [super::Vector; $len] = table();
    };
}
pub(crate) use device;
