//! Sharded studies: run only one shard's runs, each written as it finishes
//! (and skipped when started again), and merge every shard's runs into the
//! results folder a plain run writes.

use std::time::Instant;

use super::execute::execute;
use super::plan::Plan;
use super::write::{write_results, Stamp};
use super::{Outcome, RunOptions};
use crate::error::{Error, Result};
use crate::optim::{Individual, Problem, RunResult};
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
    /// The wall time estimated before it started, in s.
    pub estimated: f64,
}

/// Runs the spec's runs that belong to `shard`, writing each to
/// `results/<name>/shards/` as it finishes; runs already there (made from the
/// same spec and binary) are not run again.
pub fn run_shard(exp: &Experiment, opts: &RunOptions, shard: Shard) -> Result<ShardOutcome> {
    let clock = Instant::now();
    let made = Stamp::now(exp, opts.history)?;
    let (jobs, roads) = (Plan::jobs(exp)?, super::plan::RoadCache::default());
    let dir = shards::dir(&opts.results_root.join(&exp.name));
    let made_by = shards::Provenance {
        spec_hash: made.hash.clone(),
        binary_sha256: made.binary.clone(),
    };
    let mine: Vec<usize> = (0..jobs.len())
        .filter(|&k| shards::shard_of(&jobs[k].key, shard.count) == shard.index)
        .collect();
    let mut todo = Vec::new();
    for &k in &mine {
        match shards::read(&dir, &jobs[k].key) {
            Ok(Some(f)) if f.made_by == made_by => {}
            _ => todo.push(k),
        }
    }
    let estimated = super::work::estimate(exp, &jobs, &todo, &roads, super::work::Stage::Shard)?
        .checked(exp, opts)?;
    let plan = Plan::of(exp, jobs, roads)?;
    execute(exp, &plan, &todo, opts, &|job, r, seconds| {
        shards::write(&dir, &job.key, &made_by, r, seconds)
    })?;
    Ok(ShardOutcome {
        runs: mine.len(),
        already: mine.len() - todo.len(),
        seconds: clock.elapsed().as_secs_f64(),
        estimated,
    })
}

/// Combines the shards' finished runs into `results/<name>/`, the same data a
/// plain `run` writes; every run must be there, made from this spec and binary.
pub fn merge(exp: &Experiment, opts: &RunOptions, finish: super::Finish) -> Result<Outcome> {
    let made = Stamp::now(exp, opts.history)?;
    let (jobs, roads) = (Plan::jobs(exp)?, super::plan::RoadCache::default());
    let all: Vec<usize> = (0..jobs.len()).collect();
    let estimated = super::work::estimate(exp, &jobs, &all, &roads, super::work::Stage::Merge)?
        .checked(exp, opts)?;
    let plan = Plan::of(exp, jobs, roads)?;
    let dir = shards::dir(&opts.results_root.join(&exp.name));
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
                    crate::error::short_hash(&f.made_by.spec_hash),
                    crate::error::short_hash(&made.hash)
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
        let problem = plan.problem_of(job);
        check_run(problem, plan.budget(exp, job), &f.result).map_err(|m| {
            Error::input(
                &path,
                None,
                format!("{}: {m}; run its shard again", shards::describe(&job.key)),
            )
        })?;
        outputs.push((f.result, f.wall_time_s));
    }
    let seconds = write_results(exp, &plan, &outputs, opts, made, finish)?;
    Ok(Outcome::Ran {
        runs: plan.jobs.len(),
        seconds,
        estimated,
        repaired: Vec::new(),
    })
}

/// Checks a run read from a shard against the problem it claims to have run
/// on: every design has the problem's number of variables, finite and within
/// the bounds, and objectives of the right length; the front and the
/// selectable designs are feasible; the history counts generations and
/// evaluations as a run does, within its budget; and a sample of the front's
/// designs, evaluated again, gives the objectives written.
fn check_run(problem: &dyn Problem, budget: u64, r: &RunResult) -> std::result::Result<(), String> {
    let (lo, hi) = (problem.lower(), problem.upper());
    let n_obj = problem.n_obj();
    let design = |what: &str, k: usize, i: &Individual| -> std::result::Result<(), String> {
        if i.x.len() != lo.len() {
            return Err(format!(
                "{what} {k} has {} design variables, expected {}",
                i.x.len(),
                lo.len()
            ));
        }
        if let Some(j) = (0..lo.len()).find(|&j| !(i.x[j] >= lo[j] && i.x[j] <= hi[j])) {
            return Err(format!(
                "{what} {k}'s variable {} is {}, outside the bounds [{}, {}]",
                j + 1,
                i.x[j],
                lo[j],
                hi[j]
            ));
        }
        if i.eval.objectives.len() != n_obj {
            return Err(format!(
                "{what} {k} has {} objectives, expected {n_obj}",
                i.eval.objectives.len()
            ));
        }
        if i.eval.violations.iter().any(|v| v.is_nan() || *v < 0.0) {
            return Err(format!(
                "{what} {k} has a violation that is not a number ≥ 0"
            ));
        }
        Ok(())
    };
    for (what, set) in [
        ("front point", &r.front),
        ("selectable design", &r.selectable),
    ] {
        for (k, i) in set.iter().enumerate() {
            design(what, k, i)?;
            if !i.eval.feasible() {
                return Err(format!("{what} {k} is not feasible"));
            }
        }
    }
    for (k, (_, i)) in r.all.iter().enumerate() {
        design("evaluated design", k, i)?;
    }
    if r.history.is_empty() {
        return Err("no generation recorded".into());
    }
    for (k, g) in r.history.iter().enumerate() {
        let previous = k.checked_sub(1).map(|p| &r.history[p]);
        if g.generation != k
            || g.evaluations > budget
            || previous.is_some_and(|p| g.evaluations <= p.evaluations)
            || g.best.len() != n_obj
            || !(0.0..=1.0).contains(&g.feasible_fraction)
        {
            return Err(format!("generation {k} is not as a run records it"));
        }
    }
    for (k, g) in r.history.iter().enumerate() {
        if !(g.hypervolume.is_finite() && g.hypervolume >= 0.0) {
            return Err(format!(
                "generation {k}'s hypervolume is not a finite number ≥ 0"
            ));
        }
    }
    // Every front point and every selectable design evaluated again: the
    // same bits, objectives and violations alike.
    for (what, set) in [
        ("front point", &r.front),
        ("selectable design", &r.selectable),
    ] {
        let xs: Vec<Vec<f64>> = set.iter().map(|i| i.x.clone()).collect();
        for (k, (i, e)) in set.iter().zip(problem.evaluate(&xs)).enumerate() {
            let same = |a: &[f64], b: &[f64]| {
                a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
            };
            if !same(&i.eval.objectives, &e.objectives) || !same(&i.eval.violations, &e.violations)
            {
                return Err(format!(
                    "{what} {k}'s objectives are not what its design evaluates to"
                ));
            }
        }
    }
    // The history ends at the final front's hypervolume.
    let points: Vec<Vec<f64>> = r
        .front
        .iter()
        .filter(|i| i.eval.feasible())
        .map(|i| problem.normalise(&i.eval.objectives))
        .collect();
    let hv = crate::optim::hypervolume::hypervolume(&points, &problem.reference_point());
    let last = r.history[r.history.len() - 1].hypervolume;
    if (hv - last).abs() > 1e-12 * hv.abs().max(1.0) {
        return Err(format!(
            "its last generation's hypervolume ({last}) is not its front's ({hv})"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::nsga2::{self, GaParams};
    use crate::optim::Control;
    use crate::problems::benchmark::BenchmarkKind;
    use crate::problems::Benchmark;

    #[test]
    fn a_run_that_is_not_what_its_problem_gives_is_refused_with_the_reason() {
        let p = Benchmark::standard(BenchmarkKind::Zdt1);
        let stop = std::sync::atomic::AtomicBool::new(false);
        let params = GaParams::new(20, 5);
        let good = nsga2::run(&p, &params, 3, &mut Control::new(&stop)).unwrap();
        let budget = 20 * 6;
        assert_eq!(check_run(&p, budget, &good), Ok(()));
        let bad = |f: &dyn Fn(&mut RunResult)| {
            let mut r = good.clone();
            f(&mut r);
            check_run(&p, budget, &r).unwrap_err()
        };
        assert!(bad(&|r| r.front[0].x.truncate(1)).contains("1 design variables, expected 30"));
        assert!(bad(&|r| r.front[0].x[2] = 1.5).contains("outside the bounds"));
        assert!(bad(&|r| r.front[0].x[2] = f64::NAN).contains("outside the bounds"));
        assert!(bad(&|r| r.front[0].eval.objectives.push(0.0)).contains("3 objectives"));
        assert!(bad(&|r| r.front[0].eval.violations = vec![1.0]).contains("not feasible"));
        let last = good.front.len() - 1;
        assert!(bad(&|r| r.front[last].eval.objectives[0] += 1e-12)
            .contains("not what its design evaluates to"));
        assert!(bad(&|r| r.history[2].evaluations = 1_000_000).contains("generation 2"));
        assert!(bad(&|r| r.history.clear()).contains("no generation"));
        // Any point of the front, not only a sample; a selectable design too.
        let mid = good.front.len() / 3;
        assert!(bad(&|r| r.front[mid].eval.objectives[1] += 1e-12).contains("front point"));
        assert!(
            bad(&|r| r.selectable[0].eval.objectives[0] -= 1e-9).contains("selectable design 0")
        );
        // A history that does not end at its front's hypervolume, or holds
        // no number.
        let end = good.history.len() - 1;
        assert!(bad(&|r| r.history[end].hypervolume += 0.01).contains("front's"));
        assert!(bad(&|r| r.history[1].hypervolume = f64::NAN).contains("generation 1"));
    }
}
