//! The two-axis controller (issue 15 §3): both gimbals follow the two-axis sequence tick for
//! tick; one axis stalled while the other turns latches both in the same tick, the healthy
//! one held, and both encoders keep giving angles for navigation.

use core::f64::consts::PI;

use rins_core::motor::{MotorDriver, MotorStatus, TableCommand};
use rins_core::turntable::angle::wrap_pi;
use rins_core::turntable::dual::{DualSchedule, DualStep, Gimbal};
use rins_core::turntable::dual_controller::{DualControllerError, DualTableController};
use rins_core::turntable::{
    ControllerConfig, Profile, ScheduleProblem, Segment, TableFault, TableMode,
};

const DEG: f64 = PI / 180.0;
const Z: [f64; 3] = [0.0, 0.0, 1.0];
const X: [f64; 3] = [1.0, 0.0, 0.0];

/// An ideal one-tick servo (the encoder reads the last commanded angle), or, from tick
/// `stall_at`, one that no longer moves.
struct Gimbal1 {
    angle: f64,
    tick: u64,
    stall_at: u64,
    commands: Vec<TableCommand>,
}

impl Gimbal1 {
    fn new(stall_at: u64) -> Self {
        Self {
            angle: 0.0,
            tick: 0,
            stall_at,
            commands: Vec::new(),
        }
    }
}

#[derive(Debug)]
struct Bus;

impl MotorDriver for Gimbal1 {
    type Error = Bus;
    fn command(&mut self, cmd: TableCommand) -> Result<(), Bus> {
        self.commands.push(cmd);
        if let TableCommand::Position { angle_rad, .. } = cmd {
            if self.tick < self.stall_at {
                self.angle = angle_rad;
            }
        }
        Ok(())
    }
    fn encoder_angle_rad(&mut self) -> Result<f64, Bus> {
        self.tick += 1;
        Ok(self.angle)
    }
    fn status(&mut self) -> Result<MotorStatus, Bus> {
        Ok(MotorStatus {
            fault: None,
            enabled: true,
        })
    }
}

fn sixteen() -> DualSchedule {
    DualSchedule::sixteen_position(Z, X, 10.0 * DEG, 10.0 * DEG, 60.0).unwrap()
}

#[test]
fn both_gimbals_follow_the_sequence_tick_for_tick() {
    let s = sixteen();
    // Each gimbal's own schedule lasts one whole cycle.
    for g in [Gimbal::Inner, Gimbal::Outer] {
        let c = Profile::new(&s.gimbal_schedule(g).unwrap()).cycle_s();
        assert!(
            (c - s.cycle_s()).abs() < 1e-9,
            "{g:?}: {c} vs {}",
            s.cycle_s()
        );
    }
    let cfg = ControllerConfig::default();
    let dt = 1.0 / cfg.control_rate_hz;
    let mut c = DualTableController::new(&s, cfg).unwrap();
    let (mut i, mut o) = (Gimbal1::new(u64::MAX), Gimbal1::new(u64::MAX));
    let ticks = (2.5 * s.cycle_s() / dt) as u64;
    let mut worst: f64 = 0.0;
    for k in 0..ticks {
        let r = c.tick(&mut i, &mut o);
        assert!(r.running() && r.latched_by.is_none(), "tick {k}: {r:?}");
        // The setpoints of tick k are the sequence at k·dt (origin: both encoders at 0).
        let (alpha, beta) = s.angles_at(k as f64 * dt);
        worst = worst
            .max(wrap_pi(r.outer.setpoint.angle_rad - alpha).abs())
            .max(wrap_pi(r.inner.setpoint.angle_rad - beta).abs());
    }
    // Two and a half cycles: the two profiles stay in step to rounding.
    assert!(worst < 1e-9, "{worst:e} rad");
}

#[test]
fn one_axis_stalled_while_the_other_turns_latches_both_and_the_encoders_go_on() {
    let s = sixteen();
    let cfg = ControllerConfig::default();
    let dt = 1.0 / cfg.control_rate_hz;
    // The outer gimbal's first half-turn starts after the inner one's (19 s) and its dwell
    // (60 s); it stalls 1 s into it.
    let stall_tick = (80.0 / dt) as u64;
    let mut c = DualTableController::new(&s, cfg).unwrap();
    let (mut i, mut o) = (Gimbal1::new(u64::MAX), Gimbal1::new(stall_tick));
    let mut latched_at = None;
    let mut held_from = 0;
    for k in 0..(200.0 / dt) as u64 {
        let r = c.tick(&mut i, &mut o);
        assert!(
            r.inner.angle_valid && r.outer.angle_valid,
            "angles for navigation"
        );
        if let Some((g, f)) = r.latched_by {
            assert!(latched_at.is_none(), "latched once");
            assert_eq!((g, f), (Gimbal::Outer, TableFault::Stall));
            // Both in the same tick, the healthy one told to hold.
            assert_eq!(r.outer.mode, TableMode::Safe(TableFault::Stall));
            assert_eq!(r.inner.mode, TableMode::Safe(TableFault::Partner));
            assert_eq!(i.commands.last(), Some(&TableCommand::Hold));
            latched_at = Some(k);
            held_from = i.commands.len();
        }
        if latched_at.is_some() {
            assert!(!r.running());
        }
    }
    let at = latched_at.expect("the stall was detected");
    // Stall: `stall_ticks` ticks of a commanded rate with no motion (the first tick of the
    // stall still reads the last move).
    let ticks_late = at - stall_tick;
    assert!(
        ticks_late <= u64::from(cfg.stall_ticks) + 2,
        "{ticks_late} ticks"
    );
    // After the latch the inner gimbal only holds, and its angle stays where it was.
    let after = &i.commands[held_from..];
    assert!(after.len() > 10_000, "{}", after.len());
    assert!(
        after.iter().all(|c| *c == TableCommand::Hold),
        "inner holds"
    );
    assert_eq!(c.inner().faults(), 1);
    assert_eq!(c.outer().faults(), 1);
    // Cleared, both start the sequence again together from where they are.
    c.clear_faults();
    let r = c.tick(&mut i, &mut o);
    assert!(r.running());
}

#[test]
fn a_sequence_too_long_for_one_gimbal_is_refused() {
    let (w, a) = (10.0 * DEG, 10.0 * DEG);
    let rot = |gimbal, sign: f64| DualStep {
        gimbal,
        segment: Segment::Rotate {
            angle_rad: sign * PI,
            rate_rad_per_s: w,
            accel_rad_per_s2: a,
        },
    };
    // 40 alternating half-turns: each gimbal's own schedule would need 20 moves and 20
    // dwells, more than a schedule holds.
    let steps: Vec<DualStep> = (0..40)
        .map(|k| {
            let g = if k % 2 == 0 {
                Gimbal::Inner
            } else {
                Gimbal::Outer
            };
            rot(g, if (k / 2) % 2 == 0 { 1.0 } else { -1.0 })
        })
        .collect();
    let s = DualSchedule::new(Z, X, &steps).unwrap();
    match DualTableController::new(&s, ControllerConfig::default()) {
        Err(DualControllerError::Schedule(Gimbal::Inner, e)) => {
            assert_eq!(e.problem, ScheduleProblem::OverCapacity);
        }
        other => panic!("{other:?}"),
    }
}
