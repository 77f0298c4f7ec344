//! `DIR/axis_map.png` of an axis sweep: each point's CEP95 of the final horizontal position
//! error against its table axis, on a Lambert azimuthal equal-area map of the upper
//! hemisphere of b (the paper's Fig. 2, generalised from one residual to the whole error
//! budget the campaign draws). One panel per scheme, rate and dwell.
//!
//! The map: an axis (x, y, z) with z ≥ 0 (−U is taken for U: they modulate alike) lands at
//! `√(2(1 − z))·(x, y)/√(x² + y²)`, so the pole is the centre, the horizon the circle of
//! radius √2, and equal areas of directions stay equal (docs/physics.md §11, the axis sweep).

use std::path::Path;

use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use super::stats::Point;

/// The map position of axis `u` (any length, either sign).
pub fn lambert(u: [f64; 3]) -> (f64, f64) {
    let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    let s = if u[2] < 0.0 { -1.0 / n } else { 1.0 / n };
    let (x, y, z) = (u[0] * s, u[1] * s, u[2] * s);
    let h = (x * x + y * y).sqrt();
    if h == 0.0 {
        return (0.0, 0.0);
    }
    let rho = (2.0 * (1.0 - z)).max(0.0).sqrt();
    (rho * x / h, rho * y / h)
}

/// The panels: points grouped by their table apart from the axis, in the grid's order.
fn groups(points: &[Point]) -> Vec<(String, Vec<&Point>)> {
    let mut out: Vec<(String, Vec<&Point>)> = Vec::new();
    for p in points {
        let Some(t) = &p.table else { continue };
        let key = format!(
            "{}, {} °/s, dwell {} s",
            t.scheme, t.rate_deg_per_s, t.dwell_s
        );
        match out.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(p),
            None => out.push((key, vec![p])),
        }
    }
    out
}

/// Whether `points` sweep the axis (two or more directions at one table setting).
pub fn is_axis_sweep(points: &[Point]) -> bool {
    groups(points).iter().any(|(_, v)| v.len() > 1)
}

/// Draws the map into `path` (written via a temporary name).
pub fn draw(path: &Path, title: &str, points: &[Point]) -> Result<(), String> {
    let panels = groups(points);
    let cep = |p: &Point| p.final_.dpos_m.cep95.max(1e-6).log10();
    let lo = points.iter().map(cep).fold(f64::INFINITY, f64::min);
    let hi = points.iter().map(cep).fold(f64::NEG_INFINITY, f64::max);
    let hi = if hi > lo { hi } else { lo + 1.0 };
    let cols = panels.len().clamp(1, 3);
    let rows = panels.len().div_ceil(cols).max(1);
    let tmp = path.with_extension("tmp.png");
    {
        let (pw, ph) = (460u32, 500u32);
        let root = BitMapBackend::new(&tmp, (pw * cols as u32 + 130, ph * rows as u32 + 40))
            .into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(title, ("sans-serif", 20))
            .map_err(|e| e.to_string())?;
        let (maps, bar) = root.split_horizontally(pw * cols as u32);
        let areas = maps.split_evenly((rows, cols));
        for (area, (key, pts)) in areas.iter().zip(&panels) {
            let mut chart = ChartBuilder::on(area)
                .caption(key, ("sans-serif", 15))
                .margin(14)
                .x_label_area_size(30)
                .y_label_area_size(40)
                .build_cartesian_2d(-1.5f64..1.5, -1.5f64..1.5)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc("x_b (equal-area map; centre: z_b)")
                .y_desc("y_b")
                .draw()
                .map_err(|e| e.to_string())?;
            // The horizon, and the circles of 30° and 60° from the pole.
            for (deg, style) in [
                (90.0f64, BLACK.stroke_width(1)),
                (60.0, RGBColor(190, 190, 190).stroke_width(1)),
                (30.0, RGBColor(190, 190, 190).stroke_width(1)),
            ] {
                let r = (2.0 * (1.0 - deg.to_radians().cos())).sqrt();
                let ring = (0..=120).map(|k| {
                    let a = f64::from(k) * core::f64::consts::TAU / 120.0;
                    (r * a.cos(), r * a.sin())
                });
                chart
                    .draw_series(LineSeries::new(ring, style))
                    .map_err(|e| e.to_string())?;
            }
            let best = pts
                .iter()
                .min_by(|a, b| a.final_.dpos_m.cep95.total_cmp(&b.final_.dpos_m.cep95));
            for p in pts {
                let Some(t) = &p.table else { continue };
                let c = ViridisRGB::get_color_normalized(cep(p), lo, hi);
                chart
                    .draw_series(std::iter::once(Circle::new(
                        lambert(t.axis_b),
                        6,
                        c.filled(),
                    )))
                    .map_err(|e| e.to_string())?;
            }
            if let Some(t) = best.and_then(|p| p.table.as_ref()) {
                chart
                    .draw_series(std::iter::once(Circle::new(
                        lambert(t.axis_b),
                        10,
                        BLACK.stroke_width(2),
                    )))
                    .map_err(|e| e.to_string())?;
            }
        }
        // The colour bar: log10 of CEP95, the best point ringed.
        let steps = 100;
        for k in 0..steps {
            let v = hi - (hi - lo) * f64::from(k) / f64::from(steps);
            let y = 60 + 3 * k;
            bar.draw(&Rectangle::new(
                [(20, y), (44, y + 3)],
                ViridisRGB::get_color_normalized(v, lo, hi).filled(),
            ))
            .map_err(|e| e.to_string())?;
        }
        let font = ("sans-serif", 13).into_font().color(&BLACK);
        for (y, v) in [(54, hi), (60 + 3 * steps, lo)] {
            bar.draw(&Text::new(
                format!("{:.3} m", 10f64.powf(v)),
                (48, y),
                font.clone(),
            ))
            .map_err(|e| e.to_string())?;
        }
        bar.draw(&Text::new("CEP95", (16, 30), font.clone()))
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    std::fs::rename(&tmp, path).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_keeps_areas_and_folds_the_lower_hemisphere() {
        // Pole at the centre, horizon at √2, U and −U on the same spot; the radius of the
        // cap of half-angle α is 2·sin(α/2), so the cap's map area π·4sin²(α/2) equals its
        // solid angle 2π(1 − cos α): equal areas stay equal.
        assert_eq!(lambert([0.0, 0.0, 2.0]), (0.0, 0.0));
        let (x, y) = lambert([1.0, 0.0, 0.0]);
        assert!((x - 2f64.sqrt()).abs() < 1e-15 && y.abs() < 1e-15);
        assert_eq!(lambert([0.3, -0.4, 0.5]), lambert([-0.3, 0.4, -0.5]));
        for alpha in [0.1f64, 0.7, 1.2] {
            let (x, y) = lambert([alpha.sin(), 0.0, alpha.cos()]);
            let map_area = core::f64::consts::PI * (x * x + y * y);
            let solid = core::f64::consts::TAU * (1.0 - alpha.cos());
            assert!((map_area - solid).abs() < 1e-12, "{alpha}");
        }
    }
}
