//! PNG plots (plotters): stacked panels of error series against time in hours, like the
//! paper's Figs. 5–22.

use std::path::Path;

use plotters::prelude::*;

use crate::run::Row;

/// One line of a panel.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (t_h, value) points.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A prediction: drawn dashed in the colour of the measured series it follows.
    pub fn is_prediction(&self) -> bool {
        self.label.ends_with(PREDICTION_SUFFIX)
    }
}

/// The label ending that marks a prediction.
pub const PREDICTION_SUFFIX: &str = " (first order)";

/// One panel: a y label and its lines.
pub struct Panel {
    /// Y-axis label: the quantity and its unit.
    pub y_label: String,
    /// Lines.
    pub series: Vec<Series>,
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// A y tick: plain decimals in [1e-3, 1e5), scientific outside; 0 for values that are zero
/// to within 1e-9 of the axis span (rounding of the tick positions).
fn tick_label(v: f64, span: f64) -> String {
    let a = v.abs();
    if a <= 1e-9 * span {
        "0".into()
    } else if (1e-3..1e5).contains(&a) {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.2e}")
    }
}

/// Draws `panels` stacked vertically into the PNG `path` (written via a temporary name),
/// against time in hours.
pub fn draw(path: &Path, title: &str, panels: &[Panel]) -> Result<(), String> {
    draw_x(path, title, "time (h)", panels)
}

/// [`draw`] with another x label.
pub fn draw_x(path: &Path, title: &str, x_label: &str, panels: &[Panel]) -> Result<(), String> {
    let refs: Vec<(&Panel, bool)> = panels.iter().map(|p| (p, false)).collect();
    draw_panels(path, title, x_label, &refs)
}

/// [`draw`] with some panels on a log axis (`true`): |value|, so that errors orders of
/// magnitude apart are read side by side; values below 1e-6 of the largest sit at that floor.
pub fn draw_mixed(path: &Path, title: &str, panels: &[(&Panel, bool)]) -> Result<(), String> {
    draw_panels(path, title, "time (h)", panels)
}

/// The x and y ranges of `p`'s finite points (a default box when there are none).
fn ranges(p: &Panel, log: bool) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in p.series.iter().flat_map(|s| s.points.iter()) {
        let y = if log { y.abs() } else { y };
        if x.is_finite() && y.is_finite() {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if x0 > x1 {
        (x0, x1, y0, y1) = (0.0, 1.0, -1.0, 1.0);
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if log {
        let top = if y1 > 0.0 { y1 * 2.0 } else { 1.0 };
        return (x0, x1, (top * 1e-6).max(y0.max(f64::MIN_POSITIVE)), top);
    }
    let pad = ((y1 - y0) * 0.05)
        .max(1e-12 * y1.abs().max(y0.abs()))
        .max(1e-300);
    let (y0, y1) = if y1 - y0 <= 0.0 {
        (y0 - 1.0, y1 + 1.0)
    } else {
        (y0 - pad, y1 + pad)
    };
    (x0, x1, y0, y1)
}

/// The colour of each series: predictions take the colour of the measured series they
/// follow (matched by label), the others the palette in order.
fn colours(p: &Panel) -> Vec<RGBColor> {
    let mut next = 0;
    let mut out: Vec<RGBColor> = Vec::new();
    for (i, s) in p.series.iter().enumerate() {
        let base = s.label.trim_end_matches(PREDICTION_SUFFIX);
        let matched = s
            .is_prediction()
            .then(|| {
                p.series
                    .iter()
                    .position(|o| !o.is_prediction() && o.label == base)
            })
            .flatten()
            .and_then(|j| out.get(j).copied().filter(|_| j < i));
        out.push(matched.unwrap_or_else(|| {
            let c = COLOURS[next % COLOURS.len()];
            next += 1;
            c
        }));
    }
    out
}

/// Width of the legend column to the right of each panel (px).
const LEGEND_PX: u32 = 250;

fn draw_panels(
    path: &Path,
    title: &str,
    x_label: &str,
    panels: &[(&Panel, bool)],
) -> Result<(), String> {
    let tmp = path.with_extension("tmp.png");
    {
        let h = 260 * panels.len().max(1) as u32 + 40;
        let w = 1000 + LEGEND_PX;
        let root = BitMapBackend::new(&tmp, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(title, ("sans-serif", 22))
            .map_err(|e| e.to_string())?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        for (area, &(p, log)) in areas.iter().zip(panels) {
            // The legend beside the data, never over it.
            let (plot_area, legend_area) = area.split_horizontally(1000);
            let colour = colours(p);
            let (x0, x1, y0, y1) = ranges(p, log);
            if log {
                let mut chart = ChartBuilder::on(&plot_area)
                    .margin(12)
                    .x_label_area_size(36)
                    .y_label_area_size(90)
                    .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                    .map_err(|e| e.to_string())?;
                chart
                    .configure_mesh()
                    .x_desc(x_label)
                    .y_desc(p.y_label.as_str())
                    .y_label_formatter(&|v| format!("{v:.0e}"))
                    .draw()
                    .map_err(|e| e.to_string())?;
                for (s, c) in p.series.iter().zip(&colour) {
                    let pts = s.points.iter().map(|&(x, y)| (x, y.abs().max(y0)));
                    if s.is_prediction() {
                        chart
                            .draw_series(DashedLineSeries::new(pts, 8, 6, c.stroke_width(1)))
                            .map_err(|e| e.to_string())?;
                    } else {
                        chart
                            .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                            .map_err(|e| e.to_string())?;
                    }
                }
            } else {
                let mut chart = ChartBuilder::on(&plot_area)
                    .margin(12)
                    .x_label_area_size(36)
                    .y_label_area_size(90)
                    .build_cartesian_2d(x0..x1, y0..y1)
                    .map_err(|e| e.to_string())?;
                chart
                    .configure_mesh()
                    .x_desc(x_label)
                    .y_desc(p.y_label.as_str())
                    .y_label_formatter(&|v| tick_label(*v, y1 - y0))
                    .draw()
                    .map_err(|e| e.to_string())?;
                for (s, c) in p.series.iter().zip(&colour) {
                    let pts = s.points.iter().copied();
                    if s.is_prediction() {
                        chart
                            .draw_series(DashedLineSeries::new(pts, 8, 6, c.stroke_width(1)))
                            .map_err(|e| e.to_string())?;
                    } else {
                        chart
                            .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                            .map_err(|e| e.to_string())?;
                    }
                }
            }
            for (i, (s, c)) in p.series.iter().zip(&colour).enumerate() {
                let y = 24 + 20 * i as i32;
                let style = c.stroke_width(if s.is_prediction() { 1 } else { 2 });
                legend_area
                    .draw(&PathElement::new(vec![(4, y), (26, y)], style))
                    .map_err(|e| e.to_string())?;
                legend_area
                    .draw(&Text::new(
                        s.label.clone(),
                        (32, y - 7),
                        ("sans-serif", 13).into_font().color(&BLACK),
                    ))
                    .map_err(|e| e.to_string())?;
            }
        }
        root.present().map_err(|e| e.to_string())?;
    }
    std::fs::rename(&tmp, path).map_err(|e| e.to_string())
}

fn series(rows: &[Row], label: &str, f: impl Fn(&Row) -> f64) -> Series {
    Series {
        label: label.to_string(),
        points: rows.iter().map(|r| (r.t_s / 3600.0, f(r))).collect(),
    }
}

/// The three figures of one run: position, attitude, velocity.
pub fn run_plots(dir: &Path, name: &str, rows: &[Row]) -> Result<(), String> {
    let one = |y: &str, s: Series| Panel {
        y_label: y.to_string(),
        series: vec![s],
    };
    draw(
        &dir.join("position.png"),
        &format!("{name}: position error"),
        &[
            one(
                "latitude error δL (arcmin)",
                series(rows, "latitude", |r| r.dlat_arcmin),
            ),
            one(
                "longitude error δλ (arcmin)",
                series(rows, "longitude", |r| r.dlon_arcmin),
            ),
            position_panel(rows.iter().map(|r| (r.t_s / 3600.0, r.dpos_m)), "position"),
        ],
    )?;
    draw(
        &dir.join("attitude.png"),
        &format!("{name}: body attitude error"),
        &[Panel {
            y_label: "body attitude error (arcsec)".to_string(),
            series: vec![
                series(rows, "pitch", |r| r.dpitch_arcsec),
                series(rows, "roll", |r| r.droll_arcsec),
                series(rows, "yaw", |r| r.dyaw_arcsec),
            ],
        }],
    )?;
    draw(
        &dir.join("velocity.png"),
        &format!("{name}: velocity error"),
        &[Panel {
            y_label: "velocity error (m/s)".to_string(),
            series: vec![
                series(rows, "east", |r| r.dve_m_per_s),
                series(rows, "north", |r| r.dvn_m_per_s),
                series(rows, "up", |r| r.dvu_m_per_s),
            ],
        }],
    )
}

/// `table.png`: the table's scheduled angle (unwrapped, deg) against time in minutes, over
/// the trace of [`crate::table_trace::scheduled`].
pub fn table_plot(dir: &Path, name: &str, trace: &[(f64, f64)]) -> Result<(), String> {
    draw_x(
        &dir.join("table.png"),
        &format!("{name}: table angle, first two cycles"),
        "time (min)",
        &[Panel {
            y_label: "scheduled table angle θ (deg, unwrapped)".to_string(),
            series: vec![Series {
                label: "θ".to_string(),
                points: trace.iter().map(|&(t, a)| (t / 60.0, a)).collect(),
            }],
        }],
    )
}

/// The horizontal position error panel: in km when it exceeds 10 km, else in m.
pub fn position_panel(points: impl Iterator<Item = (f64, f64)> + Clone, label: &str) -> Panel {
    let km = points.clone().any(|(_, m)| m > 1e4);
    let scale = if km { 1e-3 } else { 1.0 };
    Panel {
        y_label: format!(
            "horizontal position error δp ({})",
            if km { "km" } else { "m" }
        ),
        series: vec![Series {
            label: label.to_string(),
            points: points.map(|(t, m)| (t, m * scale)).collect(),
        }],
    }
}
