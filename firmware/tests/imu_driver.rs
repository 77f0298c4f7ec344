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

const DT: [i32; 3] = [1 << 20, -3, 123_456];
const DV: [i32; 3] = [-(1 << 24), 7, 365_000_000];

#[test]
fn init_sets_the_rate_and_a_burst_decodes_exactly() {
    let mut tx = init_transactions(9);
    tx.extend(burst(encode_burst(41, 0, DT, DV)));
    let mut spi = SpiMock::new(&tx);
    let mut imu = Imu::new(spi.clone(), ImuConfig::default());
    imu.init(ImuConfig { rate_hz: 200 }).unwrap();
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
    let mut imu = Imu::new(spi.clone(), ImuConfig::default());
    assert_eq!(
        imu.init(ImuConfig { rate_hz: 300 }),
        Err(ImuError::BadRate(300))
    );
    assert_eq!(
        imu.init(ImuConfig { rate_hz: 1000 }),
        Err(ImuError::WrongDevice(0x3C))
    );
    spi.done();
}

#[test]
fn crc_error_then_the_next_sample_is_read_and_shows_the_gap() {
    let mut bad = encode_burst(1, 0, DT, DV);
    bad[regs::burst::DTHETA + 2] ^= 0x01;
    let mut tx = burst(encode_burst(0, 0, DT, DV));
    tx.extend(burst(bad));
    tx.extend(burst(encode_burst(2, 0, DT, DV)));
    let mut spi = SpiMock::new(&tx);
    let mut imu = Imu::new(spi.clone(), ImuConfig::default());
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
    let mut spi = SpiMock::new(&tx);
    let mut imu = Imu::new(spi.clone(), ImuConfig::default());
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
    let mut spi = SpiMock::new(&tx);
    let mut imu = Imu::new(Flaky::new(spi.clone(), &[0]), ImuConfig::default());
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
    let mut spi = SpiMock::new(&tx);
    let mut imu = Imu::new(spi.clone(), ImuConfig::default());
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
    let mut spi = SpiMock::new(&tx);
    let mut imu = Imu::new(spi.clone(), ImuConfig::default());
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
