//! Bounded, deterministic "smoke fuzz" of the IMU log readers for CI: the body of the
//! cargo-fuzz target `imu_log` (fuzz/src/imu_log.rs) over valid logs in every format and
//! twenty thousand byte-level mutants of them. The long runs are
//! `cargo +nightly fuzz run imu_log` (fuzz/README.md).
#![allow(missing_docs, clippy::unwrap_used)]

#[path = "../../fuzz/src/imu_log.rs"]
mod imu_log;
#[path = "../../fuzz/src/mutate.rs"]
mod mutate;

use rins_core::sensors::{ImuSample, ImuStatus};
use rins_sim::log::bin::BinWriter;
use rins_sim::log::csv::CsvWriter;
use rins_sim::log::psins::{PsinsScales, PsinsWriter};
use rins_sim::log::{LogHeader, LogRecord, LogWriter};

fn seeds() -> Vec<Vec<u8>> {
    let mut h = LogHeader::fixed(100.0, 39.9461, 140.0, 0.0);
    h.table_axis_b = Some([0.0, 0.0, 1.0]);
    let records: Vec<LogRecord> = (0..6u32)
        .map(|k| LogRecord {
            t_s: 0.01 * f64::from(k + 1),
            sample: ImuSample {
                dtheta_rad: [1e-7, -2e-7 * f64::from(k), 3e-6],
                dvel_m_per_s: [1e-5, 0.0, 0.098],
                dt_s: 0.01,
                seq: k,
                status: ImuStatus::OK,
            },
            table_angle_rad: 0.01 * f64::from(k),
        })
        .collect();
    let mut out = Vec::new();
    let write = |w: &mut dyn LogWriter| {
        for r in &records {
            w.write_record(r).unwrap();
        }
        w.finish().unwrap();
    };
    let mut a = Vec::new();
    write(&mut CsvWriter::new(&mut a, &h).unwrap());
    out.push(a);
    let mut b = Vec::new();
    write(&mut BinWriter::new(&mut b, &h).unwrap());
    out.push(b);
    h.table_axis_b = None;
    for dither in [false, true] {
        let mut c = Vec::new();
        write(&mut PsinsWriter::new(&mut c, &h, PsinsScales::default(), dither).unwrap());
        out.push(c);
    }
    out
}

#[test]
fn the_readers_hold_their_invariants_on_mutants() {
    let seeds = seeds();
    for s in &seeds {
        assert_eq!(imu_log::check(s), 6, "a valid seed reads whole");
    }
    let mut accepted = 0;
    for m in mutate::mutants(&seeds, 20_000, 0x10C5) {
        accepted += imu_log::check(&m);
    }
    // The mutants are mostly still logs: most records survive one to four mutations.
    assert!(
        accepted > 20_000,
        "{accepted} records accepted over 20 000 mutants"
    );
}
