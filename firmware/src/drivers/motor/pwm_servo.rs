//! Brushless servo amplifier with a velocity PWM input (`SetDutyCycle`): 50 % is standstill,
//! 5 % and 95 % full speed either way. The other [`super::TableDrive`] implementation.

use embedded_hal::digital::{InputPin, OutputPin, PinState};
use embedded_hal::pwm::SetDutyCycle;

use super::TableDrive;

/// Limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PwmServoConfig {
    /// Table rate at full command (rad/s).
    pub full_scale_rad_per_s: f64,
}

impl Default for PwmServoConfig {
    fn default() -> Self {
        Self {
            full_scale_rad_per_s: 1.0,
        }
    }
}

/// Which part failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum PwmServoError<P, G> {
    /// The PWM channel.
    Pwm(P),
    /// The enable or fault pin.
    Pin(G),
}

/// The servo amplifier: PWM velocity input, EN (active high) and FAULT (active low) pins.
#[derive(Debug)]
pub struct PwmServo<PWM, EN, FLT> {
    pwm: PWM,
    en: EN,
    flt: FLT,
    cfg: PwmServoConfig,
    enabled: bool,
}

impl<PWM: SetDutyCycle, EN: OutputPin, FLT: InputPin<Error = EN::Error>> PwmServo<PWM, EN, FLT> {
    /// Takes the channel and pins; the drive starts disabled.
    pub fn new(pwm: PWM, en: EN, flt: FLT, cfg: PwmServoConfig) -> Self {
        Self {
            pwm,
            en,
            flt,
            cfg,
            enabled: false,
        }
    }

    /// Duty (per ten thousand) for a rate.
    pub fn duty_per_10k(&self, rate_rad_per_s: f64) -> u16 {
        let x = libm::fmax(
            -1.0,
            libm::fmin(1.0, rate_rad_per_s / self.cfg.full_scale_rad_per_s),
        );
        let x = if x.is_nan() { 0.0 } else { x };
        // 5000 ± 4500: in [500, 9500], so the cast is exact.
        libm::round(5000.0 + 4500.0 * x) as u16
    }
}

impl<PWM: SetDutyCycle, EN: OutputPin, FLT: InputPin<Error = EN::Error>> TableDrive
    for PwmServo<PWM, EN, FLT>
{
    type Error = PwmServoError<PWM::Error, EN::Error>;

    fn set_rate(&mut self, rate_rad_per_s: f64) -> Result<(), Self::Error> {
        let d = self.duty_per_10k(rate_rad_per_s);
        self.pwm
            .set_duty_cycle_fraction(d, 10_000)
            .map_err(PwmServoError::Pwm)
    }

    fn set_enabled(&mut self, on: bool) -> Result<(), Self::Error> {
        if !on {
            self.pwm
                .set_duty_cycle_fraction(5000, 10_000)
                .map_err(PwmServoError::Pwm)?;
        }
        self.en
            .set_state(PinState::from(on))
            .map_err(PwmServoError::Pin)?;
        self.enabled = on;
        Ok(())
    }

    fn is_enabled(&self) -> bool {
        self.enabled
    }

    fn fault(&mut self) -> Result<bool, Self::Error> {
        self.flt.is_low().map_err(PwmServoError::Pin)
    }
}
