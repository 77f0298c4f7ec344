//! The RN-ENC-24 driver against embedded-hal-mock.

mod common;

use common::Flaky;
use core::f64::consts::TAU;
use embedded_hal::spi::ErrorKind;
use embedded_hal_mock::eh1::spi::{Mock as SpiMock, Transaction as Spi};
use rins_firmware::drivers::encoder::{
    encode_reading, Encoder, EncoderConfig, EncoderError, COUNTS_PER_TURN, STATUS_ERROR,
    STATUS_WARNING,
};

fn read(frame: [u8; 5]) -> Vec<Spi<u8>> {
    vec![
        Spi::transaction_start(),
        Spi::read_vec(frame.to_vec()),
        Spi::transaction_end(),
    ]
}

fn counts(turns: f64) -> u32 {
    (turns * f64::from(COUNTS_PER_TURN)).round() as u32
}

fn angle(c: u32) -> f64 {
    f64::from(c) * TAU / f64::from(COUNTS_PER_TURN)
}

#[test]
fn a_reading_decodes_to_its_angle() {
    let c = counts(0.3);
    let mut spi = SpiMock::new(&read(encode_reading(c, STATUS_WARNING)));
    let mut enc = Encoder::new(spi.clone(), EncoderConfig::default());
    assert_eq!(enc.read_angle_rad().unwrap(), angle(c));
    assert_eq!(enc.warnings(), 1);
    spi.done();
}

#[test]
fn crc_status_and_spi_errors_each_have_their_own_variant() {
    let c = counts(0.1);
    let mut bad_crc = encode_reading(c, 0);
    bad_crc[1] ^= 0x80;
    let mut tx = read(bad_crc);
    tx.extend(read(encode_reading(c, STATUS_ERROR)));
    tx.extend(read(encode_reading(c, 0)));
    let mut spi = SpiMock::new(&tx);
    // Transaction 1 is a bus error; the mock never sees it.
    let mut enc = Encoder::new(Flaky::new(spi.clone(), &[1]), EncoderConfig::default());
    assert!(matches!(
        enc.read_angle_rad(),
        Err(EncoderError::Crc { .. })
    ));
    assert_eq!(
        enc.read_angle_rad(),
        Err(EncoderError::Spi(ErrorKind::ModeFault))
    );
    assert_eq!(
        enc.read_angle_rad(),
        Err(EncoderError::Status(STATUS_ERROR))
    );
    assert_eq!(enc.read_angle_rad().unwrap(), angle(c));
    spi.done();
}

#[test]
fn a_glitch_is_refused_and_a_confirmed_jump_relocks() {
    let base = counts(0.25);
    let step = counts(0.001); // 6.3 mrad: plausible
    let spike = base + counts(0.1); // 0.63 rad in one read: a glitch
    let mut tx = Vec::new();
    for c in [
        base,
        base + step,
        spike,
        base + 2 * step,
        spike + step,
        spike + 2 * step,
    ] {
        tx.extend(read(encode_reading(c, 0)));
    }
    let mut spi = SpiMock::new(&tx);
    let mut enc = Encoder::new(spi.clone(), EncoderConfig::default());
    assert_eq!(enc.read_angle_rad().unwrap(), angle(base));
    assert_eq!(enc.read_angle_rad().unwrap(), angle(base + step));
    match enc.read_angle_rad() {
        Err(EncoderError::Glitch { step_rad }) => assert!((step_rad - 0.099 * TAU).abs() < 1e-6),
        other => panic!("{other:?}"),
    }
    // The loop carries on: the next plausible reading is accepted.
    assert_eq!(enc.read_angle_rad().unwrap(), angle(base + 2 * step));
    // A real jump: refused once, then confirmed by the following reading.
    assert!(matches!(
        enc.read_angle_rad(),
        Err(EncoderError::Glitch { .. })
    ));
    assert_eq!(enc.read_angle_rad().unwrap(), angle(spike + 2 * step));
    assert_eq!(enc.last_angle_rad(), Some(angle(spike + 2 * step)));
    spi.done();
}

#[test]
fn the_zero_offset_and_the_wrap_are_applied() {
    let c = counts(0.01);
    let mut spi = SpiMock::new(&read(encode_reading(c, 0)));
    let cfg = EncoderConfig {
        zero_rad: 0.2 * TAU,
        ..EncoderConfig::default()
    };
    let mut enc = Encoder::new(spi.clone(), cfg);
    let a = enc.read_angle_rad().unwrap();
    assert!((a - (angle(c) - 0.2 * TAU + TAU)).abs() < 1e-12);
    spi.done();
}
