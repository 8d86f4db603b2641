//! Strip charts: per category one dot per value, a box between the
//! quartiles, whiskers to the extremes and a bar at the median (ablation,
//! out of sample).

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{color, err, house_mesh, px, range, render, ticks, width, Area};
use crate::error::Result;
use crate::style::Rgb;

/// One category of a strip chart: its label (parts separated by ` · ` go on
/// separate lines), colour and values.
pub type Category = (String, Rgb, Vec<f64>);

/// Strip charts in rows of panels side by side, each panel with its own y
/// axis (so a row of designs far from the rest keeps its own scale): for each
/// category one dot per value, a box between the quartiles, whiskers to the
/// extremes and a bar at the median. With `zero`, every panel's range takes
/// in 0 and a line marks it (improvements: above the line is better).
pub fn strips(
    path: &Path,
    title: &str,
    y_label: &str,
    rows: &[Vec<(String, Vec<Category>)>],
    zero: bool,
    scales: &[Vec<String>],
) -> Result<()> {
    // Panels with the same scale key share one y range: the range of all
    // their values together, so that equal heights mean equal values.
    let key = |r: usize, k: usize| scales.get(r).and_then(|row| row.get(k));
    let mut shared: Vec<(String, (f64, f64))> = Vec::new();
    for (r, panels) in rows.iter().enumerate() {
        for k in 0..panels.len() {
            let Some(name) = key(r, k) else { continue };
            if shared.iter().any(|(n, _)| n == name) {
                continue;
            }
            let values = rows.iter().enumerate().flat_map(|(r2, ps)| {
                ps.iter()
                    .enumerate()
                    .filter(move |(k2, _)| key(r2, *k2) == Some(name))
                    .flat_map(|(_, p)| p.1.iter().flat_map(|c| c.2.iter().copied()))
            });
            shared.push((name.clone(), honest_range(values, zero)));
        }
    }
    let range_of = |r: usize, k: usize| {
        key(r, k).and_then(|name| shared.iter().find(|(n, _)| n == name).map(|x| x.1))
    };
    render(path, title, |root| {
        let areas = root.split_evenly((rows.len().max(1), 1));
        for (r, (row_area, panels)) in areas.iter().zip(rows).enumerate() {
            let ranges: Vec<Option<(f64, f64)>> =
                (0..panels.len()).map(|k| range_of(r, k)).collect();
            strip_row(row_area, y_label, panels, &ranges, zero, path)?;
        }
        Ok(())
    })
}

/// One row of panels, each on its own range or the shared one `ranges` gives.
fn strip_row(
    root: &Area,
    y_label: &str,
    panels: &[(String, Vec<Category>)],
    ranges: &[Option<(f64, f64)>],
    zero: bool,
    path: &Path,
) -> Result<()> {
    // Each panel's width: its categories plus one, for its own axis (a
    // panel of one category as wide as one of two, for its title).
    let weight = |p: &(String, Vec<Category>)| p.1.len().max(2) as f64 + 1.0;
    // Too many categories for one row: the panels one above the other, each
    // the whole width, so that every label fits on a line or two.
    if panels.iter().any(|p| p.1.len() > 7) || panels.iter().map(weight).sum::<f64>() > 12.0 {
        let rows = root.split_evenly((panels.len(), 1));
        for (k, (area, (panel_title, categories))) in rows.iter().zip(panels).enumerate() {
            let range = ranges.get(k).copied().flatten();
            strip_panel(
                area,
                panel_title,
                y_label,
                categories,
                range,
                path,
                true,
                zero,
            )?;
        }
        return Ok(());
    }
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
            ranges.get(k).copied().flatten(),
            path,
            false,
            zero,
        )?;
    }
    Ok(())
}

/// The y range of a panel: the data's, at least 5 % of the largest magnitude
/// wide (so run-to-run noise in the fourth digit does not fill the panel), and
/// with `zero` reaching 0.
fn honest_range(values: impl Iterator<Item = f64> + Clone, zero: bool) -> (f64, f64) {
    let (mut lo, mut hi) = range(values.clone().chain(zero.then_some(0.0)));
    if zero {
        return (lo, hi);
    }
    let big = values.fold(
        0.0f64,
        |m, v| if v.is_finite() { m.max(v.abs()) } else { m },
    );
    let min_span = 0.05 * big;
    if hi - lo < min_span {
        let mid = 0.5 * (lo + hi);
        (lo, hi) = (mid - min_span / 2.0, mid + min_span / 2.0);
    }
    (lo, hi)
}

#[allow(clippy::too_many_arguments)]
fn strip_panel(
    area: &Area,
    title: &str,
    y_label: &str,
    categories: &[Category],
    range: Option<(f64, f64)>,
    path: &Path,
    wide: bool,
    zero: bool,
) -> Result<()> {
    let n = categories.len().max(1);
    let (y0, y1) = range
        .unwrap_or_else(|| honest_range(categories.iter().flat_map(|c| c.2.iter().copied()), zero));
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", px(20)))
        .margin(px(if wide { 8 } else { 16 }))
        .x_label_area_size(px(if wide { 44 } else { 80 }))
        .y_label_area_size(px(90))
        .build_cartesian_2d(-0.5f64..(n as f64 - 0.5), y0..y1)
        .map_err(err(path))?;
    house_mesh(
        &mut chart.configure_mesh(),
        (15, 17),
        RGBColor(220, 220, 220),
    )
    .disable_x_mesh()
    .x_labels(0)
    .y_labels(6)
    .y_desc(y_label)
    .y_label_formatter(&ticks(y0, y1))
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
    if zero && y0 < 0.0 && y1 > 0.0 {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(-0.5, 0.0), (n as f64 - 0.5, 0.0)],
                RGBColor(60, 60, 60).stroke_width(width(2)),
            )))
            .map_err(err(path))?;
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
