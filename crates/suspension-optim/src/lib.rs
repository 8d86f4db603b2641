//! Optimisers and Pareto tools. They see only a [`Problem`]: bounds, the number
//! of objectives and constraints, and a batch evaluate; nothing of cars.

#![deny(missing_docs)]

pub mod ga;
pub mod hypervolume;
pub mod nsga2;
pub mod nsga3;
pub mod observe;
pub mod operators;
pub mod params;
pub mod pareto;
pub mod random_search;
pub mod reference;
pub mod select;
pub mod stats;
pub mod terminate;
pub mod weighted_sum;

use std::sync::atomic::{AtomicBool, Ordering};

use serde::{Deserialize, Serialize};

/// A minimisation problem with box bounds and inequality constraints.
pub trait Problem: Sync {
    /// Number of design variables.
    fn n_var(&self) -> usize;
    /// Number of objectives, all minimised.
    fn n_obj(&self) -> usize;
    /// Lower bound of each variable.
    fn lower(&self) -> Vec<f64>;
    /// Upper bound of each variable.
    fn upper(&self) -> Vec<f64>;
    /// Evaluates a batch of designs; result `i` belongs to design `i`. Implementations
    /// may work in parallel but must give each design the same result whatever the batch.
    fn evaluate(&self, xs: &[Vec<f64>]) -> Vec<Evaluation>;
    /// Objectives mapped to the space where hypervolumes and weighted sums are taken
    /// (for the car, each divided by the baseline's value); identity by default.
    fn normalise(&self, f: &[f64]) -> Vec<f64> {
        f.to_vec()
    }
    /// Reference point of the hypervolume, in normalised space.
    fn reference_point(&self) -> Vec<f64> {
        vec![1.1; self.n_obj()]
    }
}

/// The outcome of evaluating one design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Objective values, minimised.
    pub objectives: Vec<f64>,
    /// Constraint violations, each ≥ 0; all zero means feasible.
    pub violations: Vec<f64>,
}

impl Evaluation {
    /// Sum of the violations; infinite for a design whose objectives are not finite.
    pub fn total_violation(&self) -> f64 {
        if self.objectives.iter().any(|v| !v.is_finite()) {
            return f64::INFINITY;
        }
        self.violations.iter().sum()
    }

    /// True when every constraint holds and every objective is finite.
    pub fn feasible(&self) -> bool {
        self.total_violation() == 0.0
    }
}

/// One member of a population: its variables and their evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Individual {
    /// Design variables.
    pub x: Vec<f64>,
    /// Its evaluation.
    pub eval: Evaluation,
}

/// What an optimiser records after each generation, for convergence plots.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenerationStats {
    /// Generation number; 0 is the initial population.
    pub generation: usize,
    /// Evaluations so far.
    pub evaluations: u64,
    /// Hypervolume of the feasible non-dominated set, normalised space.
    pub hypervolume: f64,
    /// The smallest value of each objective among the population's feasible
    /// members (NaN if none), the whole population whatever the algorithm.
    pub best: Vec<f64>,
    /// Fraction of the population that is feasible.
    pub feasible_fraction: f64,
    /// The population's feasible non-dominated objectives in normalised
    /// space, where a [`observe::Fronts`] observer kept them (for distances to
    /// a reference front); empty otherwise.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub front: Vec<Vec<f64>>,
}

/// The result of one optimisation run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// The reported front, the same rule for every algorithm: the feasible
    /// non-dominated designs of the final population (when none is feasible,
    /// the least-violating designs).
    pub front: Vec<Individual>,
    /// The designs a selection rule chooses from: the front, or for the
    /// weighted-sum GA the non-dominated set of its weight vectors' bests.
    pub selectable: Vec<Individual>,
    /// The final population.
    pub population: Vec<Individual>,
    /// One entry per generation.
    pub history: Vec<GenerationStats>,
    /// Every design evaluated, where an [`observe::Archive`] kept them.
    pub all: Vec<(usize, Individual)>,
}

/// How a caller watches and stops a run: the observers it attaches (each
/// sees every generation, any may finish the run early), and a flag that,
/// once set, abandons the run at the next generation with [`Stopped`].
pub struct Control<'a> {
    /// Set to ask the run to stop (Ctrl-C): the run is abandoned.
    pub stop: &'a AtomicBool,
    /// The observers, in the order they see each generation.
    pub observers: Vec<&'a mut dyn observe::Observer>,
}

/// The run was stopped through [`Control::stop`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stopped;

impl<'a> Control<'a> {
    /// A control with no observers.
    pub fn new(stop: &'a AtomicBool) -> Self {
        Control {
            stop,
            observers: Vec::new(),
        }
    }

    /// The same with one more observer.
    pub fn with(mut self, observer: &'a mut dyn observe::Observer) -> Self {
        self.observers.push(observer);
        self
    }

    /// Hands a generation to every observer; `Finish` if any asks for it.
    fn observe(&mut self, generation: &observe::Generation<'_>) -> observe::Flow {
        let mut flow = observe::Flow::Continue;
        for o in self.observers.iter_mut() {
            if o.observe(generation) == observe::Flow::Finish {
                flow = observe::Flow::Finish;
            }
        }
        flow
    }

    fn stopped(&self) -> Result<(), Stopped> {
        if self.stop.load(Ordering::Relaxed) {
            Err(Stopped)
        } else {
            Ok(())
        }
    }
}

/// Statistics of a population: hypervolume of its feasible non-dominated set,
/// best feasible objectives and feasible fraction (the set itself is an
/// observer's, [`observe::Fronts`]).
pub fn population_stats(
    problem: &dyn Problem,
    pop: &[Individual],
    generation: usize,
    evaluations: u64,
) -> GenerationStats {
    let m = problem.n_obj();
    let feasible: Vec<&Individual> = pop.iter().filter(|i| i.eval.feasible()).collect();
    let mut best = vec![f64::NAN; m];
    for ind in &feasible {
        for (b, &v) in best.iter_mut().zip(&ind.eval.objectives) {
            if b.is_nan() || v < *b {
                *b = v;
            }
        }
    }
    let pts: Vec<Vec<f64>> = feasible
        .iter()
        .map(|i| problem.normalise(&i.eval.objectives))
        .collect();
    let hv = hypervolume::hypervolume(&pts, &problem.reference_point());
    GenerationStats {
        generation,
        evaluations,
        hypervolume: hv,
        best,
        feasible_fraction: feasible.len() as f64 / pop.len().max(1) as f64,
        front: Vec::new(),
    }
}

/// The front to report from a set of evaluated designs: the non-dominated feasible
/// designs, or, when none is feasible, the designs with the least total violation.
pub fn report_front(pop: &[Individual]) -> Vec<Individual> {
    let feasible: Vec<Individual> = pop.iter().filter(|i| i.eval.feasible()).cloned().collect();
    if !feasible.is_empty() {
        let objs: Vec<Vec<f64>> = feasible.iter().map(|i| i.eval.objectives.clone()).collect();
        let keep = pareto::non_dominated(&objs);
        return dedup(keep.into_iter().map(|i| feasible[i].clone()).collect());
    }
    let least = pop
        .iter()
        .map(|i| i.eval.total_violation())
        .fold(f64::INFINITY, f64::min);
    dedup(
        pop.iter()
            .filter(|i| i.eval.total_violation() == least)
            .cloned()
            .collect(),
    )
}

fn dedup(mut v: Vec<Individual>) -> Vec<Individual> {
    let mut out: Vec<Individual> = Vec::with_capacity(v.len());
    for ind in v.drain(..) {
        if !out.iter().any(|o| o.x == ind.x) {
            out.push(ind);
        }
    }
    out
}
