//! How close each algorithm gets to the reference front of a road set: the
//! search that made the front, which source contributes its points, each
//! algorithm's hypervolume fraction against evaluations (median and range
//! over seeds), and the evaluations it needs to reach 99 % and 99.9 % of the
//! reference hypervolume beside the budget it was given.

use std::collections::BTreeMap;

use crate::algorithms::AlgorithmKind;
use crate::results::reference::{ReferenceSearch, ReferenceSource};
use crate::results::Results;

use super::figures::Curve;
use super::summary::distinct;

/// The shares of the reference hypervolume the budget table asks about.
pub const TARGETS: [f64; 2] = [0.99, 0.999];

/// When the runs of one algorithm first reached a share of the reference
/// hypervolume.
#[derive(Debug, Clone, PartialEq)]
pub struct Reach {
    /// The share, e.g. 0.99.
    pub target: f64,
    /// Seeds that reached it within their budget.
    pub reached: usize,
    /// The median over seeds of the evaluations it took (seeds that never
    /// reached it count as beyond every budget); `None` when fewer than half did.
    pub median: Option<u64>,
    /// The fewest and the most evaluations among the seeds that reached it.
    pub range: Option<(u64, u64)>,
}

/// One algorithm's distance to the reference front.
#[derive(Debug, Clone, PartialEq)]
pub struct BudgetRow {
    /// The algorithm.
    pub algorithm: AlgorithmKind,
    /// Its runs (seeds).
    pub seeds: usize,
    /// The evaluations each run made (the budget the spec gave it).
    pub budget: u64,
    /// When it reached each of [`TARGETS`].
    pub reach: Vec<Reach>,
    /// Final hypervolume fraction: median, lowest, highest over seeds.
    pub final_fraction: (f64, f64, f64),
    /// Final IGD+ (baseline-normalised units): median, lowest, highest.
    pub final_igd_plus: (f64, f64, f64),
}

pub use crate::optim::reference::Stop;

/// The reference search's fixed settings, as the report states them: the
/// relative growth below which the refinement has converged, its cap of
/// front points and its smallest budget.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchSettings {
    /// A round growing the hypervolume by less (relative) ends the refinement.
    pub growth: f64,
    /// The refinement stops above this many front points.
    pub max_front: usize,
    /// The refinement's budget is at least this many designs.
    pub min_budget: u64,
}

/// The settings every reference search runs with.
pub const SETTINGS: SearchSettings = SearchSettings {
    growth: crate::optim::reference::GROWTH,
    max_front: crate::optim::reference::MAX_FRONT,
    min_budget: crate::optim::reference::MIN_REFINE_BUDGET,
};

/// The reference front of one road set of a variant and every algorithm's
/// distance to it.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceStudy {
    /// The variant.
    pub variant: String,
    /// The road set (`none` for a benchmark).
    pub road: String,
    /// What the search cost and found.
    pub search: ReferenceSearch,
    /// Number of design variables of the grid.
    pub n_var: usize,
    /// Points of the reference front.
    pub points: usize,
    /// Points contributed by each source, grid first.
    pub by_source: Vec<(ReferenceSource, usize)>,
    /// Hypervolume fraction against evaluations, per algorithm.
    pub curves: Vec<Curve>,
    /// The budget table, per algorithm.
    pub budgets: Vec<BudgetRow>,
}

fn spread(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.retain(|x| !x.is_nan());
    if v.is_empty() {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2], v[0], v[v.len() - 1])
}

impl ReferenceStudy {
    /// Every reference front of the results, in the order written.
    pub fn all(res: &Results) -> Vec<ReferenceStudy> {
        let cells: Vec<(String, String)> = distinct(
            res.reference
                .iter()
                .map(|r| (r.variant.clone(), r.road.clone())),
        );
        cells
            .into_iter()
            .map(|(variant, road)| Self::of(res, variant, road))
            .collect()
    }

    fn of(res: &Results, variant: String, road: String) -> ReferenceStudy {
        let rows: Vec<_> = res
            .reference
            .iter()
            .filter(|r| r.variant == variant && r.road == road)
            .collect();
        let search = rows[0].search;
        let mut counts: BTreeMap<ReferenceSource, usize> = BTreeMap::new();
        for r in &rows {
            *counts.entry(r.source).or_default() += 1;
        }
        let groups: Vec<_> = res
            .groups()
            .into_iter()
            .filter(|g| g.variant == variant && g.road == road)
            .collect();
        let mut curves = Vec::new();
        let mut budgets = Vec::new();
        for g in &groups {
            let mut by_eval: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
            let mut by_seed: BTreeMap<u64, Vec<(u64, f64, f64)>> = BTreeMap::new();
            for r in res.generations_of(g) {
                by_eval
                    .entry(r.evaluations)
                    .or_default()
                    .push(r.hv_fraction);
                by_seed.entry(r.key.seed).or_default().push((
                    r.evaluations,
                    r.hv_fraction,
                    r.igd_plus,
                ));
            }
            curves.push(Curve::over_seeds(g.algorithm, by_eval));
            let seeds = by_seed.len();
            let budget = by_seed
                .values()
                .filter_map(|h| h.iter().map(|x| x.0).max())
                .max()
                .unwrap_or(0);
            let reach = TARGETS
                .iter()
                .map(|&target| {
                    let mut first: Vec<Option<u64>> = by_seed
                        .values()
                        .map(|h| h.iter().find(|x| x.1 >= target).map(|x| x.0))
                        .collect();
                    // Unreached sorts last: it is beyond every budget.
                    first.sort_by_key(|e| e.unwrap_or(u64::MAX));
                    let reached: Vec<u64> = first.iter().flatten().copied().collect();
                    ReachBuilder {
                        target,
                        first,
                        reached,
                    }
                    .build()
                })
                .collect();
            let last = |k: usize| -> Vec<f64> {
                by_seed
                    .values()
                    .filter_map(|h| h.iter().max_by_key(|x| x.0))
                    .map(|x| if k == 0 { x.1 } else { x.2 })
                    .collect()
            };
            budgets.push(BudgetRow {
                algorithm: g.algorithm,
                seeds,
                budget,
                reach,
                final_fraction: spread(last(0)),
                final_igd_plus: spread(last(1)),
            });
        }
        ReferenceStudy {
            n_var: rows[0].variables.len(),
            points: rows.len(),
            by_source: counts.into_iter().collect(),
            variant,
            road,
            search,
            curves,
            budgets,
        }
    }

    /// The points the grid search contributed.
    pub fn grid_points(&self) -> usize {
        self.by_source
            .iter()
            .filter(|s| s.0 == ReferenceSource::Grid)
            .map(|s| s.1)
            .sum()
    }
}

struct ReachBuilder {
    target: f64,
    first: Vec<Option<u64>>,
    reached: Vec<u64>,
}

impl ReachBuilder {
    fn build(self) -> Reach {
        let n = self.first.len();
        Reach {
            target: self.target,
            reached: self.reached.len(),
            median: if n > 0 { self.first[n / 2] } else { None },
            range: match (self.reached.first(), self.reached.last()) {
                (Some(a), Some(b)) => Some((*a, *b)),
                _ => None,
            },
        }
    }
}
