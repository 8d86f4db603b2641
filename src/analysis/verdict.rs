//! The verdict a report opens with: the one design to build (one run's
//! selected design, picked by a stated rule, not a mean of parameters), how
//! much it improves each index on the road it was tuned to and on fresh
//! realisations, how far its peaks stay from the limits, and how the
//! algorithms compare on that road.

use crate::algorithms::AlgorithmKind;
use crate::model::Metric;
use crate::optim::select::improvement;
use crate::results::comparisons::HYPERVOLUME;
use crate::results::{DesignId, Results};
use crate::spec::Experiment;

use super::engineering::{median_seed, DesignModes, Margins};
use super::summary::{bootstrap_interval, Stat};

/// One index of the recommended design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerdictIndex {
    /// The objective.
    pub metric: Metric,
    /// Its improvement over the baseline on the road it was tuned to, %.
    pub in_sample: f64,
    /// The lowest and highest in-sample improvement over the algorithm's
    /// seeds (how much the pick depends on the run).
    pub seeds_range: (f64, f64),
    /// On fresh realisations: mean improvement and its 95 % bootstrap
    /// interval over realisations (`None` without validation).
    pub out: Option<(f64, f64, f64)>,
}

impl VerdictIndex {
    /// True where the out-of-sample interval includes 0: the improvement is
    /// within the noise of the road.
    pub fn within_noise(&self) -> bool {
        self.out.is_some_and(|(_, lo, hi)| lo <= 0.0 && hi >= 0.0)
    }
}

/// The fresh realisations the recommended design was checked on.
#[derive(Debug, Clone, PartialEq)]
pub struct Delivery {
    /// How many.
    pub realisations: usize,
    /// On how many every objective improves.
    pub all_improve: usize,
    /// On how many the design stays within every limit.
    pub feasible: usize,
}

/// The opening screen's numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// The main variant.
    pub variant: String,
    /// The road set it was tuned to (the report's road set).
    pub road: String,
    /// The algorithm whose design it is (the main variant's first).
    pub algorithm: AlgorithmKind,
    /// The run (seed) whose selected design it is.
    pub seed: u64,
    /// Of how many feasible seeds it is the median.
    pub seeds: usize,
    /// The selection rule that picked it from its run's front, as the spec
    /// writes it (`balanced`, …).
    pub selection: String,
    /// The design variables by name, in the grouping's order.
    pub variables: Vec<(String, f64)>,
    /// Per objective.
    pub indices: Vec<VerdictIndex>,
    /// Out of sample, where the spec validates.
    pub delivery: Option<Delivery>,
    /// Its comfort band, peaks as shares of the limits, binding limits and
    /// variables on a bound (from the engineering quantities).
    pub margins: Option<Margins>,
    /// The baseline's, for the comfort band beside it.
    pub baseline_margins: Option<Margins>,
    /// What the built design's tyres do on the road set, from its time
    /// history there (lift-off, DLC), where the results hold one.
    pub tyres: Option<crate::model::statics::TyresAndTravel>,
    /// The improvement of its ISO 2631-1 weighted acceleration over the
    /// baseline's, %, where both have margins.
    pub wk_change: Option<f64>,
    /// The rank tests of the final hypervolumes on this road set, between the
    /// main variant's algorithms.
    pub comparisons: Vec<super::Compared>,
}

/// The verdict of a car experiment: the selected design the decision builds
/// (or, keeping the baseline, the closest candidate), described as one run's
/// median-seed pick on the road set it was tuned to and on the fresh
/// realisations of the report's road set; `None` for a benchmark, when no run
/// found a feasible design, or when that candidate is a named design.
pub fn verdict(
    exp: &Experiment,
    res: &Results,
    modes: &[DesignModes],
    decision: Option<&super::decision::Decision>,
) -> Option<Verdict> {
    let chosen = decision.and_then(|d| d.built().or(d.best()));
    let (main, tuned_on, algorithm) = match chosen {
        Some(c) => (
            exp.variants.iter().find(|v| v.name == c.variant)?,
            c.tuned_on.clone(),
            c.algorithm?,
        ),
        None => (
            exp.main(),
            exp.shown_road.clone()?,
            exp.main().algorithms.first()?.kind(),
        ),
    };
    main.car()?;
    let shown = exp.shown_road.clone()?;
    let road = tuned_on;
    let objectives = &exp.main().objectives;
    let (row, seeds) = median_seed(res, &main.name, &road, algorithm, &main.objectives)?;
    let grouping = row.key.group.grouping?;
    let seed = row.key.seed;
    let all_seeds: Vec<_> = res
        .selected
        .iter()
        .filter(|s| s.key.group == row.key.group && s.feasible)
        .collect();
    let id = DesignId::seed(&main.name, algorithm, seed);
    // The same rows the decision weighed: the common evaluation set where
    // the run wrote one, the generalisation otherwise.
    let source = if res.verdict_set.is_empty() {
        &res.generalisation
    } else {
        &res.verdict_set
    };
    let fresh: Vec<_> = source
        .iter()
        .filter(|g| {
            g.variant == main.name
                && g.design == id
                && g.road == shown
                && g.tuned_on == road
                && g.realisation > 0
        })
        .collect();
    let indices = objectives
        .iter()
        .map(|&m| {
            let spread = all_seeds
                .iter()
                .map(|s| s.improvement_of(m))
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                });
            let out = (!fresh.is_empty()).then(|| {
                let v: Vec<f64> = fresh.iter().map(|g| g.improvement_of(m)).collect();
                let (lo, hi) = bootstrap_interval(&v);
                (Stat::of(&v).mean, lo, hi)
            });
            VerdictIndex {
                metric: m,
                in_sample: row.improvement_of(m),
                seeds_range: spread,
                out,
            }
        })
        .collect();
    let delivery = (!fresh.is_empty()).then(|| Delivery {
        realisations: fresh.len(),
        all_improve: fresh
            .iter()
            .filter(|g| objectives.iter().all(|m| g.improvement_of(*m) > 0.0))
            .count(),
        feasible: fresh.iter().filter(|g| g.feasible).count(),
    });
    let margins_of = |d: &DesignId| {
        modes
            .iter()
            .find(|x| &x.design == d)
            .and_then(|x| x.margins.clone())
    };
    // The main variant's designs have their margins from the report's road
    // set as written; another variant's built design from its row on
    // realisation 0 of it (the road as written) in the generalisation.
    let margins = margins_of(&DesignId::representative(&main.name, algorithm)).or_else(|| {
        let car = main.car()?;
        let r0 = res.generalisation.iter().find(|g| {
            g.design == id && g.road == shown && g.tuned_on == road && g.realisation == 0
        })?;
        Some(Margins::of(
            &shown,
            &r0.metrics,
            &main.constraints,
            &grouping.suspension(&row.variables),
            grouping,
            &car.bounds,
        ))
    });
    let baseline_margins = margins_of(&DesignId::Baseline);
    Some(Verdict {
        variables: grouping
            .variables()
            .into_iter()
            .zip(row.variables.iter().copied())
            .collect(),
        wk_change: margins
            .as_ref()
            .zip(baseline_margins.as_ref())
            .map(|(m, b)| improvement(b.wk_accel, m.wk_accel)),
        tyres: modes
            .iter()
            .find(|x| x.design == DesignId::representative(&main.name, algorithm))
            .and_then(|x| x.tyres),
        margins,
        baseline_margins,
        comparisons: res
            .comparisons
            .iter()
            .filter(|c| c.variant == main.name && c.road == road && c.metric == HYPERVOLUME)
            .map(super::Compared::of)
            .collect(),
        selection: row.selection.clone(),
        variant: main.name.clone(),
        road,
        algorithm,
        seed,
        seeds,
        indices,
        delivery,
    })
}
