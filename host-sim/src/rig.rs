//! The simulated hardware: a turntable and the IMU riding on it, over one truth trajectory.
//!
//! [`Rig`] implements `ImuSensor`; its table ([`Rig::table_mut`]) implements `MotorDriver`.
//! The loop alternates, as on the target: the controller ticks (commands the servo for the
//! next tick), the IMU delivers the samples of that tick, the encoder is read at each
//! sample's end for the navigation loop.

use core::convert::Infallible;

use rins_core::sensors::{ImuSample, ImuSensor, ImuStatus};

use crate::imu::{ErrorModel, Synth};
use crate::table::{SimTable, TickMotion};
use crate::truth::Trajectory;

/// Table, IMU and truth together.
#[derive(Clone, Debug)]
pub struct Rig {
    traj: Trajectory,
    table: SimTable,
    synth: Synth,
    errors: ErrorModel,
    dt_s: f64,
    samples_per_tick: u32,
    k: u64,
    /// Sample index within the servo tick (k mod samples_per_tick).
    j: u32,
    /// The last sample delivered.
    sample: ImuSample,
}

impl Rig {
    /// A rig sampling every `dt_s`, with `samples_per_tick` IMU samples per servo tick.
    pub fn new(
        traj: Trajectory,
        table: SimTable,
        synth: Synth,
        errors: ErrorModel,
        dt_s: f64,
        samples_per_tick: u32,
    ) -> Self {
        Self {
            traj,
            table,
            synth,
            errors,
            dt_s,
            samples_per_tick: samples_per_tick.max(1),
            k: 0,
            j: 0,
            sample: ImuSample {
                dtheta_rad: [0.0; 3],
                dvel_m_per_s: [0.0; 3],
                dt_s,
                seq: 0,
                status: ImuStatus::OK,
            },
        }
    }

    /// The table, as a `MotorDriver`.
    pub fn table_mut(&mut self) -> &mut SimTable {
        &mut self.table
    }

    /// The table.
    pub fn table(&self) -> &SimTable {
        &self.table
    }

    /// The truth trajectory.
    pub fn trajectory(&self) -> &Trajectory {
        &self.traj
    }

    /// Time at the end of the last sample (s).
    pub fn time_s(&self) -> f64 {
        self.k as f64 * self.dt_s
    }

    /// The next sample is the first of a servo tick.
    pub fn at_tick_start(&self) -> bool {
        self.j == 0
    }

    /// Samples delivered so far.
    pub fn samples(&self) -> u64 {
        self.k
    }

    /// The last sample delivered by [`Self::next_sample`].
    pub fn sample(&self) -> &ImuSample {
        &self.sample
    }

    /// The next sample, kept in the rig: the loop reads it in place (a copy of it, just
    /// written, would wait on store forwarding every sample).
    #[inline(always)]
    pub fn next_sample(&mut self) -> &ImuSample {
        // The tick's own motion is read in place (its fields were just written one by one by
        // the servo command; a packed copy of them would wait on store forwarding).
        let later;
        let sub: &TickMotion = if self.j == 0 {
            self.table.motion_ref()
        } else {
            later = self.table.motion_at(f64::from(self.j) * self.dt_s);
            &later
        };
        let t0 = self.k as f64 * self.dt_s;
        let (dth, dv) = self.synth.increments(&self.traj, t0, self.dt_s, sub);
        let (dtheta_rad, dvel_m_per_s) = self.errors.measure(dth, dv, self.dt_s);
        self.sample = ImuSample {
            dtheta_rad,
            dvel_m_per_s,
            dt_s: self.dt_s,
            seq: self.k as u32,
            status: ImuStatus::OK,
        };
        self.k += 1;
        self.j += 1;
        if self.j == self.samples_per_tick {
            self.j = 0;
            self.table.advance();
        } else {
            self.table.set_time_in_tick(f64::from(self.j) * self.dt_s);
        }
        &self.sample
    }
}

impl ImuSensor for Rig {
    type Error = Infallible;

    #[inline]
    fn read_sample(&mut self) -> Result<ImuSample, Infallible> {
        Ok(*self.next_sample())
    }
}
