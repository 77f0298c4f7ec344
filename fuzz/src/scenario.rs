//! Fuzz body of the scenario parser: `rins_sim::scenario::parse(src, "fuzz.toml")` over
//! arbitrary UTF-8.
//!
//! Shared by the cargo-fuzz target `scenario` and the stable smoke test
//! `host-sim/tests/fuzz_smoke.rs` (included there with `#[path]`).

use rins_core::turntable::Profile;
use rins_sim::scenario::parse;

/// The file name given to the parser (and expected back in every error).
pub const FILE: &str = "fuzz.toml";

/// Parses `src`; panics on a broken invariant; returns whether it was accepted.
///
/// A refusal names `fuzz.toml`, a line in 1 ..= (newlines + 1) (the line of a byte offset
/// counts the newlines before it; `line_of_key` returns a line of `src.lines()` or 1; line
/// 0 is only for unreadable files, which `parse` never sees), a non-empty message, and
/// prints as `FILE:LINE: key `KEY`: MESSAGE` (`FILE:LINE: MESSAGE` when no key applies).
/// Parsing is deterministic. An accepted scenario has every documented range and a schedule
/// whose profile is finite.
pub fn check(src: &str) -> bool {
    let r = parse(src, FILE);
    match &r {
        Err(e) => {
            assert_eq!(e.file, FILE);
            let lines = src.matches('\n').count() + 1;
            assert!(
                (1..=lines).contains(&e.line),
                "line {} of {lines}: {e}",
                e.line
            );
            assert!(!e.message.is_empty(), "{e:?}");
            let prefix = if e.key.is_empty() {
                format!("{FILE}:{}: ", e.line)
            } else {
                format!("{FILE}:{}: key `{}`: ", e.line, e.key)
            };
            assert!(e.to_string().starts_with(&prefix), "{e}");
            assert_eq!(
                parse(src, FILE).err().as_ref(),
                Some(e),
                "not deterministic"
            );
            false
        }
        Ok(s) => {
            assert_eq!(s.source, FILE);
            let d = s.duration_s;
            assert!(
                d.is_finite() && d > 0.0 && d <= 1000.0 * 3600.0,
                "duration {d}"
            );
            assert!(s.lat_rad.abs() <= 89.9f64.to_radians() * (1.0 + 1e-15));
            assert!(s.lon_rad.abs() <= core::f64::consts::PI * (1.0 + 1e-15));
            let t = &s.table;
            assert!(t.control_rate_hz.is_finite() && t.control_rate_hz > 0.0);
            assert!(t.samples_per_tick >= 1);
            assert!(t.bandwidth_hz > 0.0 && t.bandwidth_hz <= t.control_rate_hz / 10.0);
            assert!(t.encoder_bits <= 31);
            assert!((t.schedule.axis_b().norm() - 1.0).abs() <= 1e-15);
            assert!(t.max_rate_rad_per_s.is_finite() && t.max_accel_rad_per_s2.is_finite());
            let p = Profile::new(&t.schedule);
            assert!(
                p.cycle_s().is_finite() && p.cycle_s() > 0.0,
                "cycle {} s",
                p.cycle_s()
            );
            for k in 0..=8 {
                let sp = p.at(d * f64::from(k) / 8.0);
                assert!(
                    (0.0..core::f64::consts::TAU).contains(&sp.angle_rad),
                    "{sp:?}"
                );
                assert!(sp.rate_rad_per_s.is_finite(), "{sp:?}");
            }
            assert!(parse(src, FILE).is_ok(), "not deterministic");
            true
        }
    }
}
