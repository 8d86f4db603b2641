//! The report's figures: for each, one function that gathers its data from the
//! results and the study and draws it, and one place ([`Figure`]) that names
//! its file and its caption.

use std::collections::BTreeMap;
use std::path::Path;

use crate::algorithms::AlgorithmKind;
use crate::error::Result;
use crate::model::Metric;
use crate::problems::Benchmark;
use crate::results::timeseries::selected_label;
use crate::results::{Results, RunGroup, TraceRecord};
use crate::style::{palette, Marker, Rgb};

use super::plot::{self, Category, Line, Panel, Points};
use super::study::Study;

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
        }
    }

    /// The Markdown line that embeds it.
    pub fn embed(&self) -> String {
        format!("![{}]({})", self.caption(), self.file())
    }
}

/// The colour of a named design in the time histories and Pareto figures.
fn design_color(study: &Study, label: &str) -> Rgb {
    if label == "baseline" {
        palette::BASELINE
    } else if study.published.as_ref().is_some_and(|p| p.name == label) {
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
            faint: s.label == "baseline",
        })
        .collect()
}

/// What the time-history figures show: the designs' trace labels with their
/// legend text and colour.
struct Shown {
    label: String,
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
        label: "baseline".into(),
        legend: "baseline".into(),
        color: palette::BASELINE,
    }];
    if let Some(p) = &study.published {
        shown.push(Shown {
            label: p.name.clone(),
            legend: format!("{} (published)", p.name),
            color: palette::PUBLISHED,
        });
    }
    if let Some(a) = algorithms.first() {
        shown.push(Shown {
            label: selected_label(variant, *a),
            legend: format!("{} selected ({variant})", a.label()),
            color: a.identity().color,
        });
    }
    let traces: Vec<(&Shown, &TraceRecord)> = shown
        .iter()
        .filter_map(|s| res.trace(road, &s.label).map(|t| (s, t)))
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
    let window = detail.map(|d| (d[0], d[1])).unwrap_or_else(|| {
        let peak = t
            .time
            .iter()
            .zip(&t.tire_deflection[0])
            .fold(
                (0.0, 0.0f64),
                |a, (&x, &y)| if y.abs() > a.1 { (x, y.abs()) } else { a },
            )
            .0;
        (peak - 0.75, peak + 1.5)
    });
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
pub fn pareto(
    res: &Results,
    study: &Study,
    variant: &str,
    road: &str,
    dir: &Path,
) -> Result<Option<Figure>> {
    let names: Vec<String> = study
        .objectives
        .iter()
        .map(|m| format!("{} [{}]", m.name(), m.unit()))
        .collect();
    if names.len() < 2 {
        return Ok(None);
    }
    let objectives: &[Metric] = &study.objectives;
    let groups: Vec<RunGroup> = study
        .selected
        .iter()
        .filter(|s| s.group.variant == variant && s.group.road == road)
        .map(|s| s.group.clone())
        .collect();
    let mut sets = Vec::new();
    for g in &groups {
        let id = g.algorithm.identity();
        sets.push(Points {
            label: format!("{} fronts (all seeds)", id.label),
            color: id.color,
            marker: id.marker,
            points: res
                .fronts_of(g)
                .filter(|r| r.feasible)
                .map(|r| r.scores.objectives(objectives))
                .collect(),
        });
    }
    let mut designs = vec![(
        "baseline".to_string(),
        Marker::Cross,
        "baseline".to_string(),
    )];
    if let Some(p) = &study.published {
        designs.push((
            p.name.clone(),
            Marker::Ring,
            format!("{} (published)", p.name),
        ));
    }
    for (name, marker, label) in designs {
        if let Some(d) = res.design(variant, road, &name) {
            sets.push(Points {
                label,
                color: design_color(study, &name),
                marker,
                points: vec![objectives.iter().map(|m| m.of(&d.metrics)).collect()],
            });
        }
    }
    for g in &groups {
        let id = g.algorithm.identity();
        sets.push(Points {
            label: format!("{} selected (per seed)", id.label),
            color: id.color,
            marker: Marker::Square,
            points: res
                .selected_of(g)
                .map(|r| r.scores.objectives(objectives))
                .collect(),
        });
    }
    let fig = Figure::Pareto(road.to_string());
    plot::pairwise(
        &dir.join(fig.file()),
        &format!("Pareto fronts, pairwise projections (road {road})"),
        &names,
        &sets,
        None,
    )?;
    Ok(Some(fig))
}

/// One algorithm's convergence: the median line and the min–max band over seeds.
type Curve = (AlgorithmKind, Vec<(f64, f64)>, Vec<(f64, f64, f64)>);

/// Hypervolume against evaluations of every algorithm of a variant on a road
/// set: the median over seeds, shaded between the lowest and the highest.
pub fn convergence(
    res: &Results,
    variant: &str,
    road: &str,
    fig: Figure,
    dir: &Path,
) -> Result<Figure> {
    let groups: Vec<RunGroup> = res
        .groups()
        .into_iter()
        .filter(|g| g.variant == variant && g.road == road)
        .collect();
    let mut data: Vec<Curve> = Vec::new();
    for g in &groups {
        let mut by_eval: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
        for r in res.generations_of(g) {
            by_eval
                .entry(r.evaluations)
                .or_default()
                .push(r.hypervolume);
        }
        let mut median = Vec::new();
        let mut band = Vec::new();
        for (e, mut v) in by_eval {
            v.sort_by(f64::total_cmp);
            median.push((e as f64, v[v.len() / 2]));
            band.push((e as f64, v[0], v[v.len() - 1]));
        }
        data.push((g.algorithm, median, band));
    }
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
            lines: data
                .iter()
                .map(|(a, m, _)| Line {
                    label: a.label().into(),
                    color: a.identity().color,
                    points: m,
                    faint: false,
                })
                .collect(),
            x_range: None,
            bands: data
                .iter()
                .map(|(a, _, b)| (a.identity().color, b.clone()))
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
pub fn benchmark_front(
    res: &Results,
    variant: &str,
    bench: &Benchmark,
    true_front: &[Vec<f64>],
    dir: &Path,
) -> Result<Figure> {
    let names: Vec<String> = (1..=bench.n_obj).map(|k| format!("f{k}")).collect();
    let mut sets = Vec::new();
    for g in res.groups().into_iter().filter(|g| g.variant == variant) {
        let id = g.algorithm.identity();
        let first = res.fronts_of(&g).next().map(|r| r.key.seed);
        sets.push(Points {
            label: format!("{} (first seed)", id.label),
            color: id.color,
            marker: id.marker,
            points: res
                .fronts_of(&g)
                .filter(|r| Some(r.key.seed) == first)
                .map(|r| r.scores.objectives(&[]))
                .collect(),
        });
    }
    let fig = Figure::Front(variant.to_string());
    plot::pairwise(
        &dir.join(fig.file()),
        &format!("{:?}: final fronts against the true front", bench.kind),
        &names,
        &sets,
        Some(true_front),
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
                            super::study::Who::Design(d) => {
                                ("published".to_string(), design_color(study, d))
                            }
                            super::study::Who::Algorithm(a) => (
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
