//! The pieces every real-coded GA here shares: offspring by tournament, SBX
//! and polynomial mutation, batch evaluation, and the generational loop
//! ([`evolve`]) that owns the population, the history and the caller's
//! control, while an algorithm supplies its survival, its tournament and,
//! where it breeds or reports otherwise, those ([`Survival`]).

use rand::SeedableRng;
use rand_pcg::Pcg64;

use super::operators::{polynomial_mutation, random_point, sbx, tournament, Variation};
use super::{
    population_stats, report_front, Control, Evaluation, Individual, Problem, RunResult, Stopped,
};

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

/// What distinguishes one elitist GA from another: which of parents and
/// offspring survive, which of two members wins a tournament, and (where it
/// differs from one tournament over the whole population) how offspring are
/// bred and which designs a selection rule chooses from.
pub(crate) trait Survival {
    /// Keeps `size` members of the evaluated `pool` (the population, then its
    /// offspring), in the order they will be indexed by [`Survival::better`].
    fn survive(&mut self, rng: &mut Pcg64, pool: Vec<Individual>, size: usize) -> Vec<Individual>;
    /// Whether member `a` of the survivors beats member `b` in a tournament.
    fn better(&self, a: usize, b: usize) -> bool;
    /// `count` offspring of the survivors: by default binary tournaments over
    /// the whole population, SBX and polynomial mutation.
    fn breed(
        &self,
        rng: &mut Pcg64,
        pop: &[Individual],
        count: usize,
        bounds: (&[f64], &[f64]),
        v: &Variation,
    ) -> Vec<Vec<f64>> {
        offspring(rng, pop, count, bounds.0, bounds.1, v, |a, b| {
            self.better(a, b)
        })
    }
    /// The designs of the final population a selection rule chooses from: by
    /// default its feasible non-dominated set, the front.
    fn selectable(&self, pop: &[Individual]) -> Vec<Individual> {
        report_front(pop)
    }
}

/// The (μ + λ) loop: a random initial population, then each generation
/// offspring by tournament, SBX and mutation, evaluation and survival, with the
/// per-generation statistics and the caller's callback and stop flag. A pure
/// function of its arguments.
pub(crate) fn evolve(
    problem: &dyn Problem,
    population: usize,
    generations: usize,
    variation: &Variation,
    seed: u64,
    control: &Control,
    survival: &mut dyn Survival,
) -> Result<RunResult, Stopped> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let (lo, hi) = (problem.lower(), problem.upper());
    let p = population;
    let initial: Vec<Vec<f64>> = (0..p).map(|_| random_point(&mut rng, &lo, &hi)).collect();
    let mut all = Vec::new();
    let first = evaluate(problem, initial);
    if control.keep_all {
        all.extend(first.iter().cloned().map(|i| (0, i)));
    }
    let mut pop = survival.survive(&mut rng, first, p);
    let mut evaluations = p as u64;
    let mut history = vec![population_stats(
        problem,
        &pop,
        0,
        evaluations,
        control.keep_fronts,
    )];
    (control.on_generation)(&history[0]);
    for generation in 1..=generations {
        control.stopped()?;
        let children = survival.breed(&mut rng, &pop, p, (&lo, &hi), variation);
        let children = evaluate(problem, children);
        evaluations += children.len() as u64;
        if control.keep_all {
            all.extend(children.iter().cloned().map(|i| (generation, i)));
        }
        pop.extend(children);
        pop = survival.survive(&mut rng, pop, p);
        let stats = population_stats(problem, &pop, generation, evaluations, control.keep_fronts);
        (control.on_generation)(&stats);
        history.push(stats);
    }
    let front = report_front(&pop);
    Ok(RunResult {
        selectable: survival.selectable(&pop),
        front,
        population: pop,
        history,
        all,
    })
}
