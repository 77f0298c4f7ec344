//! Fuzz body of the IMU log readers (`rins_sim::log::open_reader`: rins text, rins binary,
//! PSINS text, recognised by the first bytes) over arbitrary bytes.
//!
//! Shared by the cargo-fuzz target `imu_log` and the stable smoke test
//! `host-sim/tests/fuzz_smoke_log.rs` (included there with `#[path]`).

use std::io::Cursor;

use rins_sim::log::{open_reader, LogError, Place};

fn place_ok(e: &LogError, data: &[u8]) {
    match e.at {
        Place::Line(n) => {
            let lines = data.iter().filter(|&&b| b == b'\n').count() as u64 + 2;
            assert!((1..=lines).contains(&n), "line {n} of {lines}: {e}");
        }
        Place::Offset(o) => assert!(o <= data.len() as u64, "offset {o} of {}: {e}", data.len()),
    }
    assert!(!e.to_string().is_empty());
}

/// Reads `data` to its end; panics on a broken invariant; returns the records accepted.
///
/// Every accepted record is finite, has a positive period and a time not before the last
/// accepted one; every refusal names a line within the text (or one past its end) or an
/// offset within the bytes; after a fatal error the reader ends; reading is deterministic.
pub fn check(data: &[u8]) -> usize {
    let run = || -> Vec<Result<[u64; 9], LogError>> {
        let mut out = Vec::new();
        let mut r = match open_reader(Cursor::new(data.to_vec())) {
            Ok(r) => r,
            Err(e) => {
                place_ok(&e, data);
                assert!(e.is_fatal(), "{e}");
                return vec![Err(e)];
            }
        };
        let mut last_t = f64::NEG_INFINITY;
        while let Some(x) = r.next_record() {
            match x {
                Ok(rec) => {
                    let s = &rec.sample;
                    let v = rec.floats();
                    assert!(v.iter().all(|x| x.is_finite()), "{rec:?}");
                    assert!(s.dt_s > 0.0 && rec.t_s >= last_t, "{rec:?}");
                    last_t = rec.t_s;
                    out.push(Ok(v.map(f64::to_bits)));
                }
                Err(e) => {
                    place_ok(&e, data);
                    let fatal = e.is_fatal();
                    out.push(Err(e));
                    if fatal {
                        assert!(r.next_record().is_none(), "records after a fatal error");
                        break;
                    }
                }
            }
        }
        out
    };
    let first = run();
    assert_eq!(first, run(), "not deterministic");
    first.iter().filter(|x| x.is_ok()).count()
}
