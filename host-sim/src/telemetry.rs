//! `rins-sim telemetry`: a captured firmware telemetry stream (postcard + CRC + COBS frames,
//! `rins-telemetry`) decoded into the same `errors.csv` and plots as `run`, against the
//! static truth of a scenario (by default the QEMU board's case: the paper's site, level).

use std::io::Read;
use std::path::Path;

use rins_core::earth::radii_m;
use rins_telemetry::{DecodeError, FrameSplitter, Message, StatusReport};
use serde::Serialize;

use crate::run::{position_errors, row, Row};
use crate::scenario::Scenario;

/// What the stream held.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TelemetrySummary {
    /// Frames decoded.
    pub frames: u64,
    /// Solution frames.
    pub solutions: u64,
    /// Status frames.
    pub status_frames: u64,
    /// Frames refused, by reason (`Debug` of the `DecodeError` kind).
    pub bad_frames: Vec<(String, u64)>,
    /// Frames missing by the frame counter.
    pub lost_frames: u64,
    /// The last status report.
    pub last_status: Option<StatusReport>,
    /// Errors at the last solution.
    #[serde(rename = "final")]
    pub final_: Option<crate::run::PositionErrors>,
    /// Largest absolute position errors.
    pub max_abs: crate::run::PositionErrors,
}

fn kind(e: &DecodeError) -> String {
    let s = format!("{e:?}");
    s.split([' ', '{']).next().unwrap_or("").to_string()
}

/// Decodes `input` against the static truth of `sc`.
pub fn decode_stream(
    input: &mut dyn Read,
    sc: &Scenario,
) -> std::io::Result<(TelemetrySummary, Vec<Row>)> {
    let mut bytes = Vec::new();
    input.read_to_end(&mut bytes)?;
    let truth = sc.trajectory.at(0.0);
    let r = radii_m(truth.lat_rad.sin());
    let (rm, rn_cos) = (r.meridian_m, r.prime_vertical_m * truth.lat_rad.cos());
    let mut split = FrameSplitter::default();
    let mut sum = TelemetrySummary::default();
    let mut rows = Vec::new();
    let mut last_seq: Option<u32> = None;
    for b in bytes {
        match split.push(b) {
            None => {}
            Some(Ok(f)) => {
                sum.frames += 1;
                if let Some(p) = last_seq {
                    sum.lost_frames += u64::from(f.seq.wrapping_sub(p).saturating_sub(1));
                }
                last_seq = Some(f.seq);
                match f.msg {
                    Message::Solution(sol) => {
                        sum.solutions += 1;
                        let e = position_errors(&sol.nav, &truth, rm, rn_cos);
                        sum.max_abs.dlat_arcmin = sum.max_abs.dlat_arcmin.max(e.dlat_arcmin.abs());
                        sum.max_abs.dlon_arcmin = sum.max_abs.dlon_arcmin.max(e.dlon_arcmin.abs());
                        sum.max_abs.dpos_m = sum.max_abs.dpos_m.max(e.dpos_m);
                        sum.final_ = Some(e);
                        rows.push(row(&sol, &truth, &e));
                    }
                    Message::Status(s) => {
                        sum.status_frames += 1;
                        sum.last_status = Some(s);
                    }
                }
            }
            Some(Err(e)) => {
                let k = kind(&e);
                match sum.bad_frames.iter_mut().find(|(n, _)| *n == k) {
                    Some((_, c)) => *c += 1,
                    None => sum.bad_frames.push((k, 1)),
                }
            }
        }
    }
    Ok((sum, rows))
}

/// Writes `errors.csv`, the plots and `telemetry.json` into `dir`.
pub fn write(dir: &Path, name: &str, sum: &TelemetrySummary, rows: &[Row]) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    crate::output::write_atomic(&dir.join("errors.csv"), crate::output::csv(rows).as_bytes())?;
    if !rows.is_empty() {
        crate::plot::run_plots(dir, name, rows).map_err(std::io::Error::other)?;
    }
    let json = serde_json::to_string_pretty(sum).map_err(std::io::Error::other)?;
    crate::output::write_atomic(&dir.join("telemetry.json"), json.as_bytes())
}
