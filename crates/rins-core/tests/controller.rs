//! The turntable controller: clean runs raise nothing, and each fault class is detected
//! within its stated number of ticks, enters its safe state, and keeps giving an angle for
//! navigation (issue 3 §3).

use core::f64::consts::PI;

use rins_core::motor::{MotorDriver, MotorFault, MotorStatus, TableCommand};
use rins_core::turntable::angle::{wrap_pi, wrap_two_pi};
use rins_core::turntable::{ControllerConfig, Schedule, TableController, TableFault, TableMode};

const Z: [f64; 3] = [0.0, 0.0, 1.0];
const DEG: f64 = PI / 180.0;

/// What goes wrong with the mock table, from tick `at` on.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Injected {
    None,
    Stall,
    EncoderJump(f64),
    /// The motor runs away at this rate (rad/s) whatever it is told.
    Runaway(f64),
    DriverFault,
    DeadEncoder,
    /// The servo only makes this fraction of each commanded step.
    Sluggish(f64),
}

/// An ideal one-tick servo: the encoder reads the last commanded angle.
struct MockTable {
    angle: f64,
    tick: u32,
    at: u32,
    fault: Injected,
    dt: f64,
    commands: Vec<TableCommand>,
}

impl MockTable {
    fn new(start: f64, fault: Injected, at: u32) -> Self {
        Self {
            angle: start,
            tick: 0,
            at,
            fault,
            dt: 0.01,
            commands: Vec::new(),
        }
    }
    fn active(&self) -> Injected {
        if self.tick >= self.at {
            self.fault
        } else {
            Injected::None
        }
    }
}

#[derive(Debug)]
struct Bus;

impl MotorDriver for MockTable {
    type Error = Bus;
    fn command(&mut self, cmd: TableCommand) -> Result<(), Bus> {
        self.commands.push(cmd);
        match (self.active(), cmd) {
            (Injected::Stall, _) => {}
            (Injected::Runaway(w), _) => self.angle = wrap_two_pi(self.angle + w * self.dt),
            (Injected::Sluggish(f), TableCommand::Position { angle_rad, .. }) => {
                self.angle = wrap_two_pi(self.angle + f * wrap_pi(angle_rad - self.angle));
            }
            (_, TableCommand::Position { angle_rad, .. }) => self.angle = angle_rad,
            _ => {}
        }
        self.tick += 1;
        Ok(())
    }
    fn encoder_angle_rad(&mut self) -> Result<f64, Bus> {
        match self.active() {
            Injected::DeadEncoder => Err(Bus),
            Injected::EncoderJump(j) => Ok(wrap_two_pi(self.angle + j)),
            _ => Ok(self.angle),
        }
    }
    fn status(&mut self) -> Result<MotorStatus, Bus> {
        Ok(MotorStatus {
            fault: (self.active() == Injected::DriverFault).then_some(MotorFault::Driver),
            enabled: true,
        })
    }
}

fn presets() -> Vec<(&'static str, Schedule)> {
    vec![
        ("none", Schedule::none(Z).unwrap()),
        (
            "continuous",
            Schedule::continuous(Z, 10.0 * DEG, 5.0 * DEG).unwrap(),
        ),
        (
            "reversing",
            Schedule::reversing(Z, 10.0 * DEG, 5.0 * DEG).unwrap(),
        ),
        (
            "four",
            Schedule::four_position(Z, 10.0 * DEG, 5.0 * DEG, 10.0).unwrap(),
        ),
        (
            "eight",
            Schedule::eight_position(Z, 10.0 * DEG, 5.0 * DEG, 10.0).unwrap(),
        ),
    ]
}

#[test]
fn clean_runs_of_every_preset_raise_no_fault() {
    // Two hours at 100 Hz, from a power-on angle of 123.4° (unknown to the schedule).
    for (name, s) in presets() {
        let mut c = TableController::new(&s, ControllerConfig::default()).unwrap();
        let mut m = MockTable::new(123.4 * DEG, Injected::None, u32::MAX);
        for _ in 0..720_000 {
            let r = c.tick(&mut m);
            assert_eq!(r.mode, TableMode::Running, "{name}");
            assert!(r.angle_valid);
        }
        assert_eq!(c.origin_rad(), Some(123.4 * DEG));
        assert_eq!(c.faults(), 0, "{name}");
    }
}

/// Runs the continuous 10 °/s schedule, injects `fault` at tick 1000 and returns the tick
/// of detection (from the injection), the fault and the report history after it.
fn inject(fault: Injected) -> (u32, TableFault, MockTable, TableController) {
    let s = Schedule::continuous(Z, 10.0 * DEG, 5.0 * DEG).unwrap();
    let mut c = TableController::new(&s, ControllerConfig::default()).unwrap();
    let mut m = MockTable::new(0.3, fault, 1000);
    for k in 0..5000u32 {
        let r = c.tick(&mut m);
        if let Some(f) = r.new_fault {
            assert!(k >= 1000, "false alarm {f:?} at tick {k}");
            // The safe state holds: ten more ticks, all with the safe command, and an
            // angle always given to navigation.
            for _ in 0..10 {
                let r = c.tick(&mut m);
                assert_eq!(r.mode, TableMode::Safe(f));
                assert_eq!(r.command, f.safe_command());
                assert!(r.angle_rad.is_finite());
            }
            return (k - 1000, f, m, c);
        }
    }
    panic!("{fault:?} not detected");
}

#[test]
fn each_fault_is_detected_in_its_stated_ticks() {
    let cfg = ControllerConfig::default();
    // (injected, expected fault, stated latency in ticks)
    let cases = [
        (Injected::DriverFault, TableFault::Driver, 0),
        (Injected::DeadEncoder, TableFault::EncoderDead, 0),
        (Injected::EncoderJump(0.2), TableFault::EncoderJump, 0),
        // First reading after the jump is the tick it is injected on.
        (
            Injected::Runaway(1.0),
            TableFault::Overspeed,
            u32::from(cfg.overspeed_ticks),
        ),
        (
            Injected::Stall,
            TableFault::Stall,
            u32::from(cfg.stall_ticks),
        ),
        // A servo making 5 % of each remaining error per tick at 10 °/s (s = 1.745e-3 rad
        // per tick) lags by L_n = 19·s·(1 − 0.95ⁿ): past the 0.02 rad bound at n = 18, and
        // tracking_ticks (3) later it is a fault. Its measured rate dips below 10 % of the
        // command for only two ticks, so it is not a stall.
        (Injected::Sluggish(0.05), TableFault::Tracking, 18 + 3),
    ];
    for (inj, want, within) in cases {
        let (after, got, m, c) = inject(inj);
        assert_eq!(got, want, "{inj:?}");
        assert!(
            after <= within,
            "{inj:?}: detected after {after} ticks (stated {within})"
        );
        println!("{inj:?}: {got:?} after {after} ticks");
        assert_eq!(c.faults(), 1);
        let last = m.commands.last().copied();
        assert_eq!(last, Some(want.safe_command()));
    }
}

#[test]
fn stopped_encoder_keeps_last_angle_and_recovers_after_clear() {
    let (_, f, mut m, mut c) = inject(Injected::DeadEncoder);
    assert_eq!(f, TableFault::EncoderDead);
    let r = c.tick(&mut m);
    assert!(!r.angle_valid && r.angle_rad.is_finite());
    // Repair and re-arm: the profile restarts from wherever the table stands.
    m.fault = Injected::None;
    c.clear_fault();
    let r = c.tick(&mut m);
    assert_eq!(r.mode, TableMode::Running);
    assert_eq!(c.origin_rad(), Some(m.angle));
    for _ in 0..1000 {
        assert_eq!(c.tick(&mut m).mode, TableMode::Running);
    }
}
