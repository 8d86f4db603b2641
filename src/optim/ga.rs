//! The pieces every real-coded GA here shares: default operator parameters,
//! offspring by tournament, SBX and polynomial mutation, and batch evaluation.

use rand_pcg::Pcg64;

use super::operators::{polynomial_mutation, sbx, tournament, Variation};
use super::{Evaluation, Individual, Problem};

/// pymoo's defaults for SBX and polynomial mutation.
pub(crate) mod defaults {
    pub fn crossover_eta() -> f64 {
        15.0
    }
    pub fn crossover_prob() -> f64 {
        0.9
    }
    pub fn mutation_eta() -> f64 {
        20.0
    }
}

/// Offspring of a population: binary tournaments, SBX and polynomial mutation.
pub(crate) fn offspring(
    rng: &mut Pcg64,
    pop: &[Individual],
    count: usize,
    lo: &[f64],
    hi: &[f64],
    v: &Variation,
    better: impl Fn(usize, usize) -> bool,
) -> Vec<Vec<f64>> {
    let pm = v.mutation_prob.unwrap_or(1.0 / lo.len() as f64);
    let mut out = Vec::with_capacity(count + 1);
    while out.len() < count {
        let a = tournament(rng, pop.len(), &better);
        let b = tournament(rng, pop.len(), &better);
        let (mut c1, mut c2) = sbx(
            rng,
            &pop[a].x,
            &pop[b].x,
            lo,
            hi,
            v.crossover_eta,
            v.crossover_prob,
        );
        polynomial_mutation(rng, &mut c1, lo, hi, v.mutation_eta, pm);
        polynomial_mutation(rng, &mut c2, lo, hi, v.mutation_eta, pm);
        out.push(c1);
        out.push(c2);
    }
    out.truncate(count);
    out
}

/// Evaluates designs through the problem and pairs them with their results.
pub(crate) fn evaluate(problem: &dyn Problem, xs: Vec<Vec<f64>>) -> Vec<Individual> {
    let evals: Vec<Evaluation> = problem.evaluate(&xs);
    assert_eq!(
        evals.len(),
        xs.len(),
        "the problem must return one evaluation per design"
    );
    xs.into_iter()
        .zip(evals)
        .map(|(x, eval)| Individual { x, eval })
        .collect()
}
