//! Criterion benchmark of one turntable tick: profile generator, fault checks and the motor
//! calls (to an ideal in-memory servo), for continuous rotation and four-position indexing.
#![allow(missing_docs, clippy::unwrap_used)]

use std::convert::Infallible;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use rins_core::motor::{MotorDriver, MotorStatus, TableCommand};
use rins_core::turntable::{ControllerConfig, Schedule, TableController};

/// Encoder reads the last commanded angle.
struct IdealServo(f64);

impl MotorDriver for IdealServo {
    type Error = Infallible;
    fn command(&mut self, cmd: TableCommand) -> Result<(), Infallible> {
        if let TableCommand::Position { angle_rad, .. } = cmd {
            self.0 = angle_rad;
        }
        Ok(())
    }
    fn encoder_angle_rad(&mut self) -> Result<f64, Infallible> {
        Ok(black_box(self.0))
    }
    fn status(&mut self) -> Result<MotorStatus, Infallible> {
        Ok(MotorStatus {
            fault: None,
            enabled: true,
        })
    }
}

fn bench_tick(c: &mut Criterion) {
    let u = [
        -std::f64::consts::FRAC_1_SQRT_2,
        0.0,
        std::f64::consts::FRAC_1_SQRT_2,
    ];
    let deg = std::f64::consts::PI / 180.0;
    let cases = [
        (
            "table_tick_continuous",
            Schedule::continuous(u, 5.0 * deg, 5.0 * deg),
        ),
        (
            "table_tick_four_position",
            Schedule::four_position(u, 10.0 * deg, 10.0 * deg, 5.0),
        ),
    ];
    for (name, s) in cases {
        let mut ctl = TableController::new(&s.unwrap(), ControllerConfig::default()).unwrap();
        let mut servo = IdealServo(0.0);
        c.bench_function(name, |b| b.iter(|| black_box(ctl.tick(&mut servo))));
    }
}

criterion_group!(benches, bench_tick);
criterion_main!(benches);
