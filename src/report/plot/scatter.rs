//! Pairwise projections of points in several objectives, with markers and a
//! legend strip under the panels (Pareto fronts, benchmark fronts).

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{color, err, house_mesh, px, range, render, ticks, width, Area};
use crate::error::Result;
use crate::style::{Marker, Rgb};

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
    /// Text written beside each point (the selected designs' algorithm), if any.
    pub tag: Option<String>,
    /// Outside a zoomed panel's window, drawn as an arrow at its edge
    /// pointing to where it lies (a design); `false`: left out (a front).
    pub pin: bool,
}

/// One layer of a marker, in pixel offsets from its point (drawing pixels).
enum Prim {
    Circle(i32, ShapeStyle),
    Cross(i32, ShapeStyle),
    Square(i32, ShapeStyle),
    /// A closed outline: see-through, so a front drawn later hides nothing.
    Outline(Vec<(i32, i32)>, ShapeStyle),
}

/// The layers of a marker: under the large ones, a black outline.
fn layers(marker: Marker, c: RGBColor) -> Vec<Prim> {
    match marker {
        Marker::Dot => vec![Prim::Circle(px(3), c.mix(0.75).filled())],
        Marker::Triangle => vec![Prim::Outline(
            vec![(0, -px(6)), (px(5), px(4)), (-px(5), px(4)), (0, -px(6))],
            c.stroke_width(width(2)),
        )],
        Marker::Diamond => vec![Prim::Outline(
            vec![
                (0, -px(4)),
                (px(4), 0),
                (0, px(4)),
                (-px(4), 0),
                (0, -px(4)),
            ],
            c.mix(0.7).stroke_width(width(1)),
        )],
        Marker::Cross => vec![Prim::Cross(px(8), c.stroke_width(width(3)))],
        Marker::SmallCross => vec![Prim::Cross(px(3), c.mix(0.8).stroke_width(width(1)))],
        Marker::Square => vec![
            Prim::Square(px(7), BLACK.filled()),
            Prim::Square(px(5), c.filled()),
        ],
        Marker::Ring => vec![
            Prim::Circle(px(9), BLACK.filled()),
            Prim::Circle(px(7), c.filled()),
        ],
        Marker::Halo => vec![Prim::Outline(
            (0..=24)
                .map(|k| {
                    let t = k as f64 * std::f64::consts::TAU / 24.0;
                    let r = px(15) as f64;
                    ((r * t.cos()).round() as i32, (r * t.sin()).round() as i32)
                })
                .collect(),
            c.stroke_width(width(3)),
        )],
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
            Prim::Outline(v, s) => chart
                .draw_series(
                    points
                        .iter()
                        .map(|p| at(p) + PathElement::new(v.clone(), s)),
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
            Prim::Cross(r, s) => area.draw(&(at() + Cross::new((0, 0), r, s))),
            Prim::Square(r, s) => area.draw(&(at() + Rectangle::new([(-r, -r), (r, r)], s))),
            Prim::Outline(v, s) => area.draw(&(at() + PathElement::new(v, s))),
        }
        .map_err(err(path))?;
    }
    Ok(())
}

/// Pairwise projections of point sets: one panel per pair of objectives, with
/// the legend in one row under them. With `window` (a range per objective)
/// every panel shows that range: points outside it are left out, and a
/// pinned set's are drawn as an arrow at the edge with their values.
pub fn pairwise(
    path: &Path,
    title: &str,
    names: &[String],
    sets: &[Points],
    true_front: Option<&[Vec<f64>]>,
    window: Option<&[(f64, f64)]>,
) -> Result<()> {
    render(path, title, |root| {
        let h = root.dim_in_pixel().1 as i32;
        let items = legend_items(sets, true_front.is_some());
        let (plots, strip) = root.split_vertically(h - legend_height(root, &items));
        legend_rows(&strip, &items, path)?;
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
            let ((x0, x1), (y0, y1)) = match window {
                Some(w) => (w[a], w[b]),
                None => (
                    range(pts.iter().map(|p| p[a])),
                    range(pts.iter().map(|p| p[b])),
                ),
            };
            let inside = |p: &Vec<f64>| (x0..=x1).contains(&p[a]) && (y0..=y1).contains(&p[b]);
            let mut chart = ChartBuilder::on(area)
                .margin(px(14))
                .x_label_area_size(px(48))
                .y_label_area_size(px(84))
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(err(path))?;
            house_mesh(
                &mut chart.configure_mesh(),
                (14, 16),
                RGBColor(220, 220, 220),
            )
            .x_desc(names[a].as_str())
            .y_desc(names[b].as_str())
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
            for s in sets.iter().filter(|s| !s.pin) {
                let c = color(s.color);
                let marker = s.marker;
                let pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .filter(|p| inside(p))
                    .map(|p| (p[a], p[b]))
                    .collect();
                draw_markers(&mut chart, &pts, marker, c, path)?;
            }
            // A pinned design outside the window: an arrow at the edge, on
            // the line from the window's centre to it, with its values; over
            // the fronts (whose points would hide its label) and beneath the
            // designs' markers (which it must not hide).
            let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
            for s in sets.iter().filter(|s| s.pin) {
                let c = color(s.color);
                for p in s
                    .points
                    .iter()
                    .filter(|p| !inside(p) && p[a].is_finite() && p[b].is_finite())
                {
                    // The largest step along the line that stays inside, in
                    // units of each axis's half-width.
                    let (dx, dy) = ((p[a] - cx) / (x1 - x0) * 2.0, (p[b] - cy) / (y1 - y0) * 2.0);
                    let t = 0.94 / dx.abs().max(dy.abs());
                    let edge = (cx + (p[a] - cx) * t, cy + (p[b] - cy) * t);
                    let (ex, ey) = chart.backend_coord(&edge);
                    let (fx, fy) = chart.backend_coord(&(cx, cy));
                    let (vx, vy) = ((ex - fx) as f64, (ey - fy) as f64);
                    let n = (vx * vx + vy * vy).sqrt().max(1.0);
                    let (ux, uy) = (vx / n, vy / n);
                    let at = |along: f64, across: f64| {
                        (
                            (ux * along - uy * across).round() as i32,
                            (uy * along + ux * across).round() as i32,
                        )
                    };
                    let l = px(26) as f64;
                    let h = px(9) as f64;
                    let stroke = c.stroke_width(width(3));
                    let label = format!(
                        "{} ({:.1}, {:.1})",
                        s.tag.clone().unwrap_or_else(|| s.label.clone()),
                        p[a],
                        p[b]
                    );
                    // The text inside the window, away from the edge it points at.
                    let (tw, th) = (px(6) * label.chars().count() as i32 + px(4), px(16));
                    let tx = if ux > 0.0 { -tw - px(6) } else { px(6) };
                    let ty = if uy > 0.0 { -l as i32 - th } else { l as i32 };
                    let style = TextStyle::from(("sans-serif", px(13)).into_font())
                        .pos(Pos::new(HPos::Left, VPos::Top))
                        .color(&c);
                    chart
                        .draw_series(std::iter::once(
                            EmptyElement::at(edge)
                                + PathElement::new(vec![at(-l, 0.0), at(0.0, 0.0)], stroke)
                                + PathElement::new(
                                    vec![at(-h, h * 0.6), at(0.0, 0.0), at(-h, -h * 0.6)],
                                    stroke,
                                )
                                + Rectangle::new(
                                    [(tx - px(3), ty - px(2)), (tx + tw + px(3), ty + th + px(2))],
                                    WHITE.mix(0.85).filled(),
                                )
                                + Text::new(label, (tx, ty), style),
                        ))
                        .map_err(err(path))?;
                }
            }
            for s in sets.iter().filter(|s| s.pin) {
                let c = color(s.color);
                let marker = s.marker;
                let pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .filter(|p| inside(p))
                    .map(|p| (p[a], p[b]))
                    .collect();
                draw_markers(&mut chart, &pts, marker, c, path)?;
            }
            // Tags last, over every marker: each at the first of a few places
            // around its point where it overlaps no earlier tag and no tagged
            // point (greedy, in drawing pixels).
            let tagged: Vec<(i32, i32)> = sets
                .iter()
                .filter(|s| s.tag.is_some())
                .flat_map(|s| {
                    s.points
                        .iter()
                        .filter(|p| inside(p))
                        .map(|p| chart.backend_coord(&(p[a], p[b])))
                })
                .collect();
            let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
            let (lo_x, hi_x) = (
                chart.backend_coord(&(x0, y0)).0,
                chart.backend_coord(&(x1, y0)).0,
            );
            for s in sets.iter().filter(|s| s.tag.is_some()) {
                let tag = s.tag.clone().unwrap_or_default();
                let c = color(s.color);
                let (w, h) = (px(7) * tag.chars().count() as i32 + px(4), px(19));
                for p in s.points.iter().filter(|p| inside(p)) {
                    let (cx, cy) = chart.backend_coord(&(p[a], p[b]));
                    let candidates = [
                        (px(12), -px(14)),
                        (px(12), px(14)),
                        (-px(12) - w, -px(14)),
                        (-px(12) - w, px(14)),
                        (px(12), -px(32)),
                        (-px(12) - w, -px(32)),
                        (px(12), px(32)),
                        (-px(12) - w, px(32)),
                    ];
                    let free = |(dx, dy): (i32, i32)| {
                        let (l, t) = (cx + dx, cy + dy - h / 2);
                        let (r, bt) = (l + w, t + h);
                        l >= lo_x
                            && r <= hi_x
                            && placed
                                .iter()
                                .all(|q| r < q.0 || l > q.2 || bt < q.1 || t > q.3)
                            && tagged.iter().all(|m| {
                                m.0 < l - px(7)
                                    || m.0 > r + px(7)
                                    || m.1 < t - px(7)
                                    || m.1 > bt + px(7)
                            })
                    };
                    let (dx, dy) = candidates
                        .iter()
                        .copied()
                        .find(|o| free(*o))
                        .unwrap_or(candidates[0]);
                    placed.push((cx + dx, cy + dy - h / 2, cx + dx + w, cy + dy + h / 2));
                    let style = TextStyle::from(("sans-serif", px(14)).into_font())
                        .pos(Pos::new(HPos::Left, VPos::Center))
                        .color(&c);
                    chart
                        .draw_series(std::iter::once(
                            EmptyElement::at((p[a], p[b]))
                                + Rectangle::new(
                                    [(dx - px(3), dy - h / 2), (dx + w, dy + h / 2)],
                                    WHITE.mix(0.8).filled(),
                                )
                                + Text::new(tag.clone(), (dx, dy), style),
                        ))
                        .map_err(err(path))?;
                }
            }
        }
        Ok(())
    })
}

/// The legend entries of a scatter figure.
fn legend_items(sets: &[Points], true_front: bool) -> Vec<(String, RGBColor, Option<Marker>)> {
    let mut items: Vec<(String, RGBColor, Option<Marker>)> = sets
        .iter()
        .map(|s| (s.label.clone(), color(s.color), Some(s.marker)))
        .collect();
    if true_front {
        items.insert(
            0,
            (
                "true front".into(),
                RGBColor(150, 150, 150),
                Some(Marker::Dot),
            ),
        );
    }
    items
}

/// The legend's text style.
fn legend_style() -> TextStyle<'static> {
    TextStyle::from(("sans-serif", px(15)).into_font()).pos(Pos::new(HPos::Left, VPos::Center))
}

/// The width one legend entry takes: its swatch, its text and a gap.
fn legend_advance(area: &Area, label: &str) -> i32 {
    let text = area
        .estimate_text_size(label, &legend_style())
        .map(|s| s.0 as i32)
        .unwrap_or(px(8) * label.chars().count() as i32);
    px(30) + text + px(22)
}

/// The legend's entries in rows: as many a row as fit the area's width.
fn legend_layout<'i>(
    area: &Area,
    items: &'i [(String, RGBColor, Option<Marker>)],
) -> Vec<Vec<&'i (String, RGBColor, Option<Marker>)>> {
    let width_px = area.dim_in_pixel().0 as i32 - px(20);
    let mut rows: Vec<Vec<&(String, RGBColor, Option<Marker>)>> = vec![Vec::new()];
    let mut used = 0;
    for item in items {
        let a = legend_advance(area, &item.0);
        if used + a > width_px && !rows.last().expect("one row").is_empty() {
            rows.push(Vec::new());
            used = 0;
        }
        used += a;
        rows.last_mut().expect("one row").push(item);
    }
    rows
}

/// The height of a strip that holds the legend of `items` across `area`'s
/// width, in drawing pixels.
pub(super) fn legend_height(area: &Area, items: &[(String, RGBColor, Option<Marker>)]) -> i32 {
    px(14) + px(26) * legend_layout(area, items).len() as i32
}

/// A legend of markers (`Some`) or line swatches (`None`) in centred rows
/// across an area of its own, outside every panel's data.
pub(super) fn legend_rows(
    area: &Area,
    items: &[(String, RGBColor, Option<Marker>)],
    path: &Path,
) -> Result<()> {
    let style = legend_style();
    let advance = |l: &str| legend_advance(area, l);
    let rows = legend_layout(area, items);
    let row_height = px(26);
    let top = (area.dim_in_pixel().1 as i32 - row_height * rows.len() as i32) / 2 + row_height / 2;
    for (r, row) in rows.iter().enumerate() {
        let total: i32 = row.iter().map(|i| advance(&i.0)).sum();
        let mut x = ((area.dim_in_pixel().0 as i32 - total) / 2).max(px(10));
        let y = top + row_height * r as i32;
        for (label, c, marker) in row {
            match marker {
                Some(m) => draw_marker_at(area, (x + px(10), y), *m, *c, path)?,
                None => area
                    .draw(&PathElement::new(
                        vec![(x - px(2), y), (x + px(24), y)],
                        c.stroke_width(width(3)),
                    ))
                    .map_err(err(path))?,
            }
            area.draw(&Text::new(label.clone(), (x + px(30), y), style.clone()))
                .map_err(err(path))?;
            x += advance(label);
        }
    }
    Ok(())
}
