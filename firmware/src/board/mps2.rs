//! QEMU mps2-an500: the two CMSDK APB timers and UART0.
//!
//! | peripheral | base | IRQ | use |
//! |---|---|---|---|
//! | TIMER0 | 0x4000_0000 | 8 | IMU sample clock (the simulated data-ready) |
//! | TIMER1 | 0x4000_1000 | 9 | table control tick |
//! | DUALTIMER (timer 1) | 0x4000_2000 | (10, not enabled) | [`WarpGuard`], no interrupt |
//! | UART0 | 0x4000_4000 | 0/1 | telemetry (QEMU `-serial`) |
//! | WATCHDOG (CMSDK APB) | 0x4000_8000 | NMI | [`ApbWatchdog`]: reset when not fed |
//!
//! All timers and the SysTick run from the 25 MHz system clock.

use core::sync::atomic::{AtomicBool, Ordering};

use super::Reg;
use crate::drivers::wait::{self, Timeout};

/// System (and timer) clock (Hz).
pub const SYSCLK_HZ: u32 = 25_000_000;

const TIMER0: usize = 0x4000_0000;
const TIMER1: usize = 0x4000_1000;
const DUALTIMER: usize = 0x4000_2000;
const UART0: usize = 0x4000_4000;
const WATCHDOG: usize = 0x4000_8000;

/// The CMSDK APB watchdog (ARM DDI0479C §4.3, present in QEMU's mps2 machines at 25 MHz,
/// its interrupt on NMI and its reset on the system reset). It counts WDOGLOAD down; at
/// zero it raises its interrupt and reloads; at zero again with the interrupt still raised
/// it resets the system. [`ApbWatchdog::feed`] clears the interrupt and reloads, so an
/// unfed watchdog resets `2 × load` ticks after the last feed.
#[derive(Debug)]
pub struct ApbWatchdog {
    base: usize,
    load: u32,
}

impl ApbWatchdog {
    /// WDOGLOCK's unlock key.
    const UNLOCK: u32 = 0x1ACC_E551;

    fn unlocked(&mut self, f: impl FnOnce(usize)) {
        Reg(self.base + 0xC00).write(Self::UNLOCK);
        f(self.base);
        Reg(self.base + 0xC00).write(0);
    }

    /// Starts it: interrupt and reset enabled, `load` ticks (25 MHz) per half-period.
    pub fn start(&mut self, load: u32) {
        self.load = load;
        self.unlocked(|b| {
            Reg(b).write(load);
            Reg(b + 0x0C).write(1);
            Reg(b + 0x08).write(0b11); // INTEN | RESEN
        });
    }

    /// Clears the interrupt and reloads the counter.
    pub fn feed(&mut self) {
        self.unlocked(|b| Reg(b + 0x0C).write(1));
    }

    /// Ticks until the reset if never fed again: the counter, plus one more `load` unless
    /// the interrupt is already raised.
    pub fn ticks_to_reset(&self) -> u32 {
        let value = Reg(self.base + 0x04).read();
        let raised = Reg(self.base + 0x10).read() & 1 != 0;
        if raised {
            value
        } else {
            value.saturating_add(self.load)
        }
    }
}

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

/// A workaround for QEMU 7.2 under `-icount …,sleep=off`, on the CMSDK APB dual timer's first
/// counter: a periodic timer with its interrupt disabled, started just before TIMER0 with the
/// same period, so it always expires a few nanoseconds before each TIMER0 event.
///
/// The QEMU bug (fixed upstream in commit 02ae315467ce, "util/qemu-timer.c: Don't warp timer
/// from timerlist_rearm()", QEMU 10.0 and stable 9.2.3, not in Debian 12's 7.2): when a timer
/// callback re-arms its timer and that timer becomes the earliest virtual-clock deadline,
/// `timerlist_rearm()` calls `icount_start_warp_timer()`. The CPU is still asleep in WFI,
/// because the CMSDK timer re-arms before it raises its interrupt, so QEMU moves the virtual
/// clock on to the new deadline, one whole period ahead. The interrupt is taken one period
/// late and merged with the next event: one IMU sample event lost. It happened whenever
/// TIMER0's next event was the earliest deadline, that is, whenever TIMER1 was not due first.
/// At 200 Hz, TIMER1 (10 ms, started first) was always due just before TIMER0's next event,
/// so no event was lost. At 400 Hz and 1 kHz, one and four of every four and ten were lost,
/// so the control tick ran 4/3 and 10/6 times too often per sample.
///
/// With the guard always due before TIMER0's next event, TIMER0's re-arm is never the earliest
/// deadline and never warps the clock. The guard's own re-arm does not warp it either, because
/// TIMER0, a few nanoseconds later, is still due first. The idle warps of `sleep=off` (from
/// QEMU's main loop) land on the guard's deadline and then on TIMER0's, as they should. The
/// guard raises no interrupt and costs the firmware nothing after it is started.
#[derive(Debug)]
pub struct WarpGuard {
    base: usize,
}

impl WarpGuard {
    /// Starts the counter: periodic every `ticks` clock cycles, 32-bit, prescaler 1, no
    /// interrupt. Start it right before the timer it guards, with that timer's period.
    pub fn start_periodic(&mut self, ticks: u32) {
        // Timer1Control: disabled, periodic (bit 6), 32-bit (bit 1), interrupt off (bit 5,
        // set at reset).
        Reg(self.base + 0x08).write(0b0100_0010);
        Reg(self.base + 0x0C).write(1); // Timer1IntClr
        Reg(self.base).write(ticks - 1); // Timer1Load (also loads the counter)
        Reg(self.base + 0x08).write(0b1100_0010); // enable (bit 7)
    }
}

/// CMSDK APB UART0, transmit side (telemetry), polled.
#[derive(Debug)]
pub struct Uart {
    base: usize,
}

impl Uart {
    fn init(&mut self) {
        Reg(self.base + 0x10).write(16); // BAUDDIV: the smallest the model accepts
        Reg(self.base + 0x08).write(0b11); // CTRL: TX and RX enable, no interrupts yet
    }
}

/// CMSDK APB UART0, receive side (the uplink): a one-byte buffer, polled at boot, then
/// drained by the RX interrupt.
#[derive(Debug)]
pub struct UartRx {
    base: usize,
}

impl UartRx {
    /// The received byte, if the buffer holds one (STATE bit 1).
    pub fn read_byte(&mut self) -> Option<u8> {
        if Reg(self.base + 0x04).read() & 0b10 == 0 {
            return None;
        }
        Some((Reg(self.base).read() & 0xFF) as u8)
    }

    /// A byte was lost since the last call (RX overrun, STATE bit 3; cleared here).
    pub fn take_overrun(&mut self) -> bool {
        let lost = Reg(self.base + 0x04).read() & 0b1000 != 0;
        if lost {
            Reg(self.base + 0x04).write(0b1000);
        }
        lost
    }

    /// Raises UART0RX for every byte received (CTRL bit 3, keeping TX and RX enabled).
    pub fn enable_interrupt(&mut self) {
        Reg(self.base + 0x08).modify(|c| c | 0b1000);
    }

    /// Acknowledges the RX interrupt (INTCLEAR bit 1).
    pub fn clear_interrupt(&mut self) {
        Reg(self.base + 0x0C).write(0b10);
    }
}

impl embedded_io::ErrorType for Uart {
    type Error = Timeout;
}

/// Polls of the TX-full flag before [`Timeout`]. QEMU's UART holds it while its host
/// backend (a file, or the live monitor's TCP socket) takes the byte, which is host time;
/// under `-icount` the polls run in virtual time, so the bound is wide: 25 million polls,
/// about a tenth of a second of virtual time, and far longer on the host.
pub const UART_POLLS: u32 = 25_000_000;

impl embedded_io::Write for Uart {
    /// Each byte waits for room at most [`UART_POLLS`] polls (STATE bit 0, TX buffer full).
    fn write(&mut self, buf: &[u8]) -> Result<usize, Self::Error> {
        self.write_all(buf).map(|()| buf.len())
    }

    /// As `write` (every byte or a timeout). Overridden: the provided one panics on a
    /// zero-length `write`, which links that panic.
    fn write_all(&mut self, buf: &[u8]) -> Result<(), Self::Error> {
        let state = Reg(self.base + 0x04);
        for &b in buf {
            wait::until(UART_POLLS, "UART0 TX full", || state.read() & 1 == 0)?;
            Reg(self.base).write(u32::from(b));
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<(), Self::Error> {
        let state = Reg(self.base + 0x04);
        wait::until(UART_POLLS, "UART0 TX full", || state.read() & 1 == 0)
    }
}

/// The board's peripherals, handed out once.
#[derive(Debug)]
pub struct Peripherals {
    /// IMU sample clock.
    pub timer0: ApbTimer,
    /// Control tick.
    pub timer1: ApbTimer,
    /// Keeps QEMU from losing TIMER0 events (see [`WarpGuard`]).
    pub warp_guard: WarpGuard,
    /// Telemetry.
    pub uart0: Uart,
    /// The uplink (UART0's receive side).
    pub uart0_rx: UartRx,
    /// The watchdog (stopped until started).
    pub watchdog: ApbWatchdog,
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
            warp_guard: WarpGuard { base: DUALTIMER },
            uart0,
            uart0_rx: UartRx { base: UART0 },
            watchdog: ApbWatchdog {
                base: WATCHDOG,
                load: 0,
            },
        })
    }
}
