//! Step/direction stepper stage: DIR and EN through `OutputPin`, FAULT through `InputPin`, the
//! step pulses from a hardware timer ([`StepClock`]).

use core::f64::consts::TAU;
use embedded_hal::digital::{InputPin, OutputPin, PinState};

use super::TableDrive;

/// A timer that outputs the step pulse train (one pulse per step) on the STEP pin.
pub trait StepClock {
    /// Pulses at `hz` (> 0).
    fn set_frequency_hz(&mut self, hz: f64);
    /// No pulses.
    fn stop(&mut self);
}

/// Mechanics and limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepDirConfig {
    /// Steps per table revolution: full steps × microsteps × gear ratio.
    pub steps_per_rev: u32,
    /// Highest step rate (Hz) the stage takes.
    pub max_step_hz: f64,
    /// Below this step rate (Hz) the clock is stopped instead.
    pub min_step_hz: f64,
    /// EN is active-low (most stepper drivers).
    pub enable_active_low: bool,
}

impl Default for StepDirConfig {
    /// 200 full steps × 32 microsteps × 10:1 worm: 64 000 steps per turn (≈ 98 µrad).
    fn default() -> Self {
        Self {
            steps_per_rev: 64_000,
            max_step_hz: 200_000.0,
            min_step_hz: 1.0,
            enable_active_low: true,
        }
    }
}

/// The stepper stage. FAULT is read active-low.
#[derive(Debug)]
pub struct StepDir<DIR, EN, FLT, CLK> {
    dir: DIR,
    en: EN,
    flt: FLT,
    clk: CLK,
    cfg: StepDirConfig,
    enabled: bool,
}

impl<DIR, EN, FLT, CLK, E> StepDir<DIR, EN, FLT, CLK>
where
    DIR: OutputPin<Error = E>,
    EN: OutputPin<Error = E>,
    FLT: InputPin<Error = E>,
    CLK: StepClock,
{
    /// Takes the pins and the clock; the drive starts disabled.
    pub fn new(dir: DIR, en: EN, flt: FLT, clk: CLK, cfg: StepDirConfig) -> Self {
        Self {
            dir,
            en,
            flt,
            clk,
            cfg,
            enabled: false,
        }
    }

    /// Step rate (Hz, signed) for a table rate.
    pub fn step_hz(&self, rate_rad_per_s: f64) -> f64 {
        rate_rad_per_s * f64::from(self.cfg.steps_per_rev) / TAU
    }

    /// Hands the pins and the clock back.
    pub fn release(self) -> (DIR, EN, FLT, CLK) {
        (self.dir, self.en, self.flt, self.clk)
    }
}

impl<DIR, EN, FLT, CLK, E> TableDrive for StepDir<DIR, EN, FLT, CLK>
where
    DIR: OutputPin<Error = E>,
    EN: OutputPin<Error = E>,
    FLT: InputPin<Error = E>,
    CLK: StepClock,
{
    type Error = E;

    fn set_rate(&mut self, rate_rad_per_s: f64) -> Result<(), E> {
        let hz = self.step_hz(rate_rad_per_s);
        let mag = libm::fmin(libm::fabs(hz), self.cfg.max_step_hz);
        // NaN counts as too slow.
        if mag.is_nan() || mag < self.cfg.min_step_hz {
            self.clk.stop();
            return Ok(());
        }
        self.dir.set_state(PinState::from(hz > 0.0))?;
        self.clk.set_frequency_hz(mag);
        Ok(())
    }

    fn set_enabled(&mut self, on: bool) -> Result<(), E> {
        if !on {
            self.clk.stop();
        }
        self.en
            .set_state(PinState::from(on != self.cfg.enable_active_low))?;
        self.enabled = on;
        Ok(())
    }

    fn is_enabled(&self) -> bool {
        self.enabled
    }

    fn fault(&mut self) -> Result<bool, E> {
        self.flt.is_low()
    }
}
