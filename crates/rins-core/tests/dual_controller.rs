//! The two-axis controller (issue 15 §3): both gimbals follow the two-axis sequence tick for
//! tick; one axis stalled while the other turns latches both in the same tick, the healthy
//! one held, and both encoders keep giving angles for navigation.

use core::f64::consts::PI;

use rins_core::motor::{MotorDriver, MotorFault, MotorStatus, TableCommand};
use rins_core::turntable::angle::wrap_pi;
use rins_core::turntable::dual::{DualSchedule, DualScheduleError, DualStep, Gimbal};
use rins_core::turntable::dual_controller::{DualTableController, DualTickReport};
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
    /// From this tick its driver reports a fault.
    driver_fault_at: u64,
    commands: Vec<TableCommand>,
}

impl Gimbal1 {
    fn new(stall_at: u64) -> Self {
        Self {
            angle: 0.0,
            tick: 0,
            stall_at,
            driver_fault_at: u64::MAX,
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
            fault: (self.tick >= self.driver_fault_at).then_some(MotorFault::Driver),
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
    // dwells, more than a schedule holds. Refused when the schedule is built, as the
    // controller would refuse it.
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
    match DualSchedule::new(Z, X, &steps) {
        Err(DualScheduleError::GimbalSchedule(Gimbal::Inner, e)) => {
            assert_eq!(e.problem, ScheduleProblem::OverCapacity);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_inner_stall_latches_the_outer_and_a_held_partner_still_latches_its_own_fault() {
    let s = sixteen();
    let cfg = ControllerConfig::default();
    let dt = 1.0 / cfg.control_rate_hz;
    let mut c = DualTableController::new(&s, cfg).unwrap();
    // The inner gimbal stalls 5 s into its first half-turn; the outer one's driver fails
    // at 30 s, while it is held for its partner.
    let (mut i, mut o) = (Gimbal1::new((5.0 / dt) as u64), Gimbal1::new(u64::MAX));
    o.driver_fault_at = (30.0 / dt) as u64;
    let (mut latched, mut escalated) = (None, None);
    for k in 0..(40.0 / dt) as u64 {
        let r = c.tick(&mut i, &mut o);
        if let Some((g, f)) = r.latched_by {
            if latched.is_none() {
                assert_eq!((g, f), (Gimbal::Inner, TableFault::Stall));
                assert_eq!(r.outer.mode, TableMode::Safe(TableFault::Partner));
                assert_eq!(r.outer.command, TableCommand::Hold);
                assert_eq!(o.commands.last(), Some(&TableCommand::Hold));
                assert_eq!(
                    r.outer.setpoint.angle_rad, 0.0,
                    "no setpoint in the safe state"
                );
                latched = Some(k);
            }
        }
        if r.outer.new_fault == Some(TableFault::Driver) {
            // Its own fault replaces the partner's hold: a dead drive is stopped.
            assert_eq!(r.outer.mode, TableMode::Safe(TableFault::Driver));
            assert_eq!(r.outer.command, TableCommand::Stop);
            escalated = Some(k);
        }
    }
    assert!(
        latched.is_some_and(|k| k < (6.0 / dt) as u64),
        "{latched:?}"
    );
    assert_eq!(
        escalated,
        Some((30.0 / dt) as u64),
        "the driver fault at once"
    );
    assert_eq!(o.commands.last(), Some(&TableCommand::Stop));
    assert_eq!(c.outer().mode(), TableMode::Safe(TableFault::Driver));
    assert_eq!(c.inner().mode(), TableMode::Safe(TableFault::Stall));
}

#[test]
fn running_means_both_axes_run() {
    let s = sixteen();
    let mut c = DualTableController::new(&s, ControllerConfig::default()).unwrap();
    let (mut i, mut o) = (Gimbal1::new(u64::MAX), Gimbal1::new(u64::MAX));
    let r = c.tick(&mut i, &mut o);
    assert!(r.running());
    let safe = |mut t: rins_core::turntable::TickReport| {
        t.mode = TableMode::Safe(TableFault::Stall);
        t
    };
    for (inner, outer) in [(safe(r.inner), r.outer), (r.inner, safe(r.outer))] {
        let one = DualTickReport {
            inner,
            outer,
            latched_by: None,
        };
        assert!(!one.running());
    }
}

#[test]
fn the_other_gimbals_steps_merge_into_one_dwell() {
    // 48 steps: every move followed by two 30 s dwells. Step by step, each gimbal's own
    // schedule would need 8 moves and 40 dwells, more than a schedule holds; merged, the
    // dwells between two of its moves are one.
    let (w, a) = (10.0 * DEG, 10.0 * DEG);
    let mut steps = Vec::new();
    for sign in [1.0, 1.0, -1.0, -1.0, -1.0, -1.0, 1.0, 1.0] {
        for g in [Gimbal::Inner, Gimbal::Outer] {
            steps.push(DualStep {
                gimbal: g,
                segment: Segment::Rotate {
                    angle_rad: sign * PI,
                    rate_rad_per_s: w,
                    accel_rad_per_s2: a,
                },
            });
            for _ in 0..2 {
                steps.push(DualStep {
                    gimbal: g,
                    segment: Segment::Dwell { time_s: 30.0 },
                });
            }
        }
    }
    let s = DualSchedule::new(Z, X, &steps).unwrap();
    // The inner gimbal moves first: 8 moves, 8 dwells; the outer one starts with a dwell.
    for (g, n) in [(Gimbal::Inner, 16), (Gimbal::Outer, 17)] {
        let own = s.gimbal_schedule(g).unwrap();
        assert_eq!(
            own.segments().len(),
            n,
            "{g:?}: 8 moves and the merged dwells"
        );
        let c = Profile::new(&own).cycle_s();
        assert!((c - s.cycle_s()).abs() < 1e-9);
    }
    assert!(DualTableController::new(&s, ControllerConfig::default()).is_ok());
}
