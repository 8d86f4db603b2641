//! The model's figures: the gains of every model design, the output PSDs under
//! each stationary road set and the speed × class map.

use std::path::Path;

use super::super::plot::{self, Line, Panel};
use super::{design_color, Figure};
use crate::analysis::model::Curves;
use crate::analysis::Study;
use crate::error::Result;
use crate::results::DesignId;
use crate::style::Rgb;

/// How a design of the model-only files is drawn: its legend and colour
/// (`<variant>/<algorithm>` of the main variant in the algorithm's colour, of
/// a variant tuned to a stationary road set lighter).
fn model_look(exp: &crate::spec::Experiment, study: &Study, id: &DesignId) -> (String, Rgb) {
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
/// title, gain unit, PSD unit.
const LABELS: [(&str, &str, &str); 4] = [
    ("Body acceleration", "(m/s²)/m", "(m/s²)²/Hz"),
    ("Tire deflection (Σ wheels)", "m/m", "m²/Hz"),
    ("Pitch", "rad/m", "rad²/Hz"),
    ("Roll", "rad/m", "rad²/Hz"),
];

/// Draws a 2 × 2 grid of log–log panels, one per quantity, every design a line
/// (legends on the first panel only, one legend for the figure).
fn quantity_grid(
    exp: &crate::spec::Experiment,
    study: &Study,
    c: &Curves,
    fig: &Figure,
    title: &str,
    dir: &Path,
) -> Result<()> {
    let looks: Vec<(String, Rgb)> = c
        .designs
        .iter()
        .map(|(id, _)| model_look(exp, study, id))
        .collect();
    let panels: Vec<Panel> = LABELS
        .iter()
        .enumerate()
        .map(|(k, (name, gain, psd))| Panel {
            title: name.to_string(),
            x_label: "frequency [Hz]".into(),
            y_label: match c.under {
                None => format!("gain [{gain}]"),
                Some(_) => format!("PSD [{psd}]"),
            },
            lines: c
                .designs
                .iter()
                .zip(&looks)
                .map(|((id, points), (legend, color))| Line {
                    label: if k == 0 {
                        legend.clone()
                    } else {
                        String::new()
                    },
                    color: *color,
                    points: points[k].as_slice(),
                    faint: id.is_baseline(),
                })
                .collect(),
            axes: plot::Axes::LogLog((0.5, 30.0)),
            bands: vec![],
        })
        .collect();
    plot::grid(&dir.join(fig.file()), title, 2, &panels)
}

/// The gains of every model design (`frequency_response.parquet`), 0.5–30 Hz.
pub fn frequency_response(
    exp: &crate::spec::Experiment,
    study: &Study,
    dir: &Path,
) -> Result<Option<Figure>> {
    let Some(c) = &study.model.responses else {
        return Ok(None);
    };
    let fig = Figure::FrequencyResponse;
    let title = format!(
        "Gains per unit road height at {} m/s (independent tracks, rear wheels (a+b)/v later)",
        c.speed
    );
    quantity_grid(exp, study, c, &fig, &title, dir)?;
    Ok(Some(fig))
}

/// The output PSDs (gain² × the road's temporal PSD) under each stationary road set.
pub fn output_psds(
    exp: &crate::spec::Experiment,
    study: &Study,
    dir: &Path,
) -> Result<Vec<Figure>> {
    let mut out = Vec::new();
    for c in &study.model.psds {
        let Some((road, class)) = &c.under else {
            continue;
        };
        let fig = Figure::OutputPsd(road.clone());
        let title = format!(
            "Output PSDs under {road} (ISO class {class}) at {} m/s: gain² × the road's PSD",
            c.speed
        );
        quantity_grid(exp, study, c, &fig, &title, dir)?;
        out.push(fig);
    }
    Ok(out)
}

/// Heat maps of the main variant's first algorithm's selected design's
/// expected J1–J3 improvement over speed × class (`speed_class.parquet`).
pub fn speed_class(
    exp: &crate::spec::Experiment,
    study: &Study,
    dir: &Path,
) -> Result<Option<Figure>> {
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
    // A value per (class, speed) cell, rows bottom to top, `missing` where a
    // cell has no row.
    fn grid_of<T: Copy>(
        classes: &[char],
        speeds: &[f64],
        value: &dyn Fn(char, f64) -> Option<T>,
        missing: T,
    ) -> Vec<Vec<T>> {
        classes
            .iter()
            .map(|c| {
                speeds
                    .iter()
                    .map(|v| value(*c, *v).unwrap_or(missing))
                    .collect()
            })
            .collect()
    }
    let panels: Vec<plot::HeatPanel> = ["J1", "J2", "J3"]
        .iter()
        .enumerate()
        .map(|(k, j)| plot::HeatPanel {
            title: format!("{j} improvement [%]"),
            x_label: "speed [m/s]".into(),
            y_label: "ISO class".into(),
            columns: speeds.iter().map(|v| format!("{v}")).collect(),
            rows: classes.iter().map(|c| c.to_string()).collect(),
            values: grid_of(
                &classes,
                &speeds,
                &|c, v| cell(c, v).map(|r| r.improvement[k]),
                f64::NAN,
            ),
            marked: grid_of(
                &classes,
                &speeds,
                &|c, v| cell(c, v).map(|r| !r.feasible),
                false,
            ),
        })
        .collect();
    let (legend, _) = model_look(exp, study, design);
    let fig = Figure::SpeedClass;
    plot::heat_maps(
        &dir.join(fig.file()),
        &format!("{legend}: expected improvement on stationary ISO roads (×: a peak estimate breaks a limit)"),
        &panels,
    )?;
    Ok(Some(fig))
}
