//! The data of the figures, apart from their drawing: each record holds the
//! numbers one figure shows (points, curves, bands, windows), computed here
//! from the results so that `report::figures` only lays them out and draws.

use std::collections::BTreeMap;

use super::engineering::median_seed;
use crate::algorithms::AlgorithmKind;
use crate::model::Metric;
use crate::optim::pareto::{igd, non_dominated_unique};
use crate::optim::select::improvement;
use crate::problems::Benchmark;
use crate::results::key::NONE;
use crate::results::{DesignId, Results, RunGroup, TraceRecord};
use crate::spec::Experiment;

use super::tables::{AblationRow, Published, SelectedStats};

/// One algorithm's convergence: hypervolume against evaluations, the median
/// over seeds and the band between the lowest and the highest.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// The algorithm.
    pub algorithm: AlgorithmKind,
    /// (evaluations, median hypervolume).
    pub median: Vec<(f64, f64)>,
    /// (evaluations, lowest, highest).
    pub band: Vec<(f64, f64, f64)>,
}

impl Curve {
    /// The curve of values recorded at each evaluation count, one per seed:
    /// the median (the upper of two middle values) and the range.
    pub fn over_seeds(algorithm: AlgorithmKind, by_eval: BTreeMap<u64, Vec<f64>>) -> Curve {
        let mut median = Vec::new();
        let mut band = Vec::new();
        for (e, mut v) in by_eval {
            v.sort_by(f64::total_cmp);
            median.push((e as f64, v[v.len() / 2]));
            band.push((e as f64, v[0], v[v.len() - 1]));
        }
        Curve {
            algorithm,
            median,
            band,
        }
    }
}

/// The convergence figure of one variant on one road set (`none` for a benchmark).
#[derive(Debug, Clone, PartialEq)]
pub struct Convergence {
    /// The variant.
    pub variant: String,
    /// The road set, `none` for a benchmark.
    pub road: String,
    /// One curve per algorithm, in the order the runs were written.
    pub curves: Vec<Curve>,
}

impl Convergence {
    /// The convergence of every algorithm of a variant on a road set.
    pub fn of(res: &Results, variant: &str, road: &str) -> Convergence {
        let curves = res
            .groups()
            .into_iter()
            .filter(|g| g.variant == variant && g.road == road)
            .map(|g| {
                let mut by_eval: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
                for r in res.generations_of(&g) {
                    by_eval
                        .entry(r.evaluations)
                        .or_default()
                        .push(r.hypervolume);
                }
                Curve::over_seeds(g.algorithm, by_eval)
            })
            .collect();
        Convergence {
            variant: variant.to_string(),
            road: road.to_string(),
            curves,
        }
    }
}

/// A set of points of a Pareto projection: whose, and their objective values.
#[derive(Debug, Clone, PartialEq)]
pub enum ParetoSet {
    /// The road set's reference front (grid, refinement and every run joined).
    Reference,
    /// An algorithm's feasible front points over every seed, the
    /// non-dominated ones.
    Front(AlgorithmKind),
    /// A named design or the baseline.
    Design(DesignId),
    /// An algorithm's representative selected design (its median seed, the
    /// one the verdict and the time histories show).
    Selected(AlgorithmKind),
    /// The design the verdict builds, where it was tuned to this road set
    /// by this variant (or is a named design): drawn around its marker.
    Built,
}

/// The Pareto projections of one road set: every algorithm's fronts, the
/// baseline and the published design, and every algorithm's selected designs,
/// in the order they are drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Pareto {
    /// The variant whose runs are shown.
    pub variant: String,
    /// The road set.
    pub road: String,
    /// The objectives, the projections' axes.
    pub objectives: Vec<Metric>,
    /// Each set with its points: each objective's improvement over the
    /// baseline in % where there is a baseline (`improvement`), else the
    /// objective values.
    pub sets: Vec<(ParetoSet, Vec<Vec<f64>>)>,
    /// True when the points are improvements over the baseline (positive is
    /// better), false when they are objective values.
    pub improvement: bool,
    /// Per objective, the range the projections show: the region of the
    /// candidates (the baseline, the selected designs and the one built),
    /// widened by half its span and at least 0.5 each way; `None` shows
    /// every point. A design outside it is drawn at the edge, pointing out.
    pub window: Option<Vec<(f64, f64)>>,
}

/// The region of the candidates ([`Pareto::window`]) from their points.
pub fn candidate_window(points: &[&Vec<f64>], n: usize) -> Option<Vec<(f64, f64)>> {
    if points.is_empty() {
        return None;
    }
    let window: Vec<(f64, f64)> = (0..n)
        .map(|k| {
            let (lo, hi) = points
                .iter()
                .map(|p| p[k])
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                });
            let pad = (0.5 * (hi - lo)).max(0.5);
            (lo - pad, hi + pad)
        })
        .collect();
    window
        .iter()
        .all(|(a, b)| a.is_finite() && b.is_finite())
        .then_some(window)
}

impl Pareto {
    /// The projections of a Table-1 road set; `None` with fewer than two
    /// objectives. `built` is the verdict's design, marked where it is this
    /// variant's pick on this road set or a named design; with a baseline,
    /// the projections are zoomed to the candidates ([`Pareto::window`]).
    pub fn of(
        res: &Results,
        objectives: &[Metric],
        selected: &[SelectedStats],
        published: Option<&Published>,
        built: Option<&super::decision::Candidate>,
        variant: &str,
        road: &str,
    ) -> Option<Pareto> {
        if objectives.len() < 2 {
            return None;
        }
        let groups: Vec<&RunGroup> = selected
            .iter()
            .filter(|s| s.group.variant == variant && s.group.road == road)
            .map(|s| &s.group)
            .collect();
        let mut sets = Vec::new();
        let reference: Vec<Vec<f64>> = res
            .reference
            .iter()
            .filter(|r| r.variant == variant && r.road == road)
            .map(|r| r.scores.objectives(objectives))
            .collect();
        if !reference.is_empty() {
            sets.push((ParetoSet::Reference, reference));
        }
        // Each algorithm's non-dominated points over all its seeds' fronts:
        // the trade-off it found, without the seeds' dominated spread. A
        // control is drawn first, beneath the algorithms measured against it
        // (its many points would hide them).
        let mut layered = groups.clone();
        layered.sort_by_key(|g| !g.algorithm.is_control());
        for g in &layered {
            let points: Vec<Vec<f64>> = res
                .fronts_of(g)
                .filter(|r| r.feasible)
                .map(|r| r.scores.objectives(objectives))
                .collect();
            let kept = non_dominated_unique(&points);
            sets.push((
                ParetoSet::Front(g.algorithm),
                kept.into_iter().map(|i| points[i].clone()).collect(),
            ));
        }
        // The baseline, the published design, then every other named design.
        let mut designs = vec![DesignId::Baseline];
        designs.extend(published.map(|p| DesignId::Named(p.name.clone())));
        for d in res
            .designs
            .iter()
            .filter(|d| d.variant == variant && d.road == road)
        {
            if d.design.named().is_some() && !designs.contains(&d.design) {
                designs.push(d.design.clone());
            }
        }
        for id in designs {
            if let Some(d) = res.design(variant, road, &id) {
                let point = objectives.iter().map(|m| m.of(&d.metrics)).collect();
                sets.push((ParetoSet::Design(id), vec![point]));
            }
        }
        for g in &groups {
            if let Some((r, _)) = median_seed(res, variant, road, g.algorithm, objectives) {
                sets.push((
                    ParetoSet::Selected(g.algorithm),
                    vec![r.scores.objectives(objectives)],
                ));
            }
        }
        // The design built: a pick of this variant on this road (the
        // candidates are median-seed picks), or a named design.
        if let Some(c) = built {
            let point = match (c.algorithm, c.seed) {
                (Some(a), Some(seed)) if c.variant == variant && c.tuned_on == road => {
                    median_seed(res, variant, road, a, objectives)
                        .filter(|(r, _)| r.key.seed == seed)
                        .map(|(r, _)| r.scores.objectives(objectives))
                }
                (None, _) => res
                    .design(variant, road, &DesignId::Named(c.label.clone()))
                    .map(|d| objectives.iter().map(|m| m.of(&d.metrics)).collect()),
                _ => None,
            };
            if let Some(p) = point {
                sets.push((ParetoSet::Built, vec![p]));
            }
        }
        // As improvements over the baseline on this road set, where it has one.
        let baseline = res.design(variant, road, &DesignId::Baseline).map(|d| {
            objectives
                .iter()
                .map(|m| m.of(&d.metrics))
                .collect::<Vec<f64>>()
        });
        if let Some(b) = &baseline {
            for (_, points) in &mut sets {
                for p in points.iter_mut() {
                    for (v, b) in p.iter_mut().zip(b) {
                        *v = improvement(*b, *v);
                    }
                }
            }
        }
        let focus: Vec<&Vec<f64>> = sets
            .iter()
            .filter(|(w, _)| {
                matches!(
                    w,
                    ParetoSet::Design(DesignId::Baseline)
                        | ParetoSet::Selected(_)
                        | ParetoSet::Built
                )
            })
            .flat_map(|(_, p)| p)
            .collect();
        let window = baseline
            .is_some()
            .then(|| candidate_window(&focus, objectives.len()))
            .flatten();
        Some(Pareto {
            variant: variant.to_string(),
            road: road.to_string(),
            objectives: objectives.to_vec(),
            sets,
            improvement: baseline.is_some(),
            window,
        })
    }
}

/// The time window of the enlarged details: the spec's `report.detail`, or
/// from 0.75 s before to 1.5 s after the baseline's largest front-left tire
/// deflection.
pub fn detail_window(baseline: &TraceRecord, detail: Option<[f64; 2]>) -> (f64, f64) {
    let t = &baseline.trace;
    detail.map(|d| (d[0], d[1])).unwrap_or_else(|| {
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
    })
}

/// How an algorithm's fronts on a benchmark compare with the true front.
#[derive(Debug, Clone)]
pub struct BenchmarkRow {
    /// The variant.
    pub variant: String,
    /// The problem's name.
    pub problem: String,
    /// The algorithm.
    pub algorithm: AlgorithmKind,
    /// Final hypervolume of each seed.
    pub hypervolumes: Vec<f64>,
    /// The true front's hypervolume.
    pub true_hypervolume: f64,
    /// IGD of each seed's front.
    pub igd: Vec<f64>,
}

/// A benchmark variant: its problem, the true front sampled, each
/// algorithm's first seed's final front and the rows of its table.
#[derive(Debug, Clone)]
pub struct BenchmarkStudy {
    /// The variant.
    pub variant: String,
    /// The problem at its size.
    pub problem: Benchmark,
    /// Points of the true front.
    pub true_front: Vec<Vec<f64>>,
    /// Per algorithm, the final front of its first seed.
    pub fronts: Vec<(AlgorithmKind, Vec<Vec<f64>>)>,
    /// Per algorithm, hypervolumes and IGD against the true front.
    pub rows: Vec<BenchmarkRow>,
}

impl BenchmarkStudy {
    /// Every benchmark variant of the experiment.
    pub fn all(exp: &Experiment, res: &Results, ablation: &[AblationRow]) -> Vec<BenchmarkStudy> {
        let mut out = Vec::new();
        for v in &exp.variants {
            let Some(b) = v.benchmark() else {
                continue;
            };
            let tf = b.true_front(if b.n_obj > 2 { 400 } else { 500 });
            let mut rows = Vec::new();
            let mut fronts = Vec::new();
            for g in res.groups().into_iter().filter(|g| g.variant == v.name) {
                let mut seeds: Vec<u64> = res.fronts_of(&g).map(|r| r.key.seed).collect();
                seeds.dedup();
                let points_of = |s: u64| -> Vec<Vec<f64>> {
                    res.fronts_of(&g)
                        .filter(|r| r.key.seed == s)
                        .map(|r| r.scores.objectives(&[]))
                        .collect()
                };
                let igds = seeds.iter().map(|s| igd(&points_of(*s), &tf)).collect();
                rows.push(BenchmarkRow {
                    variant: v.name.clone(),
                    problem: format!("{:?}", b.kind),
                    algorithm: g.algorithm,
                    hypervolumes: ablation
                        .iter()
                        .find(|r| {
                            r.group.variant == v.name
                                && r.group.road == NONE
                                && r.group.algorithm == g.algorithm
                        })
                        .map(|r| r.finals.clone())
                        .unwrap_or_default(),
                    true_hypervolume: b.true_hypervolume(),
                    igd: igds,
                });
                let first = res.fronts_of(&g).next().map(|r| r.key.seed);
                fronts.push((g.algorithm, first.map(points_of).unwrap_or_default()));
            }
            out.push(BenchmarkStudy {
                variant: v.name.clone(),
                problem: b.clone(),
                true_front: tf,
                fronts,
                rows,
            });
        }
        out
    }
}

/// Which of the report's looks a design in a figure takes: the baseline's,
/// the published design's, another named design's, or its algorithm's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Look {
    /// The baseline.
    Baseline,
    /// The paper's published design.
    Published,
    /// Another design of `designs:`.
    Named,
    /// An algorithm's selected design.
    Selected(AlgorithmKind),
}

/// One design's time history as the figures show it.
#[derive(Debug, Clone)]
pub struct ShownTrace {
    /// Who it is.
    pub id: DesignId,
    /// Its legend.
    pub legend: String,
    /// How it is drawn.
    pub look: Look,
    /// Every time step.
    pub trace: suspension_model::simulate::Trace,
}

/// The time histories the report draws (the paper's Figs. 3–5 and the body
/// attitude) on the road set it shows: the baseline, the published and other
/// named designs the results traced, and the first algorithm's selected
/// design of the median seed, with the detail window and the sentence that
/// says what they show.
#[derive(Debug, Clone)]
pub struct TimeHistories {
    /// The road set.
    pub road: String,
    /// The designs with a trace, the baseline first.
    pub shown: Vec<ShownTrace>,
    /// The enlarged details' window, s ([`detail_window`]).
    pub window: (f64, f64),
    /// The baseline's static front-left tyre deflection, m: above it the
    /// wheel would leave the road (its tyre pulls, or with one-sided tyres
    /// it is off the road).
    pub lift_off_deflection: Option<f64>,
    /// What they show, in one sentence.
    pub sentence: String,
}

impl TimeHistories {
    /// The time histories of the road set the report shows (the spec's
    /// `report.road`, else the first Table-1 road set); `None` without a
    /// traced design there.
    pub fn of(
        exp: &Experiment,
        res: &Results,
        roads: &[super::RoadTable],
        published: Option<&Published>,
    ) -> Option<TimeHistories> {
        let t = exp
            .shown_road
            .as_ref()
            .and_then(|r| roads.iter().find(|t| &t.road == r))
            .or(roads.first())?;
        let (road, variant) = (&t.road, &t.variant);
        let first = t.selected.first().map(|s| s.group.algorithm);
        let mut shown = vec![(DesignId::Baseline, "baseline".to_string(), Look::Baseline)];
        if let Some(p) = published {
            shown.push((
                DesignId::Named(p.name.clone()),
                format!("{} (published)", p.name),
                Look::Published,
            ));
        }
        // Every other named design the results traced on this road.
        for tr in res.timeseries.iter().filter(|tr| &tr.road == road) {
            let is_published = published.is_some_and(|p| tr.design.named() == Some(&p.name));
            if tr.design.named().is_some()
                && !is_published
                && !shown.iter().any(|s| s.0 == tr.design)
            {
                shown.push((tr.design.clone(), tr.design.to_string(), Look::Named));
            }
        }
        if let Some(a) = first {
            shown.push((
                DesignId::representative(variant, a),
                format!("{} selected ({variant})", a.label()),
                Look::Selected(a),
            ));
        }
        let traced: Vec<(ShownTrace, &TraceRecord)> = shown
            .into_iter()
            .filter_map(|(id, legend, look)| {
                res.trace(road, &id).map(|r| {
                    let s = ShownTrace {
                        id,
                        legend,
                        look,
                        trace: r.trace.clone(),
                    };
                    (s, r)
                })
            })
            .collect();
        let base = traced.first()?.1;
        let window = detail_window(base, exp.main().car().and_then(|c| c.detail));
        let mut what: Vec<String> = vec!["the baseline".into()];
        if traced.iter().any(|(s, _)| s.look == Look::Published) {
            what.push("the paper's published design".into());
        }
        if let Some(a) = first {
            if traced.len() > what.len() {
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
        let lift_off_deflection = exp.main().car().map(|c| {
            crate::model::statics::DesignPosition::of(&c.vehicle, &c.baseline).tyre_load[0]
                / c.vehicle.tire_stiffness
        });
        Some(TimeHistories {
            lift_off_deflection,
            road: road.clone(),
            shown: traced.into_iter().map(|(s, _)| s).collect(),
            window,
            sentence,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::candidate_window;

    #[test]
    fn the_window_holds_every_candidate_with_half_its_span_or_half_a_percent_each_way() {
        let (a, b, c) = (vec![0.0, 0.0], vec![6.0, 0.2], vec![2.0, 1.0]);
        let w = candidate_window(&[&a, &b, &c], 2).unwrap();
        // J1 spans 6 points: 3 each way; J2 spans 1: 0.5 each way.
        assert_eq!(w, vec![(-3.0, 9.0), (-0.5, 1.5)]);
        // One candidate alone: the least width, 0.5 each way.
        assert_eq!(
            candidate_window(&[&a], 2).unwrap(),
            vec![(-0.5, 0.5), (-0.5, 0.5)]
        );
        // A NaN is no candidate's position; none at all is no window.
        let n = vec![f64::NAN, 1.0];
        assert_eq!(
            candidate_window(&[&a, &n], 2).unwrap(),
            vec![(-0.5, 0.5), (-0.5, 1.5)]
        );
        assert_eq!(candidate_window(&[], 2), None);
        assert_eq!(candidate_window(&[&n], 2), None);
    }
}
