//! The stepper and PWM drives against embedded-hal-mock pins, and the table under the
//! rins-core controller.

use core::f64::consts::TAU;
use embedded_hal_mock::eh1::digital::{Mock as Pin, State, Transaction as PinTx};
use embedded_hal_mock::eh1::pwm::{Mock as Pwm, Transaction as PwmTx};
use embedded_hal_mock::eh1::spi::{Mock as SpiMock, Transaction as Spi};
use rins_core::motor::{MotorDriver, MotorFault, TableCommand};
use rins_firmware::drivers::encoder::{counts_for_angle, encode_reading, Encoder, EncoderConfig};
use rins_firmware::drivers::motor::{
    PwmServo, PwmServoConfig, Servo, ServoConfig, StepClock, StepDir, StepDirConfig, Table,
    TableDrive, TableError,
};

#[derive(Default, Debug, PartialEq)]
struct Clock {
    hz: Option<f64>,
}

impl StepClock for Clock {
    fn set_frequency_hz(&mut self, hz: f64) {
        self.hz = Some(hz);
    }
    fn stop(&mut self) {
        self.hz = None;
    }
}

#[test]
fn stepdir_sets_direction_enable_and_step_rate() {
    let mut dir = Pin::new(&[PinTx::set(State::High), PinTx::set(State::Low)]);
    let mut en = Pin::new(&[PinTx::set(State::Low), PinTx::set(State::High)]);
    let mut flt = Pin::new(&[PinTx::get(State::High), PinTx::get(State::Low)]);
    let mut drive = StepDir::new(
        dir.clone(),
        en.clone(),
        flt.clone(),
        Clock::default(),
        StepDirConfig::default(),
    );
    drive.set_enabled(true).unwrap();
    assert!(drive.is_enabled());
    drive.set_rate(TAU / 64.0).unwrap(); // 1000 steps/s forward
    drive.set_rate(-TAU / 6400.0).unwrap(); // 10 steps/s backward
    assert!(!drive.fault().unwrap());
    assert!(drive.fault().unwrap()); // FAULT is active-low
    drive.set_rate(1e-9).unwrap(); // below the minimum step rate: clock stopped, DIR untouched
    drive.set_enabled(false).unwrap();
    let (_, _, _, clk) = drive.release();
    assert_eq!(clk.hz, None);
    dir.done();
    en.done();
    flt.done();
}

#[test]
fn pwm_servo_maps_rate_to_duty_around_half() {
    let mut pwm = Pwm::new(&[
        PwmTx::max_duty_cycle(10_000),
        PwmTx::set_duty_cycle(9_500),
        PwmTx::max_duty_cycle(10_000),
        PwmTx::set_duty_cycle(2_750),
        PwmTx::max_duty_cycle(10_000),
        PwmTx::set_duty_cycle(5_000),
    ]);
    let mut en = Pin::new(&[PinTx::set(State::High), PinTx::set(State::Low)]);
    let mut flt = Pin::new(&[PinTx::get(State::Low)]);
    let mut drive = PwmServo::new(
        pwm.clone(),
        en.clone(),
        flt.clone(),
        PwmServoConfig::default(),
    );
    drive.set_enabled(true).unwrap();
    drive.set_rate(3.0).unwrap(); // beyond full scale: clamped
    drive.set_rate(-0.5).unwrap();
    assert!(drive.fault().unwrap());
    drive.set_enabled(false).unwrap();
    pwm.done();
    en.done();
    flt.done();
}

/// A rate drive that records, for the table tests.
#[derive(Default)]
struct Recorder {
    rates: Vec<f64>,
    enabled: bool,
    fault: bool,
}

impl TableDrive for Recorder {
    type Error = ();
    fn set_rate(&mut self, r: f64) -> Result<(), ()> {
        self.rates.push(r);
        Ok(())
    }
    fn set_enabled(&mut self, on: bool) -> Result<(), ()> {
        self.enabled = on;
        Ok(())
    }
    fn is_enabled(&self) -> bool {
        self.enabled
    }
    fn fault(&mut self) -> Result<bool, ()> {
        Ok(self.fault)
    }
}

fn enc_read(angle: f64) -> Vec<Spi<u8>> {
    vec![
        Spi::transaction_start(),
        Spi::read_vec(encode_reading(counts_for_angle(angle), 0).to_vec()),
        Spi::transaction_end(),
    ]
}

#[test]
fn the_table_servos_on_the_encoder_and_reports_drive_faults() {
    let mut spi = SpiMock::new(&[enc_read(1.0), enc_read(1.0)].concat());
    let mut enc = Encoder::new(spi.clone(), EncoderConfig::default());
    let mut servo = Servo::new(Recorder::default(), ServoConfig::default());
    {
        let mut table = Table::new(&mut servo, &mut enc);
        assert_eq!(table.status().unwrap().fault, None);
        let a = table.encoder_angle_rad().unwrap();
        assert!((a - 1.0).abs() < 1e-6);
        table
            .command(TableCommand::Position {
                angle_rad: 1.01,
                rate_rad_per_s: 0.1,
            })
            .unwrap();
    }
    servo.drive().fault = true;
    let mut table = Table::new(&mut servo, &mut enc);
    assert_eq!(table.status().unwrap().fault, Some(MotorFault::Driver));
    table.encoder_angle_rad().unwrap();
    table.command(TableCommand::Stop).unwrap();
    let rates = &servo.drive().rates;
    // Feed-forward 0.1 rad/s plus 20/s × 0.01 rad.
    assert!((rates[0] - 0.3).abs() < 1e-4, "{rates:?}");
    assert_eq!(rates[1], 0.0);
    assert!(!servo.drive().enabled);
    spi.done();
}

#[test]
fn an_encoder_error_reaches_the_controller_typed() {
    let mut bad = encode_reading(1000, 0);
    bad[4] ^= 1;
    let tx = [
        Spi::transaction_start(),
        Spi::read_vec(bad.to_vec()),
        Spi::transaction_end(),
    ];
    let mut spi = SpiMock::new(&tx);
    let mut enc = Encoder::new(spi.clone(), EncoderConfig::default());
    let mut servo = Servo::new(Recorder::default(), ServoConfig::default());
    let mut table = Table::new(&mut servo, &mut enc);
    assert!(matches!(
        table.encoder_angle_rad(),
        Err(TableError::Encoder(
            rins_firmware::drivers::encoder::EncoderError::Crc { .. }
        ))
    ));
    spi.done();
}
