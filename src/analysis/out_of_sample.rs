//! Out of sample: the published design's and each algorithm's selected
//! designs' improvements on fresh realisations of the road sets they were
//! validated on, beside the improvement they were tuned to, with bootstrap
//! intervals over realisations.

use crate::algorithms::AlgorithmKind;
use crate::model::Metric;
use crate::results::GeneralisationRow;

use super::summary::{bootstrap_interval, distinct, Stat};
use super::tables::{Published, RoadTable};

/// Whose out-of-sample figures a row holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Subject {
    /// A named design.
    Design {
        /// Its name in the spec.
        name: String,
        /// Whether it is the published design.
        published: bool,
    },
    /// An algorithm's selected designs, over its seeds.
    Algorithm(AlgorithmKind),
}

impl Subject {
    /// Its name in check keys: the design's name or the algorithm's.
    pub fn key(&self) -> String {
        match self {
            Subject::Design { name: d, .. } => d.clone(),
            Subject::Algorithm(a) => a.name().to_string(),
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
    pub who: Subject,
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

/// The out-of-sample figures of every Table-1 road set from the rows of
/// `generalisation.parquet`. Realisation 0, the road the designs were tuned
/// to, enters only the "as tuned" figure, never an out-of-sample one. For the
/// variants in `many` (tuned to many scenarios) the "as tuned" figure is the
/// statistic over those scenarios, as `selected.parquet` and
/// `designs.parquet` hold it.
pub fn out_of_sample(
    generalisation: &[GeneralisationRow],
    roads: &[RoadTable],
    published: Option<&Published>,
    objectives: &[Metric],
    many: &[String],
) -> Vec<OutOfSample> {
    let mut out = Vec::new();
    for t in roads {
        // The rows of designs tuned on this table's road set, by the road set
        // validated on; the named designs' rows are where the road is its own.
        let validated = distinct(
            generalisation
                .iter()
                .filter(|g| g.variant == t.variant && g.tuned_on == t.road)
                .map(|g| g.road.clone()),
        );
        for road in validated {
            let here = road == t.road;
            let rows: Vec<&GeneralisationRow> = generalisation
                .iter()
                .filter(|g| g.variant == t.variant && g.road == road)
                .filter(|g| g.tuned_on == t.road || g.selected().is_none())
                .collect();
            let realisations = rows.iter().map(|g| g.realisation).max().unwrap_or(0) as usize;
            // Every named design where the road is its own, the published first.
            let mut names: Vec<String> = distinct(
                rows.iter()
                    .filter(|g| g.selected().is_none())
                    .filter_map(|g| g.design.named().map(str::to_string)),
            );
            let published_name = published.map(|p| p.name.clone());
            names.sort_by_key(|n| Some(n) != published_name.as_ref());
            let mut whos: Vec<Subject> = if here {
                names
                    .into_iter()
                    .map(|n| {
                        let is = Some(&n) == published_name.as_ref();
                        Subject::Design {
                            name: n,
                            published: is,
                        }
                    })
                    .collect()
            } else {
                Vec::new()
            };
            whos.extend(
                t.selected
                    .iter()
                    .map(|s| Subject::Algorithm(s.group.algorithm)),
            );
            for who in whos {
                let mine: Vec<&GeneralisationRow> = rows
                    .iter()
                    .copied()
                    .filter(|g| match (&who, g.selected()) {
                        (Subject::Design { name: d, .. }, None) => {
                            g.design.named() == Some(d.as_str())
                        }
                        (Subject::Algorithm(a), Some((b, _))) => *a == b,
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
                    _ if here && !many.contains(&t.variant) => per_r(m, 0),
                    Subject::Algorithm(a) => t
                        .selected
                        .iter()
                        .find(|s| s.group.algorithm == *a)
                        .map(|s| s.metric(m).1.mean)
                        .unwrap_or(f64::NAN),
                    Subject::Design { name: d, .. } => t.named_improvement(d, m),
                };
                let per_realisation: Vec<Vec<f64>> = objectives
                    .iter()
                    .map(|&m| realisation_means(&mine, m, realisations as u64))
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
                let per_seed = objectives.iter().map(|&m| seed_means(&fresh, m)).collect();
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

/// Per realisation 1 … `last`, the mean over the rows' seeds of their
/// improvement of `m` on it.
pub(super) fn realisation_means(rows: &[&GeneralisationRow], m: Metric, last: u64) -> Vec<f64> {
    (1..=last)
        .map(|r| {
            let v: Vec<f64> = rows
                .iter()
                .filter(|g| g.realisation == r)
                .map(|g| g.improvement_of(m))
                .collect();
            Stat::of(&v).mean
        })
        .collect()
}

/// Per seed, in order of appearance, the mean of the rows' improvement of
/// `m` (the rows of fresh realisations: each seed's mean out of sample).
pub(super) fn seed_means(fresh: &[&GeneralisationRow], m: Metric) -> Vec<f64> {
    distinct(fresh.iter().map(|g| g.selected().map(|s| s.1)))
        .iter()
        .map(|s| {
            let v: Vec<f64> = fresh
                .iter()
                .filter(|g| g.selected().map(|x| x.1) == *s)
                .map(|g| g.improvement_of(m))
                .collect();
            Stat::of(&v).mean
        })
        .collect()
}

/// The out-of-sample entries the summary states for one Table-1 road set:
/// those of designs tuned on it, validated on the road set itself where they
/// were, else on the first road set validated on.
pub fn held_for<'a>(all: &'a [OutOfSample], t: &RoadTable) -> Vec<&'a OutOfSample> {
    let held: Vec<&OutOfSample> = all
        .iter()
        .filter(|o| o.tuned_on == t.road && o.variant == t.variant)
        .collect();
    let own = held.iter().any(|o| o.road == t.road);
    let first_road = held.first().map(|o| o.road.clone());
    held.into_iter()
        .filter(|o| {
            if own {
                o.road == t.road
            } else {
                Some(&o.road) == first_road.as_ref()
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Metrics, Suspension};
    use crate::results::DesignId;

    #[test]
    fn realisation_zero_never_counts_as_out_of_sample() {
        // A design that wins by 50 % on the road it was tuned to (r = 0) and
        // loses 5 % on every fresh realisation must look like a loser out of
        // sample: no mean, interval or pair may take in realisation 0.
        let rows: Vec<GeneralisationRow> = (0..=4u64)
            .map(|r| {
                let gain = if r == 0 { 50.0 } else { -5.0 - r as f64 };
                GeneralisationRow {
                    variant: "v".into(),
                    road: "r".into(),
                    tuned_on: "r".into(),
                    design: DesignId::Named("p".into()),
                    realisation: r,
                    metrics: Metrics::from_values([1.0; Metric::COUNT]),
                    feasible: true,
                    improvement: [gain; Metric::COUNT],
                }
            })
            .collect();
        let table = RoadTable {
            road: "r".into(),
            variant: "v".into(),
            baseline: None,
            published: None,
            named: Vec::new(),
            selected: Vec::new(),
            peak_factor: None,
        };
        let published = Published {
            name: "p".into(),
            suspension: Suspension::paper_optimized(),
        };
        let study = out_of_sample(&rows, &[table], Some(&published), &[Metric::J1], &[]);
        assert_eq!(study.len(), 1);
        let o = &study[0];
        assert_eq!(o.realisations, 4);
        let h = o.metrics[0];
        assert_eq!(h.in_sample, 50.0);
        assert_eq!(h.out, -7.5, "the mean of -6, -7, -8, -9");
        assert!(h.high < 0.0, "interval [{}, {}]", h.low, h.high);
        assert_eq!(o.per_realisation[0], vec![-6.0, -7.0, -8.0, -9.0]);
        assert_eq!(o.values[0], vec![-6.0, -7.0, -8.0, -9.0]);
        assert_eq!(o.all_improve, (0, 4));
        assert_eq!(o.per_seed[0], vec![-7.5]);
    }
}
