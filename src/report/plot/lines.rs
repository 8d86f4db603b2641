//! Line panels on linear or log–log axes, laid out in a grid (one column:
//! stacked): time histories, convergence curves and frequency responses.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::scatter::{legend_height, legend_rows};
use super::{
    color, draw_segments, err, house_mesh, px, range, render, ticks, width, Area, Band, Line,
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
    /// [`Axes::LogX`] with its ticks at the powers of two (1, 2, 4, 8, 16: a
    /// count that doubles).
    LogTwo((f64, f64)),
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
/// margins and line widths.
struct Look {
    caption: i32,
    margin: i32,
    label_areas: (i32, i32),
    text: (i32, i32),
    widths: (u32, u32),
    faint_mix: f64,
}

const LINEAR: Look = Look {
    caption: 22,
    margin: 12,
    label_areas: (48, 84),
    text: (15, 17),
    widths: (1, 2),
    faint_mix: 0.6,
};

const LOG: Look = Look {
    caption: 20,
    margin: 10,
    label_areas: (44, 80),
    text: (14, 16),
    widths: (2, 3),
    faint_mix: 1.0,
};

/// Draws panels in a grid of `columns` into one PNG.
pub fn grid(
    path: &Path,
    title: &str,
    columns: usize,
    panels: &[Panel],
) -> Result<(), crate::Error> {
    render(path, title, |root| {
        // Every labelled line once, in order: the legend goes in a strip under
        // the panels, where it covers no data.
        let mut items: Vec<(String, RGBColor, Option<crate::style::Marker>)> = Vec::new();
        for l in panels.iter().flat_map(|p| &p.lines) {
            if !l.label.is_empty() && !items.iter().any(|i| i.0 == l.label) {
                items.push((l.label.clone(), color(l.color), None));
            }
        }
        // Grey lines (the designs not highlighted) are drawn first, under the
        // rest, but listed last.
        let grey = color(crate::style::palette::REFERENCE);
        items.sort_by_key(|i| i.1 == grey);
        let body = if items.is_empty() {
            root.clone()
        } else {
            let strip = legend_height(root, &items);
            let h = root.dim_in_pixel().1 as i32;
            let (body, strip_area) = root.split_vertically(h - strip);
            legend_rows(&strip_area, &items, path)?;
            body
        };
        let rows = panels.len().div_ceil(columns.max(1));
        let areas = body.split_evenly((rows.max(1), columns.max(1)));
        for (a, p) in areas.iter().zip(panels) {
            draw_panel(a, p, path)?;
        }
        Ok(())
    })
}

/// Yes/no flags per row over the x values of a line panel: a strip of cells
/// under it (for instance: whether a design keeps within the limits on each
/// ISO class at each speed).
pub struct Flags {
    /// The strip's title.
    pub title: String,
    /// The x value of each column, the line panel's x.
    pub x: Vec<f64>,
    /// One row per label, top to bottom: a flag per column.
    pub rows: Vec<(String, Vec<bool>)>,
    /// The legend words for a set and an unset flag.
    pub words: (String, String),
}

/// One line panel over a strip of flags on the same x axis, in one PNG; the
/// legend under both.
pub fn lines_and_flags(
    path: &Path,
    title: &str,
    panel: &Panel,
    flags: &Flags,
) -> Result<(), crate::Error> {
    render(path, title, |root| {
        let (yes, no) = (RGBColor(200, 230, 201), RGBColor(213, 94, 0));
        let mut items: Vec<(String, RGBColor, Option<crate::style::Marker>)> = panel
            .lines
            .iter()
            .filter(|l| !l.label.is_empty())
            .map(|l| (l.label.clone(), color(l.color), None))
            .collect();
        items.push((
            flags.words.0.clone(),
            yes,
            Some(crate::style::Marker::Square),
        ));
        items.push((
            flags.words.1.clone(),
            no,
            Some(crate::style::Marker::Square),
        ));
        let h = root.dim_in_pixel().1 as i32;
        let (body, strip) = root.split_vertically(h - legend_height(root, &items));
        legend_rows(&strip, &items, path)?;
        let bh = body.dim_in_pixel().1 as i32;
        let cells = px(40 + 26 * flags.rows.len() as i32);
        let (top, bottom) = body.split_vertically(bh - cells);
        draw_panel(&top, panel, path)?;
        let (x0, x1) = match panel.axes {
            Axes::Linear(Some(r)) | Axes::LogLog(r) | Axes::LogX(r) | Axes::LogTwo(r) => r,
            Axes::Linear(None) => range(flags.x.iter().copied()),
        };
        let n = flags.rows.len().max(1);
        let mut chart = ChartBuilder::on(&bottom)
            .caption(&flags.title, ("sans-serif", px(16)))
            .margin(px(LINEAR.margin))
            .margin_top(px(2))
            .x_label_area_size(px(4))
            .y_label_area_size(px(LINEAR.label_areas.1))
            .build_cartesian_2d(x0..x1, 0f64..n as f64)
            .map_err(err(path))?;
        // Each row's label left of it, where the line panel has its y labels.
        let style = TextStyle::from(("sans-serif", px(14)).into_font())
            .pos(Pos::new(HPos::Right, VPos::Center));
        let (ox, oy) = bottom.get_base_pixel();
        for (r, (label, _)) in flags.rows.iter().enumerate() {
            let (cx, cy) = chart.backend_coord(&(x0, (n - 1 - r) as f64 + 0.5));
            bottom
                .draw(&Text::new(
                    label.clone(),
                    (cx - ox - px(8), cy - oy),
                    style.clone(),
                ))
                .map_err(err(path))?;
        }
        // Each flag a cell half-way to its neighbours.
        let edge = |j: usize| -> (f64, f64) {
            let x = flags.x[j];
            let left = if j == 0 {
                x0
            } else {
                0.5 * (flags.x[j - 1] + x)
            };
            let right = if j + 1 == flags.x.len() {
                x1
            } else {
                0.5 * (x + flags.x[j + 1])
            };
            (left, right)
        };
        for (r, (_, row)) in flags.rows.iter().enumerate() {
            let y = (n - 1 - r) as f64;
            chart
                .draw_series(row.iter().enumerate().map(|(j, f)| {
                    let (l, rr) = edge(j);
                    Rectangle::new(
                        [(l, y + 0.1), (rr, y + 0.9)],
                        if *f { yes } else { no }.filled(),
                    )
                }))
                .map_err(err(path))?;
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
        Axes::LogLog(_) | Axes::LogX(_) | Axes::LogTwo(_) => &LOG,
    };
    let (x0, x1) = match p.axes {
        Axes::Linear(r) => {
            r.unwrap_or_else(|| range(p.lines.iter().flat_map(|l| l.points.iter().map(|q| q.0))))
        }
        Axes::LogLog(r) | Axes::LogX(r) | Axes::LogTwo(r) => log_range(r.0, r.1, MAX_X_DECADES),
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
        // A little room above and below, in decades.
        let (y0, y1) = log_range(y0, y1, MAX_Y_DECADES);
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
        .x_label_formatter(&|v| log_tick(*v, &[1.0, 2.0, 5.0]))
        .y_label_formatter(&|v| log_tick(*v, &[1.0]))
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
        if matches!(p.axes, Axes::LogTwo(_)) {
            use plotters::coord::combinators::BindKeyPoints;
            let keys: Vec<f64> = (0..40)
                .map(|k| 2f64.powi(k))
                .filter(|v| *v >= x0 && *v <= x1)
                .collect();
            let mut chart = builder()
                .build_cartesian_2d((x0..x1).log_scale().with_key_points(keys), y0..y1)
                .map_err(err(path))?;
            house_mesh(
                &mut chart.configure_mesh(),
                look.text,
                RGBColor(225, 225, 225),
            )
            .x_desc(p.x_label.as_str())
            .y_desc(p.y_label.as_str())
            .light_line_style(WHITE.mix(0.0))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&ticks(y0, y1))
            .draw()
            .map_err(err(path))?;
            draw_bands(&mut chart, p, path)?;
            return draw_lines(&mut chart, p, look, &shown, path);
        }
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

/// Most decades a log x axis spans (evaluations: 1 to 10¹²).
const MAX_X_DECADES: i32 = 12;
/// Most decades a log y axis spans (distances, errors: 10⁻²⁰ to 1 at most).
const MAX_Y_DECADES: i32 = 20;

/// A range a log axis can draw from `[lo, hi]`: positive and finite, at most
/// `decades` decades below `hi` (values from damaged or foreign results,
/// 10⁻³⁰⁰ to 10³⁰⁰, would otherwise ask the plotting library for a tick at
/// every one of 600 decades' mantissas), a decade either side of one value,
/// and 10⁻³ to 1 where nothing positive is left.
fn log_range(lo: f64, hi: f64, decades: i32) -> (f64, f64) {
    let hi = hi.min(f64::MAX / 100.0);
    if !(hi.is_finite() && hi > 0.0) {
        return (1e-3, 1.0);
    }
    let floor = hi / 10f64.powi(decades);
    let lo = if lo.is_finite() && lo > floor {
        lo
    } else {
        floor
    };
    if lo >= hi {
        (hi / 10.0, hi * 10.0)
    } else {
        (lo, hi)
    }
}

/// A log axis's tick label: the value where its mantissa is one of `keep`
/// (powers of ten as 10 with a superscript exponent beyond 0.01–1000, else
/// plain), nothing elsewhere, so labels never crowd or collide.
fn log_tick(v: f64, keep: &[f64]) -> String {
    if v <= 0.0 || !v.is_finite() {
        return String::new();
    }
    let e = v.log10().floor();
    let m = v / 10f64.powf(e);
    let Some(k) = keep
        .iter()
        .chain(&[10.0])
        .find(|k| (m - **k).abs() < 1e-6 * **k)
    else {
        return String::new();
    };
    let (k, e) = if *k == 10.0 { (1.0, e + 1.0) } else { (*k, e) };
    if k == 1.0 && !(-2.0..=3.0).contains(&e) {
        const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
        let digits: String = format!("{}", e.abs() as i64)
            .chars()
            .map(|c| SUP[c.to_digit(10).unwrap_or(0) as usize])
            .collect();
        return format!("10{}{digits}", if e < 0.0 { "⁻" } else { "" });
    }
    let x = k * 10f64.powf(e);
    let d = (-e).max(0.0) as usize;
    format!("{x:.d$}")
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
        draw_segments(chart, &pts, style, path)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{log_range, log_tick};

    #[test]
    fn log_ranges_are_positive_finite_and_at_most_their_decades() {
        assert_eq!(log_range(1.0, 1e4, 12), (1.0, 1e4));
        assert_eq!(log_range(1e-300, 1.0, 20), (1e-20, 1.0));
        assert_eq!(log_range(0.0, 100.0, 2), (1.0, 100.0));
        assert!(log_range(f64::NAN, f64::INFINITY, 3).0 > 0.0);
        assert_eq!(log_range(5.0, 5.0, 12), (0.5, 50.0));
        assert_eq!(log_range(-1.0, -0.5, 12), (1e-3, 1.0));
        let (lo, hi) = log_range(1e-300, 1e300, 20);
        assert!(
            hi.is_finite() && (hi / lo).log10() <= 20.0 + 1e-9,
            "{lo} {hi}"
        );
    }

    #[test]
    fn log_ticks_label_powers_of_ten_and_the_kept_mantissas_only() {
        assert_eq!(log_tick(100.0, &[1.0]), "100");
        assert_eq!(log_tick(1e-4, &[1.0]), "10⁻⁴");
        assert_eq!(log_tick(1e5, &[1.0]), "10⁵");
        assert_eq!(log_tick(0.01, &[1.0]), "0.01");
        assert_eq!(log_tick(9.0, &[1.0, 2.0, 5.0]), "");
        assert_eq!(log_tick(0.5, &[1.0, 2.0, 5.0]), "0.5");
        assert_eq!(log_tick(20.0, &[1.0, 2.0, 5.0]), "20");
        assert_eq!(log_tick(3e-3, &[1.0]), "");
        assert_eq!(log_tick(0.0, &[1.0]), "");
    }
}
