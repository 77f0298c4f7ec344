//! The record of the rins binary IMU log (docs/physics.md §12.3), shared by the host's log
//! reader and writer (`rins-sim`) and the firmware's log-fed simulated IMU on QEMU.
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic [`MAGIC`] |
//! | 4 | header length L, u32 little-endian |
//! | L | the header, TOML in UTF-8 |
//! | 78 each | records: t_s, dt_s, Δθ xyz, Δv xyz, table angle (f64 LE), seq (u32 LE), status (u16 LE) |

use rins_core::sensors::{ImuSample, ImuStatus};

/// The first eight bytes.
pub const MAGIC: &[u8; 8] = b"RINSLOG1";
/// Bytes before the header text: the magic and the header length.
pub const PREAMBLE_BYTES: usize = 12;
/// Bytes per record.
pub const RECORD_BYTES: usize = 78;

/// One record: the sample over `(t_s − dt_s, t_s]` and the encoder angle at its end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogRecord {
    /// Time at the end of the sample (s).
    pub t_s: f64,
    /// The sample (increments in s, its period, sequence number and status word).
    pub sample: ImuSample,
    /// Encoder angle θ at the end of the sample (rad); 0 for a fixed IMU.
    pub table_angle_rad: f64,
}

impl LogRecord {
    /// The record's nine floats in the log's column order: t, dt, Δθ x y z, Δv x y z, θ.
    pub fn floats(&self) -> [f64; 9] {
        let s = &self.sample;
        [
            self.t_s,
            s.dt_s,
            s.dtheta_rad[0],
            s.dtheta_rad[1],
            s.dtheta_rad[2],
            s.dvel_m_per_s[0],
            s.dvel_m_per_s[1],
            s.dvel_m_per_s[2],
            self.table_angle_rad,
        ]
    }
}

/// The header's length from the preamble, `None` when the magic is wrong.
pub fn header_len(preamble: &[u8; PREAMBLE_BYTES]) -> Option<u32> {
    let (magic, len) = preamble.split_at(8);
    if magic != MAGIC {
        return None;
    }
    let mut l = [0u8; 4];
    l.copy_from_slice(len);
    Some(u32::from_le_bytes(l))
}

fn f64_at(b: &[u8; RECORD_BYTES], i: usize) -> f64 {
    let mut a = [0u8; 8];
    if let Some(s) = b.get(8 * i..8 * i + 8) {
        a.copy_from_slice(s);
    }
    f64::from_le_bytes(a)
}

/// One record from its bytes.
pub fn decode(b: &[u8; RECORD_BYTES]) -> LogRecord {
    let [s0, s1, s2, s3, u0, u1] = [b[72], b[73], b[74], b[75], b[76], b[77]];
    LogRecord {
        t_s: f64_at(b, 0),
        sample: ImuSample {
            dt_s: f64_at(b, 1),
            dtheta_rad: [f64_at(b, 2), f64_at(b, 3), f64_at(b, 4)],
            dvel_m_per_s: [f64_at(b, 5), f64_at(b, 6), f64_at(b, 7)],
            seq: u32::from_le_bytes([s0, s1, s2, s3]),
            status: ImuStatus(u16::from_le_bytes([u0, u1])),
        },
        table_angle_rad: f64_at(b, 8),
    }
}

/// The bytes of one record.
pub fn encode(r: &LogRecord) -> [u8; RECORD_BYTES] {
    let s = &r.sample;
    let v = r.floats();
    let mut b = [0u8; RECORD_BYTES];
    for (chunk, x) in b.chunks_exact_mut(8).zip(v.iter()) {
        chunk.copy_from_slice(&x.to_le_bytes());
    }
    let (_, tail) = b.split_at_mut(72);
    let (seq, status) = tail.split_at_mut(4);
    seq.copy_from_slice(&s.seq.to_le_bytes());
    status.copy_from_slice(&s.status.0.to_le_bytes());
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_round_trips_bit_for_bit() {
        let r = LogRecord {
            t_s: 0.01,
            sample: ImuSample {
                dtheta_rad: [1e-7, -0.0, f64::MIN_POSITIVE],
                dvel_m_per_s: [-1e-5, 2e-5, 0.098],
                dt_s: 0.01,
                seq: 0xDEAD_BEEF,
                status: ImuStatus(0x8001),
            },
            table_angle_rad: 5.5,
        };
        let d = decode(&encode(&r));
        assert_eq!(d, r);
        assert_eq!(d.sample.dtheta_rad[1].to_bits(), (-0.0f64).to_bits());
        let mut p = [0u8; PREAMBLE_BYTES];
        p[..8].copy_from_slice(MAGIC);
        p[8..].copy_from_slice(&300u32.to_le_bytes());
        assert_eq!(header_len(&p), Some(300));
        p[0] = b'X';
        assert_eq!(header_len(&p), None);
    }
}
