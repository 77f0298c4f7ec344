//! Writing a run's outputs: `summary.json`, `errors.csv`, plots. Every file is written under
//! a temporary name and renamed into place, and the summary last, so an interrupted or failed
//! run never leaves a half-written file (nor a summary without its CSV).

use std::fmt::Write as _;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use crate::run::{Row, RunOutput};

/// Writes `bytes` to `path` through `path.tmp` and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    fs::write(&tmp, bytes)?;
    fs::rename(&tmp, path)
}

/// The CSV header.
pub const CSV_HEADER: &str = "t_s,dlat_arcmin,dlon_arcmin,dpos_m,dve_m_per_s,dvn_m_per_s,dvu_m_per_s,dpitch_arcsec,droll_arcsec,dyaw_arcsec,table_angle_deg";

/// `errors.csv` text (shortest round-trip formatting of each f64).
pub fn csv(rows: &[Row]) -> String {
    let mut s = String::with_capacity(rows.len() * 160);
    s.push_str(CSV_HEADER);
    s.push('\n');
    for r in rows {
        for x in r.errors() {
            let _ = write!(s, "{x},");
        }
        let _ = writeln!(s, "{}", r.table_angle_deg);
    }
    s
}

/// The header of `alignment.csv`.
pub const ALIGN_CSV_HEADER: &str = "t_s,mode,phi_e_arcsec,phi_n_arcsec,heading_error_arcmin,sigma_e_arcsec,sigma_n_arcsec,sigma_heading_arcmin";

/// `alignment.csv` text: the trace (mode 0 coarse, 1 fine, 2 navigate).
pub fn align_csv(rows: &[crate::alignment::AlignRow]) -> String {
    let mut s = String::with_capacity(rows.len() * 120);
    s.push_str(ALIGN_CSV_HEADER);
    s.push('\n');
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{}",
            r.t_s,
            r.mode,
            r.phi_level_arcsec[0],
            r.phi_level_arcsec[1],
            r.heading_error_arcmin,
            r.sigma_level_arcsec[0],
            r.sigma_level_arcsec[1],
            r.sigma_heading_arcmin
        );
    }
    s
}

/// Writes `errors.csv`, the plots and `summary.json` (last) into `dir`.
pub fn write_run(dir: &Path, out: &RunOutput) -> io::Result<()> {
    fs::create_dir_all(dir)?;
    write_atomic(&dir.join("errors.csv"), csv(&out.rows).as_bytes())?;
    crate::plot::run_plots(dir, &out.summary.name, &out.rows).map_err(io::Error::other)?;
    if !out.table_trace.is_empty() {
        crate::plot::table_plot(dir, &out.summary.name, &out.table_trace)
            .map_err(io::Error::other)?;
    }
    if !out.align_rows.is_empty() {
        write_atomic(
            &dir.join("alignment.csv"),
            align_csv(&out.align_rows).as_bytes(),
        )?;
        crate::alignment::plot(dir, &out.summary.name, &out.align_rows)
            .map_err(io::Error::other)?;
    }
    let json = serde_json::to_string_pretty(&out.summary).map_err(io::Error::other)?;
    write_atomic(&dir.join("summary.json"), json.as_bytes())
}
