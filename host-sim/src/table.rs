//! A simulated turntable implementing `MotorDriver` (issue 4 §2).
//!
//! The drive is a rate- and acceleration-limited servo: on each tick it applies the constant
//! acceleration `a = a_ff + k_p·(θ_c − θ) + k_d·(θ̇_c − θ̇)`, clamped to the limits, with the
//! command's rate as feed-forward; `a_ff` is the change of the commanded rate between
//! commands. Gains place a critically damped pair at the configured bandwidth. Over the tick
//! the true motion is exactly `θ(τ) = θ0 + θ̇0·τ + ½aτ²`, which the IMU integrates. The
//! encoder quantises the true angle to its resolution and may add a once-per-turn error.
//! Faults can be scripted at given times.

use core::f64::consts::TAU;

use rins_core::motor::{MotorDriver, MotorFault, MotorStatus, TableCommand};
use rins_core::turntable::angle::{wrap_pi, wrap_two_pi};

/// A scripted table fault.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ScriptedFault {
    /// The table stops dead (mechanical jam) from `at_s` on.
    Stall {
        /// Time (s).
        at_s: f64,
    },
    /// The encoder reading jumps by `by_deg` from `at_s` on.
    EncoderJump {
        /// Time (s).
        at_s: f64,
        /// Size of the jump (deg).
        by_deg: f64,
    },
    /// The driver reports a fault and stops driving from `at_s` on.
    DriverFault {
        /// Time (s).
        at_s: f64,
    },
    /// The encoder stops answering from `at_s` on.
    DeadEncoder {
        /// Time (s).
        at_s: f64,
    },
    /// The drive runs away at `rate_deg_per_s` from `at_s` on.
    Runaway {
        /// Time (s).
        at_s: f64,
        /// Rate (deg/s).
        rate_deg_per_s: f64,
    },
}

impl ScriptedFault {
    fn at_s(&self) -> f64 {
        match *self {
            Self::Stall { at_s }
            | Self::EncoderJump { at_s, .. }
            | Self::DriverFault { at_s }
            | Self::DeadEncoder { at_s }
            | Self::Runaway { at_s, .. } => at_s,
        }
    }
}

/// Servo and encoder parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableParams {
    /// Tick of the servo (s): one command per tick.
    pub dt_s: f64,
    /// Rate limit (rad/s).
    pub max_rate_rad_per_s: f64,
    /// Acceleration limit (rad/s²).
    pub max_accel_rad_per_s2: f64,
    /// Closed-loop bandwidth (Hz).
    pub bandwidth_hz: f64,
    /// Encoder resolution (bits per turn); 0 is an ideal encoder.
    pub encoder_bits: u8,
    /// Once-per-turn encoder error amplitude (rad).
    pub encoder_error_rad: f64,
    /// Angle at power-on (rad).
    pub start_angle_rad: f64,
}

/// The table's true motion over one tick.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TickMotion {
    /// Angle at the start (rad, unwrapped).
    pub theta0_rad: f64,
    /// Rate at the start (rad/s).
    pub rate0_rad_per_s: f64,
    /// Constant acceleration over the tick (rad/s²).
    pub accel_rad_per_s2: f64,
}

/// The simulated turntable.
#[derive(Clone, Debug)]
pub struct SimTable {
    p: TableParams,
    kp: f64,
    kd: f64,
    inv_dt: f64,
    /// Encoder counts per radian and its inverse (the resolution), when quantised.
    counts_per_rad: f64,
    rad_per_count: f64,
    theta: f64,
    rate: f64,
    motion: TickMotion,
    last_cmd_rate: Option<f64>,
    time_s: f64,
    /// Time into the present tick (s), for readings between ticks.
    tau_s: f64,
    faults: Vec<ScriptedFault>,
    driver_fault: bool,
    /// What [`MotorDriver::encoder_angle_rad`] last answered, while the table has not moved
    /// since: the controller's read at a tick's start is at the instant of the loop's read at
    /// the previous sample's end. Cleared by everything that moves the table or its clock.
    last_read: Option<Result<f64, BusError>>,
}

/// Error of a simulated bus call (the dead encoder).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BusError;

impl SimTable {
    /// A table at rest at `p.start_angle_rad` with scripted `faults`.
    pub fn new(p: TableParams, faults: Vec<ScriptedFault>) -> Self {
        let wn = TAU * p.bandwidth_hz;
        Self {
            kp: wn * wn,
            kd: 2.0 * wn,
            inv_dt: 1.0 / p.dt_s,
            counts_per_rad: f64::from(1u32 << p.encoder_bits.min(31)) / TAU,
            rad_per_count: TAU / f64::from(1u32 << p.encoder_bits.min(31)),
            theta: p.start_angle_rad,
            rate: 0.0,
            motion: TickMotion {
                theta0_rad: p.start_angle_rad,
                ..TickMotion::default()
            },
            last_cmd_rate: None,
            time_s: 0.0,
            tau_s: 0.0,
            faults,
            driver_fault: false,
            last_read: None,
            p,
        }
    }

    #[inline]
    fn active(&self, pred: impl Fn(&ScriptedFault) -> bool) -> Option<ScriptedFault> {
        self.faults
            .iter()
            .copied()
            .find(|f| pred(f) && self.time_s >= f.at_s())
    }

    /// The motion over the present tick (set by the last command), in place.
    #[inline]
    pub fn motion_ref(&self) -> &TickMotion {
        &self.motion
    }

    /// The motion from `tau_s` into the present tick to its end (the motion of one IMU
    /// sample that starts there).
    #[inline]
    pub fn motion_at(&self, tau_s: f64) -> TickMotion {
        let m = &self.motion;
        let a = m.accel_rad_per_s2;
        TickMotion {
            theta0_rad: m.theta0_rad + tau_s * (m.rate0_rad_per_s + 0.5 * a * tau_s),
            rate0_rad_per_s: m.rate0_rad_per_s + a * tau_s,
            accel_rad_per_s2: a,
        }
    }

    /// True angle (rad, unwrapped) and rate now.
    pub fn state(&self) -> (f64, f64) {
        (self.theta, self.rate)
    }

    /// Moves the clock to `tau_s` into the present tick (the encoder then reads the angle
    /// there); [`Self::advance`] ends the tick.
    #[inline]
    pub fn set_time_in_tick(&mut self, tau_s: f64) {
        self.last_read = None;
        self.tau_s = tau_s;
    }

    /// Ends the tick: the table moves along [`Self::motion`] for `dt_s`.
    #[inline]
    pub fn advance(&mut self) {
        self.last_read = None;
        self.tau_s = 0.0;
        let (a, h) = (self.motion.accel_rad_per_s2, self.p.dt_s);
        // Kept in [0, 2π): an unbounded angle would lose the low bits of each step (at 72 h
        // and 5 °/s, ulp(θ)/Δθ ≈ 4e-9: a spurious 7e-5 °/h rotation about U).
        self.theta = wrap_two_pi(self.theta + h * (self.rate + 0.5 * a * h));
        self.rate += a * h;
        self.time_s += h;
        self.motion = TickMotion {
            theta0_rad: self.theta,
            rate0_rad_per_s: self.rate,
            accel_rad_per_s2: 0.0,
        };
        self.hold_still_if_stalled();
    }

    #[inline]
    fn hold_still_if_stalled(&mut self) {
        if self
            .active(|f| matches!(f, ScriptedFault::Stall { .. }))
            .is_some()
        {
            self.rate = 0.0;
            self.motion.rate0_rad_per_s = 0.0;
            self.motion.accel_rad_per_s2 = 0.0;
        }
    }

    /// What the encoder reads now (rad in [0, 2π)), before faults.
    #[inline]
    pub fn encoder_reading_rad(&self) -> f64 {
        let m = &self.motion;
        let t = self.tau_s;
        let theta = m.theta0_rad + t * (m.rate0_rad_per_s + 0.5 * m.accel_rad_per_s2 * t);
        let mut a = wrap_two_pi(theta);
        if self.p.encoder_error_rad != 0.0 {
            a = wrap_two_pi(a + self.p.encoder_error_rad * a.sin());
        }
        if self.p.encoder_bits > 0 {
            // Multiplied by the counts per radian, not divided by the resolution: within an
            // ulp of the quotient, so a count changes only within an ulp of a half count.
            a = wrap_two_pi((a * self.counts_per_rad).round() * self.rad_per_count);
        }
        a
    }

    /// The encoder as the bus answers it now: the reading with the scripted faults.
    #[inline]
    fn read_encoder(&self) -> Result<f64, BusError> {
        if self
            .active(|f| matches!(f, ScriptedFault::DeadEncoder { .. }))
            .is_some()
        {
            return Err(BusError);
        }
        let jump = match self.active(|f| matches!(f, ScriptedFault::EncoderJump { .. })) {
            Some(ScriptedFault::EncoderJump { by_deg, .. }) => by_deg.to_radians(),
            _ => 0.0,
        };
        Ok(wrap_two_pi(self.encoder_reading_rad() + jump))
    }

    fn servo_accel(&self, target: f64, target_rate: f64) -> f64 {
        let ff = match self.last_cmd_rate {
            Some(prev) => (target_rate - prev) * self.inv_dt,
            None => 0.0,
        };
        let e = wrap_pi(target - wrap_two_pi(self.theta));
        let mut a = ff + self.kp * e + self.kd * (target_rate - self.rate);
        let amax = self.p.max_accel_rad_per_s2;
        a = a.clamp(-amax, amax);
        // Keep the rate at the end of the tick within the limit.
        let wmax = self.p.max_rate_rad_per_s;
        let h = self.p.dt_s;
        if (self.rate + a * h).abs() > wmax {
            a = ((self.rate + a * h).clamp(-wmax, wmax) - self.rate) * self.inv_dt;
        }
        a
    }
}

impl MotorDriver for SimTable {
    type Error = BusError;

    #[inline]
    fn command(&mut self, cmd: TableCommand) -> Result<(), BusError> {
        self.last_read = None;
        if let Some(ScriptedFault::Runaway { rate_deg_per_s, .. }) =
            self.active(|f| matches!(f, ScriptedFault::Runaway { .. }))
        {
            self.rate = rate_deg_per_s.to_radians();
            self.motion.rate0_rad_per_s = self.rate;
            self.motion.accel_rad_per_s2 = 0.0;
            return Ok(());
        }
        if self
            .active(|f| matches!(f, ScriptedFault::DriverFault { .. }))
            .is_some()
        {
            self.driver_fault = true;
        }
        let a = match cmd {
            _ if self.driver_fault => {
                // Drive off: the table coasts to rest at the acceleration limit.
                let amax = self.p.max_accel_rad_per_s2;
                (-self.rate * self.inv_dt).clamp(-amax, amax)
            }
            TableCommand::Position {
                angle_rad,
                rate_rad_per_s,
            } => {
                let a = self.servo_accel(angle_rad, rate_rad_per_s);
                self.last_cmd_rate = Some(rate_rad_per_s);
                a
            }
            TableCommand::Rate {
                rate_rad_per_s,
                accel_rad_per_s2,
            } => {
                let amax = self.p.max_accel_rad_per_s2;
                (accel_rad_per_s2 + (rate_rad_per_s - self.rate) * self.inv_dt).clamp(-amax, amax)
            }
            TableCommand::Hold | TableCommand::Stop => {
                self.last_cmd_rate = None;
                let amax = self.p.max_accel_rad_per_s2;
                (-self.rate * self.inv_dt).clamp(-amax, amax)
            }
        };
        self.motion = TickMotion {
            theta0_rad: self.theta,
            rate0_rad_per_s: self.rate,
            accel_rad_per_s2: a,
        };
        self.hold_still_if_stalled();
        Ok(())
    }

    #[inline]
    fn encoder_angle_rad(&mut self) -> Result<f64, BusError> {
        if let Some(read) = self.last_read {
            return read;
        }
        let read = self.read_encoder();
        self.last_read = Some(read);
        read
    }

    #[inline]
    fn status(&mut self) -> Result<MotorStatus, BusError> {
        let dead = self
            .active(|f| matches!(f, ScriptedFault::DeadEncoder { .. }))
            .is_some();
        Ok(MotorStatus {
            fault: if self.driver_fault {
                Some(MotorFault::Driver)
            } else if dead {
                Some(MotorFault::Encoder)
            } else {
                None
            },
            enabled: !self.driver_fault,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(faults: Vec<ScriptedFault>) -> SimTable {
        SimTable::new(
            TableParams {
                dt_s: 0.02,
                max_rate_rad_per_s: 1.0,
                max_accel_rad_per_s2: 10.0,
                bandwidth_hz: 5.0,
                encoder_bits: 20,
                encoder_error_rad: 0.0,
                start_angle_rad: 0.3,
            },
            faults,
        )
    }

    #[test]
    fn a_kept_reading_is_what_the_encoder_reads_now() {
        // The encoder's answer is kept between reads while the table and its clock stand
        // still. Every read must equal the uncached one at that instant, through commands,
        // readings inside a tick, tick ends and a fault that starts at a tick end: a cache
        // not cleared by any of them would hand back the angle of a table that has moved.
        let faults = vec![ScriptedFault::EncoderJump {
            at_s: 0.1,
            by_deg: 2.0,
        }];
        let mut t = table(faults);
        let mut distinct = 0;
        let mut last = None;
        for k in 0..10 {
            let cmd = TableCommand::Rate {
                rate_rad_per_s: 0.5,
                accel_rad_per_s2: 0.0,
            };
            for stage in 0..4 {
                match stage {
                    0 => {}
                    1 => t.command(cmd).unwrap(),
                    2 => t.set_time_in_tick(0.01),
                    _ => t.advance(),
                }
                let got = t.encoder_angle_rad();
                assert_eq!(got, t.read_encoder(), "tick {k}, stage {stage}");
                assert_eq!(got, t.encoder_angle_rad(), "a second read, tick {k}");
                if last != Some(got) {
                    distinct += 1;
                }
                last = Some(got);
            }
        }
        // The table turned: the readings changed at the tick's middle and end (not at the
        // command, which does not move it).
        assert!(distinct >= 19, "{distinct} distinct readings");
        let jumped = t.encoder_angle_rad().unwrap() - t.encoder_reading_rad();
        assert!((jumped - 2f64.to_radians()).abs() < 1e-9, "jump {jumped}");
    }

    #[test]
    fn a_dead_encoder_is_read_dead_from_its_tick_on() {
        let mut t = table(vec![ScriptedFault::DeadEncoder { at_s: 0.04 }]);
        assert!(t.encoder_angle_rad().is_ok());
        t.advance();
        assert!(t.encoder_angle_rad().is_ok());
        t.advance();
        assert_eq!(t.encoder_angle_rad(), Err(BusError));
    }
}
