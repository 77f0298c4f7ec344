//! Campaign grids: the points a `[grid]` expands to, each the base scenario with its table's
//! scheme, rate, dwell or axis replaced, resolved and checked like any scenario
//! (docs/physics.md §11: common random numbers, the axis sweep).

use super::file::{Grid, DEFAULT_MAX_POINTS};
use super::stats::PointTable;
use crate::scenario::file::SchemeName;
use crate::scenario::{resolve, Scenario, ScenarioError, ScenarioFile};

/// One grid point: what it sets, and the scenario its runs start from.
#[derive(Clone, Debug)]
pub struct GridPoint {
    /// `base [key=value …]`, naming only the grid's keys.
    pub label: String,
    /// Its table axis in b (unit).
    pub axis_b: [f64; 3],
    /// Its scheme.
    pub scheme: SchemeName,
    /// Its table rate (deg/s).
    pub rate_deg_per_s: f64,
    /// Its dwell (s).
    pub dwell_s: f64,
    /// The scenario.
    pub scenario: Scenario,
}

impl GridPoint {
    /// The point's table as `campaign.json` reports it.
    pub fn table(&self) -> PointTable {
        PointTable {
            scheme: scheme_name(self.scheme),
            rate_deg_per_s: self.rate_deg_per_s,
            dwell_s: self.dwell_s,
            axis_b: self.axis_b,
        }
    }
}

/// The scenario file's name of `s` (`"four-position-reversing"`).
pub fn scheme_name(s: SchemeName) -> String {
    serde_json::to_string(&s)
        .unwrap_or_default()
        .trim_matches('"')
        .to_string()
}

/// `n` axes spread near-uniformly over the upper hemisphere (z > 0): the Fibonacci lattice,
/// `z_k = 1 − (k + ½)/n` (equal areas: the hemisphere's area is uniform in z), azimuth
/// `k·π(3 − √5)` (the golden angle). Only a hemisphere: U and −U modulate alike (they
/// differ by the sign of θ, and the residual ⟨C_s^b⟩·ε keeps its size).
pub fn hemisphere(n: u32) -> Vec<[f64; 3]> {
    let golden = core::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let k = f64::from(k);
            let z = 1.0 - (k + 0.5) / f64::from(n);
            let r = (1.0 - z * z).max(0.0).sqrt();
            let phi = k * golden;
            [r * phi.cos(), r * phi.sin(), z]
        })
        .collect()
}

/// Where a grid refusal points: the key of `[grid]` and why.
pub(crate) type Refuse<'a> = dyn Fn(&str, String) -> ScenarioError + 'a;

/// Expands `grid` over the base scenario `raw` (parsed from `text`, read from `file`, named
/// `name`); `finish` applies the campaign's duration override to each point's scenario.
pub(crate) fn expand(
    grid: &Grid,
    raw: &ScenarioFile,
    text: &str,
    file: &str,
    name: &str,
    refuse: &Refuse<'_>,
    finish: &dyn Fn(Scenario) -> Result<Scenario, ScenarioError>,
) -> Result<Vec<GridPoint>, ScenarioError> {
    if grid.axis.is_some() && grid.axis_count.is_some() {
        return Err(refuse(
            "axis_count",
            "give `axis` or `axis_count`, not both".into(),
        ));
    }
    let t = &raw.table;
    let schemes = list(&grid.scheme, t.scheme, "scheme", refuse)?;
    let rates = list(
        &grid.rate_deg_per_s,
        t.rate_deg_per_s,
        "rate_deg_per_s",
        refuse,
    )?;
    let dwells = list(&grid.dwell_s, t.dwell_s, "dwell_s", refuse)?;
    if schemes.iter().any(|s| s.is_dual()) {
        return Err(refuse(
            "scheme",
            "a two-axis scheme cannot be gridded yet (it takes inner_axis and outer_axis)".into(),
        ));
    }
    let n_axes = match grid.axis_count {
        Some(0) => return Err(refuse("axis_count", "must be ≥ 1".into())),
        Some(n) => n as usize,
        None => list(&grid.axis, t.axis.unwrap_or_default(), "axis", refuse)?.len(),
    };
    let max = grid.max_points.unwrap_or(DEFAULT_MAX_POINTS);
    // Counted before the hemisphere is built: a mistyped axis_count is refused, not allocated.
    let count = [schemes.len(), rates.len(), dwells.len(), n_axes]
        .iter()
        .fold(1u64, |n, k| n.saturating_mul(*k as u64));
    if max == 0 || count > max || count > super::file::MAX_RUNS {
        let key = if grid.max_points.is_some() {
            "max_points"
        } else {
            largest_key(grid)
        };
        return Err(refuse(
            key,
            format!(
                "the grid expands to {count} points, more than max_points = {max} (raise \
                 `max_points` in [grid] if that many are meant; {} at most)",
                super::file::MAX_RUNS
            ),
        ));
    }
    let axes = match grid.axis_count {
        Some(n) => hemisphere(n),
        None => list(&grid.axis, t.axis.unwrap_or_default(), "axis", refuse)?,
    };
    let mut points = Vec::with_capacity(count as usize);
    for &scheme in &schemes {
        for &rate in &rates {
            for &dwell in &dwells {
                for &axis in &axes {
                    let mut f = raw.clone();
                    f.table.scheme = scheme;
                    f.table.rate_deg_per_s = rate;
                    f.table.dwell_s = dwell;
                    f.table.axis = Some(axis);
                    let label = label(grid, name, scheme, rate, dwell, axis);
                    let at_point = |e: ScenarioError| {
                        refuse(
                            grid_key(grid, &e.key),
                            format!(
                                "at point {label}: {} (the scenario's `{}`)",
                                e.message, e.key
                            ),
                        )
                    };
                    let scenario = resolve::resolve(f, text, file).map_err(at_point)?;
                    let scenario = finish(scenario)?;
                    let axis_b = scenario.table.schedule.axis_b().into();
                    points.push(GridPoint {
                        label,
                        axis_b,
                        scheme,
                        rate_deg_per_s: rate,
                        dwell_s: dwell,
                        scenario,
                    });
                }
            }
        }
    }
    Ok(points)
}

/// The grid's list for `key`, or the base's value alone; an empty list is refused.
fn list<T: Copy>(
    given: &Option<Vec<T>>,
    base: T,
    key: &str,
    refuse: &Refuse<'_>,
) -> Result<Vec<T>, ScenarioError> {
    match given {
        Some(v) if v.is_empty() => Err(refuse(key, "an empty list gives no point".into())),
        Some(v) => Ok(v.clone()),
        None => Ok(vec![base]),
    }
}

/// The grid key that gave the longest list (where to point at a grid that is too big).
fn largest_key(g: &Grid) -> &'static str {
    let lens = [
        ("scheme", g.scheme.as_ref().map_or(0, Vec::len)),
        (
            "rate_deg_per_s",
            g.rate_deg_per_s.as_ref().map_or(0, Vec::len),
        ),
        ("dwell_s", g.dwell_s.as_ref().map_or(0, Vec::len)),
        ("axis", g.axis.as_ref().map_or(0, Vec::len)),
        ("axis_count", g.axis_count.map_or(0, |n| n as usize)),
    ];
    lens.iter()
        .max_by_key(|(_, n)| *n)
        .map_or("max_points", |(k, _)| k)
}

/// The grid key behind a refusal of the scenario's `scenario_key` at one point.
fn grid_key<'g>(g: &'g Grid, scenario_key: &str) -> &'g str {
    let given = [
        ("scheme", g.scheme.is_some()),
        ("rate_deg_per_s", g.rate_deg_per_s.is_some()),
        ("dwell_s", g.dwell_s.is_some()),
        ("axis", g.axis.is_some()),
        ("axis_count", g.axis_count.is_some()),
    ];
    let named = given
        .iter()
        .find(|(k, on)| *on && scenario_key.ends_with(k.trim_end_matches("_count")));
    let first = given.iter().find(|(_, on)| *on);
    named.or(first).map_or("scheme", |(k, _)| k)
}

/// `name [scheme=… rate=… dwell=… axis=(…)]`, with only the keys the grid varies.
fn label(
    g: &Grid,
    name: &str,
    scheme: SchemeName,
    rate: f64,
    dwell: f64,
    axis: [f64; 3],
) -> String {
    let mut parts = Vec::new();
    if g.scheme.is_some() {
        parts.push(format!("scheme={}", scheme_name(scheme)));
    }
    if g.rate_deg_per_s.is_some() {
        parts.push(format!("rate={rate}"));
    }
    if g.dwell_s.is_some() {
        parts.push(format!("dwell={dwell}"));
    }
    if g.axis.is_some() || g.axis_count.is_some() {
        parts.push(format!(
            "axis=({:.4}, {:.4}, {:.4})",
            axis[0], axis[1], axis[2]
        ));
    }
    format!("{name} [{}]", parts.join(" "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hemisphere_is_covered_evenly() {
        // Unit vectors, all with z > 0, and no two closer than the lattice's spacing allows:
        // n points on the hemisphere's 2π sr leave each about 2π/n sr, a cap of half-angle
        // ≈ √(2/n); the Fibonacci lattice keeps neighbours above ~0.7 of that spacing, and
        // every direction within ~1.5 spacings of a point. A lattice bunched at the pole (a
        // wrong z law) or on one meridian (a wrong azimuth) fails one of the two.
        let n = 200;
        let pts = hemisphere(n);
        assert_eq!(pts.len(), n as usize);
        let spacing = (2.0 / f64::from(n)).sqrt();
        let angle = |a: &[f64; 3], b: &[f64; 3]| {
            (a[0] * b[0] + a[1] * b[1] + a[2] * b[2])
                .clamp(-1.0, 1.0)
                .acos()
        };
        for (i, p) in pts.iter().enumerate() {
            let norm = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            assert!((norm - 1.0).abs() < 1e-12 && p[2] > 0.0, "{p:?}");
            for q in &pts[i + 1..] {
                assert!(angle(p, q) > 0.7 * spacing, "{p:?} {q:?}");
            }
        }
        for probe in hemisphere(997) {
            let nearest = pts
                .iter()
                .map(|p| angle(p, &probe))
                .fold(f64::MAX, f64::min);
            assert!(nearest < 1.5 * spacing, "{probe:?}: {nearest}");
        }
    }
}
