//! The ablation's baseline method: a real-coded single-objective GA on a
//! weighted sum of normalised objectives, one sub-population per weight vector,
//! with the same operators, elitism and feasibility rule as NSGA-II and the
//! same total number of evaluations. Its front is, as for every algorithm, the
//! feasible non-dominated set of its whole final population; its weight
//! vectors' bests are the designs a selection rule chooses from.

use rand::SeedableRng;
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use super::ga::{defaults, evaluate, offspring};
use super::nsga2::GaParams;
use super::operators::random_point;
use super::{population_stats, report_front, Control, Individual, Problem, RunResult, Stopped};

/// Smallest sub-population a weight vector gets when the lattice is chosen automatically.
pub const MIN_SUBPOPULATION: usize = 10;

/// A weighted-sum GA: the GA budget of NSGA-II, shared among weight vectors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeightedSumParams {
    /// Total population, divided among the weight vectors.
    pub population: usize,
    /// Number of generations after the initial population.
    pub generations: usize,
    /// Divisions of the simplex lattice of weights; omitted: the most that leave
    /// every weight vector at least 10 individuals.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub divisions: Option<usize>,
    /// Explicit weight vectors, instead of a lattice.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<Vec<f64>>>,
    /// SBX distribution index η_c.
    #[serde(default = "defaults::crossover_eta")]
    pub crossover_eta: f64,
    /// Probability that a pair of parents is crossed.
    #[serde(default = "defaults::crossover_prob")]
    pub crossover_prob: f64,
    /// Polynomial-mutation distribution index η_m.
    #[serde(default = "defaults::mutation_eta")]
    pub mutation_eta: f64,
    /// Per-variable mutation probability; omitted means 1/n.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mutation_prob: Option<f64>,
}

impl WeightedSumParams {
    /// A weighted-sum GA with this budget, an automatic lattice and default operators.
    pub fn new(population: usize, generations: usize) -> Self {
        WeightedSumParams {
            population,
            generations,
            divisions: None,
            weights: None,
            crossover_eta: defaults::crossover_eta(),
            crossover_prob: defaults::crossover_prob(),
            mutation_eta: defaults::mutation_eta(),
            mutation_prob: None,
        }
    }

    fn ga(&self) -> GaParams {
        GaParams {
            population: self.population,
            generations: self.generations,
            crossover_eta: self.crossover_eta,
            crossover_prob: self.crossover_prob,
            mutation_eta: self.mutation_eta,
            mutation_prob: self.mutation_prob,
        }
    }

    /// Checks the budget, the operators and the weights for `n_obj` objectives.
    pub fn validate(&self, n_obj: usize) -> Result<(), String> {
        self.ga().validate()?;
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
        if let Some(w) = &self.weights {
            return w.clone();
        }
        let divisions = self.divisions.unwrap_or_else(|| {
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

/// Runs the weighted-sum GA from `seed`. All sub-populations advance together so
/// that each generation is one batch of evaluations.
pub fn run(
    problem: &dyn Problem,
    params: &WeightedSumParams,
    seed: u64,
    control: &Control,
) -> Result<RunResult, Stopped> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let (lo, hi) = (problem.lower(), problem.upper());
    let weights = params.weight_vectors(problem.n_obj());
    let sub = params.population / weights.len();
    let variation = params.ga().variation();
    let initial: Vec<Vec<f64>> = (0..sub * weights.len())
        .map(|_| random_point(&mut rng, &lo, &hi))
        .collect();
    let mut evaluated = evaluate(problem, initial);
    let mut all = Vec::new();
    if control.keep_all {
        all.extend(evaluated.iter().cloned().map(|i| (0, i)));
    }
    let mut pops: Vec<Vec<Individual>> = Vec::with_capacity(weights.len());
    for w in &weights {
        let mut p: Vec<Individual> = evaluated.drain(..sub).collect();
        sort_by_key(problem, w, &mut p);
        pops.push(p);
    }
    let mut evaluations = (sub * weights.len()) as u64;
    let bests = |pops: &[Vec<Individual>]| pops.iter().map(|p| p[0].clone()).collect::<Vec<_>>();
    // Statistics and the front cover the whole population, as for every algorithm.
    let whole = |pops: &[Vec<Individual>]| pops.iter().flatten().cloned().collect::<Vec<_>>();
    let mut history = vec![population_stats(problem, &whole(&pops), 0, evaluations)];
    (control.on_generation)(&history[0]);
    for generation in 1..=params.generations {
        control.stopped()?;
        let mut children = Vec::with_capacity(sub * weights.len());
        for p in &pops {
            // Sorted best first, so a smaller index is the better contestant.
            children.extend(offspring(&mut rng, p, sub, &lo, &hi, &variation, |a, b| {
                a < b
            }));
        }
        let mut evaluated = evaluate(problem, children);
        evaluations += evaluated.len() as u64;
        if control.keep_all {
            all.extend(evaluated.iter().cloned().map(|i| (generation, i)));
        }
        for (w, p) in weights.iter().zip(pops.iter_mut()) {
            p.extend(evaluated.drain(..sub));
            sort_by_key(problem, w, p);
            p.truncate(sub);
        }
        let stats = population_stats(problem, &whole(&pops), generation, evaluations);
        (control.on_generation)(&stats);
        history.push(stats);
    }
    let population = whole(&pops);
    Ok(RunResult {
        front: report_front(&population),
        selectable: report_front(&bests(&pops)),
        population,
        history,
        all,
    })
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
