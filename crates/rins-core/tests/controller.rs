//! The turntable controller: clean runs raise nothing, and each fault class is detected
//! within its stated number of ticks, enters its safe state, and keeps giving an angle for
//! navigation (issue 3 §3).

use core::f64::consts::PI;

use rins_core::motor::{MotorDriver, MotorFault, MotorStatus, TableCommand};
use rins_core::turntable::angle::{wrap_pi, wrap_two_pi};
use rins_core::turntable::{
    ControllerConfig, Schedule, TableController, TableFault, TableMode, TickReport,
};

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

/// Tick of the injection: from it on the mock misbehaves.
const AT: u32 = 1000;

/// Runs the continuous 10 °/s schedule, injects `fault` at tick [`AT`] and returns the tick
/// of detection (from the injection), the fault and the report history after it.
fn inject(fault: Injected) -> (u32, TableFault, MockTable, TableController) {
    let (after, f, m, c, _) = inject_with_reports(fault);
    (after, f, m, c)
}

/// As [`inject`], with every tick's report from the one before the injection (index 0, tick
/// `AT − 1`) to the detecting one (index `after + 1`).
fn inject_with_reports(
    fault: Injected,
) -> (u32, TableFault, MockTable, TableController, Vec<TickReport>) {
    let s = Schedule::continuous(Z, 10.0 * DEG, 5.0 * DEG).unwrap();
    let mut c = TableController::new(&s, ControllerConfig::default()).unwrap();
    let mut m = MockTable::new(0.3, fault, AT);
    let mut reports = Vec::new();
    for k in 0..5000u32 {
        let r = c.tick(&mut m);
        if k + 1 >= AT {
            reports.push(r);
        }
        if let Some(f) = r.new_fault {
            assert!(k >= AT, "false alarm {f:?} at tick {k}");
            // The safe state holds: ten more ticks, all with the safe command, and an
            // angle always given to navigation.
            for _ in 0..10 {
                let r = c.tick(&mut m);
                assert_eq!(r.mode, TableMode::Safe(f));
                assert_eq!(r.command, f.safe_command());
                assert!(r.angle_rad.is_finite());
            }
            return (k - AT, f, m, c, reports);
        }
    }
    panic!("{fault:?} not detected");
}

/// The first tick (from the injection) whose report `r` breaks `bad(r, report before r)`.
fn first_bad(reports: &[TickReport], bad: impl Fn(&TickReport, &TickReport) -> bool) -> u32 {
    let i = reports
        .windows(2)
        .position(|w| bad(&w[1], &w[0]))
        .expect("a bad reading before detection");
    u32::try_from(i).unwrap()
}

#[test]
fn each_fault_is_detected_in_its_stated_ticks() {
    // Exact latencies (README fault table; ticks from the injection): the status, encoder
    // and jump checks fire on the injection tick itself; the debounced ones on their
    // `*_ticks`-th consecutive bad reading. A runaway or stalled motor acts on the command
    // of the injection tick, so its first bad reading is one tick later and detection comes
    // `overspeed_ticks` (3) and `stall_ticks` (10) ticks after the injection. Earlier is
    // as wrong as later: a debounce that fires early is not one.
    let cfg = ControllerConfig::default();
    let limit = cfg.overspeed_factor * 10.0 * DEG + cfg.overspeed_margin_rad_per_s;
    let overspeed = |r: &TickReport, _: &TickReport| r.rate_rad_per_s.abs() > limit;
    let stalled = |r: &TickReport, p: &TickReport| {
        let cmd = p.setpoint.rate_rad_per_s.abs();
        cmd >= cfg.stall_min_rate_rad_per_s && r.rate_rad_per_s.abs() < 0.1 * cmd
    };
    // (injected, expected fault, exact latency in ticks)
    let cases = [
        (Injected::DriverFault, TableFault::Driver, 0),
        (Injected::DeadEncoder, TableFault::EncoderDead, 0),
        // First reading after the jump is the tick it is injected on.
        (Injected::EncoderJump(0.2), TableFault::EncoderJump, 0),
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
    ];
    for (inj, want, latency) in cases {
        let (after, got, m, c, reports) = inject_with_reports(inj);
        assert_eq!(got, want, "{inj:?}");
        assert_eq!(
            after, latency,
            "{inj:?}: detected after {after} ticks (stated {latency})"
        );
        // The debounced two: the first bad reading is the one after the injection, and the
        // fault comes exactly on the debounce count's reading.
        let debounce = match want {
            TableFault::Overspeed => Some((first_bad(&reports, overspeed), cfg.overspeed_ticks)),
            TableFault::Stall => Some((first_bad(&reports, stalled), cfg.stall_ticks)),
            _ => None,
        };
        if let Some((first, n)) = debounce {
            assert_eq!(first, 1, "{inj:?}: first bad reading");
            assert_eq!(after, first + u32::from(n) - 1, "{inj:?}: debounce");
        }
        println!("{inj:?}: {got:?} after {after} ticks");
        assert_eq!(c.faults(), 1);
        let last = m.commands.last().copied();
        assert_eq!(last, Some(want.safe_command()));
    }
}

#[test]
fn tracking_fault_comes_exactly_tracking_ticks_after_the_bound_is_crossed() {
    // A servo making 5 % of each remaining error per tick at 10 °/s (s = 1.745e-3 rad per
    // tick) lags its previous command, as the n-th reading after the injection sees it, by
    // L_n = 19·s·(1 − 0.95ⁿ): first past the 0.02 rad bound at n = 19 (L_18 = 0.01999,
    // L_19 = 0.02065). The fault comes on the `tracking_ticks`-th (3rd) consecutive reading
    // over the bound, n = 21. Its measured rate dips below 10 % of the command for only two
    // ticks, so it is not a stall.
    let cfg = ControllerConfig::default();
    let step = 10.0 * DEG * 0.01;
    let lag = |n: i32| 19.0 * step * (1.0 - 0.95f64.powi(n));
    let n_cross = (1..100)
        .find(|&n| lag(n) > cfg.max_tracking_error_rad)
        .unwrap();
    assert_eq!(n_cross, 19);
    let (after, got, m, c, reports) = inject_with_reports(Injected::Sluggish(0.05));
    assert_eq!(got, TableFault::Tracking);
    // The crossing as the controller sees it: the reading against the previous command.
    let crossed = first_bad(&reports, |r, p| match p.command {
        TableCommand::Position { angle_rad, .. } => {
            wrap_pi(r.angle_rad - angle_rad).abs() > cfg.max_tracking_error_rad
        }
        _ => false,
    });
    assert_eq!(crossed, 19, "the bound is crossed at the modelled reading");
    assert_eq!(
        after,
        crossed + u32::from(cfg.tracking_ticks) - 1,
        "detected after {after} ticks, bound crossed at {crossed}"
    );
    assert_eq!(after, 21);
    assert_eq!(c.faults(), 1);
    assert_eq!(
        m.commands.last().copied(),
        Some(TableFault::Tracking.safe_command())
    );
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
