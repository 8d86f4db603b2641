//! The runner: expands an experiment into its plan of runs (variant ×
//! algorithm × road set × seed, [`plan`]), executes them in parallel with
//! progress bars ([`execute`]), and writes the results folder atomically with
//! its manifest ([`write`], rows per results file in [`rows`]); sharded
//! studies and their merge are in [`sharded`].

pub mod evaluate;
mod execute;
mod plan;
pub mod provenance;
mod reference;
mod rows;
mod sharded;
pub mod slurm;
pub mod work;
mod write;

use std::path::PathBuf;

use crate::error::{Error, Result};
use crate::results::manifest::MANIFEST;
use crate::results::Manifest;
use crate::spec::Experiment;

pub use execute::{install_interrupt_handler, STOP};
pub use plan::{car_problem, RoadCache};
pub use sharded::{merge, run_shard, Shard, ShardOutcome};

use execute::execute;
use plan::Plan;
use write::{write_results, Stamp};

/// How `run` behaves.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Recompute even when the results are up to date.
    pub force: bool,
    /// Hide progress bars.
    pub quiet: bool,
    /// Also write every evaluated design to `population.parquet`.
    pub history: bool,
    /// Folder holding `results/<name>/`.
    pub results_root: PathBuf,
    /// The most estimated work, in hours of wall time, a command starts
    /// ([`work::DEFAULT_MAX_HOURS`] unless `--max-hours` says).
    pub max_hours: f64,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            force: false,
            quiet: false,
            history: false,
            results_root: PathBuf::from("results"),
            max_hours: work::DEFAULT_MAX_HOURS,
        }
    }
}

/// What `run` did.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The results were computed and written.
    Ran {
        /// Number of optimisation runs.
        runs: usize,
        /// Wall time in s.
        seconds: f64,
        /// The wall time estimated before it started, in s.
        estimated: f64,
        /// Files of the earlier results from the same spec and binary that
        /// were damaged or missing, the reason they were computed again.
        repaired: Vec<String>,
    },
    /// Matching results existed; nothing was recomputed.
    UpToDate,
}

/// What is done with a results folder once it is written and before it
/// replaces the old one (the report is rendered from it there, so that a
/// failed report leaves the old results and report in place).
pub type Finish<'a> = &'a (dyn Fn(&std::path::Path) -> Result<()> + Sync);

/// What `run` would cost on this machine, estimated as `run` does before it
/// starts (the runs, the reference grids, the validation): nothing is run.
pub fn estimate(exp: &Experiment) -> Result<work::Estimate> {
    let (jobs, roads) = (Plan::jobs(exp)?, plan::RoadCache::default());
    let all: Vec<usize> = (0..jobs.len()).collect();
    work::estimate(exp, &jobs, &all, &roads, work::Stage::Run)
}

/// Runs every variant × algorithm × road set × seed of the experiment and writes
/// `results/<name>/`, calling `finish` on the staged folder before it is
/// swapped in; returns [`Outcome::UpToDate`] without work when the results
/// there came from the same resolved spec and the same binary and every file
/// is as the manifest recorded it.
pub fn run(exp: &Experiment, opts: &RunOptions, finish: Finish) -> Result<Outcome> {
    let target = opts.results_root.join(&exp.name);
    crate::results::Staging::sweep(&target);
    if target.symlink_metadata().is_ok_and(|m| !m.is_dir()) {
        return Err(Error::input(
            &target,
            None,
            "not a results folder (a file is in its place): move it away, then run again",
        ));
    }
    let made = Stamp::now(exp, opts.history)?;
    let mut repaired = Vec::new();
    if !opts.force {
        if let Ok(m) = Manifest::read(&target.join(MANIFEST)) {
            if m.spec_hash == made.hash && m.binary_sha256 == made.binary {
                repaired = m.damaged(&target);
                if repaired.is_empty() {
                    return Ok(Outcome::UpToDate);
                }
            }
        }
    }
    let (jobs, roads) = (Plan::jobs(exp)?, plan::RoadCache::default());
    let all: Vec<usize> = (0..jobs.len()).collect();
    let estimated =
        work::estimate(exp, &jobs, &all, &roads, work::Stage::Run)?.checked(exp, opts)?;
    let plan = Plan::of(exp, jobs, roads)?;
    let outputs = execute(exp, &plan, &all, opts, &|_, _, _| Ok(()))?;
    let seconds = write_results(exp, &plan, &outputs, opts, made, finish)?;
    Ok(Outcome::Ran {
        runs: plan.jobs.len(),
        seconds,
        estimated,
        repaired,
    })
}
