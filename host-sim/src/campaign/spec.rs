//! Loading a campaign: the file parsed and checked, its base scenario resolved (with the
//! duration override), and the fingerprint that ties records to this campaign.

use std::path::Path;

use super::file::{CampaignFile, MAX_RUNS};
use super::grid::{self, GridPoint};
use super::locate::{at_key, toml_error};
use super::record::MAX_ROWS;
use crate::scenario::{self, builtin, Scenario, ScenarioError, ScenarioFile};

/// A checked campaign, ready to run.
#[derive(Clone, Debug)]
pub struct Campaign {
    /// As written.
    pub file: CampaignFile,
    /// The campaign file (for messages).
    pub source: String,
    /// The base scenario, its duration overridden when the file says so.
    pub base: Scenario,
    /// The campaign's label: the base scenario's name.
    pub label: String,
    /// The grid's points (one, the base itself, without a grid), in the order of
    /// [`super::file::Grid`]. Run i of point p is job `p·runs + i`.
    pub points: Vec<GridPoint>,
    /// FNV-1a hash of everything that decides a run's result: the base scenario's text, the
    /// effective duration, the seed, the σ's and the grid (not `runs`: a campaign without a
    /// grid can be extended).
    pub fingerprint: u64,
}

impl Campaign {
    /// Every run of every point: `points × runs`.
    pub fn jobs(&self) -> u64 {
        self.points.len() as u64 * self.file.runs
    }

    /// Job `j`'s point and run index within it.
    pub fn job(&self, j: u64) -> (usize, u64) {
        ((j / self.file.runs) as usize, j % self.file.runs)
    }
}

/// FNV-1a, 64 bits: stable across Rust releases (std's hasher is not).
pub(crate) fn fnv1a(bytes: &[u8], mut h: u64) -> u64 {
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// FNV-1a's offset basis.
pub(crate) const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// Loads and checks the campaign file at `path`.
pub fn load(path: &Path) -> Result<Campaign, ScenarioError> {
    let name = path.display().to_string();
    let src = std::fs::read_to_string(path).map_err(|e| ScenarioError {
        file: name.clone(),
        line: 0,
        key: String::new(),
        message: format!("cannot read it ({e})"),
    })?;
    parse(&src, &name, path.parent().unwrap_or(Path::new(".")))
}

/// Parses and checks campaign text `src` read from `file`; a relative `base` path is taken
/// from `dir`.
pub fn parse(src: &str, file: &str, dir: &Path) -> Result<Campaign, ScenarioError> {
    let f: CampaignFile = toml::from_str(src).map_err(|e| toml_error(src, file, &e))?;
    let refuse = |table: Option<&str>, key: &str, why: String| at_key(src, file, table, key, why);
    if !(1..=MAX_RUNS).contains(&f.runs) {
        return Err(refuse(None, "runs", format!("must be 1 … {MAX_RUNS}")));
    }
    let sg = &f.sigma;
    let sixes = [
        ("gyro_misalignment_arcsec", &sg.gyro_misalignment_arcsec[..]),
        (
            "accel_misalignment_arcsec",
            &sg.accel_misalignment_arcsec[..],
        ),
    ];
    for (key, v) in [
        ("drift_deg_per_h", &sg.drift_deg_per_h[..]),
        ("bias_ug", &sg.bias_ug[..]),
        ("gyro_scale_factor_ppm", &sg.gyro_scale_factor_ppm[..]),
        ("accel_scale_factor_ppm", &sg.accel_scale_factor_ppm[..]),
        ("installation_arcsec", &sg.installation_arcsec[..]),
    ]
    .into_iter()
    .chain(sixes)
    {
        if !v.iter().all(|x| x.is_finite() && *x >= 0.0) {
            return Err(refuse(
                Some("sigma"),
                key,
                format!("must be finite and ≥ 0 (got {v:?})"),
            ));
        }
    }
    let (text, scenario_file) = match builtin::source(&f.base) {
        Some(s) => (s.to_string(), format!("builtin:{}", f.base)),
        None => {
            let p = dir.join(&f.base);
            let text = std::fs::read_to_string(&p).map_err(|e| {
                refuse(
                    None,
                    "base",
                    format!(
                        "`{}` is neither a built-in nor a readable scenario file ({e}); built-ins: {}",
                        p.display(),
                        builtin::names().join(", ")
                    ),
                )
            })?;
            (text, p.display().to_string())
        }
    };
    if let Some(b) = f.bound_m {
        if !(b.is_finite() && b > 0.0) {
            return Err(refuse(None, "bound_m", "must be finite and > 0".into()));
        }
    }
    if let Some(c) = f.csv_interval_s {
        if !(c.is_finite() && c > 0.0) {
            return Err(refuse(
                None,
                "csv_interval_s",
                "must be finite and > 0".into(),
            ));
        }
    }
    let finish = |mut sc: Scenario| {
        if let Some(c) = f.csv_interval_s {
            sc.file.csv_interval_s = c;
        }
        if let Some(h) = f.duration_h {
            if !(h.is_finite() && h > 0.0 && h <= 1000.0) {
                return Err(refuse(None, "duration_h", "must be in (0, 1000]".into()));
            }
            let aligning_s = sc.align.map_or(0.0, |a| a.coarse_s + a.fine_s);
            if aligning_s > h * 3600.0 {
                return Err(refuse(
                    None,
                    "duration_h",
                    format!("the base's alignment ({aligning_s} s) does not fit in it"),
                ));
            }
            sc.duration_s = h * 3600.0;
            sc.file.duration_h = h;
        }
        // After the duration override: the rows a run will record.
        let rows = sc.duration_s / sc.file.csv_interval_s;
        if rows > MAX_ROWS as f64 - 2.0 {
            let key = if f.csv_interval_s.is_some() {
                "csv_interval_s"
            } else {
                "base"
            };
            return Err(refuse(
                None,
                key,
                format!(
                    "{rows:.0} statistics rows per run (duration / csv_interval_s), more than \
                     {MAX_ROWS}; set a longer csv_interval_s"
                ),
            ));
        }
        Ok(sc)
    };
    let base = finish(scenario::parse(&text, &scenario_file)?)?;
    if base.table.dual.is_some() {
        return Err(refuse(
            None,
            "base",
            "has a two-axis table: campaigns and their prediction are single-axis so far \
             (`rins-sim run` takes it)"
                .into(),
        ));
    }
    let label = base.file.name.clone();
    let points = match &f.grid {
        None => vec![GridPoint {
            label: label.clone(),
            axis_b: base.table.schedule.axis_b().into(),
            scheme: base.file.table.scheme,
            rate_deg_per_s: base.file.table.rate_deg_per_s,
            dwell_s: base.file.table.dwell_s,
            scenario: base.clone(),
        }],
        Some(g) => {
            // The base parsed once more as written: each point is it with the table changed.
            let raw: ScenarioFile = toml::from_str(&text)
                .map_err(|e| refuse(None, "base", format!("cannot be read again ({e})")))?;
            let at_grid = |key: &str, why: String| refuse(Some("grid"), key, why);
            grid::expand(g, &raw, &text, &scenario_file, &label, &at_grid, &finish)?
        }
    };
    let jobs = (points.len() as u64).saturating_mul(f.runs);
    if jobs > MAX_RUNS {
        return Err(refuse(
            None,
            "runs",
            format!(
                "{} runs at each of {} grid points make {jobs} runs, more than {MAX_RUNS}",
                f.runs,
                points.len()
            ),
        ));
    }
    let mut fp = fnv1a(b"rins-campaign-3\0", FNV_OFFSET);
    fp = fnv1a(text.as_bytes(), fp);
    fp = fnv1a(&base.duration_s.to_bits().to_le_bytes(), fp);
    fp = fnv1a(&f.seed.to_le_bytes(), fp);
    if let Some(c) = f.csv_interval_s {
        fp = fnv1a(b"csv\0", fp);
        fp = fnv1a(&c.to_bits().to_le_bytes(), fp);
    }
    for x in f.sigma.drift_deg_per_h.iter().chain(&f.sigma.bias_ug) {
        fp = fnv1a(&x.to_bits().to_le_bytes(), fp);
    }
    if f.sigma.draws_matrices() {
        let s = &f.sigma;
        fp = fnv1a(b"matrices\0", fp);
        let all = s
            .gyro_scale_factor_ppm
            .iter()
            .chain(&s.gyro_misalignment_arcsec)
            .chain(&s.accel_scale_factor_ppm)
            .chain(&s.accel_misalignment_arcsec);
        for x in all {
            fp = fnv1a(&x.to_bits().to_le_bytes(), fp);
        }
    }
    if f.sigma.draws_installation() {
        fp = fnv1a(b"installation\0", fp);
        for x in &f.sigma.installation_arcsec {
            fp = fnv1a(&x.to_bits().to_le_bytes(), fp);
        }
    }
    if let Some(g) = &f.grid {
        // With a grid, `runs` decides which record is which (run i of point p is record
        // p·runs + i): records of another `runs` are another campaign's. Without one a
        // campaign can still be extended by raising `runs`.
        let text = serde_json::to_string(g).unwrap_or_default();
        fp = fnv1a(b"grid\0", fp);
        fp = fnv1a(text.as_bytes(), fp);
        fp = fnv1a(&f.runs.to_le_bytes(), fp);
    }
    Ok(Campaign {
        label,
        source: file.to_string(),
        base,
        points,
        file: f,
        fingerprint: fp,
    })
}
