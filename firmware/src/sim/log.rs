//! A recorded IMU log as the simulated plant (docs/physics.md §12): the QEMU board's IMU
//! and encoder answer with a rins binary log's samples instead of the closed-form truth,
//! through the same SPI frames, so the real drivers, the tasks and the navigator run on
//! recorded data (host-in-the-loop with recorded data).
//!
//! Plant sample k is the log's record k: its increments go into the IMU frame (quantised to
//! the part's LSBs with the remainder carried, as for the closed form), a record with any
//! status bit set is sent with the part's gyro-fault status, and its encoder angle is what
//! the encoder reads until the next sample. The log's sequence numbers and periods are not
//! used: the plant's clock is the board's. The bytes come from a [`LogBytes`]: semihosting
//! file reads on the target, memory on the host (the reference run).

use core::sync::atomic::{AtomicU32, Ordering};

use rins_core::Vec3;
use rins_telemetry::imu_log::{decode, header_len, PREAMBLE_BYTES, RECORD_BYTES};

/// Positioned reads of the log's bytes.
pub trait LogBytes {
    /// Fills `buf` from byte `offset`; false when it cannot (past the end, an I/O error).
    fn read_at(&mut self, offset: u64, buf: &mut [u8]) -> bool;
}

/// Where a log's bytes are: in memory (the host reference run), or a host file read by
/// semihosting (the QEMU target).
#[derive(Debug)]
pub enum LogFile {
    /// All of it in memory.
    Memory(&'static [u8]),
    /// A semihosting file.
    #[cfg(all(target_os = "none", feature = "qemu"))]
    Host(crate::board::semihost::HostFile),
}

impl LogBytes for LogFile {
    fn read_at(&mut self, offset: u64, buf: &mut [u8]) -> bool {
        match self {
            Self::Memory(m) => m.read_at(offset, buf),
            #[cfg(all(target_os = "none", feature = "qemu"))]
            Self::Host(f) => f.read_at(offset, buf),
        }
    }
}

impl LogBytes for &'static [u8] {
    fn read_at(&mut self, offset: u64, buf: &mut [u8]) -> bool {
        let start = usize::try_from(offset).unwrap_or(usize::MAX);
        match self.get(start..start.saturating_add(buf.len())) {
            Some(s) if s.len() == buf.len() => {
                buf.copy_from_slice(s);
                true
            }
            _ => false,
        }
    }
}

/// Why a log was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum LogFeedError {
    /// Not a rins binary log (magic), or too short for its header.
    NotALog,
    /// Its header does not state the board's IMU rate (`imu_rate_hz = …`).
    WrongRate,
}

/// The encoder angle of the last sample served, read by the encoder: an f64 in two 32-bit
/// words (the Cortex-M7 has no 64-bit atomics) behind a sequence count, so a reader that
/// the writer preempts sees the old angle or the new one, never half of each. One writer
/// (the IMU task, the highest priority that touches it).
#[derive(Debug, Default)]
pub struct LogAngle {
    seq: AtomicU32,
    lo: AtomicU32,
    hi: AtomicU32,
}

impl LogAngle {
    /// Zero.
    pub const fn new() -> Self {
        Self {
            seq: AtomicU32::new(0),
            lo: AtomicU32::new(0),
            hi: AtomicU32::new(0),
        }
    }

    /// The angle (rad).
    pub fn get(&self) -> f64 {
        loop {
            let s0 = self.seq.load(Ordering::Acquire);
            let (lo, hi) = (
                self.lo.load(Ordering::Acquire),
                self.hi.load(Ordering::Acquire),
            );
            if s0 % 2 == 0 && self.seq.load(Ordering::Acquire) == s0 {
                return f64::from_bits(u64::from(lo) | (u64::from(hi) << 32));
            }
        }
    }

    fn set(&self, a: f64) {
        let bits = a.to_bits();
        let s = self.seq.load(Ordering::Relaxed);
        self.seq.store(s.wrapping_add(1), Ordering::Release);
        self.lo.store(bits as u32, Ordering::Release);
        self.hi.store((bits >> 32) as u32, Ordering::Release);
        self.seq.store(s.wrapping_add(2), Ordering::Release);
    }
}

/// The log as a source of plant samples.
#[derive(Debug)]
pub struct LogFeed<B> {
    bytes: B,
    data_offset: u64,
    angle: &'static LogAngle,
}

/// Whether the header text states `imu_rate_hz = RATE` (as `rins-sim export` writes it).
fn states_rate(header: &[u8], rate_hz: u32) -> bool {
    let mut line_start = 0;
    for (i, &b) in header.iter().enumerate() {
        if b == b'\n' {
            if line_is_rate(header.get(line_start..i).unwrap_or(&[]), rate_hz) {
                return true;
            }
            line_start = i + 1;
        }
    }
    line_is_rate(header.get(line_start..).unwrap_or(&[]), rate_hz)
}

fn line_is_rate(line: &[u8], rate_hz: u32) -> bool {
    let Some(rest) = line.strip_prefix(b"imu_rate_hz = ") else {
        return false;
    };
    // `200.0` (or `200`): the integer part, then an optional `.0…`.
    let mut v: u64 = 0;
    let mut digits = 0;
    let mut it = rest.iter();
    for &c in it.by_ref() {
        match c {
            b'0'..=b'9' if digits < 10 => {
                v = v * 10 + u64::from(c - b'0');
                digits += 1;
            }
            b'.' => break,
            _ => return false,
        }
    }
    digits > 0 && it.all(|&c| c == b'0' || c == b'\r') && v == u64::from(rate_hz)
}

impl<B: LogBytes> LogFeed<B> {
    /// Opens the log: its magic, header length and stated rate (`rate_hz`, the board's).
    /// The header may be long (TOML); only a bounded prefix of it is scanned for the rate.
    pub fn open(
        mut bytes: B,
        rate_hz: u32,
        angle: &'static LogAngle,
    ) -> Result<Self, LogFeedError> {
        let mut pre = [0u8; PREAMBLE_BYTES];
        if !bytes.read_at(0, &mut pre) {
            return Err(LogFeedError::NotALog);
        }
        let len = header_len(&pre).ok_or(LogFeedError::NotALog)?;
        let mut head = [0u8; 512];
        let n = (len as usize).min(head.len());
        let scan = head.get_mut(..n).ok_or(LogFeedError::NotALog)?;
        if !bytes.read_at(PREAMBLE_BYTES as u64, scan) {
            return Err(LogFeedError::NotALog);
        }
        if !states_rate(scan, rate_hz) {
            return Err(LogFeedError::WrongRate);
        }
        Ok(Self {
            bytes,
            data_offset: PREAMBLE_BYTES as u64 + u64::from(len),
            angle,
        })
    }

    /// Plant sample `k` (from 0): Δθ, Δv and whether the record is flagged; its angle is
    /// kept for the encoder. `None` past the end of the log.
    pub fn sample(&mut self, k: u32) -> Option<(Vec3, Vec3, bool)> {
        let mut b = [0u8; RECORD_BYTES];
        let at = self.data_offset + u64::from(k) * RECORD_BYTES as u64;
        if !self.bytes.read_at(at, &mut b) {
            return None;
        }
        let r = decode(&b);
        self.angle.set(r.table_angle_rad);
        let s = r.sample;
        Some((
            Vec3::from(s.dtheta_rad),
            Vec3::from(s.dvel_m_per_s),
            !s.status.is_ok(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rate_line_is_read_exactly() {
        assert!(states_rate(
            b"format = \"x\"\nimu_rate_hz = 200.0\nt0_s = 0.0\n",
            200
        ));
        assert!(states_rate(b"imu_rate_hz = 200", 200));
        assert!(!states_rate(b"imu_rate_hz = 2000.0\n", 200));
        assert!(!states_rate(b"imu_rate_hz = 200.5\n", 200));
        assert!(!states_rate(b"# imu_rate_hz = 200.0\n", 200));
        assert!(!states_rate(b"imu_rate_hz = \n", 200));
    }

    #[test]
    fn the_angle_reads_back_whole() {
        static A: LogAngle = LogAngle::new();
        for x in [0.0, -1.5, 6.25, f64::MIN_POSITIVE] {
            A.set(x);
            assert_eq!(A.get().to_bits(), x.to_bits());
        }
    }
}
