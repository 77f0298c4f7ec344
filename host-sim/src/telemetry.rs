//! `rins-sim telemetry`: a captured firmware telemetry stream (postcard + CRC + COBS frames,
//! `rins-telemetry`) decoded into the same `errors.csv` and plots as `run`, against the
//! static truth of a scenario (by default the QEMU board's case: the paper's site, level).
//! Alignment frames (the navigator's mode, σ's and estimates) go to `alignment.csv`, the
//! `alignment.png` plot and, summarised (mode changes, the first report in Navigate, the
//! last one), `telemetry.json`.

use std::io::Read;
use std::path::Path;

use rins_core::earth::radii_m;
use rins_telemetry::{
    AlignMode, AlignmentReport, DecodeError, FrameSplitter, Message, StatusReport,
};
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
    /// Times the frame counter went back or repeated (a controller reset resumes it from
    /// its checkpoint): not counted as lost.
    pub counter_restarts: u64,
    /// The last status report.
    pub last_status: Option<StatusReport>,
    /// Errors at the last solution.
    #[serde(rename = "final")]
    pub final_: Option<crate::run::PositionErrors>,
    /// Largest absolute position errors.
    pub max_abs: crate::run::PositionErrors,
    /// Alignment frames.
    pub alignment_frames: u64,
    /// Each mode the navigator reported, with the sample of its first frame.
    pub mode_changes: Vec<(u32, AlignMode)>,
    /// The first alignment report in Navigate: the end of fine alignment.
    pub alignment_end: Option<AlignmentReport>,
    /// Its heading error against the scenario's yaw (arcmin).
    pub alignment_end_heading_error_arcmin: Option<f64>,
    /// The last alignment report.
    pub last_alignment: Option<AlignmentReport>,
    /// Every alignment frame as a row (`alignment.csv`; not in the JSON).
    #[serde(skip)]
    pub alignment_rows: Vec<AlignTelemetryRow>,
}

/// One alignment frame against the scenario's truth (angles computed − true).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AlignTelemetryRow {
    /// Navigator time (s).
    pub t_s: f64,
    /// Mode (0 coarse, 1 fine, 2 navigate).
    pub mode: u8,
    /// Heading error (arcmin).
    pub heading_error_arcmin: f64,
    /// Pitch and roll errors (arcsec).
    pub level_error_arcsec: [f64; 2],
    /// σ of φ_E, φ_N (arcsec), 0 before the filter runs.
    pub sigma_level_arcsec: [f64; 2],
    /// σ of the heading (arcmin), 0 before the filter runs.
    pub sigma_heading_arcmin: f64,
    /// Drift estimate in s (°/h).
    pub drift_deg_per_h: [f64; 3],
    /// Bias estimate in s (µg).
    pub bias_ug: [f64; 3],
    /// Zero-velocity updates accepted, rejected.
    pub zero_velocity: [u32; 2],
}

const ARCSEC: f64 = 180.0 / std::f64::consts::PI * 3600.0;
const DEG_PER_H: f64 = 180.0 / std::f64::consts::PI * 3600.0;
const UG: f64 = 1e6 / 9.80665;

use rins_core::turntable::angle::wrap_pi;

/// The row of one alignment report against the truth attitude `t`.
pub fn align_row(a: &AlignmentReport, t: &rins_core::attitude::Euler) -> AlignTelemetryRow {
    let sl = a.sigma_level_rad.unwrap_or([0.0; 2]);
    AlignTelemetryRow {
        t_s: a.time_s,
        mode: match a.mode {
            AlignMode::CoarseAlign => 0,
            AlignMode::FineAlign => 1,
            AlignMode::Navigate => 2,
        },
        heading_error_arcmin: wrap_pi(a.attitude_b.yaw_rad - t.yaw_rad) * ARCSEC / 60.0,
        level_error_arcsec: [
            wrap_pi(a.attitude_b.pitch_rad - t.pitch_rad) * ARCSEC,
            wrap_pi(a.attitude_b.roll_rad - t.roll_rad) * ARCSEC,
        ],
        sigma_level_arcsec: [sl[0] * ARCSEC, sl[1] * ARCSEC],
        sigma_heading_arcmin: a.sigma_heading_rad.unwrap_or(0.0) * ARCSEC / 60.0,
        drift_deg_per_h: a.drift_s_rad_per_s.map(|x| x * DEG_PER_H),
        bias_ug: a.bias_s_m_per_s2.map(|x| x * UG),
        zero_velocity: [
            a.counters.zero_velocity_accepted,
            a.counters.zero_velocity_rejected,
        ],
    }
}

/// `alignment.csv`.
pub fn align_csv(rows: &[AlignTelemetryRow]) -> String {
    use std::fmt::Write;
    let mut s = String::from(
        "t_s,mode,heading_error_arcmin,pitch_error_arcsec,roll_error_arcsec,\
         sigma_level_e_arcsec,sigma_level_n_arcsec,sigma_heading_arcmin,\
         drift_x_deg_per_h,drift_y_deg_per_h,drift_z_deg_per_h,bias_x_ug,bias_y_ug,bias_z_ug,\
         zero_velocity_accepted,zero_velocity_rejected\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.t_s,
            r.mode,
            r.heading_error_arcmin,
            r.level_error_arcsec[0],
            r.level_error_arcsec[1],
            r.sigma_level_arcsec[0],
            r.sigma_level_arcsec[1],
            r.sigma_heading_arcmin,
            r.drift_deg_per_h[0],
            r.drift_deg_per_h[1],
            r.drift_deg_per_h[2],
            r.bias_ug[0],
            r.bias_ug[1],
            r.bias_ug[2],
            r.zero_velocity[0],
            r.zero_velocity[1]
        );
    }
    s
}

fn align_plot(dir: &Path, name: &str, rows: &[AlignTelemetryRow]) -> Result<(), String> {
    use crate::plot::{draw_x, Panel, Series};
    // The attitude before the coarse solution is the guess, not an estimate: the error and
    // estimate panels start with the filter.
    let all = |label: &str, f: &dyn Fn(&AlignTelemetryRow) -> f64| Series {
        label: label.to_string(),
        points: rows.iter().map(|r| (r.t_s, f(r))).collect(),
    };
    let series = |label: &str, f: &dyn Fn(&AlignTelemetryRow) -> f64| Series {
        label: label.to_string(),
        points: rows
            .iter()
            .filter(|r| r.mode > 0)
            .map(|r| (r.t_s, f(r)))
            .collect(),
    };
    draw_x(
        &dir.join("alignment.png"),
        &format!("{name}: alignment (telemetry)"),
        "time (s)",
        &[
            Panel {
                y_label: "heading (arcmin)".to_string(),
                series: vec![
                    series("error", &|r| r.heading_error_arcmin),
                    series("+3σ", &|r| 3.0 * r.sigma_heading_arcmin),
                    series("−3σ", &|r| -3.0 * r.sigma_heading_arcmin),
                ],
            },
            Panel {
                y_label: "level (arcsec)".to_string(),
                series: vec![
                    series("pitch error", &|r| r.level_error_arcsec[0]),
                    series("roll error", &|r| r.level_error_arcsec[1]),
                    series("3σ E", &|r| 3.0 * r.sigma_level_arcsec[0]),
                    series("3σ N", &|r| 3.0 * r.sigma_level_arcsec[1]),
                ],
            },
            Panel {
                y_label: "estimates".to_string(),
                series: vec![
                    series("ε̂x (°/h)", &|r| r.drift_deg_per_h[0]),
                    series("ε̂y (°/h)", &|r| r.drift_deg_per_h[1]),
                    series("∇̂x (µg)", &|r| r.bias_ug[0]),
                    series("∇̂y (µg)", &|r| r.bias_ug[1]),
                ],
            },
            Panel {
                y_label: "mode".to_string(),
                series: vec![all("0 coarse, 1 fine, 2 nav", &|r| f64::from(r.mode))],
            },
        ],
    )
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
                    let ahead = f.seq.wrapping_sub(p);
                    if ahead == 0 || ahead > u32::MAX / 2 {
                        sum.counter_restarts += 1;
                    } else {
                        sum.lost_frames += u64::from(ahead - 1);
                    }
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
                    Message::Alignment(a) => {
                        sum.alignment_frames += 1;
                        if sum.mode_changes.last().map(|(_, m)| *m) != Some(a.mode) {
                            sum.mode_changes.push((f.sample, a.mode));
                        }
                        if a.mode == AlignMode::Navigate && sum.alignment_end.is_none() {
                            sum.alignment_end = Some(a);
                            sum.alignment_end_heading_error_arcmin =
                                Some(align_row(&a, &truth.attitude).heading_error_arcmin);
                        }
                        sum.last_alignment = Some(a);
                        sum.alignment_rows.push(align_row(&a, &truth.attitude));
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
    if !sum.alignment_rows.is_empty() {
        crate::output::write_atomic(
            &dir.join("alignment.csv"),
            align_csv(&sum.alignment_rows).as_bytes(),
        )?;
        align_plot(dir, name, &sum.alignment_rows).map_err(std::io::Error::other)?;
    }
    let json = serde_json::to_string_pretty(sum).map_err(std::io::Error::other)?;
    crate::output::write_atomic(&dir.join("telemetry.json"), json.as_bytes())
}
