//! `DIR/manifest.json`: what campaign a directory holds, so that `merge DIR` needs nothing
//! else and a run into a directory of another campaign is refused.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::{Deserialize, Serialize};

use super::error::CampaignError;
use super::file::CampaignFile;
use super::record::{RECORD_BYTES, ROW_BYTES};
use super::spec::Campaign;

/// The manifest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The point's label.
    pub label: String,
    /// The campaign file it came from.
    pub source: String,
    /// The campaign as written.
    pub campaign: CampaignFile,
    /// Effective duration (h), after the override.
    pub duration_h: f64,
    /// The campaign's fingerprint; every record carries it.
    pub fingerprint: u64,
    /// Size of a record before its rows.
    pub record_bytes: usize,
    /// Size of each of its rows (one per statistics interval).
    #[serde(default)]
    pub row_bytes: usize,
    /// The grid's points, in job order (run i of point p is record p·runs + i); empty in a
    /// manifest written before grids, which has the one point `label`.
    #[serde(default)]
    pub points: Vec<PointInfo>,
}

/// What a grid point sets (the table), as `merge` reports it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointInfo {
    /// `base [key=value …]`.
    pub label: String,
    /// Rotation scheme (the scenario's `table.scheme` name).
    pub scheme: String,
    /// Table rate (deg/s).
    pub rate_deg_per_s: f64,
    /// Dwell (s).
    pub dwell_s: f64,
    /// Table axis in b (unit).
    pub axis_b: [f64; 3],
}

impl Manifest {
    /// The points (one named `label` for a manifest without them).
    pub fn point_labels(&self) -> Vec<String> {
        if self.points.is_empty() {
            vec![self.label.clone()]
        } else {
            self.points.iter().map(|p| p.label.clone()).collect()
        }
    }

    /// Every record the campaign has: points × runs.
    pub fn jobs(&self) -> u64 {
        self.points.len().max(1) as u64 * self.campaign.runs
    }
}

impl Manifest {
    /// The manifest of `c`.
    pub fn of(c: &Campaign) -> Self {
        Self {
            label: c.label.clone(),
            source: c.source.clone(),
            campaign: c.file.clone(),
            duration_h: c.base.duration_s / 3600.0,
            fingerprint: c.fingerprint,
            record_bytes: RECORD_BYTES,
            row_bytes: ROW_BYTES,
            points: c
                .points
                .iter()
                .map(|p| {
                    let t = p.table();
                    PointInfo {
                        label: p.label.clone(),
                        scheme: t.scheme,
                        rate_deg_per_s: t.rate_deg_per_s,
                        dwell_s: t.dwell_s,
                        axis_b: t.axis_b,
                    }
                })
                .collect(),
        }
    }
}

fn path(dir: &Path) -> PathBuf {
    dir.join("manifest.json")
}

/// Reads `DIR/manifest.json`.
pub(crate) fn read(dir: &Path) -> Result<Manifest, CampaignError> {
    let p = path(dir);
    let text = fs::read_to_string(&p).map_err(|e| CampaignError::Io {
        path: p.clone(),
        message: format!("{e} (not a campaign directory?)"),
    })?;
    serde_json::from_str(&text).map_err(|e| CampaignError::Foreign {
        path: p,
        why: format!("not a campaign manifest ({e})"),
    })
}

/// Writes `c`'s manifest into `dir`, refusing a directory of another campaign. The
/// temporary name is unique to the process and the call: concurrent shards write the same
/// bytes, and none renames another's half-written file.
pub(crate) fn write(dir: &Path, c: &Campaign) -> Result<(), CampaignError> {
    let p = path(dir);
    let new = Manifest::of(c);
    if p.exists() {
        let old = read(dir)?;
        if old.fingerprint != new.fingerprint {
            return Err(CampaignError::Foreign {
                path: p,
                why: format!(
                    "holds campaign `{}` from {} (another base, duration, seed or σ); use \
                     another --out",
                    old.label, old.source
                ),
            });
        }
        if old == new {
            return Ok(());
        }
    }
    let json = serde_json::to_string_pretty(&new).map_err(|e| CampaignError::Io {
        path: p.clone(),
        message: e.to_string(),
    })?;
    static WRITES: AtomicU64 = AtomicU64::new(0);
    let n = WRITES.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!("manifest.json.{}.{n}.tmp", std::process::id()));
    fs::write(&tmp, json)
        .and_then(|()| fs::rename(&tmp, &p))
        .map_err(|e| CampaignError::io(&p, &e))
}
