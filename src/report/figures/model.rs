//! The model's figures: the gains of every model design, the output PSDs under
//! each stationary road set and the speed × class map.

use std::path::Path;

use super::super::plot::{self, Line, Panel};
use super::{design_color, Figure};
use crate::analysis::model::Curves;
use crate::analysis::Study;
use crate::error::Result;
use crate::identity::DesignId;
use crate::style::Rgb;

/// How a design of the model-only files is drawn: its legend and colour
/// (`<variant>/<algorithm>` of the main variant in the algorithm's colour, of
/// a variant tuned to a stationary road set lighter).
fn model_look(study: &Study, id: &DesignId) -> (String, Rgb) {
    let exp = &study.experiment;
    if let DesignId::Selected {
        variant,
        algorithm: kind,
        ..
    } = id
    {
        if exp.main().name == *variant {
            return (format!("{} selected", kind.label()), kind.identity().color);
        }
        let tuned = exp
            .variants
            .iter()
            .find(|v| v.name == *variant)
            .and_then(|v| v.car())
            .and_then(|c| c.roads.iter().find(|r| r.stationary().is_some()))
            .map(|r| r.name().to_string())
            .unwrap_or_else(|| variant.to_string());
        return (
            format!("{} tuned to {tuned}", kind.label()),
            kind.identity().color.lighter(),
        );
    }
    let label = id.to_string();
    let legend = if study.published.as_ref().is_some_and(|p| p.name == label) {
        format!("{label} (published)")
    } else {
        label
    };
    (legend, design_color(study, id))
}

/// The titles and units of the four quantities, in the order of
/// [`crate::analysis::model::QUANTITIES`]:
/// title, gain unit, the quantity's own unit (its cumulative RMS).
const LABELS: [(&str, &str, &str); 4] = [
    ("Body acceleration", "(m/s²)/m", "m/s²"),
    ("Tire deflection (Σ wheels)", "m/m", "m"),
    ("Pitch", "rad/m", "rad"),
    ("Roll", "rad/m", "rad"),
];

/// Draws a 2 × 2 grid of log–log panels, one per quantity, every design a line
/// (legends on the first panel only, one legend for the figure).
fn quantity_grid(study: &Study, c: &Curves, fig: &Figure, title: &str, dir: &Path) -> Result<()> {
    // At most five designs in colour (the baseline, the named designs, then
    // the main variant's selected ones, in order); the rest grey, under them.
    const HIGHLIGHTED: usize = 5;
    let mut looks: Vec<(String, Rgb)> = c
        .designs
        .iter()
        .map(|(id, _)| model_look(study, id))
        .collect();
    let others = looks.len().saturating_sub(HIGHLIGHTED);
    for l in looks.iter_mut().skip(HIGHLIGHTED) {
        *l = (
            format!("{others} more designs (grey)"),
            crate::style::palette::REFERENCE,
        );
    }
    // Grey lines first, so the highlighted ones are drawn over them.
    let order: Vec<usize> = (HIGHLIGHTED..looks.len())
        .chain(0..HIGHLIGHTED.min(looks.len()))
        .collect();
    let panels: Vec<Panel> = LABELS
        .iter()
        .enumerate()
        .map(|(k, (name, gain, psd))| Panel {
            title: name.to_string(),
            x_label: "frequency [Hz]".into(),
            y_label: match c.under {
                None => format!("gain [{gain}]"),
                Some(_) => format!("cumulative RMS [{psd}]"),
            },
            lines: order
                .iter()
                .map(|&i| {
                    let ((id, points), (legend, color)) = (&c.designs[i], &looks[i]);
                    Line {
                        label: if k == 0 {
                            legend.clone()
                        } else {
                            String::new()
                        },
                        color: *color,
                        points: points[k].as_slice(),
                        faint: id.is_baseline() || i >= HIGHLIGHTED,
                    }
                })
                .collect(),
            axes: match c.under {
                None => plot::Axes::LogLog((0.5, 30.0)),
                Some(_) => plot::Axes::LogX((0.5, 30.0)),
            },
            bands: vec![],
        })
        .collect();
    plot::grid(&dir.join(fig.file()), title, 2, &panels)
}

/// The gains of every model design (`frequency_response.parquet`), 0.5–30 Hz.
pub fn frequency_response(study: &Study, dir: &Path) -> Result<Option<Figure>> {
    let Some(c) = &study.model.responses else {
        return Ok(None);
    };
    let fig = Figure::FrequencyResponse;
    let title = format!(
        "Gains per unit road height at {} m/s (independent tracks, rear wheels (a+b)/v later)",
        c.speed
    );
    quantity_grid(study, c, &fig, &title, dir)?;
    Ok(Some(fig))
}

/// The outputs' cumulative RMS over frequency (from gain² × the road's
/// temporal PSD) under each stationary road set the study optimises on.
pub fn output_psds(study: &Study, dir: &Path) -> Result<Vec<Figure>> {
    let mut out = Vec::new();
    for c in &study.model.psds {
        let Some((road, class)) = &c.under else {
            continue;
        };
        let fig = Figure::OutputPsd(road.clone());
        let title = format!(
            "Cumulative RMS under {road} (ISO class {class}) at {} m/s, from 0.5 Hz",
            c.speed
        );
        quantity_grid(study, c, &fig, &title, dir)?;
        out.push(fig);
    }
    Ok(out)
}

/// Heat maps of the main variant's first algorithm's selected design's
/// expected J1–J3 improvement over speed × class (`speed_class.parquet`).
pub fn speed_class(study: &Study, dir: &Path) -> Result<Option<Figure>> {
    let Some(map) = &study.model.speed_map else {
        return Ok(None);
    };
    let (design, rows) = (&map.design, &map.rows);
    let mut speeds: Vec<f64> = rows.iter().map(|r| r.speed).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let mut classes: Vec<char> = rows.iter().map(|r| r.class).collect();
    classes.sort();
    classes.dedup();
    let cell = |c: char, v: f64| rows.iter().find(|r| r.class == c && r.speed == v);
    // The model is linear and every class has the same spectrum shape, so an
    // improvement does not depend on the class: one line per index over
    // speed (the mean over classes), and the class only in the strip of
    // whether the peak estimates keep within the limits.
    let lines: Vec<Vec<(f64, f64)>> = (0..3)
        .map(|k| {
            speeds
                .iter()
                .map(|v| {
                    let vals: Vec<f64> = classes
                        .iter()
                        .filter_map(|c| cell(*c, *v).map(|r| r.improvement[k]))
                        .collect();
                    (*v, vals.iter().sum::<f64>() / vals.len().max(1) as f64)
                })
                .collect()
        })
        .collect();
    let colors = [
        crate::style::palette::BLUE,
        crate::style::palette::GREEN,
        crate::style::palette::PURPLE,
    ];
    // The speed it was tuned at, a vertical line across the indices' range.
    let ys = lines.iter().flatten().map(|p| p.1);
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    });
    let tuned: Vec<(f64, f64)> = map
        .tuned_speed
        .filter(|v| lo.is_finite() && (speeds[0]..=speeds[speeds.len() - 1]).contains(v))
        .map(|v| vec![(v, lo), (v, hi)])
        .unwrap_or_default();
    let panel = Panel {
        title: "expected improvement over the baseline (the same on every class)".into(),
        x_label: "speed [m/s]".into(),
        y_label: "improvement [%]".into(),
        lines: ["J1", "J2", "J3"]
            .iter()
            .zip(&lines)
            .zip(colors)
            .map(|((j, points), color)| Line {
                label: j.to_string(),
                color,
                points,
                faint: false,
            })
            .chain((!tuned.is_empty()).then(|| Line {
                label: format!("tuned at {} m/s", map.tuned_speed.unwrap_or_default()),
                color: crate::style::palette::ROAD,
                points: &tuned,
                faint: true,
            }))
            .collect(),
        axes: plot::Axes::Linear(Some((speeds[0], speeds[speeds.len() - 1]))),
        bands: vec![],
    };
    let flags = plot::Flags {
        title: "within the limits (3-σ peak estimates), per ISO class".into(),
        x: speeds.clone(),
        rows: classes
            .iter()
            .rev()
            .map(|c| {
                (
                    format!("class {c}"),
                    speeds
                        .iter()
                        .map(|v| cell(*c, *v).is_some_and(|r| r.feasible))
                        .collect(),
                )
            })
            .collect(),
        words: (
            "within every limit".into(),
            "a peak estimate breaks a limit".into(),
        ),
    };
    let (legend, _) = model_look(study, design);
    let fig = Figure::SpeedClass;
    plot::lines_and_flags(
        &dir.join(fig.file()),
        &format!("{legend}: expected improvement on stationary ISO roads against speed"),
        &panel,
        &flags,
    )?;
    Ok(Some(fig))
}
