//! NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002): elitist (μ + λ) survival by
//! constraint-domination rank and crowding distance.

use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use super::ga::{defaults, evolve, Survival};
use super::operators::Variation;
use super::pareto::{crowding_distance, sort_fronts};
use super::{Control, Evaluation, Individual, Problem, RunResult, Stopped};

/// Budget and operator parameters of a GA; the operators default to pymoo's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaParams {
    /// Population size.
    pub population: usize,
    /// Number of generations after the initial population.
    pub generations: usize,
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

impl GaParams {
    /// A GA with this budget and the default operators.
    pub fn new(population: usize, generations: usize) -> Self {
        GaParams {
            population,
            generations,
            crossover_eta: defaults::crossover_eta(),
            crossover_prob: defaults::crossover_prob(),
            mutation_eta: defaults::mutation_eta(),
            mutation_prob: None,
        }
    }

    /// The operator parameters.
    pub fn variation(&self) -> Variation {
        Variation {
            crossover_eta: self.crossover_eta,
            crossover_prob: self.crossover_prob,
            mutation_eta: self.mutation_eta,
            mutation_prob: self.mutation_prob,
        }
    }

    /// Checks the budget and operator values, naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        if self.population < 4 {
            return Err(format!(
                "population: expected at least 4, got {}",
                self.population
            ));
        }
        for (name, v) in [
            ("crossover_eta", self.crossover_eta),
            ("mutation_eta", self.mutation_eta),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name}: expected a non-negative number, got {v}"));
            }
        }
        for (name, v) in [
            ("crossover_prob", Some(self.crossover_prob)),
            ("mutation_prob", self.mutation_prob),
        ] {
            if let Some(v) = v {
                if !(0.0..=1.0).contains(&v) {
                    return Err(format!(
                        "{name}: expected a probability from 0 to 1, got {v}"
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Keeps the best `size` of `pool` by front rank, then crowding distance; returns
/// the survivors with their ranks and crowding distances.
fn survive(pool: Vec<Individual>, size: usize) -> (Vec<Individual>, Vec<usize>, Vec<f64>) {
    let evals: Vec<&Evaluation> = pool.iter().map(|i| &i.eval).collect();
    let fronts = sort_fronts(&evals);
    let mut chosen: Vec<(usize, usize, f64)> = Vec::with_capacity(size);
    for (rank, front) in fronts.iter().enumerate() {
        if chosen.len() >= size {
            break;
        }
        let objs: Vec<&[f64]> = front
            .iter()
            .map(|&i| pool[i].eval.objectives.as_slice())
            .collect();
        let crowd = crowding_distance(&objs);
        let mut members: Vec<(usize, f64)> = front.iter().copied().zip(crowd).collect();
        if chosen.len() + members.len() > size {
            members.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            members.truncate(size - chosen.len());
        }
        chosen.extend(members.into_iter().map(|(i, c)| (i, rank, c)));
    }
    let mut slots: Vec<Option<Individual>> = pool.into_iter().map(Some).collect();
    let mut pop = Vec::with_capacity(size);
    let mut ranks = Vec::with_capacity(size);
    let mut crowd = Vec::with_capacity(size);
    for (i, r, c) in chosen {
        pop.push(slots[i].take().expect("each index chosen once"));
        ranks.push(r);
        crowd.push(c);
    }
    (pop, ranks, crowd)
}

/// NSGA-II's survival: rank, then crowding; its tournament reads both.
#[derive(Default)]
struct RankAndCrowding {
    ranks: Vec<usize>,
    crowd: Vec<f64>,
}

impl Survival for RankAndCrowding {
    fn survive(&mut self, _rng: &mut Pcg64, pool: Vec<Individual>, size: usize) -> Vec<Individual> {
        let (pop, ranks, crowd) = survive(pool, size);
        (self.ranks, self.crowd) = (ranks, crowd);
        pop
    }

    fn better(&self, a: usize, b: usize) -> bool {
        let (r, c) = (&self.ranks, &self.crowd);
        r[a] < r[b] || (r[a] == r[b] && c[a] > c[b])
    }
}

/// Runs NSGA-II on `problem` from `seed`; a pure function of its arguments.
pub fn run(
    problem: &dyn Problem,
    params: &GaParams,
    seed: u64,
    control: &Control,
) -> Result<RunResult, Stopped> {
    evolve(
        problem,
        params.population,
        params.generations,
        &params.variation(),
        seed,
        control,
        &mut RankAndCrowding::default(),
    )
}
