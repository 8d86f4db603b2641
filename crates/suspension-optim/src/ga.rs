//! The pieces every real-coded GA here shares: offspring by tournament, SBX
//! and polynomial mutation, batch evaluation, and the generational loop
//! ([`evolve`]) that owns the population, the history and the caller's
//! control, while an algorithm supplies its survival, its tournament and,
//! where it breeds or reports otherwise, those ([`Survival`]).

use rand::SeedableRng;
use rand_pcg::Pcg64;

use super::observe::{Flow, Generation};
use super::operators::{polynomial_mutation, random_point, sbx, tournament, Variation};
use super::terminate::{Termination, Watch};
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

/// How many rounds of mating [`distinct_offspring`] tries before it settles for
/// fewer offspring: pymoo's `n_max_iterations` (100) and its first round.
const MATING_ROUNDS: usize = 101;

/// Two designs pymoo's `DefaultDuplicateElimination` calls the same: at a
/// Euclidean distance of at most 10⁻¹⁶.
fn duplicate(a: &[f64], b: &[f64]) -> bool {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
        <= 1e-16
}

/// Offspring as [`offspring`], without duplicates, as pymoo's
/// `eliminate_duplicates=True`: a child equal to a member of the population or
/// to an earlier child is dropped and mating repeats for the ones missing, for
/// at most [`MATING_ROUNDS`] rounds (after which fewer than `count` remain).
pub(crate) fn distinct_offspring(
    rng: &mut Pcg64,
    pop: &[Individual],
    count: usize,
    lo: &[f64],
    hi: &[f64],
    v: &Variation,
    better: impl Fn(usize, usize) -> bool,
) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(count);
    for _ in 0..MATING_ROUNDS {
        if out.len() >= count {
            break;
        }
        for child in offspring(rng, pop, count - out.len(), lo, hi, v, &better) {
            let seen = pop.iter().any(|p| duplicate(&p.x, &child))
                || out.iter().any(|o| duplicate(o, &child));
            if !seen {
                out.push(child);
            }
        }
    }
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
    /// Whether offspring that duplicate the population or each other are
    /// dropped and bred again ([`distinct_offspring`]); by default not.
    fn eliminates_duplicates(&self) -> bool {
        false
    }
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
        let better = |a, b| self.better(a, b);
        if self.eliminates_duplicates() {
            distinct_offspring(rng, pop, count, bounds.0, bounds.1, v, better)
        } else {
            offspring(rng, pop, count, bounds.0, bounds.1, v, better)
        }
    }
    /// The designs of the final population a selection rule chooses from: by
    /// default its feasible non-dominated set, the front.
    fn selectable(&self, pop: &[Individual]) -> Vec<Individual> {
        report_front(pop)
    }
}

/// How long a GA runs: its population, its generations and when it may stop
/// before them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Budget {
    /// Population size.
    pub population: usize,
    /// Generations after the initial population, at most.
    pub generations: usize,
    /// The rule that may end the run earlier.
    pub termination: Option<Termination>,
}

impl<X> From<&crate::params::GaSettings<X>> for Budget {
    fn from(p: &crate::params::GaSettings<X>) -> Self {
        Budget {
            population: p.population,
            generations: p.generations,
            termination: p.termination,
        }
    }
}

/// The (μ + λ) loop: a random initial population, then each generation
/// offspring by tournament, SBX and mutation, evaluation and survival; after
/// each generation its statistics, and the generation handed to the
/// caller's observers, any of which may end the run before its budget, as
/// the budget's termination rule may. A pure function of its arguments and
/// its observers' answers.
pub(crate) fn evolve(
    problem: &dyn Problem,
    budget: Budget,
    variation: &Variation,
    seed: u64,
    control: &mut Control,
    survival: &mut dyn Survival,
) -> Result<RunResult, Stopped> {
    let (population, generations) = (budget.population, budget.generations);
    let mut watch = budget.termination.map(Watch::new);
    let mut rng = Pcg64::seed_from_u64(seed);
    let (lo, hi) = (problem.lower(), problem.upper());
    let p = population;
    let initial: Vec<Vec<f64>> = (0..p).map(|_| random_point(&mut rng, &lo, &hi)).collect();
    let first = evaluate(problem, initial);
    let mut pop = survival.survive(&mut rng, first.clone(), p);
    let mut evaluations = p as u64;
    let mut history = vec![population_stats(problem, &pop, 0, evaluations)];
    let mut flow = step(
        control,
        &mut watch,
        Generation {
            problem,
            stats: &history[0],
            evaluated: &first,
            population: &pop,
            growth: None,
        },
    );
    for generation in 1..=generations {
        if flow == Flow::Finish {
            break;
        }
        control.stopped()?;
        let children = survival.breed(&mut rng, &pop, p, (&lo, &hi), variation);
        let children = evaluate(problem, children);
        evaluations += children.len() as u64;
        pop.extend(children.iter().cloned());
        pop = survival.survive(&mut rng, pop, p);
        history.push(population_stats(problem, &pop, generation, evaluations));
        flow = step(
            control,
            &mut watch,
            Generation {
                problem,
                stats: &history[generation],
                evaluated: &children,
                population: &pop,
                growth: None,
            },
        );
    }
    let front = report_front(&pop);
    Ok(RunResult {
        selectable: survival.selectable(&pop),
        front,
        population: pop,
        history,
        all: Vec::new(),
    })
}

/// Hands one generation to the observers, with its hypervolume's growth
/// where the run has a termination rule; `Finish` when an observer or the
/// rule ends the run.
fn step(control: &mut Control, watch: &mut Option<Watch>, mut g: Generation<'_>) -> Flow {
    let growth = watch.as_mut().and_then(|w| w.push(g.stats.hypervolume));
    g.growth = growth;
    let flow = control.observe(&g);
    match watch {
        Some(w) if w.converged(growth) => Flow::Finish,
        _ => flow,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clones(x: &[f64], n: usize) -> Vec<Individual> {
        (0..n)
            .map(|_| Individual {
                x: x.to_vec(),
                eval: Evaluation {
                    objectives: vec![0.0],
                    violations: Vec::new(),
                },
            })
            .collect()
    }

    #[test]
    fn duplicates_are_bred_again_as_pymoo_does() {
        // Identical parents: crossover cannot move them, so a child is new only
        // where mutation touched it; without elimination many are copies.
        let (lo, hi) = (vec![0.0; 4], vec![1.0; 4]);
        let pop = clones(&[0.5; 4], 10);
        let v = Variation::default();
        let mut rng = Pcg64::seed_from_u64(3);
        let plain = offspring(&mut rng, &pop, 40, &lo, &hi, &v, |a, b| a < b);
        assert!(plain.iter().any(|c| duplicate(c, &pop[0].x)));
        let mut rng = Pcg64::seed_from_u64(3);
        let kids = distinct_offspring(&mut rng, &pop, 40, &lo, &hi, &v, |a, b| a < b);
        assert_eq!(kids.len(), 40);
        for (i, c) in kids.iter().enumerate() {
            assert!(!duplicate(c, &pop[0].x), "child {i} copies a parent");
            assert!(
                !kids[..i].iter().any(|o| duplicate(o, c)),
                "child {i} copies an earlier child"
            );
        }
        // Where nothing can differ (a single point), mating gives up after its
        // rounds with fewer children instead of looping for ever.
        let pinned = vec![0.5; 4];
        let pop = clones(&pinned, 4);
        let none = distinct_offspring(&mut rng, &pop, 8, &pinned, &pinned, &v, |a, b| a < b);
        assert!(none.is_empty());
    }
}
