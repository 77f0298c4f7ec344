//! The navigation IMU on an `SpiDevice`: burst reads of Δθ/Δv with a status word and a CRC.

pub mod regs;

use core::marker::PhantomData;
use embedded_hal::spi::{ErrorType as SpiErrorType, Operation, SpiDevice};
use rins_core::sensors::{ImuSample, ImuSensor, ImuStatus};

use super::CRC16;

/// Output rate and its check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuConfig {
    /// Output data rate (Hz): a divisor of [`regs::BASE_RATE_HZ`], 1 … 2000.
    pub rate_hz: u32,
}

impl Default for ImuConfig {
    fn default() -> Self {
        Self { rate_hz: 200 }
    }
}

/// What went wrong with the IMU. Each failure has its own variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum ImuError<E> {
    /// The SPI transaction failed.
    Spi(E),
    /// The frame's CRC does not match its bytes.
    Crc {
        /// CRC in the frame.
        received: u16,
        /// CRC computed over the frame.
        computed: u16,
    },
    /// The status word reports a fault (bits of [`regs::status`]); the sample is dropped.
    DeviceFault(ImuStatus),
    /// WHO_AM_I is not the RN-IMU's.
    WrongDevice(u8),
    /// The configured rate is not a divisor of the base rate.
    BadRate(u32),
}

/// Forward steps of the part's counter taken as samples missed (the driver reads at every
/// data-ready, so a longer silence is a stalled task or a dead part, not a gap to navigate
/// through): 256 samples, 1.28 s at 200 Hz.
pub const SEQ_WINDOW: u16 = 256;

/// Extends the part's 16-bit sample counter to the loop's 32-bit one.
///
/// A step of 0 … [`SEQ_WINDOW`] extends the count (0 repeats the number: the loop refuses a
/// repeat). Any other step is a stray value or a restarted counter; it is passed on as a
/// number 2³⁰ *behind* the stream, which the loop refuses and keeps as a candidate. If the
/// next reading follows it, the part really restarted: the count goes on from that number,
/// and the loop, seeing the candidate confirmed behind it, rejoins as after a reset, with
/// no time lost (`rins_core::ins::guard::SequenceTracker`). A lone stray value changes
/// nothing. Without this a reset looked like a silent forward gap of up to 65 535 samples.
#[derive(Clone, Copy, Debug, Default)]
struct SeqExtender {
    /// The last reading in the stream: (raw, extended).
    last: Option<(u16, u32)>,
    /// A reading off the window, and the number passed on for it.
    stray: Option<(u16, u32)>,
    /// After a warm restart: the next reading may be any step ahead (the samples the part
    /// produced while the controller rebooted and the checkpoint's age), once.
    resumed: bool,
}

impl SeqExtender {
    fn extend(&mut self, raw: u16) -> u32 {
        let Some((r, s)) = self.last else {
            self.last = Some((raw, u32::from(raw)));
            return u32::from(raw);
        };
        let step = raw.wrapping_sub(r);
        if core::mem::take(&mut self.resumed) && step != 0 {
            let seq = s.wrapping_add(u32::from(step));
            self.last = Some((raw, seq));
            return seq;
        }
        if step <= SEQ_WINDOW {
            let seq = s.wrapping_add(u32::from(step));
            self.last = Some((raw, seq));
            self.stray = None;
            return seq;
        }
        if let Some((sr, sseq)) = self.stray {
            if raw == sr.wrapping_add(1) {
                let seq = sseq.wrapping_add(1);
                self.last = Some((raw, seq));
                self.stray = None;
                return seq;
            }
        }
        let seq = s.wrapping_sub(1 << 30).wrapping_add(u32::from(raw));
        self.stray = Some((raw, seq));
        seq
    }
}

/// The driver's state before [`Imu::init`]: only `init` and `release` exist.
#[derive(Debug)]
pub struct Uninit;
/// The driver's state after a successful [`Imu::init`]: the part is checked and configured,
/// and samples can be read.
#[derive(Debug)]
pub struct Ready;

/// What [`Imu::init`] gives: the ready driver, or the error and the driver back, still
/// uninitialised.
pub type InitResult<SPI> =
    Result<Imu<SPI, Ready>, (ImuError<<SPI as SpiErrorType>::Error>, Imu<SPI, Uninit>)>;

/// The RN-IMU driver, in its typestate: `Imu<SPI, Uninit>` from [`Imu::new`], and
/// `Imu<SPI>` (= `Imu<SPI, Ready>`) from [`Imu::init`], the only way to one that reads. The
/// configuration is given once, to `init`.
#[derive(Debug)]
pub struct Imu<SPI, STATE = Ready> {
    spi: SPI,
    dt_s: f64,
    seq: SeqExtender,
    _state: PhantomData<STATE>,
}

fn be_u16(b: &[u8; regs::BURST_LEN], at: usize) -> u16 {
    let hi = b.get(at).copied().unwrap_or(0);
    let lo = b.get(at + 1).copied().unwrap_or(0);
    u16::from_be_bytes([hi, lo])
}

fn be_i32x3(b: &[u8; regs::BURST_LEN], at: usize, lsb: f64) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (k, v) in out.iter_mut().enumerate() {
        let mut w = [0u8; 4];
        if let Some(src) = b.get(at + 4 * k..at + 4 * k + 4) {
            w.copy_from_slice(src);
        }
        *v = f64::from(i32::from_be_bytes(w)) * lsb;
    }
    out
}

impl<SPI: SpiDevice> Imu<SPI, Uninit> {
    /// Takes the bus; [`Imu::init`] makes it a driver that reads.
    pub fn new(spi: SPI) -> Self {
        Self {
            spi,
            dt_s: 0.0,
            seq: SeqExtender::default(),
            _state: PhantomData,
        }
    }

    /// Checks WHO_AM_I, sets the output rate and enables the data-ready line: the ready
    /// driver, or the error with the uninitialised driver back (to retry or release).
    #[allow(clippy::result_large_err)]
    pub fn init(mut self, cfg: ImuConfig) -> InitResult<SPI> {
        match self.configure(cfg) {
            Ok(dt_s) => Ok(Imu {
                spi: self.spi,
                dt_s,
                seq: self.seq,
                _state: PhantomData,
            }),
            Err(e) => Err((e, self)),
        }
    }

    /// Hands the bus back.
    pub fn release(self) -> SPI {
        self.spi
    }

    /// The set-up transactions; the sample period (s) on success.
    fn configure(&mut self, cfg: ImuConfig) -> Result<f64, ImuError<SPI::Error>> {
        let r = cfg.rate_hz;
        if r == 0 || r > regs::BASE_RATE_HZ || regs::BASE_RATE_HZ % r != 0 {
            return Err(ImuError::BadRate(r));
        }
        let mut id = [0u8];
        self.spi
            .transaction(&mut [
                Operation::Write(&[regs::READ | regs::WHO_AM_I]),
                Operation::Read(&mut id),
            ])
            .map_err(ImuError::Spi)?;
        if id[0] != regs::WHO_AM_I_VALUE {
            return Err(ImuError::WrongDevice(id[0]));
        }
        let div = u8::try_from(regs::BASE_RATE_HZ / r - 1).map_err(|_| ImuError::BadRate(r))?;
        self.spi
            .write(&[regs::ODR_DIV, div])
            .map_err(ImuError::Spi)?;
        self.spi
            .write(&[regs::CTRL, regs::CTRL_DRDY_EN])
            .map_err(ImuError::Spi)?;
        Ok(1.0 / f64::from(r))
    }
}

impl<SPI: SpiDevice> Imu<SPI, Ready> {
    /// One burst read: the sample, or the reason it is unusable.
    pub fn read_burst(&mut self) -> Result<ImuSample, ImuError<SPI::Error>> {
        let mut b = [0u8; regs::BURST_LEN];
        self.spi
            .transaction(&mut [
                Operation::Write(&[regs::READ | regs::BURST]),
                Operation::Read(&mut b),
            ])
            .map_err(ImuError::Spi)?;
        let (body, _) = b.split_at(regs::burst::CRC);
        let computed = CRC16.checksum(body);
        let received = be_u16(&b, regs::burst::CRC);
        if received != computed {
            return Err(ImuError::Crc { received, computed });
        }
        // A valid frame advances the counter even when faulty, so the loop sees the gap.
        let seq = self.seq.extend(be_u16(&b, regs::burst::SEQ));
        let status = be_u16(&b, regs::burst::STATUS);
        if status & regs::status::FAULT_MASK != 0 {
            return Err(ImuError::DeviceFault(ImuStatus(status)));
        }
        Ok(ImuSample {
            dtheta_rad: be_i32x3(&b, regs::burst::DTHETA, regs::DTHETA_LSB_RAD),
            dvel_m_per_s: be_i32x3(&b, regs::burst::DVEL, regs::DVEL_LSB_M_PER_S),
            dt_s: self.dt_s,
            seq,
            status: ImuStatus(status),
        })
    }

    /// Continues the extended counter from `last_seq` (a warm restart: the part kept
    /// counting while the controller rebooted). The next reading is taken as up to 65 535
    /// samples ahead of it, once; the loop puts that gap on its clock.
    pub fn resume_sequence(&mut self, last_seq: u32) {
        self.seq = SeqExtender {
            last: Some((last_seq as u16, last_seq)),
            stray: None,
            resumed: true,
        };
    }

    /// Sample period (s).
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The bus device (the simulated part's state, for the QEMU plant's record).
    pub fn device(&self) -> &SPI {
        &self.spi
    }

    /// Hands the bus back.
    pub fn release(self) -> SPI {
        self.spi
    }
}

impl<SPI: SpiDevice> ImuSensor for Imu<SPI> {
    type Error = ImuError<SPI::Error>;

    fn read_sample(&mut self) -> Result<ImuSample, Self::Error> {
        self.read_burst()
    }
}

/// Builds a burst frame (the part's side): used by the simulated IMU and the tests.
pub fn encode_burst(
    seq: u16,
    status: u16,
    dtheta_lsb: [i32; 3],
    dvel_lsb: [i32; 3],
) -> [u8; regs::BURST_LEN] {
    let mut b = [0u8; regs::BURST_LEN];
    let mut put = |at: usize, bytes: &[u8]| {
        if let Some(dst) = b.get_mut(at..at + bytes.len()) {
            dst.copy_from_slice(bytes);
        }
    };
    put(regs::burst::SEQ, &seq.to_be_bytes());
    put(regs::burst::STATUS, &status.to_be_bytes());
    for k in 0..3 {
        let (t, v) = (
            dtheta_lsb.get(k).copied().unwrap_or(0),
            dvel_lsb.get(k).copied().unwrap_or(0),
        );
        put(regs::burst::DTHETA + 4 * k, &t.to_be_bytes());
        put(regs::burst::DVEL + 4 * k, &v.to_be_bytes());
    }
    let crc = {
        let (body, _) = b.split_at(regs::burst::CRC);
        CRC16.checksum(body)
    };
    if let Some(dst) = b.get_mut(regs::burst::CRC..) {
        dst.copy_from_slice(&crc.to_be_bytes());
    }
    b
}
