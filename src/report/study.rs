//! The report's numbers, computed once from the typed results: Table 1 per road
//! set, the selected designs of every run group, the ablation and the named
//! designs' improvements. The Markdown is rendered from these values and
//! `check` guards them, so the two can never disagree.

use crate::algorithms::AlgorithmKind;
use crate::model::{Metric, Suspension};
use crate::optim::select::improvement;
use crate::results::{DesignRow, Results, RunGroup};
use crate::spec::{Experiment, PaperTable};

use super::stats::Stat;

/// The selected designs of one run group over its seeds.
#[derive(Debug, Clone)]
pub struct SelectedStats {
    /// The group.
    pub group: RunGroup,
    /// Runs in the group, and how many found a feasible design to select.
    pub feasible: Stat,
    /// Per metric of [`Metric::ALL`]: the selected designs' values, and their
    /// improvements over the baseline in %.
    pub metrics: Vec<(Metric, Stat, Stat)>,
    /// Per design variable, by name: the selected values.
    pub variables: Vec<(String, Stat)>,
}

impl SelectedStats {
    /// The value and improvement statistics of one metric.
    pub fn metric(&self, m: Metric) -> (Stat, Stat) {
        self.metrics
            .iter()
            .find(|x| x.0 == m)
            .map(|x| (x.1, x.2))
            .unwrap_or((Stat::of(&[]), Stat::of(&[])))
    }
}

/// Table 1 of one road set: the baseline, the published design and each
/// algorithm's selected designs, on the first variant that runs the road set.
#[derive(Debug, Clone)]
pub struct RoadTable {
    /// The road set.
    pub road: String,
    /// The variant whose runs fill the table.
    pub variant: String,
    /// The baseline on this road set.
    pub baseline: Option<DesignRow>,
    /// The published design on this road set.
    pub published: Option<DesignRow>,
    /// Each algorithm's selected designs, in the order the spec lists them.
    pub selected: Vec<SelectedStats>,
    /// The peak factor when the road set is stationary (expected values, peaks
    /// as that many standard deviations); `None` for a sampled road set.
    pub peak_factor: Option<f64>,
}

impl RoadTable {
    /// The published design's improvement of one metric over the baseline.
    pub fn published_improvement(&self, m: Metric) -> f64 {
        match (&self.baseline, &self.published) {
            (Some(b), Some(p)) => improvement(m.of(&b.metrics), m.of(&p.metrics)),
            _ => f64::NAN,
        }
    }
}

/// One row of the ablation: the final hypervolumes of a run group.
#[derive(Debug, Clone)]
pub struct AblationRow {
    /// The group.
    pub group: RunGroup,
    /// The final hypervolume of each seed, in seed order.
    pub finals: Vec<f64>,
    /// Evaluations of one run.
    pub evaluations: u64,
    /// Mean number of points in a run's front.
    pub front_size: f64,
    /// Wall time per run in s (differs between runs of the same spec).
    pub wall_time: Stat,
}

/// A named design's improvement over the baseline on one road set: what the
/// model alone says, no optimiser involved.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignImprovement {
    /// The road set.
    pub road: String,
    /// The design's name.
    pub design: String,
    /// The metric.
    pub metric: Metric,
    /// `100·(baseline − design)/baseline`.
    pub value: f64,
}

/// The published design, as the spec names it.
#[derive(Debug, Clone, PartialEq)]
pub struct Published {
    /// Its key in `designs:`.
    pub name: String,
    /// Its springs and dampers.
    pub suspension: Suspension,
}

/// Whose out-of-sample figures a row holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Who {
    /// A named design (the published one).
    Design(String),
    /// An algorithm's selected designs, over its seeds.
    Algorithm(AlgorithmKind),
}

impl Who {
    /// Its name in check keys: the design's name or the algorithm's.
    pub fn key(&self) -> String {
        match self {
            Who::Design(d) => d.clone(),
            Who::Algorithm(a) => a.name().to_string(),
        }
    }

    /// It as the subject of a sentence.
    pub fn subject(&self) -> String {
        match self {
            Who::Design(d) => format!("the published design {d}"),
            Who::Algorithm(a) => format!("{}'s selected design", a.label()),
        }
    }

    /// Its name in tables.
    pub fn label(&self) -> String {
        match self {
            Who::Design(d) => format!("{d} (published)"),
            Who::Algorithm(a) => format!("{} selected", a.label()),
        }
    }
}

/// One objective's improvement on the tuned road and on fresh realisations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Holdout {
    /// The objective.
    pub metric: Metric,
    /// On realisation 0, the road the optimiser saw: mean over seeds.
    pub in_sample: f64,
    /// On realisations 1 … R: the mean over realisations of the mean over seeds.
    pub out: f64,
    /// 95 % bootstrap interval of `out` over realisations.
    pub low: f64,
    /// Its upper end.
    pub high: f64,
}

/// A design's (or an algorithm's selected designs') figures out of sample.
#[derive(Debug, Clone, PartialEq)]
pub struct OutOfSample {
    /// The variant.
    pub variant: String,
    /// The road set validated on.
    pub road: String,
    /// The road set the designs were optimised on: `road`, or another (a
    /// stationary road set validated on sampled ones).
    pub tuned_on: String,
    /// Whose.
    pub who: Who,
    /// Fresh realisations.
    pub realisations: usize,
    /// Per objective.
    pub metrics: Vec<Holdout>,
    /// (seed, realisation) pairs out of sample on which every objective improves,
    /// and how many there are.
    pub all_improve: (usize, usize),
    /// Every out-of-sample improvement per objective, one per (seed, realisation).
    pub values: Vec<Vec<f64>>,
    /// Per objective, the mean over seeds on each fresh realisation 1 … R.
    pub per_realisation: Vec<Vec<f64>>,
    /// Per objective, each seed's mean over the fresh realisations.
    pub per_seed: Vec<Vec<f64>>,
}

impl OutOfSample {
    /// True when the designs were optimised on another road set than this one.
    pub fn elsewhere(&self) -> bool {
        self.tuned_on != self.road
    }
}

/// Percentile bootstrap 95 % interval of the mean (2 000 resamples, a fixed seed:
/// the same values give the same interval).
pub fn bootstrap_interval(v: &[f64]) -> (f64, f64) {
    use rand::{RngExt, SeedableRng};
    let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if f.len() < 2 {
        return (f64::NAN, f64::NAN);
    }
    let mut rng = rand_pcg::Pcg64::seed_from_u64(2026);
    let mut means: Vec<f64> = (0..2000)
        .map(|_| {
            (0..f.len())
                .map(|_| f[rng.random_range(0..f.len())])
                .sum::<f64>()
                / f.len() as f64
        })
        .collect();
    means.sort_by(f64::total_cmp);
    (means[49], means[1949])
}

/// Everything the report and `check` say about one experiment.
#[derive(Debug, Clone)]
pub struct Study {
    /// The objectives of the main (first) variant.
    pub objectives: Vec<Metric>,
    /// Table 1's metrics: the objectives, then the peaks the limits bound.
    pub table_metrics: Vec<Metric>,
    /// The published study, when the spec gives one.
    pub paper: Option<PaperTable>,
    /// The published design, when the spec names one.
    pub published: Option<Published>,
    /// The baseline design.
    pub baseline: Option<Suspension>,
    /// Table 1 of every road set (car problems).
    pub roads: Vec<RoadTable>,
    /// The selected designs of every run group.
    pub selected: Vec<SelectedStats>,
    /// The ablation, one row per run group.
    pub ablation: Vec<AblationRow>,
    /// Every named design's improvement on every road set (car problems).
    pub design_improvements: Vec<DesignImprovement>,
    /// Out of sample, per Table-1 road set: the published design and each
    /// algorithm's selected designs (empty without `validation:`).
    pub out_of_sample: Vec<OutOfSample>,
    /// Designs tuned to a road set against designs tuned to another (the
    /// expectation) on the same fresh realisations.
    pub tuned: Vec<TunedPair>,
}

/// Distinct values in order of first appearance.
fn distinct<T: PartialEq + Clone>(items: impl Iterator<Item = T>) -> Vec<T> {
    let mut out: Vec<T> = Vec::new();
    for i in items {
        if !out.contains(&i) {
            out.push(i);
        }
    }
    out
}

impl Study {
    /// Computes the study from an experiment's results.
    pub fn of(exp: &Experiment, res: &Results) -> crate::Result<Study> {
        let main = &exp.variants[0].spec;
        let objectives = main.objectives.clone();
        let mut table_metrics = objectives.clone();
        for m in [
            Metric::MaxSuspensionTravel,
            Metric::MaxRoll,
            Metric::MaxPitch,
        ] {
            if !table_metrics.contains(&m) {
                table_metrics.push(m);
            }
        }
        let published = match main.published_design() {
            Some(name) => main
                .named_designs(&exp.path)?
                .into_iter()
                .find(|d| d.name == name)
                .map(|d| Published {
                    name: d.name,
                    suspension: d.suspension,
                }),
            None => None,
        };
        let car = main.problem == crate::spec::ProblemKind::FullCar;
        let baseline = if car {
            Some(main.baseline_design(&exp.path)?)
        } else {
            None
        };

        // Selected designs of every group, in the order the runs were written.
        let groups = distinct(res.selected.iter().map(|r| r.key.group.clone()));
        let selected: Vec<SelectedStats> = groups
            .iter()
            .map(|g| {
                let rows: Vec<_> = res.selected_of(g).collect();
                let feasible: Vec<f64> = rows
                    .iter()
                    .map(|r| if r.feasible { 1.0 } else { f64::NAN })
                    .collect();
                let metrics = if g.is_car() {
                    Metric::ALL
                        .iter()
                        .map(|&m| {
                            let v: Vec<f64> = rows
                                .iter()
                                .map(|r| r.scores.metrics().map(|x| m.of(x)).unwrap_or(f64::NAN))
                                .collect();
                            let i: Vec<f64> = rows.iter().map(|r| r.improvement_of(m)).collect();
                            (m, Stat::of(&v), Stat::of(&i))
                        })
                        .collect()
                } else {
                    Vec::new()
                };
                let n_var = rows.first().map(|r| r.variables.len()).unwrap_or(0);
                let variables = g
                    .variable_names(n_var)
                    .into_iter()
                    .enumerate()
                    .map(|(k, name)| {
                        let v: Vec<f64> = rows
                            .iter()
                            .map(|r| r.variables.get(k).copied().unwrap_or(f64::NAN))
                            .collect();
                        (name, Stat::of(&v))
                    })
                    .collect();
                SelectedStats {
                    group: g.clone(),
                    feasible: Stat::of(&feasible),
                    metrics,
                    variables,
                }
            })
            .collect();

        // Table 1: every road set, with the first variant that runs it.
        let mut roads: Vec<RoadTable> = Vec::new();
        if car {
            for v in &exp.variants {
                for road in distinct(
                    res.selected
                        .iter()
                        .filter(|r| r.key.group.variant == v.name)
                        .map(|r| r.key.group.road.clone()),
                ) {
                    if roads.iter().any(|t| t.road == road) {
                        continue;
                    }
                    roads.push(RoadTable {
                        baseline: res.design(&v.name, &road, "baseline").cloned(),
                        published: published
                            .as_ref()
                            .and_then(|p| res.design(&v.name, &road, &p.name))
                            .cloned(),
                        selected: selected
                            .iter()
                            .filter(|s| s.group.variant == v.name && s.group.road == road)
                            .cloned()
                            .collect(),
                        variant: v.name.clone(),
                        peak_factor: v
                            .spec
                            .roads
                            .iter()
                            .find(|r| r.name == road)
                            .and_then(|r| r.stationary)
                            .map(|st| st.peak_factor),
                        road,
                    });
                }
            }
        }

        // Every named design on every road set (first variant that has it).
        let mut design_improvements = Vec::new();
        let mut seen: Vec<String> = Vec::new();
        for v in &exp.variants {
            for road in distinct(
                res.designs
                    .iter()
                    .filter(|d| d.variant == v.name)
                    .map(|d| d.road.clone()),
            ) {
                if seen.contains(&road) {
                    continue;
                }
                seen.push(road.clone());
                let Some(b) = res.design(&v.name, &road, "baseline") else {
                    continue;
                };
                for d in res
                    .designs
                    .iter()
                    .filter(|d| d.variant == v.name && d.road == road && d.design != "baseline")
                {
                    for &m in &objectives {
                        design_improvements.push(DesignImprovement {
                            road: road.clone(),
                            design: d.design.clone(),
                            metric: m,
                            value: improvement(m.of(&b.metrics), m.of(&d.metrics)),
                        });
                    }
                }
            }
        }

        // The ablation: final hypervolume of every run of every group.
        let ablation = res
            .groups()
            .into_iter()
            .map(|g| {
                // Per seed: the row of its last generation.
                let mut finals: std::collections::BTreeMap<u64, (usize, f64, u64)> =
                    Default::default();
                for r in res.generations_of(&g) {
                    let e = finals.entry(r.key.seed).or_insert((0, f64::NAN, 0));
                    if e.1.is_nan() || r.generation > e.0 {
                        *e = (r.generation, r.hypervolume, r.evaluations);
                    }
                }
                let hv: Vec<f64> = finals.values().map(|x| x.1).collect();
                let evaluations = finals.values().next().map(|x| x.2).unwrap_or(0);
                let front_size = res.fronts_of(&g).count() as f64 / hv.len().max(1) as f64;
                let wall: Vec<f64> = res
                    .timings
                    .iter()
                    .filter(|t| {
                        t.variant == g.variant && t.algorithm == g.algorithm && t.road == g.road
                    })
                    .map(|t| t.wall_time_s)
                    .collect();
                AblationRow {
                    finals: hv,
                    evaluations,
                    front_size,
                    wall_time: Stat::of(&wall),
                    group: g,
                }
            })
            .collect();

        let out_of_sample = out_of_sample(res, &roads, published.as_ref(), &objectives);
        let stationary: Vec<String> = exp
            .spec
            .roads
            .iter()
            .filter(|r| r.stationary.is_some())
            .map(|r| r.name.clone())
            .collect();
        let tuned = tuned_pairs(&out_of_sample, &stationary);
        Ok(Study {
            out_of_sample,
            tuned,
            objectives,
            table_metrics,
            paper: main.paper.clone(),
            published,
            baseline,
            roads,
            selected,
            ablation,
            design_improvements,
        })
    }

    /// The ablation row of a group, if it ran.
    pub fn ablation_of(&self, variant: &str, road: &str, a: AlgorithmKind) -> Option<&AblationRow> {
        self.ablation
            .iter()
            .find(|r| r.group.variant == variant && r.group.road == road && r.group.algorithm == a)
    }
}

/// The out-of-sample figures of every Table-1 road set.
fn out_of_sample(
    res: &Results,
    roads: &[RoadTable],
    published: Option<&Published>,
    objectives: &[Metric],
) -> Vec<OutOfSample> {
    use crate::results::GeneralisationRow;
    let mut out = Vec::new();
    for t in roads {
        // The rows of designs tuned on this table's road set, by the road set
        // validated on; the named designs' rows are where the road is its own.
        let validated = distinct(
            res.generalisation
                .iter()
                .filter(|g| g.variant == t.variant && g.tuned_on == t.road)
                .map(|g| g.road.clone()),
        );
        for road in validated {
            let here = road == t.road;
            let rows: Vec<&GeneralisationRow> = res
                .generalisation
                .iter()
                .filter(|g| g.variant == t.variant && g.road == road)
                .filter(|g| g.tuned_on == t.road || g.selected.is_none())
                .collect();
            let realisations = rows.iter().map(|g| g.realisation).max().unwrap_or(0) as usize;
            let mut whos: Vec<Who> = published
                .filter(|_| here)
                .map(|p| Who::Design(p.name.clone()))
                .into_iter()
                .collect();
            whos.extend(t.selected.iter().map(|s| Who::Algorithm(s.group.algorithm)));
            for who in whos {
                let mine: Vec<&GeneralisationRow> = rows
                    .iter()
                    .copied()
                    .filter(|g| match (&who, g.selected) {
                        (Who::Design(d), None) => &g.design == d,
                        (Who::Algorithm(a), Some((b, _))) => *a == b,
                        _ => false,
                    })
                    .collect();
                // Per realisation, the mean over seeds of each objective's improvement.
                let per_r = |m: Metric, r: u64| {
                    let v: Vec<f64> = mine
                        .iter()
                        .filter(|g| g.realisation == r)
                        .map(|g| g.improvement_of(m))
                        .collect();
                    Stat::of(&v).mean
                };
                // On the road tuned to: realisation 0 here, else the run's own
                // (expected) improvement on the road set it was optimised on.
                let tuned = |m: Metric| match &who {
                    _ if here => per_r(m, 0),
                    Who::Algorithm(a) => t
                        .selected
                        .iter()
                        .find(|s| s.group.algorithm == *a)
                        .map(|s| s.metric(m).1.mean)
                        .unwrap_or(f64::NAN),
                    Who::Design(_) => t.published_improvement(m),
                };
                let per_realisation: Vec<Vec<f64>> = objectives
                    .iter()
                    .map(|&m| (1..=realisations as u64).map(|r| per_r(m, r)).collect())
                    .collect();
                let metrics = objectives
                    .iter()
                    .zip(&per_realisation)
                    .map(|(&m, means)| {
                        let (low, high) = bootstrap_interval(means);
                        Holdout {
                            metric: m,
                            in_sample: tuned(m),
                            out: Stat::of(means).mean,
                            low,
                            high,
                        }
                    })
                    .collect();
                let fresh: Vec<&GeneralisationRow> =
                    mine.iter().copied().filter(|g| g.realisation > 0).collect();
                let all = fresh
                    .iter()
                    .filter(|g| objectives.iter().all(|m| g.improvement_of(*m) > 0.0))
                    .count();
                let seeds = distinct(fresh.iter().map(|g| g.selected.map(|s| s.1)));
                let per_seed = objectives
                    .iter()
                    .map(|m| {
                        seeds
                            .iter()
                            .map(|s| {
                                let v: Vec<f64> = fresh
                                    .iter()
                                    .filter(|g| g.selected.map(|x| x.1) == *s)
                                    .map(|g| g.improvement_of(*m))
                                    .collect();
                                Stat::of(&v).mean
                            })
                            .collect()
                    })
                    .collect();
                out.push(OutOfSample {
                    variant: t.variant.clone(),
                    road: road.clone(),
                    tuned_on: t.road.clone(),
                    realisations,
                    metrics,
                    all_improve: (all, fresh.len()),
                    values: objectives
                        .iter()
                        .map(|m| fresh.iter().map(|g| g.improvement_of(*m)).collect())
                        .collect(),
                    per_realisation,
                    per_seed,
                    who,
                });
            }
        }
    }
    out
}

/// The same algorithm's selected designs tuned on two road sets and validated
/// on the same fresh realisations of one: tuned to a sample (`here`: a
/// sampled road set, this one or another) against tuned to a stationary road
/// set's expectation (`elsewhere`).
#[derive(Debug, Clone, PartialEq)]
pub struct TunedPair {
    /// The road set validated on.
    pub road: String,
    /// The sampled road set the first designs were tuned on.
    pub sample: String,
    /// The stationary road set the other designs were tuned on.
    pub elsewhere: String,
    /// The algorithm.
    pub algorithm: AlgorithmKind,
    /// Seeds with a selected design: tuned here, tuned elsewhere.
    pub seeds: (usize, usize),
    /// Per objective: the mean out-of-sample improvement tuned here and tuned
    /// elsewhere, the paired difference (elsewhere − here) over realisations
    /// with its 95 % bootstrap interval, and the rank test over seeds.
    pub metrics: Vec<TunedMetric>,
}

/// One objective of a [`TunedPair`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TunedMetric {
    /// The objective.
    pub metric: Metric,
    /// Tuned to the sample: out-of-sample mean improvement, %.
    pub here: f64,
    /// Tuned elsewhere: the same, %.
    pub elsewhere: f64,
    /// Mean over realisations of (elsewhere − here), percentage points.
    pub difference: f64,
    /// Its 95 % bootstrap interval.
    pub low: f64,
    /// Its upper end.
    pub high: f64,
    /// Two-sided Mann–Whitney p-value of the per-seed means.
    pub p_value: f64,
    /// Vargha–Delaney A12 of the per-seed means: P(elsewhere > here).
    pub a12: f64,
}

impl TunedMetric {
    /// Which tuning holds better, decided only where both noises agree: the
    /// road's (the interval over realisations excludes 0) and the optimiser's
    /// (the rank test over seeds, p < 0.05). `Some(true)`: the expectation;
    /// `Some(false)`: the sample; `None`: cannot tell.
    pub fn expectation_better(&self) -> Option<bool> {
        if self.p_value.is_nan() || self.p_value >= 0.05 {
            return None;
        }
        if self.low > 0.0 {
            Some(true)
        } else if self.high < 0.0 {
            Some(false)
        } else {
            None
        }
    }
}

/// Every pair of out-of-sample entries of one algorithm on one road set where
/// one was tuned on a sampled road set and the other on a stationary one
/// (`stationary` names them).
pub fn tuned_pairs(study: &[OutOfSample], stationary: &[String]) -> Vec<TunedPair> {
    let mut out = Vec::new();
    for e in study.iter().filter(|o| stationary.contains(&o.tuned_on)) {
        let Who::Algorithm(a) = e.who else { continue };
        for h in study
            .iter()
            .filter(|o| !stationary.contains(&o.tuned_on) && o.road == e.road && o.who == e.who)
        {
            if h.realisations != e.realisations {
                continue;
            }
            let metrics: Vec<TunedMetric> = e
                .metrics
                .iter()
                .enumerate()
                .filter_map(|(k, em)| {
                    let hk = h.metrics.iter().position(|x| x.metric == em.metric)?;
                    let diff: Vec<f64> = e.per_realisation[k]
                        .iter()
                        .zip(&h.per_realisation[hk])
                        .map(|(x, y)| x - y)
                        .collect();
                    let (low, high) = bootstrap_interval(&diff);
                    let (ea, ha): (Vec<f64>, Vec<f64>) = (
                        e.per_seed[k]
                            .iter()
                            .copied()
                            .filter(|v| v.is_finite())
                            .collect(),
                        h.per_seed[hk]
                            .iter()
                            .copied()
                            .filter(|v| v.is_finite())
                            .collect(),
                    );
                    let test = crate::stats::mann_whitney(&ea, &ha);
                    Some(TunedMetric {
                        metric: em.metric,
                        here: h.metrics[hk].out,
                        elsewhere: em.out,
                        difference: Stat::of(&diff).mean,
                        low,
                        high,
                        p_value: test.p,
                        a12: crate::stats::a12(&ea, &ha),
                    })
                })
                .collect();
            let finite = |o: &OutOfSample| {
                o.per_seed
                    .first()
                    .map(|v| v.iter().filter(|x| x.is_finite()).count())
                    .unwrap_or(0)
            };
            out.push(TunedPair {
                seeds: (finite(h), finite(e)),
                road: e.road.clone(),
                sample: h.tuned_on.clone(),
                elsewhere: e.tuned_on.clone(),
                algorithm: a,
                metrics,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(tuned_on: &str, shift: f64, seeds: [f64; 5]) -> OutOfSample {
        let per_r: Vec<f64> = (0..30).map(|r| (r as f64 * 0.7).sin() + shift).collect();
        OutOfSample {
            variant: tuned_on.into(),
            road: "sampled".into(),
            tuned_on: tuned_on.into(),
            who: Who::Algorithm(AlgorithmKind::Nsga2),
            realisations: 30,
            metrics: vec![Holdout {
                metric: Metric::J1,
                in_sample: f64::NAN,
                out: Stat::of(&per_r).mean,
                low: f64::NAN,
                high: f64::NAN,
            }],
            all_improve: (0, 0),
            values: vec![vec![]],
            per_realisation: vec![per_r],
            per_seed: vec![seeds.to_vec()],
        }
    }

    #[test]
    fn a_tuning_is_better_only_where_realisations_and_seeds_agree() {
        // Paired by realisation the expectation-tuned designs gain exactly 1
        // point everywhere; their seeds all above the sample-tuned ones.
        let here = entry("sampled", 0.0, [1.0, 2.0, 3.0, 4.0, 5.0]);
        let there = entry("expected", 1.0, [6.0, 7.0, 8.0, 9.0, 10.0]);
        let pairs = tuned_pairs(&[here.clone(), there], &["expected".to_string()]);
        assert_eq!(pairs.len(), 1);
        let m = pairs[0].metrics[0];
        assert!((m.difference - 1.0).abs() < 1e-12 && (m.low - 1.0).abs() < 1e-12);
        assert!((m.p_value - 2.0 / 252.0).abs() < 1e-12 && m.a12 == 1.0);
        assert_eq!(m.expectation_better(), Some(true));
        assert_eq!(
            (pairs[0].sample.as_str(), pairs[0].elsewhere.as_str()),
            ("sampled", "expected")
        );
        // The same shift with seeds that overlap: the optimiser's noise decides nothing.
        let mixed = entry("expected", 1.0, [1.5, 2.5, 3.5, 4.5, 5.5]);
        let m = tuned_pairs(&[here.clone(), mixed], &["expected".to_string()])[0].metrics[0];
        assert_eq!(m.expectation_better(), None);
        // Without a stationary road set there is nothing to pair.
        assert!(tuned_pairs(&[here.clone(), entry("other", 1.0, [0.0; 5])], &[]).is_empty());
    }

    #[test]
    fn the_bootstrap_interval_brackets_the_mean_and_narrows_with_more_values() {
        let v: Vec<f64> = (0..30).map(|i| (i as f64 * 0.37).sin()).collect();
        let m = Stat::of(&v).mean;
        let (lo, hi) = bootstrap_interval(&v);
        assert!(lo < m && m < hi, "{lo} {m} {hi}");
        // About ±1.96 standard errors for a sample of 30.
        let se = Stat::of(&v).sd / 30f64.sqrt();
        assert!(
            ((hi - lo) / (2.0 * 1.96 * se) - 1.0).abs() < 0.15,
            "{} vs {}",
            hi - lo,
            3.92 * se
        );
        // The same values give the same interval.
        assert_eq!(bootstrap_interval(&v), (lo, hi));
        assert!(bootstrap_interval(&[1.0]).0.is_nan());
    }
}
