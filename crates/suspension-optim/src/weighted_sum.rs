//! The ablation's baseline method: a real-coded single-objective GA on a
//! weighted sum of normalised objectives, one sub-population per weight vector,
//! with the same operators, elitism and feasibility rule as NSGA-II and the
//! same total number of evaluations. Its front is, as for every algorithm, the
//! feasible non-dominated set of its whole final population; its weight
//! vectors' bests are the designs a selection rule chooses from.

use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use super::ga::{evolve, offspring, Budget, Survival};
use super::operators::Variation;
use super::params::{GaSettings, OwnKeys};
use super::{report_front, Control, Individual, Problem, RunResult, Stopped};

/// Smallest sub-population a weight vector gets when the lattice is chosen automatically.
pub const MIN_SUBPOPULATION: usize = 10;

/// A weighted-sum GA's parameters: the shared budget and operators (the
/// population divided among the weight vectors) and its weights.
pub type WeightedSumParams = GaSettings<WeightedSumKeys>;

/// The weighted-sum GA's own keys.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeightedSumKeys {
    /// Divisions of the simplex lattice of weights; omitted: the most that leave
    /// every weight vector at least 10 individuals.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub divisions: Option<usize>,
    /// Explicit weight vectors, instead of a lattice.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<Vec<f64>>>,
}

impl OwnKeys for WeightedSumKeys {
    const KEYS: &'static [&'static str] = &["divisions", "weights"];
}

impl WeightedSumParams {
    /// Checks the budget, the operators and the weights for `n_obj` objectives.
    pub fn validate(&self, n_obj: usize) -> Result<(), String> {
        self.validate_budget()?;
        let w = self.weight_vectors(n_obj);
        if w.is_empty() {
            return Err("weights: expected at least one weight vector".into());
        }
        for v in &w {
            if v.len() != n_obj
                || v.iter().any(|x| !x.is_finite() || *x < 0.0)
                || v.iter().sum::<f64>() <= 0.0
            {
                return Err(format!(
                    "weights: expected {n_obj} non-negative weights, not all zero, got {v:?}"
                ));
            }
        }
        if self.population / w.len() < 2 {
            return Err(format!(
                "population: {} individuals cannot be shared among {} weight vectors (at least 2 each)",
                self.population,
                w.len()
            ));
        }
        Ok(())
    }

    /// The weight vectors: the explicit list, or a simplex lattice.
    pub fn weight_vectors(&self, n_obj: usize) -> Vec<Vec<f64>> {
        if let Some(w) = &self.own.weights {
            return w.clone();
        }
        let divisions = self.own.divisions.unwrap_or_else(|| {
            // Refine while every weight vector keeps its minimum share. With one
            // objective the lattice is one vector at every refinement: stop there.
            let mut h = 1;
            loop {
                let next = simplex_lattice(n_obj, h + 1).len();
                if next == simplex_lattice(n_obj, h).len()
                    || next * MIN_SUBPOPULATION > self.population
                {
                    break h;
                }
                h += 1;
            }
        });
        simplex_lattice(n_obj, divisions)
    }
}

/// All weight vectors with `m` entries that are multiples of `1/h` and sum to 1.
pub fn simplex_lattice(m: usize, h: usize) -> Vec<Vec<f64>> {
    fn rec(m: usize, left: usize, h: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<f64>>) {
        if cur.len() == m - 1 {
            cur.push(left);
            out.push(cur.iter().map(|&k| k as f64 / h as f64).collect());
            cur.pop();
            return;
        }
        for k in (0..=left).rev() {
            cur.push(k);
            rec(m, left - k, h, cur, out);
            cur.pop();
        }
    }
    let mut out = Vec::new();
    if m == 0 || h == 0 {
        return out;
    }
    rec(m, h, h, &mut Vec::new(), &mut out);
    out
}

/// Sort key of the feasibility rule: feasible before infeasible, smaller
/// violation first among the infeasible, then the smaller weighted sum.
fn key(problem: &dyn Problem, w: &[f64], ind: &Individual) -> (f64, f64) {
    let v = ind.eval.total_violation();
    let s = if ind.eval.objectives.iter().all(|x| x.is_finite()) {
        problem
            .normalise(&ind.eval.objectives)
            .iter()
            .zip(w)
            .map(|(f, w)| f * w)
            .sum()
    } else {
        f64::INFINITY
    };
    (v, s)
}

fn sort_by_key(problem: &dyn Problem, w: &[f64], pop: &mut Vec<Individual>) {
    let mut keyed: Vec<((f64, f64), Individual)> =
        pop.drain(..).map(|i| (key(problem, w, &i), i)).collect();
    keyed.sort_by(|a, b| a.0 .0.total_cmp(&b.0 .0).then(a.0 .1.total_cmp(&b.0 .1)));
    pop.extend(keyed.into_iter().map(|(_, i)| i));
}

/// Survival by weighted sum: the population is `weights.len()` sub-populations
/// of `sub` members, one per weight vector, each kept sorted best first by
/// the feasibility rule and its weighted sum.
struct BySum<'a> {
    problem: &'a dyn Problem,
    weights: Vec<Vec<f64>>,
    sub: usize,
}

impl Survival for BySum<'_> {
    fn survive(&mut self, _: &mut Pcg64, pool: Vec<Individual>, size: usize) -> Vec<Individual> {
        // The pool is the population (sub-population by sub-population), then
        // as many offspring in the same order; the initial pool has no offspring.
        let mut parents = pool;
        let children = if parents.len() > size {
            parents.split_off(size)
        } else {
            Vec::new()
        };
        let (mut parents, mut children) = (parents.into_iter(), children.into_iter());
        let mut out = Vec::with_capacity(size);
        for w in &self.weights {
            let mut p: Vec<Individual> = parents.by_ref().take(self.sub).collect();
            p.extend(children.by_ref().take(self.sub));
            sort_by_key(self.problem, w, &mut p);
            p.truncate(self.sub);
            out.extend(p);
        }
        out
    }

    /// Within one sub-population, sorted best first: the smaller index wins.
    fn better(&self, a: usize, b: usize) -> bool {
        a < b
    }

    /// Each sub-population breeds its own offspring, weight vector by weight vector.
    fn breed(
        &self,
        rng: &mut Pcg64,
        pop: &[Individual],
        count: usize,
        bounds: (&[f64], &[f64]),
        v: &Variation,
    ) -> Vec<Vec<f64>> {
        let mut out = Vec::with_capacity(count);
        for p in pop.chunks(self.sub) {
            out.extend(offspring(
                rng,
                p,
                self.sub,
                bounds.0,
                bounds.1,
                v,
                |a, b| self.better(a, b),
            ));
        }
        out
    }

    /// Each weight vector's best: the designs its selection rule chooses from.
    fn selectable(&self, pop: &[Individual]) -> Vec<Individual> {
        let bests: Vec<Individual> = pop.chunks(self.sub).map(|p| p[0].clone()).collect();
        report_front(&bests)
    }
}

/// Runs the weighted-sum GA from `seed` on the shared generational loop: all
/// sub-populations advance together, so each generation is one batch of
/// evaluations; its front, as for every algorithm, is the feasible
/// non-dominated set of the whole final population.
pub fn run(
    problem: &dyn Problem,
    params: &WeightedSumParams,
    seed: u64,
    control: &mut Control,
) -> Result<RunResult, Stopped> {
    let weights = params.weight_vectors(problem.n_obj());
    let sub = params.population / weights.len();
    let size = sub * weights.len();
    let mut survival = BySum {
        problem,
        weights,
        sub,
    };
    evolve(
        problem,
        Budget {
            population: size,
            ..Budget::from(params)
        },
        &params.variation(),
        seed,
        control,
        &mut survival,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_sizes_and_sums() {
        assert_eq!(simplex_lattice(3, 4).len(), 15);
        assert_eq!(simplex_lattice(2, 9).len(), 10);
        for w in simplex_lattice(3, 4) {
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
        // The automatic lattice for the paper's population of 150 and 3 objectives.
        assert_eq!(WeightedSumParams::new(150, 200).weight_vectors(3).len(), 15);
        // One objective: one weight vector, found at once (this used to loop forever).
        assert_eq!(
            WeightedSumParams::new(150, 200).weight_vectors(1),
            vec![vec![1.0]]
        );
        assert_eq!(WeightedSumParams::new(150, 200).weight_vectors(2).len(), 15);
    }
}
