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

/// One panel: a y label and its lines.
pub struct Panel {
    /// Y-axis label with unit.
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
    let tmp = path.with_extension("tmp.png");
    {
        let h = 260 * panels.len().max(1) as u32 + 40;
        let root = BitMapBackend::new(&tmp, (1000, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(title, ("sans-serif", 22))
            .map_err(|e| e.to_string())?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        for (area, p) in areas.iter().zip(panels) {
            let pts = p.series.iter().flat_map(|s| s.points.iter());
            let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
            for &(x, y) in pts {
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
            let pad = ((y1 - y0) * 0.05)
                .max(1e-12 * y1.abs().max(y0.abs()))
                .max(1e-300);
            let (y0, y1) = if y1 - y0 <= 0.0 {
                (y0 - 1.0, y1 + 1.0)
            } else {
                (y0 - pad, y1 + pad)
            };
            let mut chart = ChartBuilder::on(area)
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
            for (i, s) in p.series.iter().enumerate() {
                let c = COLOURS[i % COLOURS.len()];
                chart
                    .draw_series(LineSeries::new(s.points.iter().copied(), c.stroke_width(2)))
                    .map_err(|e| e.to_string())?
                    .label(s.label.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(|e| e.to_string())?;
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
            one("δL (arcmin)", series(rows, "latitude", |r| r.dlat_arcmin)),
            one("δλ (arcmin)", series(rows, "longitude", |r| r.dlon_arcmin)),
            one("δp (m)", series(rows, "position", |r| r.dpos_m)),
        ],
    )?;
    draw(
        &dir.join("attitude.png"),
        &format!("{name}: body attitude error"),
        &[Panel {
            y_label: "arcsec".to_string(),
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
            y_label: "m/s".to_string(),
            series: vec![
                series(rows, "east", |r| r.dve_m_per_s),
                series(rows, "north", |r| r.dvn_m_per_s),
                series(rows, "up", |r| r.dvu_m_per_s),
            ],
        }],
    )
}
