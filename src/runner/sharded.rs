//! Sharded studies: run only one shard's runs, each written as it finishes
//! (and skipped when started again), and merge every shard's runs into the
//! results folder a plain run writes.

use std::time::Instant;

use super::execute::execute;
use super::plan::Plan;
use super::write::{write_results, Made};
use super::{Outcome, RunOptions};
use crate::error::{Error, Result};
use crate::results::shards;
use crate::spec::Experiment;

/// One shard of a study: which it is and of how many.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Its index, from 0.
    pub index: usize,
    /// How many shards the study is split into.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Shard, String> {
        let bad = || format!("--shard: expected I/N with whole numbers 0 ≤ I < N, got `{s}`");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// What a shard did: the runs it ran now and the ones it found finished.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardOutcome {
    /// Runs of this shard.
    pub runs: usize,
    /// Of those, found finished by an earlier start (same spec and binary).
    pub already: usize,
    /// Wall time in s.
    pub seconds: f64,
}

/// Runs the spec's runs that belong to `shard`, writing each to
/// `results/<name>/shards/` as it finishes; runs already there (made from the
/// same spec and binary) are not run again.
pub fn run_shard(exp: &Experiment, opts: &RunOptions, shard: Shard) -> Result<ShardOutcome> {
    let clock = Instant::now();
    let made = Made::now(exp, opts.history)?;
    let plan = Plan::of(exp)?;
    let dir = shards::dir(&opts.results_root.join(&exp.spec.name));
    let made_by = shards::Provenance {
        spec_hash: made.hash.clone(),
        binary_sha256: made.binary.clone(),
    };
    let mine: Vec<usize> = (0..plan.jobs.len())
        .filter(|&k| shards::shard_of(&plan.jobs[k].key, shard.count) == shard.index)
        .collect();
    let mut todo = Vec::new();
    for &k in &mine {
        match shards::read(&dir, &plan.jobs[k].key) {
            Ok(Some(f)) if f.made_by == made_by => {}
            _ => todo.push(k),
        }
    }
    execute(exp, &plan, &todo, opts, &|job, r, seconds| {
        shards::write(&dir, &job.key, &made_by, r, seconds)
    })?;
    Ok(ShardOutcome {
        runs: mine.len(),
        already: mine.len() - todo.len(),
        seconds: clock.elapsed().as_secs_f64(),
    })
}

/// Combines the shards' finished runs into `results/<name>/`, the same data a
/// plain `run` writes; every run must be there, made from this spec and binary.
pub fn merge(exp: &Experiment, opts: &RunOptions, finish: super::Finish) -> Result<Outcome> {
    let made = Made::now(exp, opts.history)?;
    let plan = Plan::of(exp)?;
    let dir = shards::dir(&opts.results_root.join(&exp.spec.name));
    let mut outputs = Vec::with_capacity(plan.jobs.len());
    for job in &plan.jobs {
        let path = dir.join(shards::file_name(&job.key));
        let f = shards::read(&dir, &job.key)?.ok_or_else(|| {
            Error::input(
                &path,
                None,
                format!(
                    "missing: {} has not finished; run its shard again (`run {} --shard I/N`)",
                    shards::describe(&job.key),
                    exp.path.display()
                ),
            )
        })?;
        if f.made_by.spec_hash != made.hash {
            return Err(Error::input(
                &path,
                None,
                format!(
                    "{} was made from another spec (hash {}, this spec's {}); run its shard again",
                    shards::describe(&job.key),
                    &f.made_by.spec_hash[..12.min(f.made_by.spec_hash.len())],
                    &made.hash[..12]
                ),
            ));
        }
        if f.made_by.binary_sha256 != made.binary {
            return Err(Error::input(
                &path,
                None,
                format!(
                    "{} was made by another binary; run its shard again with this one",
                    shards::describe(&job.key)
                ),
            ));
        }
        outputs.push((f.result, f.wall_time_s));
    }
    let seconds = write_results(exp, &plan, &outputs, opts, made, finish)?;
    Ok(Outcome::Ran {
        runs: plan.jobs.len(),
        seconds,
        repaired: Vec::new(),
    })
}
