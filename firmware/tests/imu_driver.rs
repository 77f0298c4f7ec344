//! The RN-IMU driver against embedded-hal-mock: decoding, and each failure's typed error.

mod common;

use common::Flaky;
use embedded_hal::spi::ErrorKind;
use embedded_hal_mock::eh1::spi::{Mock as SpiMock, Transaction as Spi};
use rins_core::sensors::{ImuSensor, ImuStatus};
use rins_firmware::drivers::imu::{encode_burst, regs, Imu, ImuConfig, ImuError};

fn burst(frame: [u8; regs::BURST_LEN]) -> Vec<Spi<u8>> {
    vec![
        Spi::transaction_start(),
        Spi::write_vec(vec![regs::READ | regs::BURST]),
        Spi::read_vec(frame.to_vec()),
        Spi::transaction_end(),
    ]
}

fn init_transactions(div: u8) -> Vec<Spi<u8>> {
    vec![
        Spi::transaction_start(),
        Spi::write_vec(vec![regs::READ | regs::WHO_AM_I]),
        Spi::read_vec(vec![regs::WHO_AM_I_VALUE]),
        Spi::transaction_end(),
        Spi::transaction_start(),
        Spi::write_vec(vec![regs::ODR_DIV, div]),
        Spi::transaction_end(),
        Spi::transaction_start(),
        Spi::write_vec(vec![regs::CTRL, regs::CTRL_DRDY_EN]),
        Spi::transaction_end(),
    ]
}

/// `tx` after the init transactions (200 Hz: divider 9).
fn with_init(tx: Vec<Spi<u8>>) -> Vec<Spi<u8>> {
    let mut all = init_transactions(9);
    all.extend(tx);
    all
}

/// The driver initialised at 200 Hz (its bus must expect [`init_transactions`] first).
fn ready<S: embedded_hal::spi::SpiDevice>(spi: S) -> Imu<S> {
    match Imu::new(spi).init(ImuConfig { rate_hz: 200 }) {
        Ok(imu) => imu,
        Err((e, _)) => panic!("init: {e:?}"),
    }
}

const DT: [i32; 3] = [1 << 20, -3, 123_456];
const DV: [i32; 3] = [-(1 << 24), 7, 365_000_000];

#[test]
fn init_sets_the_rate_and_a_burst_decodes_exactly() {
    let mut tx = init_transactions(9);
    tx.extend(burst(encode_burst(41, 0, DT, DV)));
    let mut spi = SpiMock::new(&tx);
    let mut imu = ready(spi.clone());
    let s = imu.read_sample().unwrap();
    assert_eq!(s.seq, 41);
    assert_eq!(s.status, ImuStatus::OK);
    assert_eq!(s.dt_s, 1.0 / 200.0);
    for k in 0..3 {
        assert_eq!(s.dtheta_rad[k], f64::from(DT[k]) * regs::DTHETA_LSB_RAD);
        assert_eq!(s.dvel_m_per_s[k], f64::from(DV[k]) * regs::DVEL_LSB_M_PER_S);
    }
    spi.done();
}

#[test]
fn a_wrong_device_and_a_bad_rate_are_refused() {
    let tx = vec![
        Spi::transaction_start(),
        Spi::write_vec(vec![regs::READ | regs::WHO_AM_I]),
        Spi::read_vec(vec![0x3C]),
        Spi::transaction_end(),
    ];
    let mut spi = SpiMock::new(&tx);
    // A refused init hands the uninitialised driver back (typestate): it can be retried,
    // and it cannot read.
    let (e, imu) = Imu::new(spi.clone())
        .init(ImuConfig { rate_hz: 300 })
        .unwrap_err();
    assert_eq!(e, ImuError::BadRate(300));
    let (e, imu) = imu.init(ImuConfig { rate_hz: 1000 }).unwrap_err();
    assert_eq!(e, ImuError::WrongDevice(0x3C));
    let _bus = imu.release();
    spi.done();
}

#[test]
fn crc_error_then_the_next_sample_is_read_and_shows_the_gap() {
    let mut bad = encode_burst(1, 0, DT, DV);
    bad[regs::burst::DTHETA + 2] ^= 0x01;
    let mut tx = burst(encode_burst(0, 0, DT, DV));
    tx.extend(burst(bad));
    tx.extend(burst(encode_burst(2, 0, DT, DV)));
    let mut spi = SpiMock::new(&with_init(tx));
    let mut imu = ready(spi.clone());
    assert_eq!(imu.read_burst().unwrap().seq, 0);
    match imu.read_burst() {
        Err(ImuError::Crc { received, computed }) => assert_ne!(received, computed),
        other => panic!("{other:?}"),
    }
    assert_eq!(imu.read_burst().unwrap().seq, 2);
    spi.done();
}

#[test]
fn a_status_fault_is_its_own_error_and_the_counter_moves_on() {
    let mut tx = burst(encode_burst(10, regs::status::GYRO_FAULT, DT, DV));
    tx.extend(burst(encode_burst(11, regs::status::BIST_FAILED, DT, DV)));
    tx.extend(burst(encode_burst(12, 0, DT, DV)));
    let mut spi = SpiMock::new(&with_init(tx));
    let mut imu = ready(spi.clone());
    assert_eq!(
        imu.read_burst(),
        Err(ImuError::DeviceFault(ImuStatus(regs::status::GYRO_FAULT)))
    );
    assert_eq!(
        imu.read_burst(),
        Err(ImuError::DeviceFault(ImuStatus(regs::status::BIST_FAILED)))
    );
    assert_eq!(imu.read_burst().unwrap().seq, 12);
    spi.done();
}

#[test]
fn an_spi_error_is_its_own_error_and_the_next_read_works() {
    let tx = burst(encode_burst(5, 0, DT, DV));
    let mut spi = SpiMock::new(&with_init(tx));
    // Transactions 0–2 are the init; 3 is the first burst read.
    let mut imu = ready(Flaky::new(spi.clone(), &[3]));
    assert_eq!(imu.read_burst(), Err(ImuError::Spi(ErrorKind::ModeFault)));
    assert_eq!(imu.read_burst().unwrap().seq, 5);
    spi.done();
}

#[test]
fn the_16_bit_counter_extends_across_its_wrap() {
    let mut tx = Vec::new();
    for raw in [65_534u16, 65_535, 0, 1] {
        tx.extend(burst(encode_burst(raw, 0, DT, DV)));
    }
    let mut spi = SpiMock::new(&with_init(tx));
    let mut imu = ready(spi.clone());
    let seqs: Vec<u32> = (0..4).map(|_| imu.read_burst().unwrap().seq).collect();
    assert_eq!(seqs, [65_534, 65_535, 65_536, 65_537]);
    spi.done();
}

#[test]
fn a_restarted_part_counter_is_rejoined_by_the_loop_with_no_time_lost() {
    use rins_core::ins::{InitialState, Ins, InsConfig};
    // The part counts 100 … 104, restarts at 0 and counts on; a lone stray value (a flipped
    // high bit) comes later. The driver passes the reset on as a number the loop refuses
    // once and then rejoins; before, the 16-bit extension made it a forward gap of 65 432.
    let raws: Vec<u16> = (100..105)
        .chain(0..10)
        .chain([0x4000 + 10])
        .chain(11..20)
        .collect();
    let mut tx = Vec::new();
    for raw in &raws {
        tx.extend(burst(encode_burst(*raw, 0, [1000, -3, 12], [5, 7, 9_000])));
    }
    let mut spi = SpiMock::new(&with_init(tx));
    let mut imu = ready(spi.clone());
    let init = InitialState {
        lat_rad: 0.7,
        ..InitialState::default()
    };
    let cfg = InsConfig {
        imu_rate_hz: 1.0 / imu.dt_s(),
        ..InsConfig::default()
    };
    let mut ins = Ins::new(cfg, init).unwrap();
    let mut refused = 0;
    for _ in &raws {
        let s = imu.read_burst().unwrap();
        if ins.feed_sample(&s, 0.0).is_err() {
            refused += 1;
        }
    }
    spi.done();
    let st = ins.solution().status;
    // Two refusals: the first reading after the restart and the stray value; both periods
    // bridged, none lost, so the clock counts every reading.
    assert_eq!(refused, 2, "{st:?}");
    assert_eq!((st.filled_samples, st.lost_samples), (2, 0), "{st:?}");
    let dt = imu.dt_s();
    assert!(
        (ins.time_s() - raws.len() as f64 * dt).abs() < 1e-12,
        "{}",
        ins.time_s()
    );
}

#[test]
fn the_rate_register_follows_its_table() {
    // (rate Hz, the ODR_DIV written: BASE_RATE_HZ / rate − 1, or the refusal). 2 kHz base:
    // the rate must divide it and the divider must fit 8 bits.
    let table: [(u32, Result<u8, ImuError<ErrorKind>>); 12] = [
        (2000, Ok(0)),
        (1000, Ok(1)),
        (400, Ok(4)),
        (250, Ok(7)),
        (200, Ok(9)),
        (100, Ok(19)),
        (10, Ok(199)),
        (8, Ok(249)),
        (5, Err(ImuError::BadRate(5))),
        (300, Err(ImuError::BadRate(300))),
        (0, Err(ImuError::BadRate(0))),
        (4000, Err(ImuError::BadRate(4000))),
    ];
    for (rate, want) in table {
        let tx = match want {
            Ok(div) => init_transactions(div),
            // A divider that does not fit is found after WHO_AM_I; a rate that does not
            // divide, before any transaction.
            Err(_) if rate != 0 && rate <= regs::BASE_RATE_HZ && regs::BASE_RATE_HZ % rate == 0 => {
                init_transactions(0).into_iter().take(4).collect()
            }
            Err(_) => Vec::new(),
        };
        let mut spi = SpiMock::new(&tx);
        match (
            Imu::new(spi.clone()).init(ImuConfig { rate_hz: rate }),
            want,
        ) {
            (Ok(imu), Ok(_)) => assert_eq!(imu.dt_s(), 1.0 / f64::from(rate), "{rate} Hz"),
            (Err((e, _)), Err(w)) => assert_eq!(e, w, "{rate} Hz"),
            (got, w) => panic!(
                "{rate} Hz: got {:?}, want {w:?}",
                got.map(|_| ()).map_err(|e| e.0)
            ),
        }
        spi.done();
    }
}
