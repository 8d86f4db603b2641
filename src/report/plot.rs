//! Drawing: stacked line panels, pairwise scatter projections and strip charts
//! as PNG, through plotters' bitmap backend with an embedded DejaVu font, so
//! every machine draws the same pictures.
//!
//! Every figure is drawn at [`SUPERSAMPLE`] times its size and averaged down,
//! so lines and text are anti-aliased: a dense time history (15 000 samples
//! across 1 100 pixels) reads as a smooth curve instead of a staircase of
//! pixel-snapped one-pixel segments.

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontStyle;

use crate::error::{Error, Result};
use crate::style::{Marker, Rgb};

/// Width and height of every figure in pixels.
pub const SIZE: (u32, u32) = (1200, 800);

/// How many times larger than [`SIZE`] a figure is drawn before it is averaged down.
pub const SUPERSAMPLE: u32 = 3;

/// A length in output pixels, in drawing pixels.
const fn px(v: i32) -> i32 {
    v * SUPERSAMPLE as i32
}

/// A line width in output pixels, in drawing pixels.
const fn width(v: u32) -> u32 {
    v * SUPERSAMPLE
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

fn color(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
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

/// Draws a figure at [`SUPERSAMPLE`]× into memory, averages it down to [`SIZE`]
/// and writes the PNG.
fn render(path: &Path, title: &str, draw: impl FnOnce(&Area) -> Result<()>) -> Result<()> {
    register_fonts();
    let (w, h) = (SIZE.0 * SUPERSAMPLE, SIZE.1 * SUPERSAMPLE);
    let mut big = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut big, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err(path))?;
        // The title in a band of its own, centred on its middle line (plotters'
        // `titled` anchors the glyphs' top, which the enlarged font overshoots).
        let (band, body) = root.split_vertically(px(44));
        let style = TextStyle::from(("sans-serif", px(26)).into_font())
            .pos(Pos::new(HPos::Center, VPos::Center));
        band.draw(&Text::new(
            title.to_string(),
            (px(SIZE.0 as i32) / 2, px(24)),
            style,
        ))
        .map_err(err(path))?;
        draw(&body)?;
        root.present().map_err(err(path))?;
    }
    let s = SUPERSAMPLE as usize;
    let (ow, oh) = (SIZE.0 as usize, SIZE.1 as usize);
    let mut small = vec![0u8; ow * oh * 3];
    for y in 0..oh {
        for x in 0..ow {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..s {
                    let row = (y * s + dy) * w as usize;
                    for dx in 0..s {
                        sum += big[(row + x * s + dx) * 3 + c] as u32;
                    }
                }
                let n = (s * s) as u32;
                small[(y * ow + x) * 3 + c] = ((sum + n / 2) / n) as u8;
            }
        }
    }
    let mut out = BitMapBackend::new(path, SIZE);
    out.blit_bitmap((0, 0), SIZE, &small).map_err(err(path))?;
    out.present().map_err(err(path))?;
    Ok(())
}

/// A named line of `(x, y)` points.
pub struct Line<'a> {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: Rgb,
    /// The points.
    pub points: &'a [(f64, f64)],
    /// Drawn thinner and lighter when true (a reference such as the baseline).
    pub faint: bool,
}

/// A shaded band: its colour and `(x, low, high)` points.
pub type Band = (Rgb, Vec<(f64, f64, f64)>);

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

fn draw_panel(area: &Area, p: &Panel, path: &Path) -> Result<()> {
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
        .caption(&p.title, ("sans-serif", px(22)))
        .margin(px(12))
        .x_label_area_size(px(48))
        .y_label_area_size(px(84))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err(path))?;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style(("sans-serif", px(15)))
        .axis_desc_style(("sans-serif", px(17)))
        .bold_line_style(RGBColor(220, 220, 220).stroke_width(width(1)))
        .light_line_style(RGBColor(240, 240, 240).stroke_width(width(1)))
        .axis_style(BLACK.stroke_width(width(1)))
        .x_label_formatter(&ticks(x0, x1))
        .y_label_formatter(&ticks(y0, y1))
        .draw()
        .map_err(err(path))?;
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
    for l in &p.lines {
        let style = if l.faint {
            color(l.color).mix(0.6).stroke_width(width(1))
        } else {
            color(l.color).stroke_width(width(2))
        };
        let pts: Vec<(f64, f64)> = l
            .points
            .iter()
            .copied()
            .filter(|q| in_x(q.0) && q.1.is_finite())
            .collect();
        draw_segments(&mut chart, &pts, style, &l.label, path)?;
    }
    if p.lines.iter().any(|l| !l.label.is_empty()) {
        draw_series_legend(
            &mut chart,
            SeriesLabelPosition::UpperRight,
            (15, 8, 30),
            path,
        )?;
    }
    Ok(())
}

/// The legend of a chart's labelled series in a framed, nearly opaque box;
/// font size, margin and entry width in output pixels.
fn draw_series_legend<'a, X, Y>(
    chart: &mut ChartContext<'a, BitMapBackend<'a>, Cartesian2d<X, Y>>,
    position: SeriesLabelPosition,
    (font, margin, area): (i32, i32, i32),
    path: &Path,
) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    chart
        .configure_series_labels()
        .position(position)
        .label_font(("sans-serif", px(font)))
        .margin(px(margin))
        .legend_area_size(px(area))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180).stroke_width(width(1)))
        .draw()
        .map_err(err(path))
}

/// Draws a line one element per segment: plotters fills a wide polyline as one
/// polygon around the whole path, and where a jagged signal makes that polygon
/// cross itself the overlaps are left unfilled (a hollow, doubled line). A
/// single segment's outline is a convex quad and fills solid; a dot of the
/// line's width at each vertex rounds the joints. A non-empty `label` enters
/// the legend.
fn draw_segments<X, Y>(
    chart: &mut ChartContext<'_, BitMapBackend<'_>, Cartesian2d<X, Y>>,
    pts: &[(f64, f64)],
    style: ShapeStyle,
    label: &str,
    path: &Path,
) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let w = style.stroke_width as i32;
    let series = chart
        .draw_series(
            pts.windows(2)
                .map(|s| PathElement::new(vec![s[0], s[1]], style)),
        )
        .map_err(err(path))?;
    if !label.is_empty() {
        series
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + px(24), y)], style));
    }
    if w > 2 {
        let joint = ShapeStyle {
            filled: true,
            ..style
        };
        chart
            .draw_series(pts.iter().map(|p| Circle::new(*p, w / 2, joint)))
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
    render(path, title, |root| {
        let areas = root.split_evenly((panels.len().max(1), 1));
        for (a, p) in areas.iter().zip(panels) {
            draw_panel(a, p, path)?;
        }
        Ok(())
    })
}

/// A named set of points in every objective.
pub struct Points {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: Rgb,
    /// Marker.
    pub marker: Marker,
    /// One vector of objective values per point.
    pub points: Vec<Vec<f64>>,
}

/// One layer of a marker, in pixel offsets from its point (drawing pixels).
enum Prim {
    Circle(i32, ShapeStyle),
    Triangle(i32, ShapeStyle),
    Polygon(Vec<(i32, i32)>, ShapeStyle),
    Cross(i32, ShapeStyle),
    Square(i32, ShapeStyle),
}

/// The layers of a marker: under the large ones, a black outline.
fn layers(marker: Marker, c: RGBColor) -> Vec<Prim> {
    match marker {
        Marker::Dot => vec![Prim::Circle(px(3), c.mix(0.75).filled())],
        Marker::Triangle => vec![Prim::Triangle(px(5), c.mix(0.85).filled())],
        Marker::Diamond => vec![Prim::Polygon(
            vec![(0, -px(5)), (px(5), 0), (0, px(5)), (-px(5), 0)],
            c.mix(0.85).filled(),
        )],
        Marker::Cross => vec![Prim::Cross(px(8), c.stroke_width(width(3)))],
        Marker::Square => vec![
            Prim::Square(px(7), BLACK.filled()),
            Prim::Square(px(5), c.filled()),
        ],
        Marker::Ring => vec![
            Prim::Circle(px(9), BLACK.filled()),
            Prim::Circle(px(7), c.filled()),
        ],
    }
}

/// Draws a marker at each point of a chart, layer by layer.
fn draw_markers<DB: DrawingBackend>(
    chart: &mut ChartContext<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    points: &[(f64, f64)],
    marker: Marker,
    c: RGBColor,
    path: &Path,
) -> Result<()> {
    let at = |p: &(f64, f64)| EmptyElement::at(*p);
    for prim in layers(marker, c) {
        match prim {
            Prim::Circle(r, s) => chart
                .draw_series(points.iter().map(|p| at(p) + Circle::new((0, 0), r, s)))
                .map(|_| ()),
            Prim::Triangle(r, s) => chart
                .draw_series(
                    points
                        .iter()
                        .map(|p| at(p) + TriangleMarker::new((0, 0), r, s)),
                )
                .map(|_| ()),
            Prim::Polygon(v, s) => chart
                .draw_series(points.iter().map(|p| at(p) + Polygon::new(v.clone(), s)))
                .map(|_| ()),
            Prim::Cross(r, s) => chart
                .draw_series(points.iter().map(|p| at(p) + Cross::new((0, 0), r, s)))
                .map(|_| ()),
            Prim::Square(r, s) => chart
                .draw_series(
                    points
                        .iter()
                        .map(|p| at(p) + Rectangle::new([(-r, -r), (r, r)], s)),
                )
                .map(|_| ()),
        }
        .map_err(err(path))?;
    }
    Ok(())
}

/// Draws one marker at a pixel position of an area (legends).
fn draw_marker_at(
    area: &Area,
    p: (i32, i32),
    marker: Marker,
    c: RGBColor,
    path: &Path,
) -> Result<()> {
    let at = || EmptyElement::at(p);
    for prim in layers(marker, c) {
        match prim {
            Prim::Circle(r, s) => area.draw(&(at() + Circle::new((0, 0), r, s))),
            Prim::Triangle(r, s) => area.draw(&(at() + TriangleMarker::new((0, 0), r, s))),
            Prim::Polygon(v, s) => area.draw(&(at() + Polygon::new(v, s))),
            Prim::Cross(r, s) => area.draw(&(at() + Cross::new((0, 0), r, s))),
            Prim::Square(r, s) => area.draw(&(at() + Rectangle::new([(-r, -r), (r, r)], s))),
        }
        .map_err(err(path))?;
    }
    Ok(())
}

/// Pairwise projections of point sets: one panel per pair of objectives, with
/// the legend in one row under them.
pub fn pairwise(
    path: &Path,
    title: &str,
    names: &[String],
    sets: &[Points],
    true_front: Option<&[Vec<f64>]>,
) -> Result<()> {
    render(path, title, |root| {
        let h = root.dim_in_pixel().1 as i32;
        let (plots, strip) = root.split_vertically(h - px(64));
        draw_legend(&strip, sets, true_front.is_some(), path)?;
        let m = names.len();
        let pairs: Vec<(usize, usize)> = (0..m)
            .flat_map(|a| (a + 1..m).map(move |b| (a, b)))
            .collect();
        let cols = pairs.len().clamp(1, 3);
        let rows = pairs.len().div_ceil(cols).max(1);
        let areas = plots.split_evenly((rows, cols));
        for (area, &(a, b)) in areas.iter().zip(&pairs) {
            let pts: Vec<&Vec<f64>> = sets
                .iter()
                .flat_map(|s| s.points.iter())
                .chain(true_front.into_iter().flatten())
                .collect();
            let (x0, x1) = range(pts.iter().map(|p| p[a]));
            let (y0, y1) = range(pts.iter().map(|p| p[b]));
            let mut chart = ChartBuilder::on(area)
                .margin(px(14))
                .x_label_area_size(px(48))
                .y_label_area_size(px(84))
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(err(path))?;
            chart
                .configure_mesh()
                .x_desc(names[a].as_str())
                .y_desc(names[b].as_str())
                .label_style(("sans-serif", px(14)))
                .axis_desc_style(("sans-serif", px(16)))
                .bold_line_style(RGBColor(220, 220, 220).stroke_width(width(1)))
                .light_line_style(RGBColor(240, 240, 240).stroke_width(width(1)))
                .axis_style(BLACK.stroke_width(width(1)))
                .x_label_formatter(&ticks(x0, x1))
                .y_label_formatter(&ticks(y0, y1))
                .x_labels(5)
                .draw()
                .map_err(err(path))?;
            if let Some(tf) = true_front {
                let c = RGBColor(150, 150, 150);
                chart
                    .draw_series(
                        tf.iter()
                            .map(|p| Circle::new((p[a], p[b]), px(1), c.filled())),
                    )
                    .map_err(err(path))?;
            }
            for s in sets {
                let c = color(s.color);
                let marker = s.marker;
                let pts: Vec<(f64, f64)> = s.points.iter().map(|p| (p[a], p[b])).collect();
                draw_markers(&mut chart, &pts, marker, c, path)?;
            }
        }
        Ok(())
    })
}

/// The legend of a scatter figure, in one row under its panels.
fn draw_legend(area: &Area, sets: &[Points], true_front: bool, path: &Path) -> Result<()> {
    let mut items: Vec<(String, RGBColor, Marker)> = sets
        .iter()
        .map(|s| (s.label.clone(), color(s.color), s.marker))
        .collect();
    if true_front {
        items.insert(
            0,
            ("true front".into(), RGBColor(150, 150, 150), Marker::Dot),
        );
    }
    let font = ("sans-serif", px(15)).into_font();
    let style = TextStyle::from(font.clone()).pos(Pos::new(HPos::Left, VPos::Center));
    let advance = |l: &str| -> i32 {
        let text = area
            .estimate_text_size(l, &style)
            .map(|s| s.0 as i32)
            .unwrap_or(px(8) * l.chars().count() as i32);
        px(24) + text + px(22)
    };
    // As many items per row as fit, each row centred.
    let width = area.dim_in_pixel().0 as i32 - px(20);
    let mut rows: Vec<Vec<(String, RGBColor, Marker)>> = vec![Vec::new()];
    let mut used = 0;
    for item in items {
        let a = advance(&item.0);
        if used + a > width && !rows.last().expect("one row").is_empty() {
            rows.push(Vec::new());
            used = 0;
        }
        used += a;
        rows.last_mut().expect("one row").push(item);
    }
    let row_height = px(26);
    let top = (area.dim_in_pixel().1 as i32 - row_height * rows.len() as i32) / 2 + row_height / 2;
    for (r, row) in rows.iter().enumerate() {
        let total: i32 = row.iter().map(|i| advance(&i.0)).sum();
        let mut x = ((area.dim_in_pixel().0 as i32 - total) / 2).max(px(10));
        let y = top + row_height * r as i32;
        for (label, c, marker) in row {
            draw_marker_at(area, (x + px(10), y), *marker, *c, path)?;
            area.draw(&Text::new(label.clone(), (x + px(24), y), style.clone()))
                .map_err(err(path))?;
            x += advance(label);
        }
    }
    Ok(())
}

/// One category of a strip chart: its label (parts separated by ` · ` go on
/// separate lines), colour and values.
pub type Category = (String, Rgb, Vec<f64>);

/// A strip chart in panels side by side, each with its own y axis: for each
/// category one dot per value, a box between the quartiles, whiskers to the
/// extremes and a bar at the median.
pub fn strips(
    path: &Path,
    title: &str,
    y_label: &str,
    panels: &[(String, Vec<Category>)],
) -> Result<()> {
    render(path, title, |root| {
        // More than four categories a panel: the panels one above the other,
        // each the whole width, so that every label fits on a line or two.
        if panels.iter().any(|p| p.1.len() > 4) {
            let rows = root.split_evenly((panels.len(), 1));
            for (area, (panel_title, categories)) in rows.iter().zip(panels) {
                strip_panel(area, panel_title, y_label, categories, path, true)?;
            }
            return Ok(());
        }
        // Each panel's width: its categories plus one, for its own axis.
        let weight = |p: &(String, Vec<Category>)| p.1.len() as f64 + 1.0;
        let mut rest = root.clone();
        for (k, (panel_title, categories)) in panels.iter().enumerate() {
            let area = if k + 1 == panels.len() {
                rest.clone()
            } else {
                let share = weight(&panels[k]) / panels[k..].iter().map(weight).sum::<f64>();
                let (left, right) =
                    rest.split_horizontally((rest.dim_in_pixel().0 as f64 * share).round() as i32);
                rest = right;
                left
            };
            strip_panel(
                &area,
                panel_title,
                if k == 0 { y_label } else { "" },
                categories,
                path,
                false,
            )?;
        }
        Ok(())
    })
}

fn strip_panel(
    area: &Area,
    title: &str,
    y_label: &str,
    categories: &[Category],
    path: &Path,
    wide: bool,
) -> Result<()> {
    let n = categories.len().max(1);
    let (y0, y1) = range(categories.iter().flat_map(|c| c.2.iter().copied()));
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", px(20)))
        .margin(px(if wide { 8 } else { 16 }))
        .x_label_area_size(px(if wide { 44 } else { 80 }))
        .y_label_area_size(px(90))
        .build_cartesian_2d(-0.5f64..(n as f64 - 0.5), y0..y1)
        .map_err(err(path))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_desc(y_label)
        .y_label_formatter(&ticks(y0, y1))
        .label_style(("sans-serif", px(15)))
        .axis_desc_style(("sans-serif", px(17)))
        .bold_line_style(RGBColor(220, 220, 220).stroke_width(width(1)))
        .light_line_style(RGBColor(240, 240, 240).stroke_width(width(1)))
        .axis_style(BLACK.stroke_width(width(1)))
        .draw()
        .map_err(err(path))?;
    // Category labels: one short line per ` · `-separated part, centred under
    // the column; on a wide panel the parts two to a line.
    let style =
        TextStyle::from(("sans-serif", px(14)).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
    for (i, (label, _, _)) in categories.iter().enumerate() {
        let (cx, cy) = chart.backend_coord(&(i as f64, y0));
        let (ox, oy) = area.get_base_pixel();
        let parts: Vec<&str> = label.split(" · ").collect();
        let lines: Vec<String> = if wide {
            parts.chunks(2).map(|c| c.join(" ")).collect()
        } else {
            parts.iter().map(|p| p.to_string()).collect()
        };
        for (k, part) in lines.iter().enumerate() {
            area.draw(&Text::new(
                part.to_string(),
                (cx - ox, cy - oy + px(8) + px(18) * k as i32),
                style.clone(),
            ))
            .map_err(err(path))?;
        }
    }
    for (i, (_, c, values)) in categories.iter().enumerate() {
        let x = i as f64;
        let c = color(*c);
        let mut v: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        if !v.is_empty() {
            // A box from the lower to the upper quartile, whiskers to the extremes,
            // a bar at the median.
            let q = |p: f64| {
                let h = p * (v.len() - 1) as f64;
                let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
                v[lo] + (h - lo as f64) * (v[hi] - v[lo])
            };
            let (q1, med, q3) = (q(0.25), q(0.5), q(0.75));
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.25, q1), (x + 0.25, q3)],
                    c.mix(0.15).filled(),
                )))
                .map_err(err(path))?;
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.25, q1), (x + 0.25, q3)],
                    c.stroke_width(width(2)),
                )))
                .map_err(err(path))?;
            for (from, to) in [(v[0], q1), (q3, v[v.len() - 1])] {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(x, from), (x, to)],
                        c.stroke_width(width(1)),
                    )))
                    .map_err(err(path))?;
            }
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(x - 0.3, med), (x + 0.3, med)],
                    BLACK.stroke_width(width(3)),
                )))
                .map_err(err(path))?;
        }
        let k = values.len().max(1) as f64;
        chart
            .draw_series(values.iter().enumerate().map(|(j, v)| {
                Circle::new(
                    (x - 0.2 + 0.4 * (j as f64 + 0.5) / k, *v),
                    px(4),
                    c.mix(0.8).filled(),
                )
            }))
            .map_err(err(path))?;
    }
    Ok(())
}

/// One panel of lines on logarithmic axes (both x and y).
pub struct LogPanel<'a> {
    /// Panel title.
    pub title: String,
    /// X-axis label with unit.
    pub x_label: String,
    /// Y-axis label with unit.
    pub y_label: String,
    /// The lines (points with a non-positive y are left out); labels on the
    /// first panel only make one legend for the figure.
    pub lines: Vec<Line<'a>>,
    /// X range.
    pub x_range: (f64, f64),
}

/// Draws log–log panels in a grid of `columns` into one PNG.
pub fn log_grid(path: &Path, title: &str, columns: usize, panels: &[LogPanel]) -> Result<()> {
    render(path, title, |root| {
        let rows = panels.len().div_ceil(columns.max(1));
        let areas = root.split_evenly((rows.max(1), columns.max(1)));
        for (a, p) in areas.iter().zip(panels) {
            draw_log_panel(a, p, path)?;
        }
        Ok(())
    })
}

fn draw_log_panel(area: &Area, p: &LogPanel, path: &Path) -> Result<()> {
    let (x0, x1) = p.x_range;
    let ys = p
        .lines
        .iter()
        .flat_map(|l| l.points.iter())
        .filter(|q| q.0 >= x0 && q.0 <= x1 && q.1 > 0.0 && q.1.is_finite())
        .map(|q| q.1);
    let (mut y0, mut y1) = (f64::INFINITY, 0.0f64);
    for y in ys {
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !(y0.is_finite() && y1 > 0.0) {
        (y0, y1) = (1e-3, 1.0);
    }
    // A little room above and below, in decades.
    let (y0, y1) = (y0 / 1.5, y1 * 1.5);
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", px(20)))
        .margin(px(10))
        .x_label_area_size(px(44))
        .y_label_area_size(px(80))
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
        .map_err(err(path))?;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style(("sans-serif", px(14)))
        .axis_desc_style(("sans-serif", px(16)))
        .bold_line_style(RGBColor(225, 225, 225).stroke_width(width(1)))
        // No minor lines: on a log axis they crowd into a grey band.
        .light_line_style(WHITE.mix(0.0))
        .y_labels(6)
        .axis_style(BLACK.stroke_width(width(1)))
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
    for l in &p.lines {
        let style = if l.faint {
            color(l.color).stroke_width(width(2))
        } else {
            color(l.color).stroke_width(width(3))
        };
        let pts: Vec<(f64, f64)> = l
            .points
            .iter()
            .copied()
            .filter(|q| q.0 >= x0 && q.0 <= x1 && q.1 > 0.0 && q.1.is_finite())
            .collect();
        draw_segments(&mut chart, &pts, style, &l.label, path)?;
    }
    if p.lines.iter().any(|l| !l.label.is_empty()) {
        draw_series_legend(
            &mut chart,
            SeriesLabelPosition::LowerLeft,
            (13, 6, 28),
            path,
        )?;
    }
    Ok(())
}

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
            chart
                .configure_mesh()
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
                .label_style(("sans-serif", px(14)))
                .axis_desc_style(("sans-serif", px(16)))
                .axis_style(BLACK.stroke_width(width(1)))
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
