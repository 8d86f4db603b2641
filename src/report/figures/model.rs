//! The model's figures: the gains of every model design, the output PSDs under
//! each stationary road set and the speed × class map.

use std::path::Path;

use super::super::plot::{self, Line, Panel};
use super::{design_color, Figure};
use crate::analysis::Study;
use crate::error::Result;
use crate::results::{DesignId, Results};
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

/// The four quantities the gain and PSD figures show: title, gain unit, PSD
/// unit, value.
type Quantity = (
    &'static str,
    &'static str,
    &'static str,
    fn(&crate::model::stationary::Gains) -> f64,
);

const QUANTITIES: [Quantity; 4] = [
    ("Body acceleration", "(m/s²)/m", "(m/s²)²/Hz", |g| {
        g.accel
    }),
    ("Tire deflection (Σ wheels)", "m/m", "m²/Hz", |g| g.tire),
    ("Pitch", "rad/m", "rad²/Hz", |g| g.pitch),
    ("Roll", "rad/m", "rad²/Hz", |g| g.roll),
];

/// One design's line in the model figures: legend, colour, faint, points.
type ModelLine = (String, Rgb, bool, Vec<(f64, f64)>);

/// Each model design's points of one quantity, as `map(f, gain)`.
fn response_lines(
    exp: &crate::spec::Experiment,
    res: &Results,
    study: &Study,
    value: fn(&crate::model::stationary::Gains) -> f64,
    map: &dyn Fn(f64, f64) -> f64,
) -> Vec<ModelLine> {
    crate::stats::distinct(res.responses.iter().map(|r| &r.design))
        .into_iter()
        .map(|n| {
            let (legend, color) = model_look(exp, study, n);
            let pts = res
                .responses
                .iter()
                .filter(|r| &r.design == n)
                .map(|r| (r.frequency, map(r.frequency, value(&r.gains))))
                .collect();
            (legend, color, n.is_baseline(), pts)
        })
        .collect()
}

/// Draws a 2 × 2 grid of log–log panels, one per quantity.
#[allow(clippy::too_many_arguments)]
fn quantity_grid(
    exp: &crate::spec::Experiment,
    res: &Results,
    study: &Study,
    fig: &Figure,
    title: &str,
    unit: &dyn Fn(&Quantity) -> String,
    map: &dyn Fn(f64, f64) -> f64,
    dir: &Path,
) -> Result<()> {
    let data: Vec<Vec<ModelLine>> = QUANTITIES
        .iter()
        .map(|q| response_lines(exp, res, study, q.3, map))
        .collect();
    let panels: Vec<Panel> = QUANTITIES
        .iter()
        .zip(&data)
        .enumerate()
        .map(|(k, (q, lines))| Panel {
            title: q.0.to_string(),
            x_label: "frequency [Hz]".into(),
            y_label: unit(q),
            lines: lines
                .iter()
                .map(|(legend, color, faint, pts)| Line {
                    label: if k == 0 {
                        legend.clone()
                    } else {
                        String::new()
                    },
                    color: *color,
                    points: pts.as_slice(),
                    faint: *faint,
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
    res: &Results,
    study: &Study,
    dir: &Path,
) -> Result<Option<Figure>> {
    if res.responses.is_empty() {
        return Ok(None);
    }
    let fig = Figure::FrequencyResponse;
    quantity_grid(
        exp,
        res,
        study,
        &fig,
        &format!(
            "Gains per unit road height at {} m/s (independent tracks, rear wheels (a+b)/v later)",
            exp.main().spec.vehicle.speed
        ),
        &|q| format!("gain [{}]", q.1),
        &|_, g| g,
        dir,
    )?;
    Ok(Some(fig))
}

/// The output PSDs (gain² × the road's temporal PSD) under a stationary road set.
pub fn output_psd(
    exp: &crate::spec::Experiment,
    res: &Results,
    study: &Study,
    road: &crate::spec::RoadSet,
    dir: &Path,
) -> Result<Option<Figure>> {
    let (Some((r, _)), false) = (road.stationary(), res.responses.is_empty()) else {
        return Ok(None);
    };
    let class = road.class().unwrap_or('?');
    let v = exp.main().spec.vehicle.speed;
    let fig = Figure::OutputPsd(road.name().to_string());
    quantity_grid(
        exp,
        res,
        study,
        &fig,
        &format!(
            "Output PSDs under {} (ISO class {class}) at {v} m/s: gain² × the road's PSD",
            road.name()
        ),
        &|q| format!("PSD [{}]", q.2),
        // The gains are amplitude ratios; the PSD is gain² × the road's.
        &|f, g| g * g * r.temporal_psd(f, v),
        dir,
    )?;
    Ok(Some(fig))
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
