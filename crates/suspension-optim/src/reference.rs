//! A problem's reference front where no true front is known: every point of a
//! grid over the bounds evaluated, the feasible non-dominated set kept, then
//! refined by a pattern search around its points: each round evaluates every
//! front point's neighbours one step away along each variable; a round that
//! grows the front's hypervolume by less than [`GROWTH`] relative halves the
//! step, and the search ends when the first round at a halved step grows it
//! by less than that too (or at a cap on the front's size, the evaluations or
//! the rounds, which the result records). Callers join it with the
//! optimisers' fronts ([`join`]) so that no run can beat it.

use std::collections::HashSet;

use super::hypervolume::hypervolume;
use super::pareto::non_dominated_unique;
use super::{Individual, Problem};

/// A refinement round that grows the hypervolume by less than this share ends
/// the search at its step; the first such round after a halving ends it all.
pub const GROWTH: f64 = 1e-4;
/// Most halvings of the refinement step.
pub const MAX_HALVINGS: usize = 12;
/// Most refinement rounds in all.
pub const MAX_ROUNDS: usize = 60;
/// The refinement stops once the front holds more points than this: a
/// surface's front doubles its points with every halving of the step in each
/// of its dimensions, and the distances to it cost in proportion.
pub const MAX_FRONT: usize = 10_000;
/// The refinement evaluates at most as many designs as the grid, or this many
/// where the grid is smaller.
pub const MIN_REFINE_BUDGET: u64 = 20_000;
/// Designs evaluated per call of the problem's batch evaluate.
const CHUNK: usize = 8192;

/// The grid-and-refinement front of one problem.
#[derive(Debug, Clone, PartialEq)]
pub struct GridFront {
    /// Its feasible non-dominated designs, lexicographic in objectives.
    pub points: Vec<Individual>,
    /// Grid points per variable.
    pub grid: usize,
    /// Designs evaluated on the grid (`grid^n_var`).
    pub grid_evaluations: u64,
    /// Designs evaluated by the refinement.
    pub refine_evaluations: u64,
    /// Refinement rounds run.
    pub rounds: usize,
    /// Hypervolume of the grid's front alone, normalised space.
    pub grid_hypervolume: f64,
    /// Hypervolume of the refined front, normalised space.
    pub hypervolume: f64,
    /// The relative hypervolume growth of the last round.
    pub last_growth: f64,
    /// Why the refinement stopped.
    pub stopped: Stop,
}

/// Why a refinement stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// The first round at a halved step grew the hypervolume by less than [`GROWTH`].
    Converged,
    /// The front grew past [`MAX_FRONT`] points.
    FrontCap,
    /// The refinement evaluated as many designs as the grid (at least
    /// [`MIN_REFINE_BUDGET`]).
    EvaluationCap,
    /// [`MAX_ROUNDS`] rounds or [`MAX_HALVINGS`] halvings.
    RoundCap,
}

impl Stop {
    /// How results files and the report name it.
    pub fn name(self) -> &'static str {
        match self {
            Stop::Converged => "converged",
            Stop::FrontCap => "front_cap",
            Stop::EvaluationCap => "evaluation_cap",
            Stop::RoundCap => "round_cap",
        }
    }

    /// The stop a results cell names.
    pub fn from_name(s: &str) -> Option<Stop> {
        [
            Stop::Converged,
            Stop::FrontCap,
            Stop::EvaluationCap,
            Stop::RoundCap,
        ]
        .into_iter()
        .find(|x| x.name() == s)
    }
}

/// How many grid points `grid` values per variable make for `n_var`
/// variables, or `None` when the count overflows.
pub fn grid_size(grid: usize, n_var: usize) -> Option<u64> {
    let mut n: u64 = 1;
    for _ in 0..n_var {
        n = n.checked_mul(grid as u64)?;
    }
    Some(n)
}

/// The feasible non-dominated members of `pool`, by their objectives
/// (duplicates dropped, the earlier kept).
fn front_of(pool: Vec<Individual>) -> Vec<Individual> {
    let feasible: Vec<Individual> = pool.into_iter().filter(|i| i.eval.feasible()).collect();
    let objs: Vec<Vec<f64>> = feasible.iter().map(|i| i.eval.objectives.clone()).collect();
    let keep = non_dominated_unique(&objs);
    let mut out: Vec<Option<Individual>> = feasible.into_iter().map(Some).collect();
    keep.into_iter()
        .map(|k| out[k].take().expect("each index once"))
        .collect()
}

/// Hypervolume of individuals in the problem's normalised space.
pub fn front_hypervolume(problem: &dyn Problem, points: &[Individual]) -> f64 {
    let pts: Vec<Vec<f64>> = points
        .iter()
        .map(|i| problem.normalise(&i.eval.objectives))
        .collect();
    hypervolume(&pts, &problem.reference_point())
}

fn evaluate(problem: &dyn Problem, xs: Vec<Vec<f64>>) -> Vec<Individual> {
    let evals = problem.evaluate(&xs);
    xs.into_iter()
        .zip(evals)
        .map(|(x, eval)| Individual { x, eval })
        .collect()
}

/// The grid's point number `k` (mixed radix, the first variable fastest).
fn grid_point(k: u64, grid: usize, lo: &[f64], hi: &[f64]) -> Vec<f64> {
    let mut k = k;
    lo.iter()
        .zip(hi)
        .map(|(&l, &h)| {
            let i = (k % grid as u64) as usize;
            k /= grid as u64;
            if i + 1 == grid {
                h
            } else {
                l + (h - l) * i as f64 / (grid - 1) as f64
            }
        })
        .collect()
}

/// The feasible non-dominated designs of the grid of `grid ≥ 2` values per
/// variable over the problem's bounds (bounds included), lexicographic in
/// objectives; `progress` is told the evaluations made after every batch.
pub fn grid_only(problem: &dyn Problem, grid: usize, progress: &dyn Fn(u64)) -> Vec<Individual> {
    assert!(grid >= 2, "the spec's validation requires grid ≥ 2");
    let (lo, hi) = (problem.lower(), problem.upper());
    let n = grid_size(grid, lo.len()).expect("bounded by the spec's limits");
    let mut front: Vec<Individual> = Vec::new();
    let mut k = 0u64;
    while k < n {
        let end = (k + CHUNK as u64).min(n);
        let xs: Vec<Vec<f64>> = (k..end).map(|i| grid_point(i, grid, &lo, &hi)).collect();
        let mut pool = std::mem::take(&mut front);
        pool.extend(evaluate(problem, xs));
        front = front_of(pool);
        progress(end);
        k = end;
    }
    front
}

/// The reference front of `problem` from a grid of `grid ≥ 2` values per
/// variable (bounds included), refined; `progress` is told the evaluations
/// made so far after every batch. Deterministic: the same problem and grid
/// give the same front, whatever the thread count.
pub fn grid_front(problem: &dyn Problem, grid: usize, progress: &dyn Fn(u64)) -> GridFront {
    let (lo, hi) = (problem.lower(), problem.upper());
    let n = grid_size(grid, lo.len()).expect("bounded by the spec's limits");
    let mut front = grid_only(problem, grid, progress);
    let mut done = n;
    let grid_hypervolume = front_hypervolume(problem, &front);
    // Pattern search: every front point's 2·n_var neighbours at the current
    // step, each design evaluated once; the step halves when a round stops
    // paying, and the search ends when the first round after a halving does not.
    let mut seen: HashSet<Vec<u64>> = HashSet::new();
    let key = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<u64>>();
    for p in &front {
        seen.insert(key(&p.x));
    }
    let mut explored: HashSet<(Vec<u64>, usize)> = HashSet::new();
    let cell: Vec<f64> = lo
        .iter()
        .zip(&hi)
        .map(|(l, h)| (h - l) / (grid - 1) as f64)
        .collect();
    let mut hv = grid_hypervolume;
    let (mut level, mut rounds, mut refine, mut first_at_level) = (1usize, 0usize, 0u64, true);
    let (mut last_growth, mut stopped) = (f64::NAN, Stop::RoundCap);
    while rounds < MAX_ROUNDS && level <= MAX_HALVINGS && !front.is_empty() {
        let scale = 0.5f64.powi(level as i32);
        let mut xs = Vec::new();
        for p in &front {
            if !explored.insert((key(&p.x), level)) {
                continue;
            }
            for d in 0..lo.len() {
                for sign in [-1.0, 1.0] {
                    let mut x = p.x.clone();
                    x[d] = (x[d] + sign * scale * cell[d]).clamp(lo[d], hi[d]);
                    if seen.insert(key(&x)) {
                        xs.push(x);
                    }
                }
            }
        }
        rounds += 1;
        refine += xs.len() as u64;
        done += xs.len() as u64;
        let mut pool = std::mem::take(&mut front);
        for chunk in xs.chunks(CHUNK) {
            pool.extend(evaluate(problem, chunk.to_vec()));
            progress(done);
        }
        front = front_of(pool);
        let new = front_hypervolume(problem, &front);
        let growth = if hv > 0.0 {
            (new - hv) / hv
        } else if new > 0.0 {
            f64::INFINITY
        } else {
            0.0
        };
        hv = new;
        last_growth = growth;
        if growth < GROWTH {
            if first_at_level {
                stopped = Stop::Converged;
                break;
            }
            level += 1;
            first_at_level = true;
        } else {
            first_at_level = false;
        }
        if front.len() > MAX_FRONT {
            stopped = Stop::FrontCap;
            break;
        }
        if refine >= n.max(MIN_REFINE_BUDGET) {
            stopped = Stop::EvaluationCap;
            break;
        }
    }
    if front.is_empty() {
        stopped = Stop::Converged;
    }
    GridFront {
        points: front,
        grid,
        grid_evaluations: n,
        refine_evaluations: refine,
        rounds,
        grid_hypervolume,
        hypervolume: hv,
        last_growth,
        stopped,
    }
}

/// Where a point of a joined reference front came from: the grid search, or
/// source `k` of the fronts joined to it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Source {
    /// The grid and its refinement.
    Grid,
    /// The `k`-th of the joined sources.
    Joined(usize),
}

/// The non-dominated set of the grid's front and every `(source, front)`
/// given (feasible members only), each point tagged with where it came from;
/// of equal points the grid's, then the earliest source's, is kept.
pub fn join(grid: &[Individual], others: &[(usize, &[Individual])]) -> Vec<(Source, Individual)> {
    let pool: Vec<(Source, Individual)> = grid
        .iter()
        .map(|i| (Source::Grid, i.clone()))
        .chain(others.iter().flat_map(|(k, f)| {
            f.iter()
                .filter(|i| i.eval.feasible())
                .map(move |i| (Source::Joined(*k), i.clone()))
        }))
        .collect();
    let objs: Vec<Vec<f64>> = pool
        .iter()
        .map(|(_, i)| i.eval.objectives.clone())
        .collect();
    let keep = non_dominated_unique(&objs);
    let mut pool: Vec<Option<(Source, Individual)>> = pool.into_iter().map(Some).collect();
    keep.into_iter()
        .map(|k| pool[k].take().expect("each index once"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Evaluation;

    /// Two variables on [0, 1]², f = (x, 1 − √x + y) (ZDT1 with one tail
    /// variable): the true front is y = 0, f2 = 1 − √f1.
    struct Tiny;
    impl Problem for Tiny {
        fn n_var(&self) -> usize {
            2
        }
        fn n_obj(&self) -> usize {
            2
        }
        fn lower(&self) -> Vec<f64> {
            vec![0.0, 0.0]
        }
        fn upper(&self) -> Vec<f64> {
            vec![1.0, 1.0]
        }
        fn evaluate(&self, xs: &[Vec<f64>]) -> Vec<Evaluation> {
            xs.iter()
                .map(|x| Evaluation {
                    objectives: vec![x[0], 1.0 - x[0].sqrt() + x[1]],
                    violations: vec![(x[0] - 0.8).max(0.0)],
                })
                .collect()
        }
    }

    #[test]
    fn the_grid_is_every_point_and_the_refinement_only_adds() {
        let p = Tiny;
        let calls = std::cell::Cell::new(0u64);
        let f = grid_front(&p, 5, &|n| calls.set(n));
        assert_eq!(f.grid_evaluations, 25);
        assert_eq!(calls.get(), f.grid_evaluations + f.refine_evaluations);
        assert!(f.hypervolume >= f.grid_hypervolume);
        // Feasible, on the true front (y = 0), within the constraint x ≤ 0.8.
        for i in &f.points {
            assert!(i.eval.feasible());
            assert_eq!(i.x[1], 0.0);
            assert!(i.x[0] <= 0.8);
        }
        // The refinement fills the front: the hypervolume of 1 − √x on
        // [0, 0.8] against (1.1, 1.1), by quadrature, is approached within the
        // growth tolerance's order.
        let n = 200_000;
        let exact: f64 = (0..n)
            .map(|k| {
                let x = (k as f64 + 0.5) / n as f64 * 0.8;
                (1.1 - (1.0 - x.sqrt())) * 0.8 / n as f64
            })
            .sum::<f64>()
            + 0.3 * (1.1 - (1.0 - 0.8f64.sqrt()));
        assert!(f.hypervolume <= exact + 1e-12);
        assert!(
            f.hypervolume > exact * (1.0 - 2e-3),
            "{} vs {exact}",
            f.hypervolume
        );
        assert!(f.grid_hypervolume < f.hypervolume);
    }

    #[test]
    fn joined_points_keep_their_source_and_duplicates_go_to_the_grid() {
        let ind = |a: f64, b: f64| Individual {
            x: vec![a, b],
            eval: Evaluation {
                objectives: vec![a, b],
                violations: vec![],
            },
        };
        let grid = vec![ind(0.0, 1.0), ind(1.0, 0.0)];
        let run = vec![ind(0.0, 1.0), ind(0.4, 0.4), ind(2.0, 2.0)];
        let j = join(&grid, &[(3, &run)]);
        let tags: Vec<(Source, Vec<f64>)> = j.into_iter().map(|(s, i)| (s, i.x)).collect();
        assert_eq!(
            tags,
            vec![
                (Source::Grid, vec![0.0, 1.0]),
                (Source::Joined(3), vec![0.4, 0.4]),
                (Source::Grid, vec![1.0, 0.0]),
            ]
        );
    }

    #[test]
    fn grid_sizes_overflow_to_none() {
        assert_eq!(grid_size(20, 4), Some(160_000));
        assert_eq!(grid_size(1 << 20, 4), None);
    }
}
