//! One run's result on disk: `DIR/runs/NNNNNN.rec`, a little-endian record of
//! [`RECORD_BYTES`] bytes and the run's error rows, [`ROW_BYTES`] each (the same count for every
//! run of a campaign: one per statistics interval), written under a temporary name and
//! renamed (a killed run leaves no record, only a `.tmp` that nothing reads).
//!
//! | bytes | field |
//! |---|---|
//! | 0–7 | magic `RINSMC03` |
//! | 8–15 | campaign fingerprint (u64) |
//! | 16–23 | run index (u64) |
//! | 24–31 | the run's noise seed (u64) |
//! | 32–55 | final δL (′), δλ (′), δp (m) (f64) |
//! | 56–79 | drawn drift x, y, z (°/h) |
//! | 80–103 | drawn bias x, y, z (µg) |
//! | 104–111 | wall time of the run (s): the only field that differs between reruns |
//! | 112–119 | number of rows n (u64) |
//! | 120–263 | drawn gyro scale factors (ppm, 3), misalignments (″, 6), accelerometer scale factors (3), misalignments (6) (f64) |
//! | 264–287 | drawn installation error about x, y, z (″) (f64) |
//! | 288 + 80k … | row k: t (s), δL (′), δλ (′), δp (m), δv E, N, U (m/s), δpitch, δroll, δyaw (″) (f64) |

use std::path::{Path, PathBuf};

use super::draw::Draw;

/// Size of a record before its rows.
pub const RECORD_BYTES: usize = 288;
/// Size of one row.
pub const ROW_BYTES: usize = 8 * ROW_FIELDS;
/// Fields of a row: time and the nine errors of `errors.csv`.
pub const ROW_FIELDS: usize = 10;
/// Most rows a record may hold (100 000: 1.2 days at 1 s, 69 days at 60 s).
pub const MAX_ROWS: usize = 100_000;
const MAGIC: &[u8; 8] = b"RINSMC03";

/// One row: t (s), δL (′), δλ (′), δp (m), δv E, N, U (m/s), δpitch, δroll, δyaw (″).
pub type ErrorRow = [f64; ROW_FIELDS];

/// One run's result.
#[derive(Clone, Debug, PartialEq)]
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
    /// The errors every statistics interval (the first at t = 0, the last at the end).
    pub rows: Vec<ErrorRow>,
}

/// `DIR/runs/NNNNNN.rec`.
pub fn path(dir: &Path, index: u64) -> PathBuf {
    dir.join("runs").join(format!("{index:06}.rec"))
}

impl Record {
    /// The bytes on disk.
    pub fn encode(&self) -> Vec<u8> {
        let d = &self.draw;
        let words: [u64; 14] = [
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
            self.rows.len() as u64,
        ];
        let mut out = Vec::with_capacity(RECORD_BYTES + ROW_BYTES * self.rows.len());
        out.extend_from_slice(MAGIC);
        for w in words {
            out.extend_from_slice(&w.to_le_bytes());
        }
        let matrices = d
            .gyro_scale_factor_ppm
            .iter()
            .chain(&d.gyro_misalignment_arcsec)
            .chain(&d.accel_scale_factor_ppm)
            .chain(&d.accel_misalignment_arcsec)
            .chain(&d.installation_arcsec);
        for x in matrices {
            out.extend_from_slice(&x.to_bits().to_le_bytes());
        }
        for x in self.rows.iter().flatten() {
            out.extend_from_slice(&x.to_bits().to_le_bytes());
        }
        out
    }

    /// Reads a record back; `None` when the bytes are not one (wrong magic, or a length
    /// that is not its row count's).
    pub fn decode(bytes: &[u8]) -> Option<Self> {
        if bytes.len() < RECORD_BYTES || &bytes[..8] != MAGIC {
            return None;
        }
        let word = |i: usize| -> Option<u64> {
            let b = bytes.get(8 + 8 * i..16 + 8 * i)?;
            Some(u64::from_le_bytes(b.try_into().ok()?))
        };
        let mut w = [0u64; 14];
        for (i, slot) in w.iter_mut().enumerate() {
            *slot = word(i)?;
        }
        let n = usize::try_from(w[13]).ok().filter(|n| *n <= MAX_ROWS)?;
        if bytes.len() != RECORD_BYTES + ROW_BYTES * n {
            return None;
        }
        let rows = bytes[RECORD_BYTES..]
            .chunks_exact(ROW_BYTES)
            .map(|row| {
                let mut r = [0.0; ROW_FIELDS];
                for (x, b) in r.iter_mut().zip(row.chunks_exact(8)) {
                    *x = f64::from_bits(u64::from_le_bytes(b.try_into().unwrap_or([0; 8])));
                }
                r
            })
            .collect();
        let f = |i: usize| f64::from_bits(w[i]);
        // The matrices' 18 words and the installation's 3 follow the 14 of the header.
        let m = |i: usize| word(14 + i).map_or(f64::NAN, f64::from_bits);
        Some(Self {
            fingerprint: w[0],
            index: w[1],
            draw: Draw {
                drift_deg_per_h: [f(6), f(7), f(8)],
                bias_ug: [f(9), f(10), f(11)],
                noise_seed: w[2],
                gyro_scale_factor_ppm: core::array::from_fn(m),
                gyro_misalignment_arcsec: core::array::from_fn(|k| m(3 + k)),
                accel_scale_factor_ppm: core::array::from_fn(|k| m(9 + k)),
                accel_misalignment_arcsec: core::array::from_fn(|k| m(12 + k)),
                installation_arcsec: core::array::from_fn(|k| m(18 + k)),
            },
            dlat_arcmin: f(3),
            dlon_arcmin: f(4),
            dpos_m: f(5),
            wall_s: f(12),
            rows,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_reads_back_as_written_and_a_cut_one_is_refused() {
        let r = Record {
            fingerprint: 0x0123_4567_89ab_cdef,
            index: 42,
            draw: Draw {
                drift_deg_per_h: [0.1, -0.2, 0.3],
                bias_ug: [4.0, 5.0, -6.0],
                noise_seed: 7,
                gyro_scale_factor_ppm: [1.0, 2.0, 3.0],
                gyro_misalignment_arcsec: [4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
                accel_scale_factor_ppm: [10.0, 11.0, 12.0],
                accel_misalignment_arcsec: [13.0, 14.0, 15.0, 16.0, 17.0, 18.0],
                installation_arcsec: [19.0, 20.0, 21.0],
            },
            dlat_arcmin: 1.5,
            dlon_arcmin: -2.5,
            dpos_m: 3.5,
            wall_s: 0.25,
            rows: (0..3)
                .map(|k| core::array::from_fn(|i| (k * 10 + i) as f64 + 0.5))
                .collect(),
        };
        let bytes = r.encode();
        assert_eq!(bytes.len(), RECORD_BYTES + 3 * ROW_BYTES);
        assert_eq!(Record::decode(&bytes), Some(r.clone()));
        assert_eq!(Record::decode(&bytes[..bytes.len() - 1]), None);
        let mut more = bytes.clone();
        more.extend_from_slice(&[0; ROW_BYTES]);
        assert_eq!(Record::decode(&more), None);
        let mut old = bytes;
        old[7] = b'1';
        assert_eq!(Record::decode(&old), None);
    }
}
