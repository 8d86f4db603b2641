//! The report's figures: for each, one function that lays out the data the
//! analysis computed for it and hands it to a plot kind, and one place
//! ([`Figure`]) that names its file and its caption. Time histories are in
//! [`time`], the model's figures (frequency responses, output PSDs, the
//! speed × class map) in [`model`].

mod model;
mod time;

use std::path::Path;

use crate::error::Result;
use crate::identity::{DesignId, NO_ROAD};
use crate::style::{palette, Marker, Rgb};

use super::doc::Doc;
use super::plot::{self, Category, Line, Panel, Points};
use crate::analysis::figures::{BenchmarkStudy, Convergence, Pareto, ParetoSet};
use crate::analysis::reference::ReferenceStudy;
use crate::analysis::{Study, Subject};

pub use model::{frequency_response, output_psds, speed_class};
pub use time::time_histories;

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
    /// Hypervolume fraction of the reference front against evaluations, of a
    /// variant on a road set (`none` for a benchmark).
    Distance(String, String),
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
    /// Promise (gain as tuned) and delivery (gain out of sample) against the
    /// realisations tuned to, on a road set.
    PromiseDelivery(String),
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
            Figure::Distance(variant, road) if road == NO_ROAD => {
                format!("distance_{variant}.png")
            }
            Figure::Distance(variant, road) => format!("distance_{variant}_{road}.png"),
            Figure::Ablation => "ablation.png".into(),
            Figure::OutOfSample(road) => format!("out_of_sample_{road}.png"),
            Figure::FrequencyResponse => "frequency_response.png".into(),
            Figure::OutputPsd(road) => format!("psd_{road}.png"),
            Figure::SpeedClass => "speed_class.png".into(),
            Figure::PromiseDelivery(road) => format!("promise_delivery_{road}.png"),
        }
    }

    /// The caption the report gives it.
    pub fn caption(&self) -> String {
        match self {
            Figure::RoadHeave => {
                "Road profile and chassis displacement (the paper's Fig. 3)".into()
            }
            Figure::Accel => "Chassis vertical acceleration (the paper's Fig. 4)".into(),
            Figure::Tire => "Tire deflection, with an enlarged detail (the paper's Fig. 5)".into(),
            Figure::Attitude => "Pitch and roll".into(),
            Figure::Pareto(road) => format!(
                "Pareto fronts on {road}: each algorithm's non-dominated points over all its seeds, zoomed to the candidates (the baseline, the selected designs and the one built, ringed); a design outside the panel is an arrow at its edge with its gains"
            ),
            Figure::Convergence(of) => format!("Convergence on {of}"),
            Figure::Front(v) => format!("Final fronts of {v} against the true front"),
            Figure::Distance(v, road) if road == NO_ROAD => {
                format!("Hypervolume fraction of the reference front, variant {v}")
            }
            Figure::Distance(v, road) => {
                format!("Hypervolume fraction of the reference front on {road}, variant {v}")
            }
            Figure::Ablation => {
                "Ablation: final hypervolume of each seed per road set, algorithms apart from the other variants"
                    .into()
            }
            Figure::OutOfSample(road) => format!("Out-of-sample improvements on {road}"),
            Figure::FrequencyResponse => "Gains per unit road height against frequency".into(),
            Figure::OutputPsd(road) => format!("Cumulative RMS under {road}"),
            Figure::SpeedClass => {
                "Expected improvement of the selected design over speed and ISO class".into()
            }
            Figure::PromiseDelivery(road) => format!(
                "Promise (gain as tuned) against delivery (gain on fresh realisations) by the realisations tuned to, on {road}"
            ),
        }
    }

    /// Embeds it in the report's document.
    pub fn embed(&self, doc: &mut Doc) {
        doc.figure(self.caption(), self.file());
    }

    /// The same for a report without the paper: no reference to its figures.
    pub fn embed_for(&self, paper: bool, doc: &mut Doc) {
        if paper {
            return self.embed(doc);
        }
        let caption = self.caption();
        let caption = caption
            .split(" (the paper's Fig.")
            .next()
            .unwrap_or(&caption)
            .to_string();
        doc.figure(caption, self.file());
    }
}

/// The colour of a named design in the time histories and Pareto figures.
pub(super) fn design_color(study: &Study, id: &DesignId) -> Rgb {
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

/// Pairwise projections of the fronts on one road set, with the baseline, the
/// published design and every algorithm's selected designs marked.
pub fn pareto(study: &Study, p: &Pareto, dir: &Path) -> Result<Figure> {
    let names: Vec<String> = p
        .objectives
        .iter()
        .map(|m| {
            if p.improvement {
                format!("{} gain over the baseline [%]", m.name())
            } else {
                format!("{} [{}]", m.name(), m.unit())
            }
        })
        .collect();
    let sets: Vec<Points> = p
        .sets
        .iter()
        .map(|(who, points)| {
            let mut tag = None;
            let (label, color, marker) = match who {
                ParetoSet::Reference => (
                    "reference front (grid, refined, and every run)".to_string(),
                    palette::REFERENCE,
                    Marker::Dot,
                ),
                ParetoSet::Front(a) => {
                    let id = a.identity();
                    (
                        format!("{} front (all seeds)", id.label),
                        id.color,
                        id.marker,
                    )
                }
                ParetoSet::Design(d) => {
                    let (label, marker) = match d {
                        DesignId::Baseline => (d.to_string(), Marker::Cross),
                        _ if study
                            .published
                            .as_ref()
                            .is_some_and(|p| d.named() == Some(&p.name)) =>
                        {
                            (format!("{d} (published)"), Marker::Ring)
                        }
                        _ => (d.to_string(), Marker::Ring),
                    };
                    if !d.is_baseline() {
                        tag = d.named().map(str::to_string);
                    }
                    (label, design_color(study, d), marker)
                }
                ParetoSet::Selected(a) => {
                    let id = a.identity();
                    tag = Some(id.label.to_string());
                    (
                        format!("{} selected (median seed)", id.label),
                        id.color,
                        Marker::Square,
                    )
                }
                ParetoSet::Built => (
                    "built (the verdict's design)".to_string(),
                    palette::BUILT,
                    Marker::Halo,
                ),
            };
            Points {
                label,
                color,
                marker,
                points: points.clone(),
                tag,
                pin: !matches!(who, ParetoSet::Reference | ParetoSet::Front(_)),
            }
        })
        .collect();
    let fig = Figure::Pareto(p.road.clone());
    plot::pairwise(
        &dir.join(fig.file()),
        &format!(
            "Pareto fronts{} (road {}){}",
            if p.window.is_some() {
                ", zoomed to the candidates"
            } else {
                ", pairwise projections"
            },
            p.road,
            if p.improvement {
                ": gain over the baseline, up and right is better"
            } else {
                ""
            }
        ),
        &names,
        &sets,
        None,
        p.window.as_deref(),
    )?;
    Ok(fig)
}

/// Hypervolume against evaluations of every algorithm of a variant on a road
/// set: the median over seeds, shaded between the lowest and the highest.
pub fn convergence(c: &Convergence, fig: Figure, dir: &Path) -> Result<Figure> {
    let (variant, road) = (&c.variant, c.road.as_str());
    let title = if road == NO_ROAD {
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
            y_label: if road == NO_ROAD {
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
            axes: plot::Axes::Linear(None),
            bands: c
                .curves
                .iter()
                .map(|k| (k.algorithm.identity().color, k.band.clone()))
                .collect(),
        }],
    )?;
    Ok(fig)
}

/// Every algorithm's hypervolume as a fraction of the reference front's
/// against evaluations (log axis): the median over seeds, shaded between the
/// lowest and the highest, with the 99 % and 99.9 % lines of the budget table.
pub fn distance(r: &ReferenceStudy, dir: &Path) -> Result<Figure> {
    let fig = Figure::Distance(r.variant.clone(), r.road.clone());
    let xs = r.curves.iter().flat_map(|c| c.median.iter().map(|p| p.0));
    let x0 = xs.clone().fold(f64::INFINITY, f64::min).max(1.0);
    let x1 = xs.fold(0.0, f64::max).max(x0 * 10.0);
    // The y range starts where the slowest median passes a tenth of the way
    // up, so that the approach to 1 is visible rather than the first generations.
    let lows: Vec<f64> = r
        .curves
        .iter()
        .filter_map(|c| c.median.iter().map(|p| p.1).find(|v| v.is_finite()))
        .collect();
    let lo = lows.iter().copied().fold(1.0, f64::min);
    let y0 = (lo.max(0.0) * 0.98).min(0.95);
    let clip = |v: f64| v.max(y0);
    let targets: Vec<Vec<(f64, f64)>> = crate::analysis::reference::TARGETS
        .iter()
        .map(|t| vec![(x0, *t), (x1, *t)])
        .collect();
    type Clipped = (Vec<(f64, f64)>, Vec<(f64, f64, f64)>);
    let curves: Vec<Clipped> = r
        .curves
        .iter()
        .map(|c| {
            (
                c.median.iter().map(|p| (p.0, clip(p.1))).collect(),
                c.band.iter().map(|p| (p.0, clip(p.1), clip(p.2))).collect(),
            )
        })
        .collect();
    let mut lines: Vec<Line> = r
        .curves
        .iter()
        .zip(&curves)
        .map(|(c, (m, _))| Line {
            label: c.algorithm.label().into(),
            color: c.algorithm.identity().color,
            points: m,
            faint: false,
        })
        .collect();
    // Each target its own grey, the tighter darker, so that the two read apart.
    for (i, (t, pts)) in crate::analysis::reference::TARGETS
        .iter()
        .zip(&targets)
        .enumerate()
    {
        lines.push(Line {
            label: format!("{:.1} % of the reference", t * 100.0).replace(".0 %", " %"),
            color: palette::TARGETS[i.min(palette::TARGETS.len() - 1)],
            points: pts,
            faint: false,
        });
    }
    let title = if r.road == NO_ROAD {
        format!("Distance to the reference front (variant {})", r.variant)
    } else {
        format!(
            "Distance to the reference front (road {}, variant {})",
            r.road, r.variant
        )
    };
    plot::stacked(
        &dir.join(fig.file()),
        &title,
        &[Panel {
            title: "median over seeds, shaded: range; values below the axis drawn at its foot"
                .into(),
            x_label: "evaluations".into(),
            y_label: "hypervolume / reference front's".into(),
            lines,
            axes: plot::Axes::LogX((x0, x1)),
            bands: r
                .curves
                .iter()
                .zip(&curves)
                .map(|(c, (_, b))| (c.algorithm.identity().color, b.clone()))
                .collect(),
        }],
    )?;
    Ok(fig)
}

/// The ablation: final hypervolume of every run group, per road set (the
/// hypervolumes of different road sets are not comparable: each is normalised
/// by its own baseline), with the algorithms of a road set's first variant in
/// one panel and the other variants (groupings, other settings) beside that
/// variant's first algorithm in another; at most three panels a row.
pub fn ablation(study: &Study, dir: &Path) -> Result<Figure> {
    let mut panels: Vec<(String, Vec<Category>)> = Vec::new();
    let mut scales: Vec<String> = Vec::new();
    let compared = &study.compared_ablation;
    let roads = crate::analysis::summary::distinct(compared.iter().map(|r| r.group.road.clone()));
    for road in roads {
        let rows: Vec<_> = compared.iter().filter(|r| r.group.road == road).collect();
        let place = if road == NO_ROAD {
            "benchmarks".to_string()
        } else {
            road.clone()
        };
        let (variant, algorithm) = (rows[0].group.variant.clone(), rows[0].group.algorithm);
        let cat = |r: &crate::analysis::AblationRow, label: String| -> Category {
            (label, r.group.algorithm.identity().color, r.finals.clone())
        };
        let algorithms: Vec<Category> = rows
            .iter()
            .filter(|r| r.group.variant == variant)
            .map(|r| cat(r, r.group.algorithm.label().replace(' ', " · ")))
            .collect();
        let others: Vec<_> = rows.iter().filter(|r| r.group.variant != variant).collect();
        if others.is_empty() {
            panels.push((format!("{place}: {variant}"), algorithms));
            scales.push(road.clone());
            continue;
        }
        if algorithms.len() > 1 {
            panels.push((format!("{place}: algorithms, {variant}"), algorithms));
            scales.push(road.clone());
        }
        let variants: Vec<Category> = rows
            .iter()
            .filter(|r| r.group.variant == variant && r.group.algorithm == algorithm)
            .chain(others)
            .map(|r| {
                cat(
                    r,
                    format!("{} · {}", r.group.variant, r.group.algorithm.label()),
                )
            })
            .collect();
        panels.push((
            format!("{place}: variants, {}", algorithm.label()),
            variants,
        ));
        scales.push(road.clone());
    }
    // The panels of one road set share a scale: their hypervolumes are of
    // one problem, so equal heights are equal values.
    let rows: Vec<Vec<(String, Vec<Category>)>> = panels.chunks(3).map(|c| c.to_vec()).collect();
    let scales: Vec<Vec<String>> = scales.chunks(3).map(|c| c.to_vec()).collect();
    let fig = Figure::Ablation;
    plot::strips(
        &dir.join(fig.file()),
        "Ablation — final hypervolume of each seed (box: quartiles; bar: median; one scale per road set)",
        "hypervolume",
        &rows,
        false,
        &scales,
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
                tag: None,
                pin: false,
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
        None,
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
    // Named designs (the published one may lose 40 % where the selected
    // designs gain 2 %) in a row of their own, on their own scale.
    let named: Vec<_> = rows
        .iter()
        .filter(|o| matches!(o.who, Subject::Design { .. }))
        .collect();
    let selected: Vec<_> = rows
        .iter()
        .filter(|o| matches!(o.who, Subject::Algorithm(_)))
        .collect();
    let panels_of =
        |these: &[&&crate::analysis::OutOfSample], what: &str| -> Vec<(String, Vec<Category>)> {
            first
                .metrics
                .iter()
                .enumerate()
                .map(|(k, h)| {
                    (
                        format!("{} gain [%], {what}", h.metric.name()),
                        these
                            .iter()
                            .map(|o| {
                                // Short labels, a word a line: four fit under a third of the width.
                                let (label, color) = match &o.who {
                                    Subject::Design { name: d, published } => (
                                        if *published {
                                            "published".to_string()
                                        } else {
                                            d.clone()
                                        },
                                        design_color(study, &DesignId::Named(d.clone())),
                                    ),
                                    // Tuned elsewhere: named by the road set; lighter
                                    // when that is a stationary road set's expectation.
                                    Subject::Algorithm(a) if o.elsewhere() => (
                                        format!("{} · tuned to · {}", a.label(), o.tuned_on),
                                        if study.tuned.iter().any(|t| t.elsewhere == o.tuned_on) {
                                            a.identity().color.lighter()
                                        } else {
                                            a.identity().color
                                        },
                                    ),
                                    Subject::Algorithm(a) => (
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
                .collect()
        };
    // One row per objective: the named designs' panel beside the selected
    // designs', each on its own scale.
    let parts: Vec<Vec<(String, Vec<Category>)>> = [
        (named.as_slice(), "named designs"),
        (selected.as_slice(), "selected designs"),
    ]
    .iter()
    .filter(|(these, _)| !these.is_empty())
    .map(|(these, what)| panels_of(these, what))
    .collect();
    let rows: Vec<Vec<(String, Vec<Category>)>> = (0..first.metrics.len())
        .map(|k| parts.iter().map(|p| p[k].clone()).collect())
        .collect();
    let fig = Figure::OutOfSample(road.to_string());
    plot::strips(
        &dir.join(fig.file()),
        &format!(
            "Out of sample — {} fresh realisations of {road} (dots: seed × realisation)",
            first.realisations
        ),
        "improvement [%]",
        &rows,
        true,
        // Each panel its own scale: a named design far off (the published
        // one's −40 %) would flatten the selected designs' spread.
        &[],
    )?;
    Ok(Some(fig))
}

/// Promise and delivery against K, the realisations tuned to, one panel per
/// objective: the promise (mean over seeds) and the delivery (mean over fresh
/// realisations), each shaded with its 95 % bootstrap interval, of the
/// single-condition tunings; a duty-cycle tuning as a short stroke at its K.
pub fn promise_delivery(r: &crate::analysis::robust::Robustness, dir: &Path) -> Result<Figure> {
    let fig = Figure::PromiseDelivery(r.road.clone());
    let ks = r.by_realisations();
    let duty: Vec<&crate::analysis::robust::Tuning> =
        r.tunings.iter().filter(|t| t.conditions > 1).collect();
    let kmax = r
        .tunings
        .iter()
        .map(|t| t.realisations)
        .max()
        .unwrap_or(1)
        .max(2) as f64;
    let n = ks
        .first()
        .or(duty.first())
        .map(|t| t.gaps.len())
        .unwrap_or(0);
    let delivery_color = palette::OTHERS[2];
    // Per objective: promise, delivery, zero, and each duty cycle's two strokes.
    let mut data: Vec<Vec<Vec<(f64, f64)>>> = Vec::new();
    let mut bands: Vec<Vec<crate::report::plot::Band>> = Vec::new();
    for k in 0..n {
        let at = |t: &crate::analysis::robust::Tuning| t.realisations as f64;
        let mut lines = vec![
            ks.iter().map(|t| (at(t), t.gaps[k].promise)).collect(),
            ks.iter().map(|t| (at(t), t.gaps[k].delivery)).collect(),
            vec![(0.8, 0.0), (kmax * 1.25, 0.0)],
        ];
        for t in &duty {
            let x = at(t);
            lines.push(vec![
                (x * 0.85, t.gaps[k].promise),
                (x * 1.15, t.gaps[k].promise),
            ]);
            lines.push(vec![
                (x * 0.85, t.gaps[k].delivery),
                (x * 1.15, t.gaps[k].delivery),
            ]);
        }
        data.push(lines);
        let mut these = vec![
            (
                palette::BLUE.lighter(),
                ks.iter()
                    .map(|t| {
                        let (lo, hi) = t.gaps[k].promise_interval;
                        (at(t), lo, hi)
                    })
                    .collect(),
            ),
            (
                delivery_color.lighter(),
                ks.iter()
                    .map(|t| (at(t), t.gaps[k].interval.0, t.gaps[k].interval.1))
                    .collect(),
            ),
        ];
        for t in &duty {
            let x = at(t);
            for (c, (lo, hi)) in [
                (palette::OTHERS[0], t.gaps[k].promise_interval),
                (palette::OTHERS[1], t.gaps[k].interval),
            ] {
                these.push((c.lighter(), vec![(x * 0.85, lo, hi), (x * 1.15, lo, hi)]));
            }
        }
        bands.push(these);
    }
    let panels: Vec<Panel> = (0..n)
        .map(|k| {
            let metric = ks.first().or(duty.first()).expect("a tuning").gaps[k].metric;
            let mut lines = vec![
                Line {
                    label: "promise: gain as tuned, mean over seeds (shaded: 95 % interval)".into(),
                    color: palette::BLUE,
                    points: &data[k][0],
                    faint: false,
                },
                Line {
                    label: format!(
                        "delivery: gain on {} fresh realisations (shaded: 95 % interval)",
                        r.realisations
                    ),
                    color: delivery_color,
                    points: &data[k][1],
                    faint: false,
                },
                Line {
                    label: "baseline".into(),
                    color: palette::BASELINE,
                    points: &data[k][2],
                    faint: true,
                },
            ];
            for (i, t) in duty.iter().enumerate() {
                lines.push(Line {
                    label: format!("{}: promise", t.variant),
                    color: palette::OTHERS[0],
                    points: &data[k][3 + 2 * i],
                    faint: false,
                });
                lines.push(Line {
                    label: format!("{}: delivery", t.variant),
                    color: palette::OTHERS[1],
                    points: &data[k][4 + 2 * i],
                    faint: false,
                });
            }
            Panel {
                title: format!("{} gain", metric.name()),
                x_label: "realisations tuned to, K".into(),
                y_label: format!("{} gain over the baseline [%]", metric.name()),
                lines,
                axes: plot::Axes::LogTwo((0.8, kmax * 1.25)),
                bands: bands[k].clone(),
            }
        })
        .collect();
    plot::grid(
        &dir.join(fig.file()),
        &format!(
            "Promise against delivery — {} on {}, by the realisations tuned to",
            r.algorithm.label(),
            r.road
        ),
        n.clamp(1, 3),
        &panels,
    )?;
    Ok(fig)
}
