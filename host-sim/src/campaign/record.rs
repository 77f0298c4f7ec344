//! One run's result on disk: `DIR/runs/NNNNNN.rec`, a fixed-size little-endian record of
//! [`RECORD_BYTES`] bytes, written under a temporary name and renamed (a killed run leaves
//! no record, only a `.tmp` that nothing reads).
//!
//! | bytes | field |
//! |---|---|
//! | 0–7 | magic `RINSMC01` |
//! | 8–15 | campaign fingerprint (u64) |
//! | 16–23 | run index (u64) |
//! | 24–31 | the run's noise seed (u64) |
//! | 32–55 | final δL (′), δλ (′), δp (m) (f64) |
//! | 56–79 | drawn drift x, y, z (°/h) |
//! | 80–103 | drawn bias x, y, z (µg) |
//! | 104–111 | wall time of the run (s): the only field that differs between reruns |

use std::path::{Path, PathBuf};

use super::draw::Draw;

/// Size of one record.
pub const RECORD_BYTES: usize = 112;
const MAGIC: &[u8; 8] = b"RINSMC01";

/// One run's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Record {
    /// The campaign it belongs to.
    pub fingerprint: u64,
    /// Run index i.
    pub index: u64,
    /// What the run drew.
    pub draw: Draw,
    /// Final δL (arcmin).
    pub dlat_arcmin: f64,
    /// Final δλ (arcmin).
    pub dlon_arcmin: f64,
    /// Final horizontal position error (m).
    pub dpos_m: f64,
    /// Wall time of the run (s), on one thread.
    pub wall_s: f64,
}

/// `DIR/runs/NNNNNN.rec`.
pub fn path(dir: &Path, index: u64) -> PathBuf {
    dir.join("runs").join(format!("{index:06}.rec"))
}

impl Record {
    /// The bytes on disk.
    pub fn encode(&self) -> [u8; RECORD_BYTES] {
        let d = &self.draw;
        let words: [u64; 13] = [
            self.fingerprint,
            self.index,
            d.noise_seed,
            self.dlat_arcmin.to_bits(),
            self.dlon_arcmin.to_bits(),
            self.dpos_m.to_bits(),
            d.drift_deg_per_h[0].to_bits(),
            d.drift_deg_per_h[1].to_bits(),
            d.drift_deg_per_h[2].to_bits(),
            d.bias_ug[0].to_bits(),
            d.bias_ug[1].to_bits(),
            d.bias_ug[2].to_bits(),
            self.wall_s.to_bits(),
        ];
        let mut out = [0u8; RECORD_BYTES];
        out[..8].copy_from_slice(MAGIC);
        for (chunk, w) in out[8..].chunks_exact_mut(8).zip(words) {
            chunk.copy_from_slice(&w.to_le_bytes());
        }
        out
    }

    /// Reads a record back; `None` when the bytes are not one (wrong size or magic).
    pub fn decode(bytes: &[u8]) -> Option<Self> {
        if bytes.len() != RECORD_BYTES || &bytes[..8] != MAGIC {
            return None;
        }
        let mut w = [0u64; 13];
        for (slot, chunk) in w.iter_mut().zip(bytes[8..].chunks_exact(8)) {
            *slot = u64::from_le_bytes(chunk.try_into().ok()?);
        }
        let f = |i: usize| f64::from_bits(w[i]);
        Some(Self {
            fingerprint: w[0],
            index: w[1],
            draw: Draw {
                drift_deg_per_h: [f(6), f(7), f(8)],
                bias_ug: [f(9), f(10), f(11)],
                noise_seed: w[2],
            },
            dlat_arcmin: f(3),
            dlon_arcmin: f(4),
            dpos_m: f(5),
            wall_s: f(12),
        })
    }
}
