//! Heat maps with each cell's value written in it and a diverging colour
//! scale per panel (the speed × class map).

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{err, house_mesh, px, render, width};
use crate::error::Result;

/// One heat map: `values[row][column]` with their labels, and cells to mark.
pub struct HeatPanel {
    /// Panel title.
    pub title: String,
    /// X-axis label.
    pub x_label: String,
    /// Y-axis label.
    pub y_label: String,
    /// One label per column.
    pub columns: Vec<String>,
    /// One label per row, bottom to top.
    pub rows: Vec<String>,
    /// The values, `values[row][column]`.
    pub values: Vec<Vec<f64>>,
    /// Cells drawn with a cross (for instance: the design breaks a limit there).
    pub marked: Vec<Vec<bool>>,
}

/// The diverging colour of `v` on a scale of ±`scale`: vermillion below 0,
/// white at 0, blue above.
fn diverging(v: f64, scale: f64) -> RGBColor {
    if !v.is_finite() {
        return RGBColor(200, 200, 200);
    }
    let t = (v / scale.max(1e-12)).clamp(-1.0, 1.0);
    let (end, t) = if t < 0.0 {
        ((213.0, 94.0, 0.0), -t)
    } else {
        ((0.0, 114.0, 178.0), t)
    };
    let mix = |e: f64| (255.0 + (e - 255.0) * t).round() as u8;
    RGBColor(mix(end.0), mix(end.1), mix(end.2))
}

/// Draws heat maps side by side into one PNG, each cell with its value
/// written in it; one colour scale (±the largest |value|) per panel.
pub fn heat_maps(path: &Path, title: &str, panels: &[HeatPanel]) -> Result<()> {
    render(path, title, |root| {
        let areas = root.split_evenly((panels.len().max(1), 1));
        for (area, p) in areas.iter().zip(panels) {
            let (nx, ny) = (p.columns.len().max(1), p.rows.len().max(1));
            let scale = p
                .values
                .iter()
                .flatten()
                .filter(|v| v.is_finite())
                .fold(0.0f64, |m, v| m.max(v.abs()));
            let mut chart = ChartBuilder::on(area)
                .caption(&p.title, ("sans-serif", px(20)))
                .margin(px(8))
                .x_label_area_size(px(40))
                .y_label_area_size(px(70))
                .build_cartesian_2d(0f64..nx as f64, 0f64..ny as f64)
                .map_err(err(path))?;
            let (cols, rows) = (p.columns.clone(), p.rows.clone());
            house_mesh(
                &mut chart.configure_mesh(),
                (14, 16),
                RGBColor(220, 220, 220),
            )
            .disable_mesh()
            .x_desc(p.x_label.as_str())
            .y_desc(p.y_label.as_str())
            .x_labels(nx * 2 + 1)
            .y_labels(ny * 2 + 1)
            .x_label_formatter(&move |v| {
                let k = v - 0.5;
                if (k - k.round()).abs() < 1e-6 && k >= 0.0 {
                    cols.get(k.round() as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_label_formatter(&move |v| {
                let k = v - 0.5;
                if (k - k.round()).abs() < 1e-6 && k >= 0.0 {
                    rows.get(k.round() as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .draw()
            .map_err(err(path))?;
            let text = TextStyle::from(("sans-serif", px(13)).into_font())
                .pos(Pos::new(HPos::Center, VPos::Center));
            for (r, row) in p.values.iter().enumerate() {
                for (c, v) in row.iter().enumerate() {
                    let (x, y) = (c as f64, r as f64);
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [(x, y), (x + 1.0, y + 1.0)],
                            diverging(*v, scale).filled(),
                        )))
                        .map_err(err(path))?;
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [(x, y), (x + 1.0, y + 1.0)],
                            WHITE.stroke_width(width(1)),
                        )))
                        .map_err(err(path))?;
                    let marked = p
                        .marked
                        .get(r)
                        .and_then(|m| m.get(c))
                        .copied()
                        .unwrap_or(false);
                    let label = if marked {
                        format!("{v:+.1} ×")
                    } else {
                        format!("{v:+.1}")
                    };
                    chart
                        .draw_series(std::iter::once(Text::new(
                            label,
                            (x + 0.5, y + 0.5),
                            text.clone(),
                        )))
                        .map_err(err(path))?;
                }
            }
        }
        Ok(())
    })
}
