//! The control tick's timer setting, computed and checked when the rate is configured: the
//! timer's reload value is never divided out at run time, so a bad rate is a typed error (or,
//! for a constant rate, a compile-time error), never a division by zero or an underflow.

/// A checked tick rate: `timer_hz / hz` counts per tick, loaded as `reload = counts − 1`
/// into a 16-bit auto-reload register (the basic timers TIM6/TIM7 of the STM32H7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub struct TickRate {
    hz: u32,
    reload: u16,
}

/// Why a tick rate was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum TickRateError {
    /// 0 Hz.
    Zero,
    /// Faster than the timer's own clock: less than one count per tick.
    TooFast,
    /// So slow that the counts per tick overflow the 16-bit reload register.
    TooSlow,
}

impl TickRate {
    /// `hz` ticks per second from a timer counting at `timer_hz`. The rate is `hz` exactly
    /// when it divides `timer_hz`; otherwise the tick is the whole number of counts below.
    pub const fn new(timer_hz: u32, hz: u32) -> Result<Self, TickRateError> {
        if hz == 0 {
            return Err(TickRateError::Zero);
        }
        if hz > timer_hz {
            return Err(TickRateError::TooFast);
        }
        let counts = timer_hz / hz;
        if counts - 1 > u16::MAX as u32 {
            return Err(TickRateError::TooSlow);
        }
        Ok(Self {
            hz,
            reload: (counts - 1) as u16,
        })
    }

    /// The rate asked for (Hz).
    pub const fn hz(&self) -> u32 {
        self.hz
    }

    /// The auto-reload value: counts per tick − 1.
    pub const fn reload(&self) -> u16 {
        self.reload
    }
}
