//! NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002): elitist (μ + λ) survival by
//! constraint-domination rank and crowding distance.

use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use super::ga::{evolve, Budget, Survival};
use super::params::{GaSettings, OwnKeys};
use super::pareto::{crowding_distance, sort_fronts};
use super::{Control, Evaluation, Individual, Problem, RunResult, Stopped};

/// NSGA-II's parameters: the shared budget and operators (pymoo's defaults),
/// and no keys of its own.
pub type GaParams = GaSettings<Nsga2Keys>;

/// NSGA-II has no keys beside the shared block.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Nsga2Keys {}

impl OwnKeys for Nsga2Keys {
    const KEYS: &'static [&'static str] = &[];
}

impl GaParams {
    /// Checks the budget and operator values, naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        self.validate_budget()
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

    fn eliminates_duplicates(&self) -> bool {
        true
    }
}

/// Runs NSGA-II on `problem` from `seed`; a pure function of its arguments.
pub fn run(
    problem: &dyn Problem,
    params: &GaParams,
    seed: u64,
    control: &mut Control,
) -> Result<RunResult, Stopped> {
    evolve(
        problem,
        Budget::from(params),
        &params.variation(),
        seed,
        control,
        &mut RankAndCrowding::default(),
    )
}
