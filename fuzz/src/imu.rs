//! Fuzz body of the IMU driver's burst-frame decoder (`rins_firmware::drivers::imu`:
//! `Imu::init` and `Imu::read_burst`, over an `SpiDevice` that answers with the fuzz bytes),
//! checked against a model of the frame written here from the register map.
//!
//! Input layout: `rate_hz` (u16, big-endian), the WHO_AM_I answer (1 byte), then records
//! of 1 control byte + one 30-byte burst frame (a short last frame is zero-padded). Control
//! bit 0: replace the frame's CRC with the right one (so the fuzzer gets past the CRC);
//! bit 1: the SPI transaction fails.
//!
//! Shared by the cargo-fuzz target `imu_frame` and the stable smoke test
//! `firmware/tests/fuzz_smoke.rs` (included there with `#[path]`).

use std::cell::RefCell;
use std::rc::Rc;

use embedded_hal::spi::{ErrorKind, ErrorType, Operation, SpiDevice};
use rins_core::sensors::{ImuSensor, ImuStatus};
use rins_firmware::drivers::imu::{encode_burst, regs, Imu, ImuConfig, ImuError, SEQ_WINDOW};

/// Bytes of one record: control byte and frame.
pub const RECORD_LEN: usize = 1 + regs::BURST_LEN;

/// The bus as the harness sets it before each call.
#[derive(Debug, Default)]
struct Bus {
    answer: Vec<u8>,
    fail: bool,
    written: Vec<Vec<u8>>,
}

/// An `SpiDevice` that answers every read with the bus's `answer` (zero-padded), fails when
/// told to, and logs the writes. Shared with the harness, which keeps the other handle.
#[derive(Debug, Default, Clone)]
struct Answer(Rc<RefCell<Bus>>);

impl ErrorType for Answer {
    type Error = ErrorKind;
}

impl SpiDevice for Answer {
    fn transaction(&mut self, ops: &mut [Operation<'_, u8>]) -> Result<(), ErrorKind> {
        let mut bus = self.0.borrow_mut();
        if bus.fail {
            return Err(ErrorKind::Other);
        }
        for op in ops {
            match op {
                Operation::Read(buf) => {
                    for (i, b) in buf.iter_mut().enumerate() {
                        *b = bus.answer.get(i).copied().unwrap_or(0);
                    }
                }
                Operation::Write(w) => bus.written.push(w.to_vec()),
                Operation::Transfer(r, w) => {
                    bus.written.push(w.to_vec());
                    r.fill(0);
                }
                Operation::TransferInPlace(b) => {
                    bus.written.push(b.to_vec());
                    b.fill(0);
                }
                Operation::DelayNs(_) => {}
            }
        }
        Ok(())
    }
}

/// What the driver returned for each record, for the smoke test's statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Samples decoded.
    pub ok: usize,
    /// CRC errors.
    pub crc: usize,
    /// Device faults.
    pub fault: usize,
    /// Bus errors.
    pub bus: usize,
    /// Whether init accepted the rate and the device.
    pub init_ok: bool,
}

fn be16(b: &[u8], at: usize) -> u16 {
    u16::from_be_bytes([b[at], b[at + 1]])
}

fn be_i32x3(b: &[u8], at: usize) -> [i32; 3] {
    [0, 1, 2].map(|k| {
        let i = at + 4 * k;
        i32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]])
    })
}

/// Runs the driver over `data`; panics where it disagrees with the model.
pub fn check(data: &[u8]) -> Counts {
    let mut counts = Counts::default();
    let (Some(head), Some(rest)) = (data.get(..3), data.get(3..)) else {
        return counts;
    };
    let rate = u32::from(be16(head, 0));
    let spi = Answer::default();
    let bus = spi.0.clone();
    bus.borrow_mut().answer = vec![head[2]];
    // init: the rate must divide the base rate (checked first), the part must answer
    // WHO_AM_I, and the divider must fit its 8 bits (so 1, 2, 4 and 5 Hz are refused,
    // after the WHO_AM_I read, although `ImuConfig` documents 1 … 2000).
    let divides = (1..=regs::BASE_RATE_HZ).contains(&rate) && regs::BASE_RATE_HZ % rate == 0;
    let div = divides
        .then(|| u8::try_from(regs::BASE_RATE_HZ / rate - 1).ok())
        .flatten();
    let (mut imu, dt) = match Imu::new(spi).init(ImuConfig { rate_hz: rate }) {
        Ok(imu) => {
            let d = match div {
                Some(d) if head[2] == regs::WHO_AM_I_VALUE => d,
                _ => panic!("init accepted {rate} Hz with WHO_AM_I {:#04x}", head[2]),
            };
            counts.init_ok = true;
            let want = [
                vec![regs::READ | regs::WHO_AM_I],
                vec![regs::ODR_DIV, d],
                vec![regs::CTRL, regs::CTRL_DRDY_EN],
            ];
            assert_eq!(bus.borrow().written, want);
            (imu, 1.0 / f64::from(rate))
        }
        Err((e, uninit)) => {
            let want = if !divides {
                ImuError::BadRate(rate)
            } else if head[2] != regs::WHO_AM_I_VALUE {
                ImuError::WrongDevice(head[2])
            } else {
                ImuError::BadRate(rate)
            };
            assert_eq!(e, want);
            // The refused driver comes back uninitialised (it cannot read: typestate).
            // Initialised again at 200 Hz with a part that answers, it decodes the rest.
            bus.borrow_mut().answer = vec![regs::WHO_AM_I_VALUE];
            match uninit.init(ImuConfig { rate_hz: 200 }) {
                Ok(imu) => (imu, 1.0 / 200.0),
                Err((e, _)) => panic!("the retry at 200 Hz was refused: {e:?}"),
            }
        }
    };
    assert_eq!(imu.dt_s(), dt);
    // The model of the 32-bit sample counter: the first valid frame's raw value, then +
    // the wrapping 16-bit step per valid frame (faulty ones included) while the step is
    // 0 … SEQ_WINDOW; a reading off that window goes out 2³⁰ behind the stream and is adopted
    // only if the next reading follows it (a restarted part counter).
    let mut last: Option<(u16, u32)> = None;
    let mut stray: Option<(u16, u32)> = None;
    for rec in rest.chunks(RECORD_LEN) {
        let ctl = rec[0];
        let mut frame = [0u8; regs::BURST_LEN];
        for (d, s) in frame.iter_mut().zip(&rec[1..]) {
            *d = *s;
        }
        let (seq_raw, status) = (
            be16(&frame, regs::burst::SEQ),
            be16(&frame, regs::burst::STATUS),
        );
        let (dt_lsb, dv_lsb) = (
            be_i32x3(&frame, regs::burst::DTHETA),
            be_i32x3(&frame, regs::burst::DVEL),
        );
        let canonical = encode_burst(seq_raw, status, dt_lsb, dv_lsb);
        assert_eq!(
            canonical[..regs::burst::CRC],
            frame[..regs::burst::CRC],
            "layout"
        );
        if ctl & 1 != 0 {
            frame[regs::burst::CRC..].copy_from_slice(&canonical[regs::burst::CRC..]);
        }
        {
            let mut b = bus.borrow_mut();
            b.answer = frame.to_vec();
            b.fail = ctl & 2 != 0;
            b.written.clear();
        }
        let r = imu.read_sample();
        if ctl & 2 == 0 {
            assert_eq!(bus.borrow().written, [vec![regs::READ | regs::BURST]]);
        }
        let received = be16(&frame, regs::burst::CRC);
        let computed = be16(&canonical, regs::burst::CRC);
        if ctl & 2 != 0 {
            assert_eq!(r, Err(ImuError::Spi(ErrorKind::Other)));
            counts.bus += 1;
            continue;
        }
        if received != computed {
            assert_eq!(r, Err(ImuError::Crc { received, computed }));
            counts.crc += 1;
            continue;
        }
        let seq = match last {
            None => {
                last = Some((seq_raw, u32::from(seq_raw)));
                u32::from(seq_raw)
            }
            Some((raw, s)) => {
                let step = seq_raw.wrapping_sub(raw);
                if step <= SEQ_WINDOW {
                    let n = s.wrapping_add(u32::from(step));
                    (last, stray) = (Some((seq_raw, n)), None);
                    n
                } else if let Some((_, sn)) = stray.filter(|(sr, _)| seq_raw == sr.wrapping_add(1))
                {
                    let n = sn.wrapping_add(1);
                    (last, stray) = (Some((seq_raw, n)), None);
                    n
                } else {
                    let n = s.wrapping_sub(1 << 30).wrapping_add(u32::from(seq_raw));
                    stray = Some((seq_raw, n));
                    n
                }
            }
        };
        if status & regs::status::FAULT_MASK != 0 {
            assert_eq!(r, Err(ImuError::DeviceFault(ImuStatus(status))));
            counts.fault += 1;
            continue;
        }
        let s = r.expect("a valid frame without fault bits decodes");
        assert_eq!(s.seq, seq);
        assert_eq!(s.status, ImuStatus(status));
        assert_eq!(s.dt_s, dt);
        for k in 0..3 {
            assert_eq!(s.dtheta_rad[k], f64::from(dt_lsb[k]) * regs::DTHETA_LSB_RAD);
            assert_eq!(
                s.dvel_m_per_s[k],
                f64::from(dv_lsb[k]) * regs::DVEL_LSB_M_PER_S
            );
            assert!(s.dtheta_rad[k].abs() <= 0.25 && s.dvel_m_per_s[k].abs() <= 16.0);
        }
        counts.ok += 1;
    }
    counts
}
