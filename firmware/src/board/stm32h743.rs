//! The hypothetical real board: STM32H743ZI (Cortex-M7, double-precision FPU). Register-level
//! and polled; written from RM0433 and not yet run on hardware (see the README).
//!
//! | signal | pin | peripheral |
//! |---|---|---|
//! | IMU SCK / MISO / MOSI / CS | PA5 / PA6 / PA7 / PA4 | SPI1 (AF5), CS by GPIO |
//! | IMU data-ready | PE0 | EXTI0, rising edge |
//! | encoder SCK / MISO / MOSI / CS | PB13 / PB14 / PB15 / PB12 | SPI2 (AF5), CS by GPIO |
//! | stepper STEP | PA0 | TIM2_CH1 (AF1), toggle on compare |
//! | stepper DIR / EN / FAULT | PE2 / PE3 / PE4 | GPIO out / out / in, pull-up |
//! | telemetry TX / RX | PD8 / PD9 | USART3 (AF7) |
//! | control tick | — | TIM6 update interrupt |
//!
//! Clocks: the reset clock, HSI 64 MHz, on every bus and kernel (no PLL set-up yet; the
//! planned tree is HSE 8 MHz → PLL1 400 MHz, AHB 200 MHz, APB 100 MHz).

use core::convert::Infallible;
use core::sync::atomic::{AtomicBool, Ordering};
use embedded_hal::digital::{ErrorType as PinErrorType, InputPin, OutputPin};
use embedded_hal::spi::{ErrorType, Operation, SpiDevice};

use super::Reg;
use crate::drivers::motor::StepClock;
use crate::drivers::wait::{self, Timeout};

/// Polls of an SPI flag before [`Timeout`]: one byte takes 1 µs at 8 MHz (64 cycles of the
/// 64 MHz core) and a poll at least a few cycles, so 10,000 polls are ≥ 100 byte times.
pub const SPI_POLLS: u32 = 10_000;
/// Polls of a USART flag before [`Timeout`]: one byte takes 11 µs at 921,600 Bd; 100,000
/// polls are ≥ 25 byte times.
pub const UART_POLLS: u32 = 100_000;
/// Polls of the IWDG's update flags before [`Timeout`]: an update takes a few LSI periods
/// (some 100 µs); 100,000 polls of a 64 MHz core are several times that.
pub const IWDG_POLLS: u32 = 100_000;

/// Bus and timer clock (Hz): HSI at reset.
pub const CLOCK_HZ: u32 = 64_000_000;

const RCC: usize = 0x5802_4400;
const GPIO: usize = 0x5802_0000; // port A; +0x400 per port
const SPI1: usize = 0x4001_3000;
const SPI2: usize = 0x4000_3800;
const USART3: usize = 0x4000_4800;
const TIM2: usize = 0x4000_0000;
const TIM6: usize = 0x4000_1000;
const EXTI: usize = 0x5800_0000;
const SYSCFG: usize = 0x5800_0400;

/// GPIO port letters as indices.
#[derive(Clone, Copy, Debug)]
#[allow(missing_docs)]
pub enum Port {
    A = 0,
    B = 1,
    D = 3,
    E = 4,
}

/// One GPIO pin.
#[derive(Debug)]
pub struct Pin {
    base: usize,
    n: u32,
}

impl Pin {
    fn new(port: Port, n: u32) -> Self {
        Self {
            base: GPIO + 0x400 * port as usize,
            n,
        }
    }

    fn mode(&self, mode: u32) {
        let s = 2 * self.n;
        Reg(self.base).modify(|v| (v & !(3 << s)) | (mode << s));
    }

    fn output(self) -> Self {
        self.mode(0b01);
        self
    }

    fn input_pull_up(self) -> Self {
        self.mode(0b00);
        let s = 2 * self.n;
        Reg(self.base + 0x0C).modify(|v| (v & !(3 << s)) | (0b01 << s));
        self
    }

    fn alternate(self, af: u32) -> Self {
        let (reg, s) = if self.n < 8 {
            (0x20, 4 * self.n)
        } else {
            (0x24, 4 * (self.n - 8))
        };
        Reg(self.base + reg).modify(|v| (v & !(0xF << s)) | (af << s));
        Reg(self.base + 0x08).modify(|v| v | (0b11 << (2 * self.n))); // very high speed
        self.mode(0b10);
        self
    }
}

impl PinErrorType for Pin {
    type Error = Infallible;
}

impl OutputPin for Pin {
    fn set_low(&mut self) -> Result<(), Infallible> {
        Reg(self.base + 0x18).write(1 << (self.n + 16));
        Ok(())
    }
    fn set_high(&mut self) -> Result<(), Infallible> {
        Reg(self.base + 0x18).write(1 << self.n);
        Ok(())
    }
}

impl InputPin for Pin {
    fn is_high(&mut self) -> Result<bool, Infallible> {
        Ok(Reg(self.base + 0x10).read() & (1 << self.n) != 0)
    }
    fn is_low(&mut self) -> Result<bool, Infallible> {
        self.is_high().map(|h| !h)
    }
}

/// An SPI master (mode 3, 8-bit, polled) with its chip select: an `SpiDevice`.
#[derive(Debug)]
pub struct SpiDev {
    base: usize,
    cs: Pin,
}

impl SpiDev {
    fn new(base: usize, mut cs: Pin, baud_div_log2: u32) -> Self {
        let _ = cs.set_high();
        // CFG1: MBR (bits 30:28) = f/2^(n+1), DSIZE = 7 (8 bit). CFG2: master, CPOL=CPHA=1,
        // software slave management with SSI high.
        Reg(base + 0x08).write((baud_div_log2 << 28) | 7);
        Reg(base + 0x0C).write((1 << 26) | (1 << 22) | (1 << 25) | (1 << 24));
        Reg(base).write(1 << 12); // SSI
        Reg(base).modify(|v| v | 1); // SPE
        Reg(base).modify(|v| v | (1 << 9)); // CSTART (endless transfer, TSIZE = 0)
        Self { base, cs }
    }

    /// One byte out and one in, each flag waited for at most [`SPI_POLLS`] polls.
    fn byte(&mut self, out: u8) -> Result<u8, Timeout> {
        let sr = Reg(self.base + 0x14);
        wait::until(SPI_POLLS, "SPI TXP", || sr.read() & (1 << 1) != 0)?;
        Reg8(self.base + 0x20).write(out);
        wait::until(SPI_POLLS, "SPI RXP", || sr.read() & 1 != 0)?;
        Ok(Reg8(self.base + 0x30).read())
    }

    /// After a timeout: a late byte may sit in the RX FIFO (shifting every later frame by
    /// one) and an overrun or suspend may be latched. Disabling the SPI flushes the FIFOs
    /// (RM0433 §50.4.14); the flags are cleared through IFCR, and the endless transfer is
    /// started again.
    fn recover(&mut self) {
        Reg(self.base).modify(|v| v & !1); // SPE off
        Reg(self.base + 0x18).write(0xFF8); // IFCR: clear EOT … SUSP
        Reg(self.base).modify(|v| v | 1); // SPE
        Reg(self.base).modify(|v| v | (1 << 9)); // CSTART
    }

    /// The operations of one transaction, stopping at the first timeout.
    fn run(&mut self, ops: &mut [Operation<'_, u8>]) -> Result<(), Timeout> {
        for op in ops.iter_mut() {
            match op {
                Operation::Write(w) => {
                    for &b in w.iter() {
                        self.byte(b)?;
                    }
                }
                Operation::Read(r) => {
                    for b in r.iter_mut() {
                        *b = self.byte(0)?;
                    }
                }
                Operation::Transfer(r, w) => {
                    for i in 0..r.len().max(w.len()) {
                        let got = self.byte(w.get(i).copied().unwrap_or(0))?;
                        if let Some(d) = r.get_mut(i) {
                            *d = got;
                        }
                    }
                }
                Operation::TransferInPlace(b) => {
                    for x in b.iter_mut() {
                        *x = self.byte(*x)?;
                    }
                }
                Operation::DelayNs(ns) => cortex_m::asm::delay(*ns / 15 + 1),
            }
        }
        Ok(())
    }
}

/// An 8-bit register (the SPI data registers must be accessed at the frame size).
#[derive(Clone, Copy)]
struct Reg8(usize);

#[allow(unsafe_code)]
impl Reg8 {
    fn read(self) -> u8 {
        // SAFETY: a documented SPI data register of this MCU, byte access as RM0433 requires;
        // the owning `SpiDev` is the only user.
        unsafe { core::ptr::read_volatile(self.0 as *const u8) }
    }
    fn write(self, v: u8) {
        // SAFETY: as in `read`.
        unsafe { core::ptr::write_volatile(self.0 as *mut u8, v) }
    }
}

impl ErrorType for SpiDev {
    type Error = Timeout;
}

impl SpiDevice for SpiDev {
    /// The operations in order under CS; a flag that never comes ends the transaction with
    /// its [`Timeout`] (CS released either way), which the IMU and encoder drivers pass up as
    /// their `Spi` error.
    fn transaction(&mut self, ops: &mut [Operation<'_, u8>]) -> Result<(), Timeout> {
        let _ = self.cs.set_low();
        let result = self.run(ops);
        let _ = self.cs.set_high();
        if result.is_err() {
            self.recover();
        }
        result
    }
}

/// TIM2 channel 1 in toggle mode on PA0: the STEP pulse train.
#[derive(Debug)]
pub struct Tim2Step {
    /// Private: only [`Board::take`] makes one, once (the register block's one owner).
    _owned: Owned,
}

impl StepClock for Tim2Step {
    fn set_frequency_hz(&mut self, hz: f64) {
        // Toggle at 2·hz: ARR = f / (2 hz) − 1 (32-bit counter, prescaler 1).
        let arr = (f64::from(CLOCK_HZ) / (2.0 * hz)) as u32;
        Reg(TIM2 + 0x2C).write(arr.saturating_sub(1).max(1));
        Reg(TIM2).modify(|v| v | 1);
    }
    fn stop(&mut self) {
        Reg(TIM2).modify(|v| v & !1);
    }
}

/// TIM6: the control tick.
#[derive(Debug)]
pub struct Tim6 {
    /// Private: only [`Board::take`] makes one, once (the register block's one owner).
    _owned: Owned,
}

impl Tim6 {
    /// The timer's count rate after its prescaler.
    pub const COUNT_HZ: u32 = 1_000_000;

    /// Starts update interrupts at `rate` (checked when it was made, against [`Self::COUNT_HZ`]).
    pub fn start(&mut self, rate: crate::drivers::tick::TickRate) {
        Reg(TIM6 + 0x28).write(CLOCK_HZ / Self::COUNT_HZ - 1); // 1 MHz
        Reg(TIM6 + 0x2C).write(u32::from(rate.reload()));
        Reg(TIM6 + 0x0C).write(1); // UIE
        Reg(TIM6).write(1); // CEN
    }
    /// Clears the update flag.
    pub fn clear_interrupt(&mut self) {
        Reg(TIM6 + 0x10).write(0);
    }
    /// Whether the next update already happened.
    pub fn interrupt_pending(&self) -> bool {
        Reg(TIM6 + 0x10).read() & 1 != 0
    }
}

/// EXTI line 0 (PE0): the IMU data-ready.
#[derive(Debug)]
pub struct DataReady {
    /// Private: only [`Board::take`] makes one, once (the register block's one owner).
    _owned: Owned,
}

impl DataReady {
    /// Clears the pending flag.
    pub fn clear_interrupt(&mut self) {
        Reg(EXTI + 0x88).write(1); // CPUPR1
    }
    /// Whether the next data-ready already came.
    pub fn interrupt_pending(&self) -> bool {
        Reg(EXTI + 0x88).read() & 1 != 0
    }
}

/// USART3, transmit only, polled.
#[derive(Debug)]
pub struct Usart3 {
    /// Private: only [`Board::take`] makes one, once (the register block's one owner).
    _owned: Owned,
}

impl embedded_io::ErrorType for Usart3 {
    type Error = Timeout;
}

impl embedded_io::Write for Usart3 {
    /// Each byte waits for TXE at most [`UART_POLLS`] polls; a timeout ends the write (the
    /// telemetry frame is then cut short and counted by the receiver as truncated).
    fn write(&mut self, buf: &[u8]) -> Result<usize, Timeout> {
        self.write_all(buf).map(|()| buf.len())
    }
    /// As `write` (every byte or a timeout). Overridden: the provided one panics on a
    /// zero-length `write`, which links that panic.
    fn write_all(&mut self, buf: &[u8]) -> Result<(), Timeout> {
        for &b in buf {
            wait::until(UART_POLLS, "USART3 TXE", || {
                Reg(USART3 + 0x1C).read() & (1 << 7) != 0
            })?;
            Reg(USART3 + 0x28).write(u32::from(b));
        }
        Ok(())
    }
    fn flush(&mut self) -> Result<(), Timeout> {
        wait::until(UART_POLLS, "USART3 TC", || {
            Reg(USART3 + 0x1C).read() & (1 << 6) != 0
        })
    }
}

/// IWDG1 (RM0433 §45), clocked by the 32 kHz LSI: once started it cannot be stopped, and
/// it resets the MCU when its down-counter reaches 0 without a refresh.
#[derive(Debug)]
pub struct Iwdg {
    /// Private: only [`Board::take`] makes one, once (the register block's one owner).
    _owned: Owned,
}

const IWDG1: usize = 0x5800_4800;

impl Iwdg {
    /// The LSI (Hz, nominal; RM0433 gives 29–34 kHz over temperature and supply).
    pub const LSI_HZ: u32 = 32_000;
    /// Prescaler /64 (PR = 4): 500 Hz, 2 ms a count.
    const PR_DIV64: u32 = 4;

    /// Starts it with a timeout of `ms` (2 … 8,190 ms at /64, rounded down to 2 ms). The
    /// prescaler and reload registers are written through their update flags, each waited
    /// for at most [`IWDG_POLLS`] polls.
    pub fn start(&mut self, ms: u32) -> Result<(), Timeout> {
        // Not `clamp`: its bounds assert would stay linked (scripts/panic-check.py).
        let reload = match ms / 2 {
            0 => 1,
            r if r > 0xFFF => 0xFFF,
            r => r,
        };
        Reg(IWDG1).write(0xCCCC); // start (the LSI starts with it)
        Reg(IWDG1).write(0x5555); // PR and RLR writable
        Reg(IWDG1 + 0x04).write(Self::PR_DIV64);
        Reg(IWDG1 + 0x08).write(reload);
        wait::until(IWDG_POLLS, "IWDG SR (PVU, RVU)", || {
            Reg(IWDG1 + 0x0C).read() & 0b11 == 0
        })?;
        self.feed();
        Ok(())
    }

    /// Reloads the counter.
    pub fn feed(&mut self) {
        Reg(IWDG1).write(0xAAAA);
    }
}

/// The proof of ownership inside each peripheral value: not constructible outside this
/// module, so a peripheral exists only as [`Board::take`] handed it out (once, `TAKEN`).
#[derive(Debug)]
struct Owned;

/// Everything the application uses, configured.
#[derive(Debug)]
pub struct Board {
    /// IMU bus.
    pub imu_spi: SpiDev,
    /// Encoder bus.
    pub encoder_spi: SpiDev,
    /// Stepper DIR, EN, FAULT.
    pub dir: Pin,
    /// Stepper enable.
    pub en: Pin,
    /// Stepper fault input.
    pub fault: Pin,
    /// Step pulse timer.
    pub step: Tim2Step,
    /// Control tick timer.
    pub tick: Tim6,
    /// IMU data-ready.
    pub drdy: DataReady,
    /// Telemetry UART.
    pub uart: Usart3,
    /// The independent watchdog (not started).
    pub watchdog: Iwdg,
}

static TAKEN: AtomicBool = AtomicBool::new(false);

impl Board {
    /// Clocks on, pins muxed, peripherals set up; the first time only.
    pub fn take(telemetry_baud: u32) -> Option<Self> {
        if TAKEN.swap(true, Ordering::AcqRel) {
            return None;
        }
        Reg(RCC + 0x0E0).modify(|v| v | 0b1_1011); // AHB4ENR: GPIOA, B, D, E
        Reg(RCC + 0x0F4).modify(|v| v | (1 << 1)); // APB4ENR: SYSCFG
        Reg(RCC + 0x0E8).modify(|v| v | (1 << 0) | (1 << 4) | (1 << 14) | (1 << 18)); // TIM2, TIM6, SPI2, USART3
        Reg(RCC + 0x0F0).modify(|v| v | (1 << 12)); // APB2ENR: SPI1
        for (port, n) in [(Port::A, 5), (Port::A, 6), (Port::A, 7)] {
            Pin::new(port, n).alternate(5);
        }
        for n in [13, 14, 15] {
            Pin::new(Port::B, n).alternate(5);
        }
        Pin::new(Port::A, 0).alternate(1);
        Pin::new(Port::D, 8).alternate(7);
        Pin::new(Port::D, 9).alternate(7);
        let imu_spi = SpiDev::new(SPI1, Pin::new(Port::A, 4).output(), 2); // 64/8 = 8 MHz
        let encoder_spi = SpiDev::new(SPI2, Pin::new(Port::B, 12).output(), 3); // 4 MHz
                                                                                // TIM2 CH1 toggle on match (OC1M = 011), output enabled.
        Reg(TIM2 + 0x18).write(0b011 << 4);
        Reg(TIM2 + 0x20).write(1);
        // USART3 8N1, TX only.
        Reg(USART3 + 0x0C).write(CLOCK_HZ / telemetry_baud);
        Reg(USART3).write((1 << 3) | 1); // TE, UE
                                         // EXTI0 from port E, rising edge, unmasked for the CPU.
        Reg(SYSCFG + 0x08).modify(|v| (v & !0xF) | 4);
        Reg(EXTI).modify(|v| v | 1); // RTSR1
        Reg(EXTI + 0x80).modify(|v| v | 1); // CPUIMR1
        Some(Self {
            imu_spi,
            encoder_spi,
            dir: Pin::new(Port::E, 2).output(),
            en: Pin::new(Port::E, 3).output(),
            fault: Pin::new(Port::E, 4).input_pull_up(),
            step: Tim2Step { _owned: Owned },
            tick: Tim6 { _owned: Owned },
            drdy: DataReady { _owned: Owned },
            uart: Usart3 { _owned: Owned },
            watchdog: Iwdg { _owned: Owned },
        })
    }
}
