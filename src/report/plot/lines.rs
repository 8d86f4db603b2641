//! Line panels on linear or log–log axes, laid out in a grid (one column:
//! stacked): time histories, convergence curves and frequency responses.

use std::path::Path;

use plotters::prelude::*;

use super::{
    color, draw_segments, draw_series_legend, err, house_mesh, px, range, render, ticks, width,
    Area, Band, Line,
};

/// The axes of a panel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Axes {
    /// Linear axes; the x range is the data's where `None`.
    Linear(Option<(f64, f64)>),
    /// Logarithmic x and y over this x range; points with a non-positive y
    /// are left out.
    LogLog((f64, f64)),
    /// Logarithmic x over this range (positive), linear y over the data's range
    /// (bands included).
    LogX((f64, f64)),
}

/// One panel of lines.
pub struct Panel<'a> {
    /// Panel title.
    pub title: String,
    /// X-axis label with unit.
    pub x_label: String,
    /// Y-axis label with unit.
    pub y_label: String,
    /// The lines; only labelled lines enter the legend.
    pub lines: Vec<Line<'a>>,
    /// Linear or log–log, and the x range.
    pub axes: Axes,
    /// Shaded bands `(x, low, high)` with their colour, drawn under the lines.
    pub bands: Vec<Band>,
}

/// How a panel of each kind of axes is drawn: caption and label sizes,
/// margins, line widths and where the legend goes.
struct Look {
    caption: i32,
    margin: i32,
    label_areas: (i32, i32),
    text: (i32, i32),
    widths: (u32, u32),
    faint_mix: f64,
    /// The legend: in the upper right (else the lower left), and its font,
    /// margin and entry width.
    legend: (bool, (i32, i32, i32)),
}

const LINEAR: Look = Look {
    caption: 22,
    margin: 12,
    label_areas: (48, 84),
    text: (15, 17),
    widths: (1, 2),
    faint_mix: 0.6,
    legend: (true, (15, 8, 30)),
};

const LOG: Look = Look {
    caption: 20,
    margin: 10,
    label_areas: (44, 80),
    text: (14, 16),
    widths: (2, 3),
    faint_mix: 1.0,
    legend: (false, (13, 6, 28)),
};

/// Draws panels in a grid of `columns` into one PNG.
pub fn grid(
    path: &Path,
    title: &str,
    columns: usize,
    panels: &[Panel],
) -> Result<(), crate::Error> {
    render(path, title, |root| {
        let rows = panels.len().div_ceil(columns.max(1));
        let areas = root.split_evenly((rows.max(1), columns.max(1)));
        for (a, p) in areas.iter().zip(panels) {
            draw_panel(a, p, path)?;
        }
        Ok(())
    })
}

/// Draws panels stacked vertically into one PNG.
pub fn stacked(path: &Path, title: &str, panels: &[Panel]) -> Result<(), crate::Error> {
    grid(path, title, 1, panels)
}

fn draw_panel(area: &Area, p: &Panel, path: &Path) -> Result<(), crate::Error> {
    let look = match p.axes {
        Axes::Linear(_) => &LINEAR,
        Axes::LogLog(_) | Axes::LogX(_) => &LOG,
    };
    let (x0, x1) = match p.axes {
        Axes::Linear(r) => {
            r.unwrap_or_else(|| range(p.lines.iter().flat_map(|l| l.points.iter().map(|q| q.0))))
        }
        Axes::LogLog(r) | Axes::LogX(r) => r,
    };
    let log = matches!(p.axes, Axes::LogLog(_));
    let shown = |q: &(f64, f64)| q.0 >= x0 && q.0 <= x1 && (!log || q.1 > 0.0);
    let builder = || {
        let mut b = ChartBuilder::on(area);
        b.caption(&p.title, ("sans-serif", px(look.caption)))
            .margin(px(look.margin))
            .x_label_area_size(px(look.label_areas.0))
            .y_label_area_size(px(look.label_areas.1));
        b
    };
    if log {
        let (mut y0, mut y1) = (f64::INFINITY, 0.0f64);
        for q in p.lines.iter().flat_map(|l| l.points.iter()) {
            if shown(q) && q.1.is_finite() {
                y0 = y0.min(q.1);
                y1 = y1.max(q.1);
            }
        }
        if !(y0.is_finite() && y1 > 0.0) {
            (y0, y1) = (1e-3, 1.0);
        }
        // A little room above and below, in decades.
        let (y0, y1) = (y0 / 1.5, y1 * 1.5);
        let mut chart = builder()
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(err(path))?;
        house_mesh(
            &mut chart.configure_mesh(),
            look.text,
            RGBColor(225, 225, 225),
        )
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        // No minor lines: on a log axis they crowd into a grey band.
        .light_line_style(WHITE.mix(0.0))
        .y_labels(6)
        .x_label_formatter(&|v| {
            if *v >= 1.0 {
                format!("{v:.0}")
            } else {
                format!("{v:.1}")
            }
        })
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(err(path))?;
        draw_lines(&mut chart, p, look, &shown, path)
    } else {
        let (y0, y1) = range(
            p.lines
                .iter()
                .flat_map(|l| l.points.iter().filter(|q| shown(q)).map(|q| q.1))
                .chain(
                    p.bands
                        .iter()
                        .flat_map(|b| b.1.iter().flat_map(|q| [q.1, q.2])),
                ),
        );
        if matches!(p.axes, Axes::LogX(_)) {
            let mut chart = builder()
                .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                .map_err(err(path))?;
            house_mesh(
                &mut chart.configure_mesh(),
                look.text,
                RGBColor(225, 225, 225),
            )
            .x_desc(p.x_label.as_str())
            .y_desc(p.y_label.as_str())
            .light_line_style(WHITE.mix(0.0))
            .x_label_formatter(&|v| {
                if *v >= 1e4 {
                    format!("{:.0}k", v / 1e3)
                } else {
                    format!("{v:.0}")
                }
            })
            .y_label_formatter(&ticks(y0, y1))
            .draw()
            .map_err(err(path))?;
            draw_bands(&mut chart, p, path)?;
            return draw_lines(&mut chart, p, look, &shown, path);
        }
        let mut chart = builder()
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err(path))?;
        house_mesh(
            &mut chart.configure_mesh(),
            look.text,
            RGBColor(220, 220, 220),
        )
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .x_label_formatter(&ticks(x0, x1))
        .y_label_formatter(&ticks(y0, y1))
        .draw()
        .map_err(err(path))?;
        draw_bands(&mut chart, p, path)?;
        draw_lines(&mut chart, p, look, &shown, path)
    }
}

/// The panel's shaded bands, each between its lower and upper values.
fn draw_bands<'a, X, Y>(
    chart: &mut ChartContext<'a, BitMapBackend<'a>, Cartesian2d<X, Y>>,
    p: &Panel,
    path: &Path,
) -> Result<(), crate::Error>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (c, band) in &p.bands {
        let mut poly: Vec<(f64, f64)> = band.iter().map(|q| (q.0, q.2)).collect();
        poly.extend(band.iter().rev().map(|q| (q.0, q.1)));
        chart
            .draw_series(std::iter::once(Polygon::new(
                poly,
                color(*c).mix(0.18).filled(),
            )))
            .map_err(err(path))?;
    }
    Ok(())
}

/// The panel's lines (the points `shown` keeps, finite) and, where a line is
/// labelled, the legend.
fn draw_lines<'a, X, Y>(
    chart: &mut ChartContext<'a, BitMapBackend<'a>, Cartesian2d<X, Y>>,
    p: &Panel,
    look: &Look,
    shown: &dyn Fn(&(f64, f64)) -> bool,
    path: &Path,
) -> Result<(), crate::Error>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for l in &p.lines {
        let style = if l.faint {
            color(l.color)
                .mix(look.faint_mix)
                .stroke_width(width(look.widths.0))
        } else {
            color(l.color).stroke_width(width(look.widths.1))
        };
        let pts: Vec<(f64, f64)> = l
            .points
            .iter()
            .copied()
            .filter(|q| shown(q) && q.1.is_finite())
            .collect();
        draw_segments(chart, &pts, style, &l.label, path)?;
    }
    if p.lines.iter().any(|l| !l.label.is_empty()) {
        let position = if look.legend.0 {
            SeriesLabelPosition::UpperRight
        } else {
            SeriesLabelPosition::LowerLeft
        };
        draw_series_legend(chart, position, look.legend.1, path)?;
    }
    Ok(())
}
