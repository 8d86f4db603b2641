//! The study's answer to "what do I build?": every variant's and algorithm's
//! representative selected design and every named design, weighed on one
//! evaluation set (the fresh realisations of the report's road set, paired
//! with the baseline on each), built only where every objective's delivered
//! gain clears a practical margin; otherwise the baseline is kept. The
//! warnings a reader must see before trusting it are [`super::warnings`]'s,
//! the built design's tolerances and rounding [`super::manufacture`]'s.

use crate::algorithms::AlgorithmKind;
use crate::model::Metric;
use crate::optim::select::SelectionRule;
use crate::problems::Grouping;
use crate::results::{DesignId, GeneralisationRow, Results};
use crate::spec::{Experiment, Variant};

use super::engineering::median_seed;
use super::equivalence::{simpler_equivalent, Equivalent};
use super::manufacture::{rounded, tolerance_share, Rounded, ToleranceShare};
use super::summary::{bootstrap_interval, two_level_interval};
use super::warnings::{warnings, StudyWarning};

/// A candidate's generalisation rows below this count give no interval; with
/// fewer the decision rests on the road tuned to.
pub(super) const MIN_REALISATIONS: usize = 2;

/// A design the verdict weighs.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// The variant it comes from (a named design: the main variant).
    pub variant: String,
    /// The algorithm whose selected design it is; `None` for a named design.
    pub algorithm: Option<AlgorithmKind>,
    /// The run (seed) whose selected design it is.
    pub seed: Option<u64>,
    /// The road set it was tuned to (a named design: the evaluation road).
    pub tuned_on: String,
    /// The selection rule that picked it, or the named design's name.
    pub label: String,
    /// Its design variables by name.
    pub variables: Vec<(String, f64)>,
    /// Per objective (the main variant's, in order): the mean gain over the
    /// baseline on the evaluation set, %.
    pub delivered: Vec<f64>,
    /// Per objective: the 95 % bootstrap interval of that mean over the
    /// realisations (the gain itself, twice, without validation).
    pub interval: Vec<(f64, f64)>,
    /// The share of the evaluation set's realisations on which every
    /// objective improves (1 or 0 without validation).
    pub every_index_better: f64,
    /// Of the algorithm's seeds with fresh rows, on how many the seed's own
    /// pick delivers a positive mean gain on every objective, and of how many.
    pub seeds_holding: Option<(usize, usize)>,
    /// Per objective: the 95 % interval of the gain over the algorithm's
    /// seeds' picks, a two-level bootstrap (seeds, then realisations): what
    /// running the study again would deliver (NaN with one seed).
    pub seeds_interval: Vec<(f64, f64)>,
    /// Per design variable: the lowest and highest value among the seeds'
    /// picks, how far the other runs' designs lie from the one built.
    pub seeds_spread: Vec<(String, f64, f64)>,
    /// Its score by the spec's selection rule over the delivered gains.
    pub score: f64,
    /// Per objective, its gain on each realisation of the evaluation set in
    /// order (empty without validation): what two candidates are paired on.
    pub per_realisation: Vec<Vec<f64>>,
    /// How many conditions it was tuned to: the training realisations ×
    /// loads × speeds of its variant (0 for a named design, tuned to none
    /// here): the simpler of two equivalent candidates has fewer.
    pub conditions: u64,
}

impl Candidate {
    /// True when every objective's interval lies at least `margin` % above zero.
    pub fn clears(&self, margin: f64) -> bool {
        self.interval.iter().all(|(lo, _)| *lo >= margin)
    }

    /// A short name for tables and sentences: "NSGA-II's on `k16` (seed 3)"
    /// or the named design's name.
    pub fn name(&self) -> String {
        match (self.algorithm, self.seed) {
            (Some(a), Some(s)) if self.is_knee() => format!(
                "{}'s {} knee of `{}` (seed {s})",
                a.label(),
                self.label,
                self.variant
            ),
            (Some(a), Some(s)) => format!("{}'s of `{}` (seed {s})", a.label(), self.variant),
            _ => format!("`{}`", self.label),
        }
    }

    /// True for a run's comfort-first or road-holding-first knee rather than
    /// its pick by the selection rule or a named design.
    pub fn is_knee(&self) -> bool {
        self.knee().is_some()
    }

    /// The index a knee is best on (J1 comfort first, J2 road holding
    /// first); `None` for a pick by the rule or a named design.
    pub fn knee(&self) -> Option<Metric> {
        match (self.algorithm, self.label.as_str()) {
            (Some(_), COMFORT_FIRST) => Some(Metric::J1),
            (Some(_), ROAD_HOLDING_FIRST) => Some(Metric::J2),
            _ => None,
        }
    }
}

/// The decision and the candidates it weighed.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    /// The road set whose fresh realisations are the evaluation set.
    pub road: String,
    /// The objectives the gains are of (the main variant's).
    pub objectives: Vec<Metric>,
    /// The practical margin, %.
    pub margin: f64,
    /// The selection rule as the spec writes it.
    pub rule: String,
    /// How many fresh realisations the evaluation set holds (0: none, so the
    /// candidates are judged on the road they were tuned to).
    pub realisations: usize,
    /// The conditions of each realisation where the set is the common one
    /// (`verdict_set.parquet`): the variant whose loads and speeds they are
    /// (the union's variants joined by ` + `), and how many loads and
    /// speeds; `None`: the vehicle as written.
    pub conditions: Option<(String, usize, usize)>,
    /// Every candidate, in the study's order (main variant first).
    pub candidates: Vec<Candidate>,
    /// The candidate built; `None`: keep the baseline.
    pub built: Option<usize>,
    /// The best candidate by the rule, built or not.
    pub best: Option<usize>,
    /// Variants left out, each with whether it was validated on the road at
    /// all: not (`false`), or under other conditions, as its baseline differs
    /// there (`true`: another car, or a duty cycle's loads and speeds).
    pub excluded: Vec<(String, bool)>,
    /// The baseline's design variables, in the main variant's grouping.
    pub baseline: Vec<(String, f64)>,
    /// What the reader must know before trusting the answer.
    pub warnings: Vec<StudyWarning>,
    /// With `tolerances:`, the built (or closest) candidate's draws.
    pub tolerance: Option<ToleranceShare>,
    /// Where the candidate built is not the best by the rule: the best, and
    /// how the two were found equivalent.
    pub equivalent: Option<Equivalent>,
    /// With `round:`, the built (or closest) candidate rounded to the
    /// catalogue steps and what it delivers on the same evaluation set.
    pub rounded: Option<Rounded>,
}

impl Decision {
    /// The candidate built, if any.
    pub fn built(&self) -> Option<&Candidate> {
        self.built.map(|i| &self.candidates[i])
    }

    /// The best candidate by the rule, if any.
    pub fn best(&self) -> Option<&Candidate> {
        self.best.map(|i| &self.candidates[i])
    }

    /// Where the best candidate falls short of the margin: each objective
    /// whose interval's lower end is below it, with that end.
    pub fn shortfalls(&self) -> Vec<(Metric, f64)> {
        self.best()
            .map(|c| {
                self.objectives
                    .iter()
                    .zip(&c.interval)
                    .filter(|(_, (lo, _))| lo.is_nan() || *lo < self.margin)
                    .map(|(m, (lo, _))| (*m, *lo))
                    .collect()
            })
            .unwrap_or_default()
    }
}

/// The score of delivered gains by a selection rule: the worst gain for
/// `balanced` and `knee` (among a handful of candidates there is no knee),
/// the weighted mean for weights.
fn score(rule: &SelectionRule, gains: &[f64]) -> f64 {
    match rule {
        SelectionRule::Weights(w) => {
            let total: f64 = w.iter().sum();
            gains.iter().zip(w).map(|(g, w)| g * w).sum::<f64>() / total
        }
        _ => gains.iter().copied().fold(f64::INFINITY, f64::min),
    }
}

/// A design's variables in `grouping`'s names, or every wheel's where that
/// grouping cannot write it.
fn variables_of(grouping: Grouping, s: &crate::model::Suspension) -> Vec<(String, f64)> {
    let (g, x) = grouping.variables_or_native(s);
    g.variables().into_iter().zip(x).collect()
}

/// The delivered gains of a set of rows: mean, interval and the share on
/// which every objective improves.
fn gains_on(
    rows: &[&GeneralisationRow],
    objectives: &[Metric],
) -> (Vec<f64>, Vec<(f64, f64)>, f64) {
    let mut means = Vec::new();
    let mut intervals = Vec::new();
    for &m in objectives {
        let v: Vec<f64> = rows.iter().map(|g| g.improvement_of(m)).collect();
        means.push(v.iter().sum::<f64>() / v.len() as f64);
        intervals.push(bootstrap_interval(&v));
    }
    let better = rows
        .iter()
        .filter(|g| objectives.iter().all(|m| g.improvement_of(*m) > 0.0))
        .count();
    (means, intervals, better as f64 / rows.len() as f64)
}

/// Per objective, the gain on each of the rows (realisations) in order.
fn per_realisation(rows: &[&GeneralisationRow], objectives: &[Metric]) -> Vec<Vec<f64>> {
    objectives
        .iter()
        .map(|m| rows.iter().map(|g| g.improvement_of(*m)).collect())
        .collect()
}

/// Gains on the road tuned to, without validation, as [`gains_on`] gives
/// them: no interval but the gain itself, and every index better (1) or not (0).
fn in_sample(g: Vec<f64>) -> (Vec<f64>, Vec<(f64, f64)>, f64) {
    let every = if g.iter().all(|x| *x > 0.0) { 1.0 } else { 0.0 };
    let interval = g.iter().map(|x| (*x, *x)).collect();
    (g, interval, every)
}

/// The label of a run's comfort-first knee: the best on J1 among its front
/// designs no worse than the baseline on the other objectives.
pub const COMFORT_FIRST: &str = "comfort-first";

/// The label of a run's road-holding-first knee (the best on J2 so).
pub const ROAD_HOLDING_FIRST: &str = "road-holding-first";

/// A 95 % interval, lower and upper end.
type Interval = (f64, f64);

/// One seed's knee: its rows on the evaluation set and its design variables.
type SeedKnee<'a> = (Vec<&'a GeneralisationRow>, Vec<(String, f64)>);

/// Of a candidate's seeds' own designs on the evaluation set (each seed's
/// rows), on how many the mean gain is positive on every objective, of how
/// many (`None` without fresh rows), and per objective the two-level
/// bootstrap interval of the gain over them.
fn over_seeds(
    per_seed: &[Vec<&GeneralisationRow>],
    realisations: usize,
    objectives: &[Metric],
) -> (Option<(usize, usize)>, Vec<Interval>) {
    let holding = (realisations > 0).then(|| {
        let k = per_seed
            .iter()
            .filter(|rows| gains_on(rows, objectives).0.iter().all(|x| *x > 0.0))
            .count();
        (k, per_seed.len())
    });
    let interval = objectives
        .iter()
        .map(|m| {
            let groups: Vec<Vec<f64>> = per_seed
                .iter()
                .map(|rows| rows.iter().map(|g| g.improvement_of(*m)).collect())
                .collect();
            two_level_interval(&groups)
        })
        .collect();
    (holding, interval)
}

/// The decision of a car study; `None` for a benchmark.
pub fn decide(exp: &Experiment, res: &Results) -> Option<Decision> {
    let main = exp.main();
    let car = main.car()?;
    let road = exp.shown_road.clone()?;
    let objectives = main.objectives.clone();
    // The common evaluation set where the run wrote one (a variant runs loads
    // or speeds), else the generalisation's rows of the report's road set.
    let common = !res.verdict_set.is_empty();
    let source = if common {
        &res.verdict_set
    } else {
        &res.generalisation
    };
    let conditions = exp.evaluation.as_ref().filter(|_| common).map(|e| {
        (
            e.name(),
            e.car.scenarios.loads.len(),
            e.car.scenarios.speeds.len(),
        )
    });
    let fresh = |variant: &str, id: &DesignId, tuned: &str| -> Vec<&GeneralisationRow> {
        let mut rows: Vec<&GeneralisationRow> = source
            .iter()
            .filter(|g| {
                g.variant == variant
                    && &g.design == id
                    && g.road == road
                    && g.tuned_on == tuned
                    && g.realisation > 0
            })
            .collect();
        rows.sort_by_key(|g| g.realisation);
        rows
    };
    // The evaluation set: the main variant's baseline on the fresh
    // realisations; a variant whose baseline differs there ran other
    // conditions, and its gains are not on the same set.
    let baseline = fresh(&main.name, &DesignId::Baseline, &road);
    let realisations = if baseline.len() >= MIN_REALISATIONS {
        baseline.len()
    } else {
        0
    };
    let same_set = |v: &Variant| {
        let theirs = fresh(&v.name, &DesignId::Baseline, &road);
        theirs.len() == baseline.len()
            && theirs
                .iter()
                .zip(&baseline)
                .all(|(a, b)| a.realisation == b.realisation && a.metrics == b.metrics)
    };
    let mut candidates = Vec::new();
    let mut excluded = Vec::new();
    for v in &exp.variants {
        let Some(vcar) = v.car() else { continue };
        if realisations > 0 && !common && !same_set(v) {
            let validated = !fresh(&v.name, &DesignId::Baseline, &road).is_empty();
            excluded.push((v.name.clone(), validated));
            continue;
        }
        for a in v.algorithms.iter().map(|a| a.kind()) {
            for t in vcar.roads.iter().map(|r| r.name()) {
                let Some((row, _)) = median_seed(res, &v.name, t, a, &v.objectives) else {
                    continue;
                };
                let Some(grouping) = row.key.group.grouping else {
                    continue;
                };
                let id = DesignId::seed(&v.name, a, row.key.seed);
                let rows = fresh(&v.name, &id, t);
                let (delivered, interval, every) = if realisations > 0 {
                    if rows.len() != realisations {
                        continue;
                    }
                    gains_on(&rows, &objectives)
                } else if t == road {
                    in_sample(objectives.iter().map(|m| row.improvement_of(*m)).collect())
                } else {
                    continue;
                };
                // Every seed's own pick of this group on the same set.
                let picks: Vec<_> = res
                    .selected
                    .iter()
                    .filter(|s| s.key.group == row.key.group && s.feasible)
                    .collect();
                let per_seed: Vec<Vec<&GeneralisationRow>> = picks
                    .iter()
                    .map(|s| fresh(&v.name, &DesignId::seed(&v.name, a, s.key.seed), t))
                    .filter(|rows| realisations > 0 && !rows.is_empty())
                    .collect();
                let (seeds_holding, seeds_interval) =
                    over_seeds(&per_seed, realisations, &objectives);
                let seeds_spread = grouping
                    .variables()
                    .into_iter()
                    .enumerate()
                    .map(|(i, name)| {
                        let (lo, hi) = picks
                            .iter()
                            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                                (lo.min(s.variables[i]), hi.max(s.variables[i]))
                            });
                        (name, lo, hi)
                    })
                    .collect();
                candidates.push(Candidate {
                    variant: v.name.clone(),
                    algorithm: Some(a),
                    seed: Some(row.key.seed),
                    tuned_on: t.to_string(),
                    label: row.selection.clone(),
                    variables: grouping
                        .variables()
                        .into_iter()
                        .zip(row.variables.iter().copied())
                        .collect(),
                    score: score(&main.selection, &delivered),
                    delivered,
                    interval,
                    every_index_better: every,
                    seeds_holding,
                    seeds_interval,
                    seeds_spread,
                    per_realisation: if realisations > 0 {
                        per_realisation(&rows, &objectives)
                    } else {
                        Vec::new()
                    },
                    conditions: vcar.scenarios.realisations.max(1)
                        * vcar.scenarios.loads.len() as u64
                        * vcar.scenarios.speeds.len() as u64,
                });
                // The same run's knees, where they are other designs than
                // its balanced pick, on the same set.
                let balanced = row.variables.clone();
                for (m, label) in [
                    (Metric::J1, COMFORT_FIRST),
                    (Metric::J2, ROAD_HOLDING_FIRST),
                ] {
                    let knee = |seed: u64| -> SeedKnee {
                        let id = DesignId::seed(&v.name, a, seed);
                        let of: Vec<&crate::results::KneeRow> = res
                            .knees
                            .iter()
                            .filter(|k| {
                                k.knee == m
                                    && k.row.variant == v.name
                                    && k.row.design == id
                                    && k.row.road == road
                                    && k.row.tuned_on == t
                                    && k.row.realisation > 0
                            })
                            .collect();
                        let mut rows: Vec<&GeneralisationRow> = of.iter().map(|k| &k.row).collect();
                        rows.sort_by_key(|g| g.realisation);
                        (
                            rows,
                            of.first().map(|k| k.variables.clone()).unwrap_or_default(),
                        )
                    };
                    let (rows, variables) = knee(row.key.seed);
                    let same = variables.iter().map(|v| v.1).eq(balanced.iter().copied());
                    if realisations == 0 || rows.len() != realisations || same {
                        continue;
                    }
                    let seeds: Vec<SeedKnee> = picks
                        .iter()
                        .map(|s| knee(s.key.seed))
                        .filter(|(rows, _)| !rows.is_empty())
                        .collect();
                    let per_seed: Vec<Vec<&GeneralisationRow>> =
                        seeds.iter().map(|s| s.0.clone()).collect();
                    let (seeds_holding, seeds_interval) =
                        over_seeds(&per_seed, realisations, &objectives);
                    let seeds_spread = variables
                        .iter()
                        .enumerate()
                        .map(|(i, (name, _))| {
                            let (lo, hi) = seeds
                                .iter()
                                .filter_map(|s| s.1.get(i).map(|x| x.1))
                                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                                    (lo.min(x), hi.max(x))
                                });
                            (name.clone(), lo, hi)
                        })
                        .collect();
                    let (delivered, interval, every) = gains_on(&rows, &objectives);
                    candidates.push(Candidate {
                        variant: v.name.clone(),
                        algorithm: Some(a),
                        seed: Some(row.key.seed),
                        tuned_on: t.to_string(),
                        label: label.to_string(),
                        variables,
                        score: score(&main.selection, &delivered),
                        delivered,
                        interval,
                        every_index_better: every,
                        seeds_holding,
                        seeds_interval,
                        seeds_spread,
                        per_realisation: per_realisation(&rows, &objectives),
                        conditions: vcar.scenarios.realisations.max(1)
                            * vcar.scenarios.loads.len() as u64
                            * vcar.scenarios.speeds.len() as u64,
                    });
                }
            }
        }
    }
    // The named designs, on the main variant's rows.
    for d in &car.designs {
        let id = DesignId::Named(d.name.clone());
        let rows = fresh(&main.name, &id, &road);
        let (delivered, interval, every) = if realisations > 0 && rows.len() == realisations {
            gains_on(&rows, &objectives)
        } else if realisations == 0 {
            let of = |id: &DesignId| {
                res.designs
                    .iter()
                    .find(|r| r.variant == main.name && r.road == road && &r.design == id)
            };
            let (Some(row), Some(base)) = (of(&id), of(&DesignId::Baseline)) else {
                continue;
            };
            in_sample(
                objectives
                    .iter()
                    .map(|m| {
                        crate::optim::select::improvement(m.of(&base.metrics), m.of(&row.metrics))
                    })
                    .collect(),
            )
        } else {
            continue;
        };
        candidates.push(Candidate {
            variant: main.name.clone(),
            algorithm: None,
            seed: None,
            tuned_on: road.clone(),
            label: d.name.clone(),
            variables: variables_of(car.grouping, &d.suspension),
            score: score(&main.selection, &delivered),
            delivered,
            interval,
            every_index_better: every,
            seeds_holding: None,
            seeds_interval: Vec::new(),
            seeds_spread: Vec::new(),
            per_realisation: if realisations > 0 {
                per_realisation(&rows, &objectives)
            } else {
                Vec::new()
            },
            conditions: 0,
        });
    }
    let margin = exp.verdict_margin;
    let best_of = |pick: &dyn Fn(&Candidate) -> bool| {
        candidates
            .iter()
            .enumerate()
            .filter(|(_, c)| pick(c) && c.score.is_finite())
            .fold(None, |acc: Option<(usize, f64)>, (i, c)| match acc {
                Some((_, s)) if s >= c.score => acc,
                _ => Some((i, c.score)),
            })
            .map(|(i, _)| i)
    };
    let by_rule = best_of(&|c| c.clears(margin));
    let best = by_rule.or_else(|| best_of(&|_| true));
    let simpler = by_rule.and_then(|b| simpler_equivalent(&candidates, b, margin));
    let built = simpler.map(|(i, _)| i).or(by_rule);
    let equivalent = simpler
        .zip(by_rule)
        .map(|((_, largest), best)| Equivalent { best, largest });
    let mut decision = Decision {
        road,
        objectives,
        margin,
        rule: serde_json::to_string(&main.selection)
            .unwrap_or_default()
            .replace('"', ""),
        realisations,
        conditions,
        candidates,
        built,
        best,
        excluded,
        baseline: variables_of(car.grouping, &car.baseline),
        warnings: Vec::new(),
        tolerance: None,
        equivalent,
        rounded: None,
    };
    decision.warnings = warnings(exp, res, &decision);
    decision.tolerance = tolerance_share(exp, res, &decision);
    decision.rounded = rounded(exp, res, &decision);
    Some(decision)
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    pub(in crate::analysis) fn candidate(interval: [(f64, f64); 2], score: f64) -> Candidate {
        Candidate {
            variant: "v".into(),
            algorithm: Some(AlgorithmKind::Nsga2),
            seed: Some(1),
            tuned_on: "r".into(),
            label: "balanced".into(),
            variables: Vec::new(),
            delivered: interval.iter().map(|(lo, hi)| (lo + hi) / 2.0).collect(),
            interval: interval.to_vec(),
            every_index_better: 0.5,
            seeds_holding: None,
            seeds_interval: Vec::new(),
            seeds_spread: Vec::new(),
            score,
            per_realisation: Vec::new(),
            conditions: 1,
        }
    }

    #[test]
    fn the_rule_scores_the_worst_gain_or_the_weighted_mean() {
        assert_eq!(score(&SelectionRule::Balanced, &[2.0, -1.0, 3.0]), -1.0);
        assert_eq!(score(&SelectionRule::Knee, &[2.0, 0.5]), 0.5);
        assert_eq!(
            score(&SelectionRule::Weights(vec![3.0, 1.0]), &[2.0, 6.0]),
            3.0
        );
    }

    #[test]
    fn a_candidate_clears_the_margin_only_with_every_interval_above_it() {
        let c = candidate([(0.6, 1.0), (0.5, 2.0)], 0.0);
        assert!(c.clears(0.5));
        assert!(!c.clears(0.55));
        // An interval that cannot be computed (NaN) never clears.
        assert!(!candidate([(f64::NAN, 1.0), (1.0, 2.0)], 0.0).clears(0.0));
    }

    #[test]
    fn the_shortfall_names_each_index_below_the_margin() {
        let d = Decision {
            road: "r".into(),
            objectives: vec![Metric::J1, Metric::J2],
            margin: 0.5,
            rule: "balanced".into(),
            realisations: 30,
            conditions: None,
            candidates: vec![candidate([(0.2, 1.0), (0.7, 2.0)], 0.6)],
            built: None,
            best: Some(0),
            excluded: Vec::new(),
            baseline: Vec::new(),
            warnings: Vec::new(),
            tolerance: None,
            equivalent: None,
            rounded: None,
        };
        assert_eq!(d.shortfalls(), vec![(Metric::J1, 0.2)]);
        assert!(d.built().is_none());
    }
}
