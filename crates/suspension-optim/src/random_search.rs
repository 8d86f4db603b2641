//! The control every algorithm is measured against: `evaluations` designs
//! drawn uniformly over the bounds from the run's seed, in batches; its front
//! is the feasible non-dominated set of everything it drew. Each batch is one
//! "generation" of its history, so its hypervolume against evaluations is a
//! budget curve like a GA's.

use rand::SeedableRng;
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use super::ga::evaluate;
use super::observe::{Flow, Generation};
use super::operators::random_point;
use super::{population_stats, report_front, Control, Problem, RunResult, Stopped};

/// Designs drawn a batch when a spec does not say.
pub const DEFAULT_BATCH: usize = 100;

/// A random search's parameters (`random_search: {evaluations: 30150}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomSearchParams {
    /// Designs drawn in all: its budget.
    pub evaluations: usize,
    /// Designs drawn and evaluated together, one entry of the history each
    /// (default [`DEFAULT_BATCH`], at most the evaluations).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub batch: Option<usize>,
}

impl RandomSearchParams {
    /// The batch size in use.
    pub fn batch(&self) -> usize {
        self.batch
            .unwrap_or(DEFAULT_BATCH)
            .min(self.evaluations)
            .max(1)
    }

    /// Batches after the first: what a GA calls its generations.
    pub fn generations(&self) -> usize {
        self.evaluations.div_ceil(self.batch()).saturating_sub(1)
    }

    /// Checks the values, naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        if self.evaluations == 0 {
            return Err("evaluations: expected at least 1 design".into());
        }
        if self.batch == Some(0) {
            return Err("batch: expected at least 1 design a batch".into());
        }
        Ok(())
    }
}

/// Runs the random search on `problem` from `seed`: a pure function of its
/// arguments (and of its observers' answers: one may end it after a batch).
pub fn run(
    problem: &dyn Problem,
    params: &RandomSearchParams,
    seed: u64,
    control: &mut Control,
) -> Result<RunResult, Stopped> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let (lo, hi) = (problem.lower(), problem.upper());
    let batch = params.batch();
    let mut archive = Vec::new();
    let mut history = Vec::new();
    let (mut drawn, mut feasible) = (0usize, 0usize);
    for generation in 0..=params.generations() {
        if generation > 0 {
            control.stopped()?;
        }
        let n = batch.min(params.evaluations - drawn);
        let xs = (0..n).map(|_| random_point(&mut rng, &lo, &hi)).collect();
        let evaluated = evaluate(problem, xs);
        drawn += n;
        feasible += evaluated.iter().filter(|i| i.eval.feasible()).count();
        archive.extend(evaluated.iter().cloned());
        archive = report_front(&archive);
        let mut stats = population_stats(problem, &archive, generation, drawn as u64);
        // Its "population" is its archive; the share that is feasible is
        // that of everything it drew.
        stats.feasible_fraction = feasible as f64 / drawn as f64;
        history.push(stats);
        let flow = control.observe(&Generation {
            problem,
            stats: &history[generation],
            evaluated: &evaluated,
            population: &archive,
            growth: None,
        });
        if flow == Flow::Finish {
            break;
        }
    }
    Ok(RunResult {
        front: archive.clone(),
        selectable: archive.clone(),
        population: archive,
        history,
        all: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::AtomicBool;

    use super::*;
    use crate::observe::Archive;
    use crate::{pareto, Evaluation};

    /// Two objectives on [0, 1]²: f = (x, 1 − x + y), feasible where y ≤ 0.5.
    struct Plane;

    impl Problem for Plane {
        fn n_var(&self) -> usize {
            2
        }
        fn n_obj(&self) -> usize {
            2
        }
        fn lower(&self) -> Vec<f64> {
            vec![0.0; 2]
        }
        fn upper(&self) -> Vec<f64> {
            vec![1.0; 2]
        }
        fn evaluate(&self, xs: &[Vec<f64>]) -> Vec<Evaluation> {
            xs.iter()
                .map(|x| Evaluation {
                    objectives: vec![x[0], 1.0 - x[0] + x[1]],
                    violations: vec![(x[1] - 0.5).max(0.0)],
                })
                .collect()
        }
    }

    #[test]
    fn its_front_is_the_feasible_non_dominated_set_of_everything_it_drew() {
        let stop = AtomicBool::new(false);
        let params = RandomSearchParams {
            evaluations: 250,
            batch: Some(60),
        };
        assert_eq!(params.generations(), 4);
        let mut all = Archive::default();
        let r = run(&Plane, &params, 7, &mut Control::new(&stop).with(&mut all)).unwrap();
        // Batches of 60, the last one short; evaluations as drawn.
        let evals: Vec<u64> = r.history.iter().map(|h| h.evaluations).collect();
        assert_eq!(evals, vec![60, 120, 180, 240, 250]);
        assert_eq!(all.0.len(), 250);
        // Every design drawn lies within the bounds; the front is exactly the
        // feasible designs no other feasible design dominates.
        assert!(all
            .0
            .iter()
            .all(|(_, i)| i.x.iter().all(|v| (0.0..1.0).contains(v))));
        let feasible: Vec<Vec<f64>> = all
            .0
            .iter()
            .filter(|(_, i)| i.eval.feasible())
            .map(|(_, i)| i.eval.objectives.clone())
            .collect();
        let mut expected: Vec<Vec<f64>> = pareto::non_dominated(&feasible)
            .into_iter()
            .map(|k| feasible[k].clone())
            .collect();
        let mut got: Vec<Vec<f64>> = r.front.iter().map(|i| i.eval.objectives.clone()).collect();
        expected.sort_by(|a, b| a.partial_cmp(b).unwrap());
        got.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(got, expected);
        // Its hypervolume never falls (an archive only gains), and the
        // feasible share is that of all draws: about half here.
        assert!(r
            .history
            .windows(2)
            .all(|w| w[1].hypervolume >= w[0].hypervolume));
        let share = r.history.last().unwrap().feasible_fraction;
        assert!((share - feasible.len() as f64 / 250.0).abs() < 1e-15);
        assert!((0.35..0.65).contains(&share), "{share}");
        // The same seed, the same run; another seed, other designs.
        let again = run(&Plane, &params, 7, &mut Control::new(&stop)).unwrap();
        assert_eq!(again.front, r.front);
        let other = run(&Plane, &params, 8, &mut Control::new(&stop)).unwrap();
        assert_ne!(other.front, r.front);
    }

    #[test]
    fn bad_parameters_are_named() {
        let p = |evaluations, batch| RandomSearchParams { evaluations, batch }.validate();
        assert!(p(100, None).is_ok());
        assert!(p(0, None).unwrap_err().contains("evaluations"));
        assert!(p(100, Some(0)).unwrap_err().contains("batch"));
        // A batch larger than the budget draws the budget at once.
        let one = RandomSearchParams {
            evaluations: 30,
            batch: None,
        };
        assert_eq!((one.batch(), one.generations()), (30, 0));
    }
}
