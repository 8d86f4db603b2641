//! The report's figures: for each, one function that gathers its data from the
//! results and the study and draws it, and one place ([`Figure`]) that names
//! its file and its caption.

use std::path::Path;

use crate::algorithms::AlgorithmKind;
use crate::error::Result;
use crate::results::{DesignId, Results, TraceRecord};
use crate::style::{palette, Marker, Rgb};

use super::plot::{self, Category, Line, Panel, Points};
use crate::analysis::figures::{
    detail_window, BenchmarkStudy, Convergence, Pareto, Who as ParetoSet,
};
use crate::analysis::{Study, Who};

/// Every figure the report embeds: its file name and caption are decided here.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Figure {
    /// Fig. 3: road profile and chassis displacement.
    RoadHeave,
    /// Fig. 4: chassis vertical acceleration.
    Accel,
    /// Fig. 5: tire deflection with an enlarged detail.
    Tire,
    /// Pitch and roll histories.
    Attitude,
    /// Pairwise Pareto projections on a road set.
    Pareto(String),
    /// Hypervolume against evaluations on a road set (car) or of a variant (benchmark).
    Convergence(String),
    /// Final fronts of a benchmark variant against its true front.
    Front(String),
    /// Final hypervolumes of every run group, a panel per road set.
    Ablation,
    /// Out-of-sample improvements on a road set, a panel per objective.
    OutOfSample(String),
    /// Gains per unit road height against frequency of the model designs.
    FrequencyResponse,
    /// The output PSDs under a stationary road set.
    OutputPsd(String),
    /// The selected design's expected improvement over speed × ISO class.
    SpeedClass,
}

impl Figure {
    /// The PNG's file name within `reports/<name>/`.
    pub fn file(&self) -> String {
        match self {
            Figure::RoadHeave => "fig3_road_heave.png".into(),
            Figure::Accel => "fig4_accel.png".into(),
            Figure::Tire => "fig5_tire.png".into(),
            Figure::Attitude => "attitude.png".into(),
            Figure::Pareto(road) => format!("pareto_{road}.png"),
            Figure::Convergence(of) => format!("convergence_{of}.png"),
            Figure::Front(variant) => format!("front_{variant}.png"),
            Figure::Ablation => "ablation.png".into(),
            Figure::OutOfSample(road) => format!("out_of_sample_{road}.png"),
            Figure::FrequencyResponse => "frequency_response.png".into(),
            Figure::OutputPsd(road) => format!("psd_{road}.png"),
            Figure::SpeedClass => "speed_class.png".into(),
        }
    }

    /// The caption the report gives it.
    pub fn caption(&self) -> String {
        match self {
            Figure::RoadHeave => "Fig. 3: road profile and chassis displacement".into(),
            Figure::Accel => "Fig. 4: chassis vertical acceleration".into(),
            Figure::Tire => "Fig. 5: tire deflection, with an enlarged detail".into(),
            Figure::Attitude => "Pitch and roll".into(),
            Figure::Pareto(road) => format!("Pareto fronts on {road}"),
            Figure::Convergence(of) => format!("Convergence on {of}"),
            Figure::Front(v) => format!("Final fronts of {v} against the true front"),
            Figure::Ablation => {
                "Ablation: final hypervolume per variant and algorithm, one panel per road set"
                    .into()
            }
            Figure::OutOfSample(road) => format!("Out-of-sample improvements on {road}"),
            Figure::FrequencyResponse => "Gains per unit road height against frequency".into(),
            Figure::OutputPsd(road) => format!("Output PSDs under {road}"),
            Figure::SpeedClass => {
                "Expected improvement of the selected design over speed and ISO class".into()
            }
        }
    }

    /// The Markdown line that embeds it.
    pub fn embed(&self) -> String {
        format!("![{}]({})", self.caption(), self.file())
    }
}

/// The colour of a named design in the time histories and Pareto figures.
fn design_color(study: &Study, id: &DesignId) -> Rgb {
    if id.is_baseline() {
        palette::BASELINE
    } else if study
        .published
        .as_ref()
        .is_some_and(|p| id.named() == Some(&p.name))
    {
        palette::PUBLISHED
    } else {
        palette::OTHERS[0]
    }
}

/// Lines of a panel, one per shown design, borrowing their points.
fn to_lines<'a>(data: &'a [(&Shown, Vec<(f64, f64)>)]) -> Vec<Line<'a>> {
    data.iter()
        .map(|(s, p)| Line {
            label: s.legend.clone(),
            color: s.color,
            points: p.as_slice(),
            faint: s.id.is_baseline(),
        })
        .collect()
}

/// What the time-history figures show: the designs' trace labels with their
/// legend text and colour.
struct Shown {
    id: DesignId,
    legend: String,
    color: Rgb,
}

/// The time-history figures (Figs. 3–5 and attitude) on one road set: the
/// baseline, the published design and the first algorithm's selected design of
/// the median seed. Returns the figures and a sentence saying what they show.
pub fn time_histories(
    res: &Results,
    study: &Study,
    road: &str,
    variant: &str,
    algorithms: &[AlgorithmKind],
    detail: Option<[f64; 2]>,
    dir: &Path,
) -> Result<Option<(String, Vec<Figure>)>> {
    let mut shown = vec![Shown {
        id: DesignId::Baseline,
        legend: "baseline".into(),
        color: palette::BASELINE,
    }];
    if let Some(p) = &study.published {
        shown.push(Shown {
            id: DesignId::Named(p.name.clone()),
            legend: format!("{} (published)", p.name),
            color: palette::PUBLISHED,
        });
    }
    if let Some(a) = algorithms.first() {
        shown.push(Shown {
            id: DesignId::representative(variant, *a),
            legend: format!("{} selected ({variant})", a.label()),
            color: a.identity().color,
        });
    }
    let traces: Vec<(&Shown, &TraceRecord)> = shown
        .iter()
        .filter_map(|s| res.trace(road, &s.id).map(|t| (s, t)))
        .collect();
    let Some((_, base)) = traces.first() else {
        return Ok(None);
    };
    let series = |f: &dyn Fn(&TraceRecord) -> &[f64]| -> Vec<(&Shown, Vec<(f64, f64)>)> {
        traces
            .iter()
            .map(|(s, t)| {
                let y = f(t);
                (
                    *s,
                    t.trace
                        .time
                        .iter()
                        .copied()
                        .zip(y.iter().copied())
                        .collect(),
                )
            })
            .collect()
    };
    let t = &base.trace;
    let time_of =
        |y: &[f64]| -> Vec<(f64, f64)> { t.time.iter().copied().zip(y.iter().copied()).collect() };

    // Fig. 3: road and chassis displacement.
    let road_fl = time_of(&t.road[0]);
    let road_fr = time_of(&t.road[1]);
    let heave = series(&|r| &r.trace.heave);
    plot::stacked(
        &dir.join(Figure::RoadHeave.file()),
        &format!("Fig. 3 — road profile and chassis displacement (road {road})"),
        &[
            Panel {
                title: "road height under the front wheels".into(),
                x_label: "time [s]".into(),
                y_label: "height [m]".into(),
                lines: vec![
                    Line {
                        label: "front left".into(),
                        color: palette::ROAD,
                        points: &road_fl,
                        faint: false,
                    },
                    Line {
                        label: "front right".into(),
                        color: palette::OTHERS[0],
                        points: &road_fr,
                        faint: true,
                    },
                ],
                x_range: None,
                bands: vec![],
            },
            Panel {
                title: "chassis displacement x_c".into(),
                x_label: "time [s]".into(),
                y_label: "x_c [m]".into(),
                lines: to_lines(&heave),
                x_range: None,
                bands: vec![],
            },
        ],
    )?;

    // Fig. 4: body acceleration, whole run and a detail around the baseline's
    // largest front-left tire deflection.
    let window = detail_window(base, detail);
    let accel = series(&|r| &r.trace.accel);
    plot::stacked(
        &dir.join(Figure::Accel.file()),
        &format!("Fig. 4 — chassis vertical acceleration, a measure of ride comfort (road {road})"),
        &[
            Panel {
                title: "whole run".into(),
                x_label: "time [s]".into(),
                y_label: "ẍ_c [m/s²]".into(),
                lines: to_lines(&accel),
                x_range: None,
                bands: vec![],
            },
            Panel {
                title: format!("detail, {:.2}–{:.2} s", window.0, window.1),
                x_label: "time [s]".into(),
                y_label: "ẍ_c [m/s²]".into(),
                lines: to_lines(&accel),
                x_range: Some(window),
                bands: vec![],
            },
        ],
    )?;

    // Fig. 5: tire deflection with an enlarged detail.
    let tire = series(&|r| &r.trace.tire_deflection[0]);
    plot::stacked(
        &dir.join(Figure::Tire.file()),
        &format!("Fig. 5 — tire deflection at the front-left wheel, a measure of road holding (road {road})"),
        &[
            Panel {
                title: "whole run".into(),
                x_label: "time [s]".into(),
                y_label: "x_w1 − x_r1 [m]".into(),
                lines: to_lines(&tire),
                x_range: None,
                bands: vec![],
            },
            Panel {
                title: format!("enlarged detail, {:.2}–{:.2} s", window.0, window.1),
                x_label: "time [s]".into(),
                y_label: "x_w1 − x_r1 [m]".into(),
                lines: to_lines(&tire),
                x_range: Some(window),
                bands: vec![],
            },
        ],
    )?;

    // Body attitude.
    let pitch = series(&|r| &r.trace.pitch);
    let roll = series(&|r| &r.trace.roll);
    plot::stacked(
        &dir.join(Figure::Attitude.file()),
        &format!("Body attitude — pitch θy and roll θx (road {road})"),
        &[
            Panel {
                title: "pitch θy".into(),
                x_label: "time [s]".into(),
                y_label: "θy [rad]".into(),
                lines: to_lines(&pitch),
                x_range: None,
                bands: vec![],
            },
            Panel {
                title: "roll θx".into(),
                x_label: "time [s]".into(),
                y_label: "θx [rad]".into(),
                lines: to_lines(&roll),
                x_range: None,
                bands: vec![],
            },
        ],
    )?;

    let mut what: Vec<String> = vec!["the baseline".into()];
    if traces.iter().any(|(s, _)| s.color == palette::PUBLISHED) {
        what.push("the paper's published design".into());
    }
    if let Some(a) = algorithms.first() {
        if traces.len() > what.len() {
            what.push(format!(
                "{}'s selected design (the median seed by the balanced score)",
                a.label()
            ));
        }
    }
    let sentence = format!(
        "Time histories on road `{road}`: {}.",
        match what.len() {
            1 => what[0].clone(),
            _ => format!(
                "{} and {}",
                what[..what.len() - 1].join(", "),
                what[what.len() - 1]
            ),
        }
    );
    Ok(Some((
        sentence,
        vec![
            Figure::RoadHeave,
            Figure::Accel,
            Figure::Tire,
            Figure::Attitude,
        ],
    )))
}

/// Pairwise projections of the fronts on one road set, with the baseline, the
/// published design and every algorithm's selected designs marked.
pub fn pareto(study: &Study, p: &Pareto, dir: &Path) -> Result<Figure> {
    let names: Vec<String> = p
        .objectives
        .iter()
        .map(|m| format!("{} [{}]", m.name(), m.unit()))
        .collect();
    let sets: Vec<Points> = p
        .sets
        .iter()
        .map(|(who, points)| {
            let (label, color, marker) = match who {
                ParetoSet::Front(a) => {
                    let id = a.identity();
                    (
                        format!("{} fronts (all seeds)", id.label),
                        id.color,
                        id.marker,
                    )
                }
                ParetoSet::Design(d) => {
                    let (label, marker) = match d {
                        DesignId::Baseline => ("baseline".to_string(), Marker::Cross),
                        _ => (format!("{d} (published)"), Marker::Ring),
                    };
                    (label, design_color(study, d), marker)
                }
                ParetoSet::Selected(a) => {
                    let id = a.identity();
                    (
                        format!("{} selected (per seed)", id.label),
                        id.color,
                        Marker::Square,
                    )
                }
            };
            Points {
                label,
                color,
                marker,
                points: points.clone(),
            }
        })
        .collect();
    let fig = Figure::Pareto(p.road.clone());
    plot::pairwise(
        &dir.join(fig.file()),
        &format!("Pareto fronts, pairwise projections (road {})", p.road),
        &names,
        &sets,
        None,
    )?;
    Ok(fig)
}

/// Hypervolume against evaluations of every algorithm of a variant on a road
/// set: the median over seeds, shaded between the lowest and the highest.
pub fn convergence(c: &Convergence, fig: Figure, dir: &Path) -> Result<Figure> {
    let (variant, road) = (&c.variant, c.road.as_str());
    let title = if road == crate::results::key::NONE {
        format!("Convergence — hypervolume against evaluations (variant {variant})")
    } else {
        format!("Convergence — hypervolume against evaluations (road {road}, variant {variant})")
    };
    plot::stacked(
        &dir.join(fig.file()),
        &title,
        &[Panel {
            title: "median over seeds, shaded: range".into(),
            x_label: "evaluations".into(),
            y_label: if road == crate::results::key::NONE {
                "hypervolume".into()
            } else {
                "hypervolume (baseline-normalised)".into()
            },
            lines: c
                .curves
                .iter()
                .map(|k| Line {
                    label: k.algorithm.label().into(),
                    color: k.algorithm.identity().color,
                    points: &k.median,
                    faint: false,
                })
                .collect(),
            x_range: None,
            bands: c
                .curves
                .iter()
                .map(|k| (k.algorithm.identity().color, k.band.clone()))
                .collect(),
        }],
    )?;
    Ok(fig)
}

/// The ablation: final hypervolume of every run group, one panel per road set,
/// since hypervolumes of different road sets are not comparable (each is
/// normalised by its own baseline).
pub fn ablation(study: &Study, dir: &Path) -> Result<Figure> {
    let mut panels: Vec<(String, Vec<Category>)> = Vec::new();
    for row in &study.ablation {
        let g = &row.group;
        let title = if g.road == crate::results::key::NONE {
            "benchmarks".to_string()
        } else {
            format!("road {}", g.road)
        };
        let cat: Category = (
            format!("{} · {}", g.variant, g.algorithm.label()),
            g.algorithm.identity().color,
            row.finals.clone(),
        );
        match panels.iter_mut().find(|p| p.0 == title) {
            Some(p) => p.1.push(cat),
            None => panels.push((title, vec![cat])),
        }
    }
    let fig = Figure::Ablation;
    plot::strips(
        &dir.join(fig.file()),
        "Ablation — final hypervolume per variant and algorithm (dots: seeds; box: quartiles; bar: median)",
        "hypervolume",
        &panels,
    )?;
    Ok(fig)
}

/// A benchmark variant's final fronts (first seed of each algorithm) against
/// the true front.
pub fn benchmark_front(b: &BenchmarkStudy, dir: &Path) -> Result<Figure> {
    let names: Vec<String> = (1..=b.problem.n_obj).map(|k| format!("f{k}")).collect();
    let sets: Vec<Points> = b
        .fronts
        .iter()
        .map(|(a, points)| {
            let id = a.identity();
            Points {
                label: format!("{} (first seed)", id.label),
                color: id.color,
                marker: id.marker,
                points: points.clone(),
            }
        })
        .collect();
    let fig = Figure::Front(b.variant.clone());
    plot::pairwise(
        &dir.join(fig.file()),
        &format!("{:?}: final fronts against the true front", b.problem.kind),
        &names,
        &sets,
        Some(&b.true_front),
    )?;
    Ok(fig)
}

/// The out-of-sample improvements on one road set: per objective a panel, per
/// design (published, each algorithm's selected) its (seed, realisation) values.
pub fn out_of_sample(study: &Study, road: &str, dir: &Path) -> Result<Option<Figure>> {
    let rows: Vec<_> = study
        .out_of_sample
        .iter()
        .filter(|o| o.road == road)
        .collect();
    let Some(first) = rows.first() else {
        return Ok(None);
    };
    let panels: Vec<(String, Vec<Category>)> = first
        .metrics
        .iter()
        .enumerate()
        .map(|(k, h)| {
            (
                format!("{} improvement [%]", h.metric.name()),
                rows.iter()
                    .map(|o| {
                        // Short labels, a word a line: four fit under a third of the width.
                        let (label, color) = match &o.who {
                            Who::Design(d) => (
                                "published".to_string(),
                                design_color(study, &DesignId::Named(d.clone())),
                            ),
                            // Tuned elsewhere: named by the road set; lighter
                            // when that is a stationary road set's expectation.
                            Who::Algorithm(a) if o.elsewhere() => (
                                format!("{} · tuned to · {}", a.label(), o.tuned_on),
                                if study.tuned.iter().any(|t| t.elsewhere == o.tuned_on) {
                                    a.identity().color.lighter()
                                } else {
                                    a.identity().color
                                },
                            ),
                            Who::Algorithm(a) => (
                                a.label()
                                    .replace(' ', " · ")
                                    .replace("weighted-sum", "weighted · sum"),
                                a.identity().color,
                            ),
                        };
                        (label, color, o.values[k].clone())
                    })
                    .collect(),
            )
        })
        .collect();
    let fig = Figure::OutOfSample(road.to_string());
    plot::strips(
        &dir.join(fig.file()),
        &format!(
            "Out of sample — {} fresh realisations of {road} (dots: seed × realisation)",
            first.realisations
        ),
        "improvement [%]",
        &panels,
    )?;
    Ok(Some(fig))
}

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
    let mut names: Vec<DesignId> = Vec::new();
    for r in &res.responses {
        if !names.contains(&r.design) {
            names.push(r.design.clone());
        }
    }
    names
        .into_iter()
        .map(|n| {
            let (legend, color) = model_look(exp, study, &n);
            let pts = res
                .responses
                .iter()
                .filter(|r| r.design == n)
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
    let panels: Vec<plot::LogPanel> = QUANTITIES
        .iter()
        .zip(&data)
        .enumerate()
        .map(|(k, (q, lines))| plot::LogPanel {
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
            x_range: (0.5, 30.0),
        })
        .collect();
    plot::log_grid(&dir.join(fig.file()), title, 2, &panels)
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
    let class = road.spec.stationary.map(|s| s.class).unwrap_or('?');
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
