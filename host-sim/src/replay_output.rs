//! Writing a replay's outputs: `solution.csv` and `solution.png` always; with a truth the
//! same `errors.csv` and plots as `run`; `alignment.csv` and its plot when aligned against
//! a truth; `summary.json` last (every file through a temporary name, as for `run`).

use std::fmt::Write as _;
use std::fs;
use std::io;
use std::path::Path;

use rins_core::earth::radii_m;

use crate::output::{align_csv, csv, write_atomic};
use crate::plot::{draw, Panel, Series};
use crate::replay::{ReplayOutput, SolutionRow};

/// The header of `solution.csv`.
pub const SOLUTION_CSV_HEADER: &str = "t_s,lat_deg,lon_deg,height_m,ve_m_per_s,vn_m_per_s,vu_m_per_s,pitch_deg,roll_deg,yaw_deg,table_angle_deg";

/// `solution.csv` text (shortest round-trip formatting).
pub fn solution_csv(rows: &[SolutionRow]) -> String {
    let mut s = String::with_capacity(rows.len() * 200);
    s.push_str(SOLUTION_CSV_HEADER);
    s.push('\n');
    for r in rows {
        let [ve, vn, vu] = r.v_enu_m_per_s;
        let [p, ro, y] = r.attitude_deg;
        let _ = writeln!(
            s,
            "{},{},{},{},{ve},{vn},{vu},{p},{ro},{y},{}",
            r.t_s, r.lat_deg, r.lon_deg, r.height_m, r.table_angle_deg
        );
    }
    s
}

/// `solution.png`: displacement from the first row (east, north, m), velocity, attitude.
fn solution_plot(dir: &Path, name: &str, rows: &[SolutionRow]) -> Result<(), String> {
    let Some(first) = rows.first() else {
        return Ok(());
    };
    let lat0 = first.lat_deg.to_radians();
    let r = radii_m(lat0.sin());
    let line = |label: &str, f: &dyn Fn(&SolutionRow) -> f64| Series {
        label: label.to_string(),
        points: rows.iter().map(|x| (x.t_s / 3600.0, f(x))).collect(),
    };
    let east = |x: &SolutionRow| {
        (x.lon_deg - first.lon_deg).to_radians() * r.prime_vertical_m * lat0.cos()
    };
    let north = |x: &SolutionRow| (x.lat_deg - first.lat_deg).to_radians() * r.meridian_m;
    draw(
        &dir.join("solution.png"),
        &format!("{name}: navigation solution"),
        &[
            Panel {
                y_label: "from start (m)".into(),
                series: vec![line("east", &east), line("north", &north)],
            },
            Panel {
                y_label: "velocity (m/s)".into(),
                series: vec![
                    line("east", &|x| x.v_enu_m_per_s[0]),
                    line("north", &|x| x.v_enu_m_per_s[1]),
                    line("up", &|x| x.v_enu_m_per_s[2]),
                ],
            },
            Panel {
                y_label: "pitch, roll (deg)".into(),
                series: vec![
                    line("pitch", &|x| x.attitude_deg[0]),
                    line("roll", &|x| x.attitude_deg[1]),
                ],
            },
            Panel {
                y_label: "yaw (deg)".into(),
                series: vec![line("yaw", &|x| x.attitude_deg[2])],
            },
        ],
    )
}

/// Writes the outputs into `dir`.
pub fn write_replay(dir: &Path, out: &ReplayOutput) -> io::Result<()> {
    fs::create_dir_all(dir)?;
    let name = &out.summary.name;
    write_atomic(
        &dir.join("solution.csv"),
        solution_csv(&out.solution).as_bytes(),
    )?;
    solution_plot(dir, name, &out.solution).map_err(io::Error::other)?;
    if out.summary.final_.is_some() {
        write_atomic(&dir.join("errors.csv"), csv(&out.rows).as_bytes())?;
        crate::plot::run_plots(dir, name, &out.rows).map_err(io::Error::other)?;
    }
    if !out.align_rows.is_empty() {
        write_atomic(
            &dir.join("alignment.csv"),
            align_csv(&out.align_rows).as_bytes(),
        )?;
        crate::alignment::plot(dir, name, &out.align_rows).map_err(io::Error::other)?;
    }
    let json = serde_json::to_string_pretty(&out.summary).map_err(io::Error::other)?;
    write_atomic(&dir.join("summary.json"), json.as_bytes())
}
