//! Promise against delivery: for the variants that tune the same algorithm on
//! the same road set to different scenarios (one realisation, K realisations,
//! a duty cycle), each selected design's gain as tuned (the promise: the
//! statistic over the scenarios the optimiser saw) beside its gain on the
//! fresh realisations of the validation (the delivery), and rank tests of
//! each scenario-tuned variant's delivery against the single-sample one's.

use crate::algorithms::AlgorithmKind;
use crate::model::Metric;
use crate::optim::select::improvement;
use crate::results::{DesignId, GeneralisationRow, Results, ScenarioRow};
use crate::spec::Experiment;
use crate::stats::{a12, holm, mann_whitney};

use super::out_of_sample::{realisation_means, seed_means};
use super::summary::{bootstrap_interval, distinct, Stat};

/// One objective of one tuning: promise and delivery.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gap {
    /// The objective.
    pub metric: Metric,
    /// The gain as tuned, mean over seeds, %.
    pub promise: f64,
    /// Its smallest and largest value over seeds.
    pub promise_range: (f64, f64),
    /// The 95 % bootstrap interval of the promise's mean over seeds: the
    /// same kind of interval as the delivery's, for the figure.
    pub promise_interval: (f64, f64),
    /// The gain on the fresh realisations: mean over realisations of the mean over seeds, %.
    pub delivery: f64,
    /// The 95 % bootstrap interval of `delivery` over realisations.
    pub interval: (f64, f64),
    /// The 90 % two-level bootstrap interval (seeds, then realisations) of
    /// the mean paired gap, each seed's promise minus its delivery on each
    /// fresh realisation, in percentage points.
    pub gap_interval: (f64, f64),
}

impl Gap {
    /// True when the promise and the delivery are equivalent within
    /// `margin` points: the paired gap's 90 % interval lies inside
    /// ±margin (two one-sided tests at 5 % each). A wide interval, from few
    /// seeds or noisy deliveries, does not close it.
    pub fn closed(&self, margin: f64) -> bool {
        let (lo, hi) = self.gap_interval;
        lo > -margin && hi < margin
    }
}

/// One variant's tuning: what it was tuned to and how its designs delivered.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuning {
    /// The variant.
    pub variant: String,
    /// Realisations K of the road set it was tuned to.
    pub realisations: u64,
    /// Loads × speeds of each realisation (1: the vehicle as written).
    pub conditions: usize,
    /// Per objective.
    pub gaps: Vec<Gap>,
    /// Per objective, each seed's mean gain over the fresh realisations.
    pub per_seed: Vec<Vec<f64>>,
    /// (seed, realisation) pairs on which every objective improves, of how many.
    pub all_improve: (usize, usize),
    /// (seed, realisation) pairs within every limit, of how many.
    pub feasible: (usize, usize),
}

/// One scenario-tuned variant's delivery against the single-sample one's.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustTest {
    /// The scenario-tuned variant.
    pub variant: String,
    /// The objective.
    pub metric: Metric,
    /// Two-sided Mann–Whitney p over the seeds' mean out-of-sample gains.
    pub p: f64,
    /// Holm-adjusted over the scenario-tuned variants of this objective.
    pub p_holm: f64,
    /// Vargha–Delaney A12: the chance a seed of `variant` delivers more.
    pub a12: f64,
}

/// Every tuning of one algorithm on one road set, and their tests.
#[derive(Debug, Clone, PartialEq)]
pub struct Robustness {
    /// The road set tuned on and validated on.
    pub road: String,
    /// The algorithm.
    pub algorithm: AlgorithmKind,
    /// Fresh realisations of the validation.
    pub realisations: usize,
    /// The tunings, in the spec's order.
    pub tunings: Vec<Tuning>,
    /// The single-sample variant the tests compare against, if there is one.
    pub reference: Option<String>,
    /// The tests, per objective then variant.
    pub tests: Vec<RobustTest>,
    /// The equivalence margin, points (the verdict's).
    pub margin: f64,
    /// The smallest K from which on every single-condition tuning's promise
    /// is equivalent to its delivery within the margin on every index
    /// ([`Gap::closed`]); `None` if none is.
    pub gap_closes_at: Option<u64>,
}

impl Robustness {
    /// The record of one road set and algorithm, with where its gap closes.
    pub fn new(
        road: String,
        algorithm: AlgorithmKind,
        realisations: usize,
        tunings: Vec<Tuning>,
        reference: Option<String>,
        tests: Vec<RobustTest>,
        margin: f64,
    ) -> Robustness {
        let mut r = Robustness {
            road,
            algorithm,
            realisations,
            tunings,
            reference,
            tests,
            margin,
            gap_closes_at: None,
        };
        r.gap_closes_at = r.closing();
        r
    }

    /// The tunings to one condition (the vehicle as written), by K.
    pub fn by_realisations(&self) -> Vec<&Tuning> {
        let mut t: Vec<&Tuning> = self.tunings.iter().filter(|t| t.conditions == 1).collect();
        t.sort_by_key(|t| t.realisations);
        t
    }

    fn closing(&self) -> Option<u64> {
        let t = self.by_realisations();
        (0..t.len())
            .find(|&i| {
                t[i..]
                    .iter()
                    .all(|x| x.gaps.iter().all(|g| g.closed(self.margin)))
            })
            .map(|i| t[i].realisations)
    }
}

/// The promise against the delivery of every road set and algorithm that more
/// than one variant tunes, one of them with scenarios, where they are validated.
pub fn robustness(exp: &Experiment, res: &Results, objectives: &[Metric]) -> Vec<Robustness> {
    let groups = res.groups();
    let mut out = Vec::new();
    for (road, algorithm) in distinct(groups.iter().map(|g| (g.road.clone(), g.algorithm))) {
        let variants: Vec<&crate::spec::Variant> = exp
            .variants
            .iter()
            .filter(|v| {
                groups
                    .iter()
                    .any(|g| g.variant == v.name && g.road == road && g.algorithm == algorithm)
            })
            .collect();
        let scenario = |v: &crate::spec::Variant| v.car().is_some_and(|c| c.scenarios.is_many());
        // Only tunings of the same design variables compare: the grouping of
        // the first scenario-tuned variant.
        let Some(grouping) = variants
            .iter()
            .find(|v| scenario(v))
            .and_then(|v| v.grouping())
        else {
            continue;
        };
        let variants: Vec<&crate::spec::Variant> = variants
            .into_iter()
            .filter(|v| v.grouping() == Some(grouping))
            .collect();
        if variants.len() < 2 {
            continue;
        }
        let mut tunings = Vec::new();
        let mut realisations = 0;
        for v in &variants {
            let Some(car) = v.car() else { continue };
            let sc = &car.scenarios;
            let rows: Vec<&GeneralisationRow> = res
                .generalisation
                .iter()
                .filter(|g| g.variant == v.name && g.road == road && g.tuned_on == road)
                .filter(|g| g.selected().is_some_and(|s| s.0 == algorithm))
                .collect();
            let fresh: Vec<&GeneralisationRow> =
                rows.iter().copied().filter(|g| g.realisation > 0).collect();
            if fresh.is_empty() {
                continue;
            }
            let r_max = fresh.iter().map(|g| g.realisation).max().unwrap_or(0);
            realisations = r_max as usize;
            let promised: Vec<&crate::results::SelectedRow> = res
                .selected
                .iter()
                .filter(|s| {
                    s.key.group.variant == v.name
                        && s.key.group.road == road
                        && s.key.group.algorithm == algorithm
                })
                .collect();
            let mut gaps = Vec::new();
            let mut per_seed = Vec::new();
            for &m in objectives {
                let p: Vec<f64> = promised.iter().map(|s| s.improvement_of(m)).collect();
                let finite: Vec<f64> = p.iter().copied().filter(|x| x.is_finite()).collect();
                let means = realisation_means(&fresh, m, r_max);
                // Each seed's promise minus its delivery on each realisation.
                let paired: Vec<Vec<f64>> = promised
                    .iter()
                    .map(|s| {
                        let id = crate::results::DesignId::seed(&v.name, algorithm, s.key.seed);
                        let promise = s.improvement_of(m);
                        fresh
                            .iter()
                            .filter(|g| g.design == id)
                            .map(|g| promise - g.improvement_of(m))
                            .collect()
                    })
                    .collect();
                gaps.push(Gap {
                    metric: m,
                    promise: Stat::of(&p).mean,
                    promise_range: (
                        finite.iter().copied().fold(f64::INFINITY, f64::min),
                        finite.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                    ),
                    promise_interval: bootstrap_interval(&finite),
                    delivery: Stat::of(&means).mean,
                    interval: bootstrap_interval(&means),
                    gap_interval: super::summary::two_level_interval_90(&paired),
                });
                per_seed.push(seed_means(&fresh, m));
            }
            let every = fresh
                .iter()
                .filter(|g| objectives.iter().all(|m| g.improvement_of(*m) > 0.0))
                .count();
            tunings.push(Tuning {
                variant: v.name.clone(),
                realisations: sc.realisations,
                conditions: sc.loads.len() * sc.speeds.len(),
                gaps,
                per_seed,
                all_improve: (every, fresh.len()),
                feasible: (fresh.iter().filter(|g| g.feasible).count(), fresh.len()),
            });
        }
        if tunings.len() < 2 {
            continue;
        }
        let reference = variants
            .iter()
            .find(|v| !scenario(v) && tunings.iter().any(|t| t.variant == v.name))
            .map(|v| v.name.clone());
        let mut tests = Vec::new();
        if let Some(r) = &reference {
            let base = tunings.iter().find(|t| &t.variant == r).expect("found");
            for (k, &m) in objectives.iter().enumerate() {
                // Only tunings delivering under the same conditions compare: a
                // duty cycle's delivery is over its own loads and speeds.
                let others: Vec<&Tuning> = tunings
                    .iter()
                    .filter(|t| &t.variant != r && t.conditions == 1)
                    .collect();
                let p: Vec<f64> = others
                    .iter()
                    .map(|t| mann_whitney(&t.per_seed[k], &base.per_seed[k]).p)
                    .collect();
                let adjusted = holm(&p);
                for ((t, p), p_holm) in others.iter().zip(p).zip(adjusted) {
                    tests.push(RobustTest {
                        variant: t.variant.clone(),
                        metric: m,
                        p,
                        p_holm,
                        a12: a12(&t.per_seed[k], &base.per_seed[k]),
                    });
                }
            }
        }
        out.push(Robustness::new(
            road,
            algorithm,
            realisations,
            tunings,
            reference,
            tests,
            exp.verdict_margin,
        ));
    }
    out
}

/// The selected designs in one (load, speed) of a variant's scenarios on a road set.
#[derive(Debug, Clone, PartialEq)]
pub struct ConditionGains {
    /// The load's name.
    pub load: String,
    /// The speed in m/s.
    pub speed: f64,
    /// Its weight among the scenarios (its realisations' weights summed).
    pub weight: f64,
    /// Per objective, the mean gain over the baseline in the same scenarios,
    /// over runs and realisations, %.
    pub gains: Vec<f64>,
    /// (run, realisation) pairs within every limit …
    pub feasible: usize,
    /// … of how many.
    pub pairs: usize,
}

/// One road set's gains by load and speed for a variant tuned to more than
/// one load or speed: the report's table of its scenarios.
#[derive(Debug, Clone, PartialEq)]
pub struct ConditionTable {
    /// The variant.
    pub variant: String,
    /// The road set.
    pub road: String,
    /// The runs whose selected designs it averages.
    pub runs: usize,
    /// Per load and speed, in the scenarios' order.
    pub cells: Vec<ConditionGains>,
}

/// The condition tables of every car variant with more than one load or
/// speed, on each of its road sets, in the spec's order (none where a road
/// set has no scenario rows).
pub fn condition_tables(exp: &Experiment, res: &Results) -> Vec<ConditionTable> {
    let mut out = Vec::new();
    for cv in exp.variants.iter().filter_map(crate::spec::Variant::as_car) {
        let sc = &cv.car.scenarios;
        if !sc.is_many() || sc.loads.len() * sc.speeds.len() <= 1 {
            continue;
        }
        for road in &cv.car.roads {
            let (runs, cells) = by_condition(
                &cv.variant.name,
                road.name(),
                &res.scenarios,
                &cv.variant.objectives,
            );
            if !cells.is_empty() {
                out.push(ConditionTable {
                    variant: cv.variant.name.clone(),
                    road: road.name().to_string(),
                    runs,
                    cells,
                });
            }
        }
    }
    out
}

/// Per load and speed, in the scenarios' order, how the selected designs of
/// `variant` did on `road` against the baseline in the same scenarios (rows
/// of `scenarios.parquet`); and how many runs there are.
pub fn by_condition(
    variant: &str,
    road: &str,
    rows: &[ScenarioRow],
    objectives: &[Metric],
) -> (usize, Vec<ConditionGains>) {
    let here: Vec<&ScenarioRow> = rows
        .iter()
        .filter(|r| r.variant == variant && r.road == road)
        .collect();
    let same = |a: &ScenarioRow, b: &ScenarioRow| {
        a.realisation == b.realisation && a.load == b.load && a.speed == b.speed
    };
    let runs = distinct(here.iter().filter_map(|r| r.design.seeded())).len();
    let mut out: Vec<(ConditionGains, Vec<Vec<f64>>)> = Vec::new();
    for r in here.iter().filter(|r| r.design.seeded().is_some()) {
        let Some(b) = here
            .iter()
            .find(|b| b.design == DesignId::Baseline && same(b, r))
        else {
            continue;
        };
        let at = match out
            .iter()
            .position(|c| c.0.load == r.load && c.0.speed == r.speed)
        {
            Some(k) => k,
            None => {
                out.push((
                    ConditionGains {
                        load: r.load.clone(),
                        speed: r.speed,
                        weight: 0.0,
                        gains: Vec::new(),
                        feasible: 0,
                        pairs: 0,
                    },
                    vec![Vec::new(); objectives.len()],
                ));
                out.len() - 1
            }
        };
        let c = &mut out[at];
        for (k, m) in objectives.iter().enumerate() {
            c.1[k].push(improvement(m.of(&b.metrics), m.of(&r.metrics)));
        }
        c.0.feasible += r.feasible as usize;
        c.0.pairs += 1;
        c.0.weight += r.weight / runs.max(1) as f64;
    }
    let cells = out
        .into_iter()
        .map(|(mut c, g)| {
            c.gains = g.iter().map(|v| Stat::of(v).mean).collect();
            c
        })
        .collect();
    (runs, cells)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A gap whose paired promise − delivery has the 90 % interval [lo, hi].
    fn gap(lo: f64, hi: f64) -> Gap {
        Gap {
            metric: Metric::J1,
            promise: 1.0,
            promise_range: (1.0, 1.0),
            promise_interval: (1.0, 1.0),
            delivery: 1.0 - (lo + hi) / 2.0,
            interval: (0.0, 2.0),
            gap_interval: (lo, hi),
        }
    }

    fn tuning(k: u64, gaps: Vec<Gap>) -> Tuning {
        Tuning {
            variant: format!("k{k}"),
            realisations: k,
            conditions: 1,
            gaps,
            per_seed: vec![],
            all_improve: (0, 0),
            feasible: (0, 0),
        }
    }

    #[test]
    fn the_gap_closes_where_every_later_promise_is_equivalent_to_its_delivery() {
        let r = |tunings| {
            Robustness::new(
                "r".into(),
                AlgorithmKind::Nsga2,
                30,
                tunings,
                None,
                vec![],
                0.5,
            )
        };
        // K = 2 and 4 are equivalent within ±0.5 (4 by delivering more), but
        // K = 8's interval is too wide to say so although it holds zero: the
        // gap closes at 16, not at 2.
        let x = r(vec![
            tuning(8, vec![gap(-0.2, 0.7)]),
            tuning(1, vec![gap(1.2, 2.0)]),
            tuning(2, vec![gap(-0.3, 0.4)]),
            tuning(4, vec![gap(-0.45, -0.1)]),
            tuning(16, vec![gap(-0.1, 0.3)]),
        ]);
        assert_eq!(
            x.by_realisations()
                .iter()
                .map(|t| t.realisations)
                .collect::<Vec<_>>(),
            vec![1, 2, 4, 8, 16]
        );
        assert_eq!(x.gap_closes_at, Some(16));
        // The margin decides: at ±1 point K = 8 is equivalent too.
        let wide = Robustness::new(
            "r".into(),
            AlgorithmKind::Nsga2,
            30,
            x.tunings.clone(),
            None,
            vec![],
            1.0,
        );
        assert_eq!(wide.gap_closes_at, Some(2));
        let y = r(vec![
            tuning(1, vec![gap(1.2, 2.0)]),
            tuning(2, vec![gap(0.0, 0.6)]),
        ]);
        assert_eq!(y.gap_closes_at, None);
        // An interval reaching the margin's edge is not inside it.
        assert!(!gap(-0.5, 0.2).closed(0.5) && gap(-0.49, 0.49).closed(0.5));
    }
}
