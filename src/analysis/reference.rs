//! How close each algorithm gets to the reference front of a road set: the
//! search that made the front, which source contributes its points, each
//! algorithm's hypervolume fraction against evaluations (median and range
//! over seeds), and the evaluations it needs to reach 99 % and 99.9 % of the
//! reference hypervolume beside the budget it was given.

use std::collections::BTreeMap;

use crate::algorithms::AlgorithmKind;
use crate::model::Metric;
use crate::optim::terminate::{stop_generation, Termination};
use crate::results::reference::{ReferenceSearch, ReferenceSource};
use crate::results::Results;
use crate::spec::Experiment;

use super::figures::Curve;
use super::summary::distinct;
use super::tables::AblationRow;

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
    /// Final IGD+ to the grid's refined front alone, the runs' own points
    /// left out of the reference (baseline-normalised units, car studies
    /// only; NaN otherwise): median, lowest, highest.
    pub final_igd_plus_grid: (f64, f64, f64),
    /// Final hypervolume with the objectives normalised by the reference
    /// front's ideal and nadir points and the reference point `1 + 1/H` in
    /// every objective ([`normalised_hypervolume`]): median, lowest, highest.
    pub final_normalised: (f64, f64, f64),
    /// The runs were stopped by a `termination:` rule of their own, so the
    /// full-budget front is not known and no setting is measured.
    pub terminated: bool,
    /// The cheapest `termination:` setting that keeps every seed's front
    /// within 1 % of its full-budget hypervolume, measured on these runs;
    /// `None` for the random search, runs already terminated, or where no
    /// candidate keeps it.
    pub setting: Option<Setting>,
    /// Where the study has a control (the random search): the control, and
    /// when this algorithm's runs reached the control's median final share
    /// of the reference hypervolume; `None` for the control itself.
    pub control: Option<(AlgorithmKind, Reach)>,
}

/// A `termination:` setting measured on a study's full-budget runs: where
/// each seed would have stopped (a run that stops is its full run's first
/// generations bit for bit, so its front there is the full run's front at
/// that generation) and what it would have kept.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setting {
    /// The setting.
    pub termination: Termination,
    /// Mean over seeds of the share of the budget it would have used.
    pub mean_share: f64,
    /// The largest share over seeds.
    pub max_share: f64,
    /// The smallest, over seeds, of the hypervolume where it stops over
    /// the full run's final hypervolume.
    pub kept: f64,
}

/// The relative tolerances the measurement tries.
pub const CANDIDATE_TOLS: [f64; 7] = [1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5];
/// The windows (generations) the measurement tries.
pub const CANDIDATE_WINDOWS: [usize; 5] = [5, 10, 20, 30, 50];
/// The share of its full-budget hypervolume every seed must keep.
pub const KEEP: f64 = 0.99;

/// The cheapest candidate setting (smallest mean share of the budget) under
/// which every run keeps at least [`KEEP`] of its final hypervolume and some
/// run stops before its budget; `runs`
/// holds each seed's `(evaluations, hypervolume)` per generation, in order.
pub fn cheapest_setting(runs: &[Vec<(u64, f64)>], budget: u64) -> Option<Setting> {
    let shortest = runs.iter().map(Vec::len).min()?;
    if budget == 0 || shortest < 2 {
        return None;
    }
    let mut best: Option<Setting> = None;
    for &window in CANDIDATE_WINDOWS.iter().filter(|&&w| w < shortest) {
        for &hv_tol in &CANDIDATE_TOLS {
            let rule = Termination { hv_tol, window };
            let (mut shares, mut kept) = (Vec::new(), f64::INFINITY);
            for run in runs {
                let hv: Vec<f64> = run.iter().map(|r| r.1).collect();
                let at = stop_generation(rule, &hv).expect("a non-empty run");
                let last = hv[hv.len() - 1];
                let k = if last > 0.0 { hv[at] / last } else { 1.0 };
                kept = kept.min(k);
                shares.push(run[at].0 as f64 / budget as f64);
            }
            // A setting must keep the front and stop some run early.
            if kept < KEEP || shares.iter().all(|&x| x >= 1.0) {
                continue;
            }
            let mean_share = shares.iter().sum::<f64>() / shares.len() as f64;
            if best.is_none_or(|b| mean_share < b.mean_share) {
                best = Some(Setting {
                    termination: rule,
                    mean_share,
                    max_share: shares.iter().copied().fold(0.0, f64::max),
                    kept,
                });
            }
        }
    }
    best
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
    /// The reference front's own normalised hypervolume and its `H`.
    pub normalised: (f64, usize),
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
    /// Every reference front of the results, in the order written; the
    /// ablation's rows give each group's budget and termination rule.
    pub fn all(res: &Results, ablation: &[AblationRow], exp: &Experiment) -> Vec<ReferenceStudy> {
        let cells: Vec<(String, String)> = distinct(
            res.reference
                .iter()
                .map(|r| (r.variant.clone(), r.road.clone())),
        );
        cells
            .into_iter()
            .map(|(variant, road)| {
                // The variant's objectives, and one population for every
                // algorithm's normalised hypervolume: its first algorithm's.
                let v = exp.variants.iter().find(|x| x.name == variant);
                let objectives = v.map_or_else(Vec::new, |v| v.objectives.clone());
                let population = v
                    .and_then(|v| v.algorithms.first())
                    .map_or(0, |a| a.shape().0);
                Self::of(res, ablation, &objectives, population, variant, road)
            })
            .collect()
    }

    fn of(
        res: &Results,
        ablation: &[AblationRow],
        objectives: &[Metric],
        population: usize,
        variant: String,
        road: String,
    ) -> ReferenceStudy {
        let rows: Vec<_> = res
            .reference
            .iter()
            .filter(|r| r.variant == variant && r.road == road)
            .collect();
        let reference: Vec<Vec<f64>> = rows
            .iter()
            .filter(|r| r.feasible)
            .map(|r| r.scores.objectives(objectives))
            .collect();
        // The grid's refined front alone, in baseline units (a car's
        // objectives over the baseline's on the same road set).
        let baseline: Option<Vec<f64>> = res
            .designs
            .iter()
            .find(|d| d.variant == variant && d.road == road && d.design.is_baseline())
            .map(|d| objectives.iter().map(|m| m.of(&d.metrics)).collect());
        let in_baseline_units = |p: Vec<f64>| -> Option<Vec<f64>> {
            let b = baseline.as_ref()?;
            Some(p.iter().zip(b).map(|(x, y)| x / y).collect())
        };
        let grid: Vec<Vec<f64>> = rows
            .iter()
            .filter(|r| r.feasible && r.source == ReferenceSource::Grid)
            .filter_map(|r| in_baseline_units(r.scores.objectives(objectives)))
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
        let mut seeds_of = Vec::new();
        for g in &groups {
            let mut by_eval: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
            let mut by_seed: BTreeMap<u64, Vec<(u64, f64, f64)>> = BTreeMap::new();
            let mut hv_by_seed: BTreeMap<u64, Vec<(usize, u64, f64)>> = BTreeMap::new();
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
                hv_by_seed.entry(r.key.seed).or_default().push((
                    r.generation,
                    r.evaluations,
                    r.hypervolume,
                ));
            }
            curves.push(Curve::over_seeds(g.algorithm, by_eval));
            let seeds = by_seed.len();
            let row = ablation.iter().find(|a| &a.group == g);
            let used = by_seed
                .values()
                .filter_map(|h| h.iter().map(|x| x.0).max())
                .max()
                .unwrap_or(0);
            // The spec's budget where the spec still names the algorithm,
            // else the most any run used.
            let budget = row.map_or(0, |r| r.budget).max(used);
            let terminated = row.is_some_and(|r| r.termination.is_some());
            let setting = if g.algorithm.takes_termination() && !terminated {
                let runs: Vec<Vec<(u64, f64)>> = hv_by_seed
                    .into_values()
                    .map(|mut h| {
                        h.sort_by_key(|x| x.0);
                        h.into_iter().map(|x| (x.1, x.2)).collect()
                    })
                    .collect();
                cheapest_setting(&runs, budget)
            } else {
                None
            };
            let reach = TARGETS.iter().map(|&t| reach_of(&by_seed, t)).collect();
            let last = |k: usize| -> Vec<f64> {
                by_seed
                    .values()
                    .filter_map(|h| h.iter().max_by_key(|x| x.0))
                    .map(|x| if k == 0 { x.1 } else { x.2 })
                    .collect()
            };
            // Each seed's final feasible front, normalised as Ishibuchi et al. do.
            let mut fronts: BTreeMap<u64, Vec<Vec<f64>>> = BTreeMap::new();
            for f in res.fronts_of(g).filter(|f| f.feasible) {
                fronts
                    .entry(f.key.seed)
                    .or_default()
                    .push(f.scores.objectives(objectives));
            }
            let normalised: Vec<f64> = fronts
                .values()
                .map(|front| normalised_hypervolume(front, &reference, population).0)
                .collect();
            let to_grid: Vec<f64> = fronts
                .values()
                .map(|front| {
                    let f: Vec<Vec<f64>> = front
                        .iter()
                        .filter_map(|p| in_baseline_units(p.clone()))
                        .collect();
                    if f.is_empty() || grid.is_empty() {
                        f64::NAN
                    } else {
                        crate::optim::pareto::igd_plus(&f, &grid)
                    }
                })
                .collect();
            budgets.push(BudgetRow {
                algorithm: g.algorithm,
                seeds,
                budget,
                reach,
                final_fraction: spread(last(0)),
                final_igd_plus: spread(last(1)),
                final_igd_plus_grid: spread(to_grid),
                final_normalised: spread(normalised),
                terminated,
                setting,
                control: None,
            });
            seeds_of.push(by_seed);
        }
        // Against a control (the random search): when each algorithm's runs
        // reached the front the control's median run ended with.
        if let Some(c) = budgets.iter().position(|b| b.algorithm.is_control()) {
            let (kind, target) = (budgets[c].algorithm, budgets[c].final_fraction.0);
            if target.is_finite() {
                for (b, by_seed) in budgets.iter_mut().zip(&seeds_of) {
                    if !b.algorithm.is_control() {
                        b.control = Some((kind, reach_of(by_seed, target)));
                    }
                }
            }
        }
        let (own, h) = normalised_hypervolume(&reference, &reference, population);
        ReferenceStudy {
            normalised: (own, h),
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

/// The hypervolume of `front` with every objective normalised by the
/// reference front's ideal and nadir points, `(f − ideal)/(nadir − ideal)`,
/// and the reference point `1 + 1/H` in each (Ishibuchi et al. 2017, "How to
/// specify a reference point in hypervolume calculation"): `H` the largest
/// number of divisions whose simplex lattice, `C(H + m − 1, m − 1)` points,
/// fits in the population (1 at least). So a front's share of the box
/// rewards reaching the reference front's extremes no more than its middle.
/// Returns the hypervolume and `H`; NaN for an empty front or reference.
pub fn normalised_hypervolume(
    front: &[Vec<f64>],
    reference: &[Vec<f64>],
    population: usize,
) -> (f64, usize) {
    let m = reference.first().map_or(0, |r| r.len());
    let mut h = 1usize;
    let lattice = |h: usize| -> f64 {
        // C(h + m − 1, m − 1)
        (1..m).fold(1.0, |c, k| c * (h + k) as f64 / k as f64)
    };
    while m > 0 && lattice(h + 1) <= population as f64 {
        h += 1;
    }
    if front.is_empty() || reference.is_empty() {
        return (f64::NAN, h);
    }
    let ideal: Vec<f64> = (0..m)
        .map(|k| reference.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min))
        .collect();
    let nadir: Vec<f64> = (0..m)
        .map(|k| {
            reference
                .iter()
                .map(|p| p[k])
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect();
    let scaled: Vec<Vec<f64>> = front
        .iter()
        .map(|p| {
            (0..m)
                .map(|k| {
                    let span = nadir[k] - ideal[k];
                    if span > 0.0 {
                        (p[k] - ideal[k]) / span
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    let r = vec![1.0 + 1.0 / h as f64; m];
    (crate::optim::hypervolume::hypervolume(&scaled, &r), h)
}

/// When each seed's run (its `(evaluations, hv_fraction, igd_plus)` per
/// generation) first reached `target` of the reference hypervolume.
fn reach_of(by_seed: &BTreeMap<u64, Vec<(u64, f64, f64)>>, target: f64) -> Reach {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normalised_hypervolume_is_the_box_to_one_plus_one_over_h_from_the_reference_corners() {
        // Three objectives and a population of 150: the largest simplex
        // lattice that fits has H = 15 divisions (136 points; 16 would need 153).
        let reference = vec![
            vec![0.0, 5.0, 5.0],
            vec![5.0, 0.0, 5.0],
            vec![5.0, 5.0, 0.0],
        ];
        let r: f64 = 1.0 + 1.0 / 15.0;
        // A front at the ideal corner holds the whole box; one at the nadir
        // only its 1/H corner; scale and offset of the objectives drop out.
        let (ideal, h) = normalised_hypervolume(&[vec![0.0, 0.0, 0.0]], &reference, 150);
        assert_eq!(h, 15);
        assert!((ideal - r.powi(3)).abs() < 1e-12, "{ideal}");
        let (nadir, _) = normalised_hypervolume(&[vec![5.0, 5.0, 5.0]], &reference, 150);
        assert!((nadir - (1.0 / 15.0f64).powi(3)).abs() < 1e-12, "{nadir}");
        let shifted: Vec<Vec<f64>> = reference
            .iter()
            .map(|p| p.iter().map(|x| 10.0 + 2.0 * x).collect())
            .collect();
        let (a, _) = normalised_hypervolume(&reference, &reference, 150);
        let (b, _) = normalised_hypervolume(&shifted, &shifted, 150);
        assert!((a - b).abs() < 1e-12 && a > nadir && a < ideal, "{a} {b}");
        // Two objectives and 100 points: H = 99; nothing to measure: NaN.
        assert_eq!(
            normalised_hypervolume(&[vec![0.0, 0.0]], &[vec![0.0, 1.0], vec![1.0, 0.0]], 100).1,
            99
        );
        assert!(normalised_hypervolume(&[], &reference, 150).0.is_nan());
    }

    /// A run of 100 generations of 10 evaluations whose hypervolume rises
    /// linearly to 1 at generation 10, then jumps by `jump` at generation
    /// `at` (if any).
    fn run(jump: Option<(usize, f64)>) -> Vec<(u64, f64)> {
        (0..100)
            .map(|g| {
                let mut hv = 0.5 + 0.05 * g.min(10) as f64;
                if let Some((at, by)) = jump {
                    if g >= at {
                        hv += by;
                    }
                }
                (10 * (g as u64 + 1), hv)
            })
            .collect()
    }

    #[test]
    fn the_cheapest_setting_keeps_every_seeds_front_and_is_derived_by_hand() {
        // A front that stops growing at generation 10: any tolerance and
        // window w stops at 10 + w, so the shortest window is cheapest: 16
        // generations of 160 evaluations of 1 000, nothing lost.
        let s = cheapest_setting(&[run(None)], 1000).unwrap();
        assert_eq!(s.termination.window, 5);
        assert!((s.mean_share - 0.16).abs() < 1e-12, "{s:?}");
        assert_eq!((s.max_share, s.kept), (0.16, 1.0));
        // A second seed whose front jumps by 5 % at generation 60: a window
        // that stops it before 60 (10 + w < 60) loses the jump, so only a
        // window of 50 keeps it; that window stops the first seed at 60
        // (610 evaluations) and never stops the second (1 000).
        let s = cheapest_setting(&[run(None), run(Some((60, 0.05)))], 1000).unwrap();
        assert_eq!(s.termination.window, 50, "{s:?}");
        assert!((s.mean_share - 0.805).abs() < 1e-12, "{s:?}");
        assert_eq!((s.max_share, s.kept), (1.0, 1.0));
        // A jump no window of the candidates can wait for: no setting.
        assert_eq!(
            cheapest_setting(&[run(None), run(Some((90, 0.05)))], 1000),
            None
        );
        // No runs, or no budget: nothing to measure.
        assert_eq!(cheapest_setting(&[], 1000), None);
        assert_eq!(cheapest_setting(&[run(None)], 0), None);
    }
}
