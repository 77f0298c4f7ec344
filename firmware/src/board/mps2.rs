//! QEMU mps2-an500: the two CMSDK APB timers and UART0.
//!
//! | peripheral | base | IRQ | use |
//! |---|---|---|---|
//! | TIMER0 | 0x4000_0000 | 8 | IMU sample clock (the simulated data-ready) |
//! | TIMER1 | 0x4000_1000 | 9 | table control tick |
//! | UART0 | 0x4000_4000 | 0/1 | telemetry (QEMU `-serial`) |
//!
//! Both timers and the SysTick run from the 25 MHz system clock.

use core::sync::atomic::{AtomicBool, Ordering};

use super::Reg;

/// System (and timer) clock (Hz).
pub const SYSCLK_HZ: u32 = 25_000_000;

const TIMER0: usize = 0x4000_0000;
const TIMER1: usize = 0x4000_1000;
const UART0: usize = 0x4000_4000;

/// A CMSDK APB timer: counts down from RELOAD at SYSCLK, interrupts at zero and reloads.
#[derive(Debug)]
pub struct ApbTimer {
    base: usize,
}

impl ApbTimer {
    fn ctrl(&self) -> Reg {
        Reg(self.base)
    }

    /// Starts periodic interrupts every `ticks` clock cycles.
    pub fn start_periodic(&mut self, ticks: u32) {
        self.ctrl().write(0);
        Reg(self.base + 0x08).write(ticks - 1);
        Reg(self.base + 0x04).write(ticks - 1);
        Reg(self.base + 0x0C).write(1);
        // Enable (bit 0) with interrupt (bit 3).
        self.ctrl().write(0b1001);
    }

    /// Stops the timer.
    pub fn stop(&mut self) {
        self.ctrl().write(0);
        Reg(self.base + 0x0C).write(1);
    }

    /// Clears the interrupt.
    pub fn clear_interrupt(&mut self) {
        Reg(self.base + 0x0C).write(1);
    }

    /// Whether the interrupt is raised (and not yet cleared).
    pub fn interrupt_pending(&self) -> bool {
        Reg(self.base + 0x0C).read() & 1 != 0
    }

    /// Clock cycles since the last reload: RELOAD − VALUE.
    pub fn elapsed_ticks(&self) -> u32 {
        Reg(self.base + 0x08)
            .read()
            .wrapping_sub(Reg(self.base + 0x04).read())
    }
}

/// CMSDK APB UART0, transmit only, polled.
#[derive(Debug)]
pub struct Uart {
    base: usize,
}

impl Uart {
    fn init(&mut self) {
        Reg(self.base + 0x10).write(16); // BAUDDIV: the smallest the model accepts
        Reg(self.base + 0x08).write(1); // CTRL: TX enable
    }
}

impl embedded_io::ErrorType for Uart {
    type Error = core::convert::Infallible;
}

impl embedded_io::Write for Uart {
    fn write(&mut self, buf: &[u8]) -> Result<usize, Self::Error> {
        for &b in buf {
            while Reg(self.base + 0x04).read() & 1 != 0 {}
            Reg(self.base).write(u32::from(b));
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> Result<(), Self::Error> {
        while Reg(self.base + 0x04).read() & 1 != 0 {}
        Ok(())
    }
}

/// The board's peripherals, handed out once.
#[derive(Debug)]
pub struct Peripherals {
    /// IMU sample clock.
    pub timer0: ApbTimer,
    /// Control tick.
    pub timer1: ApbTimer,
    /// Telemetry.
    pub uart0: Uart,
}

static TAKEN: AtomicBool = AtomicBool::new(false);

impl Peripherals {
    /// The peripherals, the first time only.
    pub fn take() -> Option<Self> {
        if TAKEN.swap(true, Ordering::AcqRel) {
            return None;
        }
        let mut uart0 = Uart { base: UART0 };
        uart0.init();
        Some(Self {
            timer0: ApbTimer { base: TIMER0 },
            timer1: ApbTimer { base: TIMER1 },
            uart0,
        })
    }
}
