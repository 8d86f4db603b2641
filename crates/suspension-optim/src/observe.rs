//! Observers of a run (argmin's model): the generational loop hands each
//! generation to the observers its caller attached and knows nothing of what
//! they keep. Progress bars, the archive of every evaluated design and each
//! generation's front are observers; so is anything that decides a run has
//! converged, since an observer may ask the loop to stop.

use crate::{pareto, GenerationStats, Individual, Problem, RunResult};

/// One generation as the loop hands it to its observers.
pub struct Generation<'a> {
    /// The problem being solved.
    pub problem: &'a dyn Problem,
    /// The statistics the run records for it (generation 0: the initial population).
    pub stats: &'a GenerationStats,
    /// The designs evaluated in it (the initial population, then the offspring).
    pub evaluated: &'a [Individual],
    /// The population that survived it.
    pub population: &'a [Individual],
    /// Where the run has a [`Termination`](crate::terminate::Termination):
    /// the hypervolume's relative growth over its window, once the window
    /// is full and a front exists (what a progress bar shows instead of an ETA).
    pub growth: Option<f64>,
}

/// What an observer tells the loop after a generation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Go on to the next generation (or end at the budget).
    Continue,
    /// End the run after this generation, as if it were the budget's last.
    Finish,
}

/// Watches a run generation by generation.
pub trait Observer {
    /// Sees one generation; [`Flow::Finish`] ends the run after it.
    fn observe(&mut self, generation: &Generation<'_>) -> Flow;
}

/// Any closure over a generation is an observer that never stops the run
/// (a progress bar, a log line).
impl<F: FnMut(&Generation<'_>)> Observer for F {
    fn observe(&mut self, generation: &Generation<'_>) -> Flow {
        self(generation);
        Flow::Continue
    }
}

/// Every design a run evaluated, with the generation that evaluated it
/// (`run --history`'s `population.parquet`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Archive(pub Vec<(usize, Individual)>);

impl Observer for Archive {
    fn observe(&mut self, g: &Generation<'_>) -> Flow {
        let n = g.stats.generation;
        self.0.extend(g.evaluated.iter().cloned().map(|i| (n, i)));
        Flow::Continue
    }
}

impl Archive {
    /// Puts what it kept into the run's record ([`RunResult::all`]).
    pub fn record(self, run: &mut RunResult) {
        run.all = self.0;
    }
}

/// Each generation's feasible non-dominated objectives in normalised space,
/// for distances to a reference front.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Fronts(pub Vec<Vec<Vec<f64>>>);

impl Observer for Fronts {
    fn observe(&mut self, g: &Generation<'_>) -> Flow {
        self.0.push(front_of(g.problem, g.population));
        Flow::Continue
    }
}

impl Fronts {
    /// Puts what it kept into the run's record, generation by generation
    /// ([`GenerationStats::front`]).
    pub fn record(self, run: &mut RunResult) {
        for (stats, front) in run.history.iter_mut().zip(self.0) {
            stats.front = front;
        }
    }
}

/// The feasible non-dominated objectives of a population in normalised space,
/// each once.
pub fn front_of(problem: &dyn Problem, pop: &[Individual]) -> Vec<Vec<f64>> {
    let pts: Vec<Vec<f64>> = pop
        .iter()
        .filter(|i| i.eval.feasible())
        .map(|i| problem.normalise(&i.eval.objectives))
        .collect();
    pareto::non_dominated_unique(&pts)
        .into_iter()
        .map(|k| pts[k].clone())
        .collect()
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::AtomicBool;

    use super::*;
    use crate::nsga2::{self, GaParams};
    use crate::{Control, Evaluation};

    /// Schaffer's problem on [0, 2]: f1 = x², f2 = (x − 2)², every x Pareto-optimal.
    struct Schaffer;

    impl Problem for Schaffer {
        fn n_var(&self) -> usize {
            1
        }
        fn n_obj(&self) -> usize {
            2
        }
        fn lower(&self) -> Vec<f64> {
            vec![0.0]
        }
        fn upper(&self) -> Vec<f64> {
            vec![2.0]
        }
        fn evaluate(&self, xs: &[Vec<f64>]) -> Vec<Evaluation> {
            xs.iter()
                .map(|x| Evaluation {
                    objectives: vec![x[0] * x[0] / 4.0, (x[0] - 2.0).powi(2) / 4.0],
                    violations: Vec::new(),
                })
                .collect()
        }
    }

    /// Finishes the run once it has seen generation `at`.
    struct FinishAt(usize);

    impl Observer for FinishAt {
        fn observe(&mut self, g: &Generation<'_>) -> Flow {
            if g.stats.generation >= self.0 {
                Flow::Finish
            } else {
                Flow::Continue
            }
        }
    }

    #[test]
    fn observers_see_every_generation_and_change_nothing_they_do_not_finish() {
        let stop = AtomicBool::new(false);
        let params = GaParams::new(12, 6);
        let plain = nsga2::run(&Schaffer, &params, 5, &mut Control::new(&stop)).unwrap();
        let (mut archive, mut fronts) = (Archive::default(), Fronts::default());
        let mut seen = Vec::new();
        let mut log = |g: &Generation<'_>| seen.push((g.stats.generation, g.evaluated.len()));
        let mut control = Control::new(&stop)
            .with(&mut log)
            .with(&mut archive)
            .with(&mut fronts);
        let mut watched = nsga2::run(&Schaffer, &params, 5, &mut control).unwrap();
        drop(control);
        // The same run, bit for bit: observers only watch.
        assert_eq!(watched.front, plain.front);
        assert_eq!(watched.history, plain.history);
        // Generation 0 evaluates the initial population, each later one its offspring.
        assert_eq!(seen, (0..=6).map(|g| (g, 12)).collect::<Vec<_>>());
        assert_eq!(archive.0.len(), 12 * 7);
        assert!(archive.0.iter().all(|(g, _)| *g <= 6));
        // Each generation's front is a non-empty set of its population's
        // objectives (every design is feasible here), none dominating another.
        assert_eq!(fronts.0.len(), 7);
        for f in &fronts.0 {
            assert!(!f.is_empty());
            for a in f {
                assert!(!f.iter().any(|b| pareto::dominates(b, a)));
            }
        }
        let kept = fronts.0.clone();
        archive.record(&mut watched);
        fronts.record(&mut watched);
        assert_eq!(watched.all.len(), 84);
        let recorded: Vec<_> = watched.history.iter().map(|h| h.front.clone()).collect();
        assert_eq!(recorded, kept);
    }

    #[test]
    fn an_observer_that_finishes_ends_the_run_after_that_generation() {
        let stop = AtomicBool::new(false);
        let params = GaParams::new(12, 20);
        let mut finish = FinishAt(4);
        let r = nsga2::run(
            &Schaffer,
            &params,
            9,
            &mut Control::new(&stop).with(&mut finish),
        )
        .unwrap();
        assert_eq!(r.history.len(), 5);
        assert_eq!(r.history.last().unwrap().evaluations, 12 * 5);
        // What it ran is the full run's first generations exactly.
        let full = nsga2::run(&Schaffer, &params, 9, &mut Control::new(&stop)).unwrap();
        assert_eq!(r.history[..], full.history[..5]);
    }

    #[test]
    fn a_termination_stops_where_the_full_runs_hypervolumes_say_and_nowhere_else() {
        use crate::terminate::{stop_generation, Termination};
        let stop = AtomicBool::new(false);
        let full_params = GaParams::new(12, 60);
        let full = nsga2::run(&Schaffer, &full_params, 3, &mut Control::new(&stop)).unwrap();
        let hv: Vec<f64> = full.history.iter().map(|h| h.hypervolume).collect();
        let mut early = 0;
        for (hv_tol, window) in [(1e-3, 5), (1e-2, 3), (0.0, 10), (1e-9, 60)] {
            let rule = Termination { hv_tol, window };
            let mut params = full_params.clone();
            params.termination = Some(rule);
            let mut growths = Vec::new();
            let mut log = |g: &Generation<'_>| growths.push(g.growth);
            let r = nsga2::run(
                &Schaffer,
                &params,
                3,
                &mut Control::new(&stop).with(&mut log),
            )
            .unwrap();
            // The rule written out over the full run's history says where.
            let at = stop_generation(rule, &hv).unwrap();
            assert_eq!(r.history.len(), at + 1, "{rule:?}");
            early += usize::from(at < 60);
            // What ran is the full run's first generations, bit for bit.
            assert_eq!(r.history[..], full.history[..=at]);
            // Observers saw the growth over the window once it was full.
            assert!(growths[..window].iter().all(|g| g.is_none()));
            for (g, growth) in growths.iter().enumerate().skip(window) {
                let want = (hv[g] - hv[g - window]) / hv[g - window];
                assert_eq!(*growth, Some(want));
            }
        }
        // The rule did stop runs early, not only at the budget.
        assert!(early >= 2, "{early}");
        // A tolerance no growth falls below ends at the budget.
        let mut params = full_params.clone();
        params.termination = Some(Termination {
            hv_tol: -1.0,
            window: 5,
        });
        let r = nsga2::run(&Schaffer, &params, 3, &mut Control::new(&stop)).unwrap();
        assert_eq!(r.history, full.history);
    }
}
