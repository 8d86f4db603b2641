//! The reference fronts of the variants with `reference:`: for each of their
//! road sets, the grid over the bounds refined ([`crate::optim::reference`]),
//! then joined with every run's final front on that road set, so that no run
//! can beat it; and each run's distance to it per generation.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use super::plan::{Job, Plan};
use crate::optim::hypervolume::hypervolume;
use crate::optim::pareto::igd_plus;
use crate::optim::reference::{grid_front, join, Source};
use crate::optim::{Individual, RunResult};
use crate::results::reference::{ReferenceSearch, ReferenceSource};
use crate::spec::Experiment;

/// The reference front of one road set of one variant.
pub(super) struct Reference {
    /// The variant's index.
    pub variant: usize,
    /// The road set's index within the variant.
    pub road: usize,
    /// Its points and where each came from.
    pub points: Vec<(ReferenceSource, Individual)>,
    /// Their objectives in the problem's normalised space.
    pub normalised: Vec<Vec<f64>>,
    /// What the search cost and found.
    pub search: ReferenceSearch,
}

/// Every reference front the experiment asks for, from the finished runs.
pub(super) fn references(
    exp: &Experiment,
    plan: &Plan,
    outputs: &[(RunResult, f64)],
    hidden: bool,
) -> Vec<Reference> {
    let mut out = Vec::new();
    for (vi, v) in exp.variants.iter().enumerate() {
        let Some(spec) = v.reference else {
            continue;
        };
        let names = plan.problems[vi].road_names();
        for (ri, road) in names.iter().enumerate() {
            let problem = plan.problems[vi].get(ri);
            let bar = ProgressBar::with_draw_target(
                None,
                if hidden {
                    ProgressDrawTarget::hidden()
                } else {
                    ProgressDrawTarget::stderr()
                },
            );
            bar.set_style(
                ProgressStyle::with_template(
                    "{prefix:>8} [{elapsed_precise}] {spinner} reference front {msg}: {pos} evaluations ({per_sec})",
                )
                .expect("valid template"),
            );
            bar.set_prefix(exp.name.clone());
            bar.set_message(format!("{} {road}, grid {}", v.name, spec.grid));
            let grid = grid_front(problem, spec.grid, &|n| bar.set_position(n));
            bar.finish_and_clear();
            let runs: Vec<(&Job, &RunResult)> = plan
                .jobs
                .iter()
                .zip(outputs.iter().map(|o| &o.0))
                .filter(|(j, _)| j.variant == vi && j.road == ri)
                .collect();
            let fronts: Vec<(usize, &[Individual])> = runs
                .iter()
                .map(|(j, r)| (j.algorithm, r.front.as_slice()))
                .collect();
            let points: Vec<(ReferenceSource, Individual)> = join(&grid.points, &fronts)
                .into_iter()
                .map(|(s, i)| {
                    let source = match s {
                        Source::Grid => ReferenceSource::Grid,
                        Source::Joined(a) => ReferenceSource::Algorithm(v.algorithms[a].kind()),
                    };
                    (source, i)
                })
                .collect();
            // No feasible design anywhere: no front to measure against (the
            // runs' distances stay NaN, and the report says nothing of it).
            if points.is_empty() {
                continue;
            }
            let normalised: Vec<Vec<f64>> = points
                .iter()
                .map(|(_, i)| problem.normalise(&i.eval.objectives))
                .collect();
            let hv = hypervolume(&normalised, &problem.reference_point());
            out.push(Reference {
                variant: vi,
                road: ri,
                points,
                normalised,
                search: ReferenceSearch {
                    grid: spec.grid,
                    evaluations: grid.grid_evaluations + grid.refine_evaluations,
                    grid_evaluations: grid.grid_evaluations,
                    rounds: grid.rounds,
                    grid_hypervolume: grid.grid_hypervolume,
                    refined_hypervolume: grid.hypervolume,
                    hypervolume: hv,
                    last_growth: grid.last_growth,
                    stopped: grid.stopped,
                },
            });
        }
    }
    out
}

/// Each run's distance to its reference front after every generation:
/// `(hv_fraction, igd_plus)` per generation, NaN where the run's road set has
/// no reference; runs in plan order.
pub(super) fn distances(
    plan: &Plan,
    outputs: &[(RunResult, f64)],
    refs: &[Reference],
) -> Vec<Vec<(f64, f64)>> {
    plan.jobs
        .par_iter()
        .zip(outputs.par_iter())
        .map(|(j, (r, _))| {
            let reference = refs
                .iter()
                .find(|x| x.variant == j.variant && x.road == j.road);
            r.history
                .iter()
                .map(|g| match reference {
                    Some(x) => (
                        g.hypervolume / x.search.hypervolume,
                        igd_plus(&g.front, &x.normalised),
                    ),
                    None => (f64::NAN, f64::NAN),
                })
                .collect()
        })
        .collect()
}
