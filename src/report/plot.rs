//! The report's figures: PNG through plotters' bitmap backend with an embedded
//! DejaVu font, so every machine draws the same pictures.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontStyle;

use crate::error::{Error, Result};

/// Width and height of every figure in pixels.
pub const SIZE: (u32, u32) = (1200, 800);

/// The report's palette (Okabe–Ito, readable by colour-blind readers).
pub mod palette {
    use plotters::style::RGBColor;
    /// Baseline design.
    pub const BASELINE: RGBColor = RGBColor(90, 90, 90);
    /// The paper's published design.
    pub const PAPER: RGBColor = RGBColor(230, 159, 0);
    /// NSGA-II.
    pub const NSGA2: RGBColor = RGBColor(0, 114, 178);
    /// The weighted-sum GA.
    pub const WEIGHTED: RGBColor = RGBColor(213, 94, 0);
    /// A selected design.
    pub const SELECTED: RGBColor = RGBColor(0, 158, 115);
    /// Road profiles.
    pub const ROAD: RGBColor = RGBColor(120, 85, 60);
    /// Further series, in order.
    pub const OTHERS: [RGBColor; 4] = [
        RGBColor(86, 180, 233),
        RGBColor(204, 121, 167),
        RGBColor(0, 0, 0),
        RGBColor(240, 228, 66),
    ];
}

/// The colour of an algorithm or design label.
pub fn color_of(label: &str) -> RGBColor {
    if label == "baseline" {
        palette::BASELINE
    } else if label.contains("paper") {
        palette::PAPER
    } else if label.contains("weighted") {
        palette::WEIGHTED
    } else if label.contains("nsga2") {
        palette::NSGA2
    } else {
        palette::OTHERS[label.bytes().map(|b| b as usize).sum::<usize>() % palette::OTHERS.len()]
    }
}

/// The marker of an algorithm's fronts: dots for NSGA-II, triangles otherwise.
pub fn marker_of(algorithm: &str) -> Marker {
    if algorithm == "nsga2" {
        Marker::Dot
    } else {
        Marker::Triangle
    }
}

fn register_fonts() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

fn err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> Error + '_ {
    move |e| Error::Results {
        path: path.to_path_buf(),
        message: format!("drawing failed: {e}"),
    }
}

/// A named line of `(x, y)` points.
pub struct Line<'a> {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// The points.
    pub points: &'a [(f64, f64)],
    /// Drawn dashed-looking (thinner and lighter) when true.
    pub faint: bool,
}

/// A shaded band: its colour and `(x, low, high)` points.
pub type Band = (RGBColor, Vec<(f64, f64, f64)>);

/// One panel of line plots.
pub struct Panel<'a> {
    /// Panel title.
    pub title: String,
    /// X-axis label with unit.
    pub x_label: String,
    /// Y-axis label with unit.
    pub y_label: String,
    /// The lines.
    pub lines: Vec<Line<'a>>,
    /// X range; the data's if `None`.
    pub x_range: Option<(f64, f64)>,
    /// Shaded bands `(x, low, high)` with their colour, drawn under the lines.
    pub bands: Vec<Band>,
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-300 {
        return (lo - 1.0, hi + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

fn draw_panel(area: &DrawingArea<BitMapBackend, Shift>, p: &Panel, path: &Path) -> Result<()> {
    let (x0, x1) = p
        .x_range
        .unwrap_or_else(|| range(p.lines.iter().flat_map(|l| l.points.iter().map(|q| q.0))));
    let in_x = |x: f64| x >= x0 && x <= x1;
    let (y0, y1) = range(
        p.lines
            .iter()
            .flat_map(|l| l.points.iter().filter(|q| in_x(q.0)).map(|q| q.1))
            .chain(
                p.bands
                    .iter()
                    .flat_map(|b| b.1.iter().flat_map(|q| [q.1, q.2])),
            ),
    );
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(84)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err(path))?;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .light_line_style(RGBColor(235, 235, 235))
        .x_label_formatter(&ticks(x0, x1))
        .y_label_formatter(&ticks(y0, y1))
        .draw()
        .map_err(err(path))?;
    for (color, band) in &p.bands {
        let mut poly: Vec<(f64, f64)> = band.iter().map(|q| (q.0, q.2)).collect();
        poly.extend(band.iter().rev().map(|q| (q.0, q.1)));
        chart
            .draw_series(std::iter::once(Polygon::new(
                poly,
                color.mix(0.18).filled(),
            )))
            .map_err(err(path))?;
    }
    for l in &p.lines {
        let style = if l.faint {
            l.color.mix(0.55).stroke_width(1)
        } else {
            l.color.stroke_width(2)
        };
        let pts: Vec<(f64, f64)> = l
            .points
            .iter()
            .copied()
            .filter(|q| in_x(q.0) && q.1.is_finite())
            .collect();
        chart
            .draw_series(LineSeries::new(pts, style))
            .map_err(err(path))?
            .label(l.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
    }
    if p.lines.iter().any(|l| !l.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 15))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .draw()
            .map_err(err(path))?;
    }
    Ok(())
}

/// Tick labels with as many decimals as the axis span needs (about eight ticks).
fn ticks(lo: f64, hi: f64) -> impl Fn(&f64) -> String {
    let span = (hi - lo).abs().max(1e-300);
    let big = lo.abs().max(hi.abs());
    let step = span / 8.0;
    let decimals = (-step.log10()).ceil().clamp(0.0, 10.0) as usize;
    move |v: &f64| {
        if !(1e-3..1e5).contains(&big) {
            format!("{v:.1e}")
        } else if v.abs() < step * 1e-6 {
            "0".into()
        } else {
            format!("{v:.decimals$}")
        }
    }
}

/// Draws panels stacked vertically into one PNG.
pub fn stacked(path: &Path, title: &str, panels: &[Panel]) -> Result<()> {
    register_fonts();
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let root = root.titled(title, ("sans-serif", 26)).map_err(err(path))?;
    let areas = root.split_evenly((panels.len(), 1));
    for (a, p) in areas.iter().zip(panels) {
        draw_panel(a, p, path)?;
    }
    root.present().map_err(err(path))?;
    Ok(())
}

/// A marker shape for scatter plots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// Small filled circle.
    Dot,
    /// Triangle.
    Triangle,
    /// Large cross.
    Cross,
    /// Large filled square with an outline.
    Square,
    /// Large filled diamond-like circle with an outline.
    Ring,
}

/// A named set of points in every objective.
pub struct Points {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Marker.
    pub marker: Marker,
    /// One vector of objective values per point.
    pub points: Vec<Vec<f64>>,
}

/// Pairwise projections of point sets: one panel per pair of objectives.
pub fn pairwise(
    path: &Path,
    title: &str,
    names: &[String],
    sets: &[Points],
    true_front: Option<&[Vec<f64>]>,
) -> Result<()> {
    register_fonts();
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let root = root.titled(title, ("sans-serif", 26)).map_err(err(path))?;
    let (plots, strip) = root.split_vertically(SIZE.1 as i32 - 90);
    draw_legend(&strip, sets, true_front.is_some(), path)?;
    let root = plots;
    let m = names.len();
    let pairs: Vec<(usize, usize)> = (0..m)
        .flat_map(|a| (a + 1..m).map(move |b| (a, b)))
        .collect();
    let cols = pairs.len().clamp(1, 3);
    let rows = pairs.len().div_ceil(cols);
    let areas = root.split_evenly((rows, cols));
    for (area, &(a, b)) in areas.iter().zip(&pairs) {
        let all = sets
            .iter()
            .flat_map(|s| s.points.iter())
            .chain(true_front.into_iter().flatten());
        let pts: Vec<&Vec<f64>> = all.collect();
        let (x0, x1) = range(pts.iter().map(|p| p[a]));
        let (y0, y1) = range(pts.iter().map(|p| p[b]));
        let (pw, ph) = area.dim_in_pixel();
        let mut chart = ChartBuilder::on(area)
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(84)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err(path))?;
        chart
            .configure_mesh()
            .x_desc(names[a].as_str())
            .y_desc(names[b].as_str())
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .light_line_style(RGBColor(235, 235, 235))
            .x_label_formatter(&ticks(x0, x1))
            .y_label_formatter(&ticks(y0, y1))
            .x_labels(5)
            .draw()
            .map_err(err(path))?;
        if let Some(tf) = true_front {
            let c = RGBColor(150, 150, 150);
            chart
                .draw_series(tf.iter().map(|p| Circle::new((p[a], p[b]), 1, c.filled())))
                .map_err(err(path))?
                .label("true front")
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, c.filled()));
        }
        for s in sets {
            let c = s.color;
            let series = s.points.iter().map(|p| (p[a], p[b]));
            let drawn = match s.marker {
                Marker::Dot => chart.draw_series(
                    series.map(move |q| Circle::new(q, 3, c.mix(0.75).filled()).into_dyn()),
                ),
                Marker::Triangle => chart.draw_series(
                    series.map(move |q| TriangleMarker::new(q, 5, c.filled()).into_dyn()),
                ),
                Marker::Cross => chart.draw_series(
                    series.map(move |q| Cross::new(q, 9, c.stroke_width(3)).into_dyn()),
                ),
                Marker::Square => {
                    // About 7 pixels either side of the point, in data units.
                    let (hx, hy) = (
                        (x1 - x0) * 6.0 / (pw as f64 - 100.0),
                        (y1 - y0) * 6.0 / (ph as f64 - 62.0),
                    );
                    let boxes: Vec<[(f64, f64); 2]> = s
                        .points
                        .iter()
                        .map(|p| [(p[a] - hx, p[b] - hy), (p[a] + hx, p[b] + hy)])
                        .collect();
                    chart
                        .draw_series(
                            boxes
                                .iter()
                                .map(|r| Rectangle::new(*r, BLACK.stroke_width(2))),
                        )
                        .map_err(err(path))?;
                    chart.draw_series(
                        boxes
                            .into_iter()
                            .map(move |r| Rectangle::new(r, c.filled()).into_dyn()),
                    )
                }
                Marker::Ring => {
                    chart
                        .draw_series(
                            s.points
                                .iter()
                                .map(|p| Circle::new((p[a], p[b]), 8, BLACK.stroke_width(2))),
                        )
                        .map_err(err(path))?;
                    chart.draw_series(series.map(move |q| Circle::new(q, 7, c.filled()).into_dyn()))
                }
            }
            .map_err(err(path))?;
            let marker = s.marker;
            drawn
                .label(s.label.as_str())
                .legend(move |(x, y)| match marker {
                    Marker::Triangle => TriangleMarker::new((x + 10, y), 5, c.filled()).into_dyn(),
                    Marker::Cross => Cross::new((x + 10, y), 6, c.stroke_width(3)).into_dyn(),
                    Marker::Square => {
                        Rectangle::new([(x + 4, y - 6), (x + 16, y + 6)], c.filled()).into_dyn()
                    }
                    _ => Circle::new((x + 10, y), 5, c.filled()).into_dyn(),
                });
        }
    }
    root.present().map_err(err(path))?;
    Ok(())
}

/// The legend of a scatter figure, in one row under its panels.
fn draw_legend(
    area: &DrawingArea<BitMapBackend, Shift>,
    sets: &[Points],
    true_front: bool,
    path: &Path,
) -> Result<()> {
    let mut items: Vec<(String, RGBColor, Marker)> = sets
        .iter()
        .map(|s| (s.label.clone(), s.color, s.marker))
        .collect();
    if true_front {
        items.insert(
            0,
            ("true front".into(), RGBColor(150, 150, 150), Marker::Dot),
        );
    }
    let font = ("sans-serif", 15).into_font();
    let total: i32 = items
        .iter()
        .map(|(l, _, _)| 40 + 8 * l.chars().count() as i32)
        .sum();
    let mut x = ((SIZE.0 as i32 - total) / 2).max(10);
    let y = 40;
    for (label, c, marker) in items {
        let p = (x + 10, y);
        match marker {
            Marker::Dot => area.draw(&Circle::new(p, 5, c.filled())),
            Marker::Triangle => area.draw(&TriangleMarker::new(p, 7, c.filled())),
            Marker::Cross => area.draw(&Cross::new(p, 7, c.stroke_width(3))),
            Marker::Square => area.draw(&Rectangle::new(
                [(p.0 - 6, p.1 - 6), (p.0 + 6, p.1 + 6)],
                c.filled(),
            )),
            Marker::Ring => area.draw(&Circle::new(p, 7, c.filled())),
        }
        .map_err(err(path))?;
        area.draw(&Text::new(label.clone(), (x + 24, y - 9), font.clone()))
            .map_err(err(path))?;
        x += 40 + 8 * label.chars().count() as i32;
    }
    Ok(())
}

/// A strip chart: for each category, one dot per value and a bar at their mean.
pub fn strips(
    path: &Path,
    title: &str,
    y_label: &str,
    categories: &[(String, RGBColor, Vec<f64>)],
) -> Result<()> {
    register_fonts();
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let root = root.titled(title, ("sans-serif", 26)).map_err(err(path))?;
    let n = categories.len().max(1);
    let (y0, y1) = range(categories.iter().flat_map(|c| c.2.iter().copied()));
    let mut chart = ChartBuilder::on(&root)
        .margin(20)
        .x_label_area_size(80)
        .y_label_area_size(90)
        .build_cartesian_2d(-0.5f64..(n as f64 - 0.5), y0..y1)
        .map_err(err(path))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_desc(y_label)
        .y_label_formatter(&ticks(y0, y1))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err(path))?;
    // Category labels: one short line per ` · `-separated part, centred under the column.
    let style =
        TextStyle::from(("sans-serif", 14).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
    for (i, (label, _, _)) in categories.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(i as f64, y0));
        for (k, part) in label.split(" · ").enumerate() {
            root.draw(&Text::new(
                part.to_string(),
                (px, py + 8 + 18 * k as i32),
                style.clone(),
            ))
            .map_err(err(path))?;
        }
    }
    for (i, (_, color, values)) in categories.iter().enumerate() {
        let x = i as f64;
        let k = values.len().max(1) as f64;
        chart
            .draw_series(
                values.iter().enumerate().map(|(j, v)| {
                    Circle::new((x - 0.15 + 0.3 * j as f64 / k, *v), 5, color.filled())
                }),
            )
            .map_err(err(path))?;
        if !values.is_empty() {
            let mean = values.iter().sum::<f64>() / values.len() as f64;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(x - 0.3, mean), (x + 0.3, mean)],
                    BLACK.stroke_width(3),
                )))
                .map_err(err(path))?;
        }
    }
    root.present().map_err(err(path))?;
    Ok(())
}
