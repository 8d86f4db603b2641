//! After the runs: the post stages ([`post`]) compute every results file's
//! rows from the finished runs, then the folder is written with its timings
//! and manifest, staged beside the old one and swapped in whole.

use std::path::Path;
use std::time::Instant;

use super::plan::Plan;
use super::{provenance, rows, RunOptions};
use crate::error::{Error, Result};
use crate::optim::RunResult;
use crate::results::manifest::{self, MANIFEST, TIMINGS};
use crate::results::{
    self, shards, ComparisonRow, DesignRow, FrontRow, GeneralisationRow, GenerationRow, Manifest,
    PopulationRow, ReferenceRow, ResponseRow, RunTiming, ScenarioRow, SelectedRow, SpeedClassRow,
    Staging, TraceRecord,
};
use crate::spec::Experiment;

/// What every results folder records about how it was made.
pub(super) struct Stamp {
    /// The spec's hash.
    pub hash: String,
    /// The binary's hash.
    pub binary: String,
    started: String,
    clock: Instant,
}

impl Stamp {
    /// Now, for this experiment and binary.
    pub fn now(exp: &Experiment, history: bool) -> Result<Stamp> {
        Ok(Stamp {
            hash: exp.hash(history)?,
            binary: provenance::binary_sha256(),
            started: humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string(),
            clock: Instant::now(),
        })
    }
}

/// Every row the post stages computed from the finished runs, one field per
/// results file (empty, or `None`, where the spec writes no such file).
struct Tables {
    fronts: Vec<FrontRow>,
    generations: Vec<GenerationRow>,
    selected: Vec<SelectedRow>,
    comparisons: Vec<ComparisonRow>,
    /// Car studies: the time histories and the evaluated designs.
    car: Option<(Vec<TraceRecord>, Vec<DesignRow>)>,
    /// A car main variant: the frequency responses and the speed × class map.
    model: Option<(Vec<ResponseRow>, Vec<SpeedClassRow>)>,
    generalisation: Vec<GeneralisationRow>,
    verdict_set: Vec<crate::results::VerdictSetRow>,
    knees: Vec<crate::results::KneeRow>,
    tolerance: Vec<crate::results::ToleranceRow>,
    linearised: Vec<crate::results::LinearisedRow>,
    scenarios: Vec<ScenarioRow>,
    reference: Vec<ReferenceRow>,
    population: Option<Vec<PopulationRow>>,
}

/// The post stages, in order, over the finished runs: the reference fronts
/// and every run's distance to them, the selection of each run's design, the
/// validation on fresh realisations, the algorithm comparisons, the designs
/// simulated again with every output (time histories, scenarios), and what
/// the linear model says of them without a road sample (frequency
/// responses, speed × class). Nothing is written here.
fn post(
    exp: &Experiment,
    plan: &Plan,
    outputs: &[(RunResult, f64)],
    opts: &RunOptions,
) -> Result<Tables> {
    let refs = super::reference::references(exp, plan, outputs, super::execute::hidden(opts.quiet));
    let distances = super::reference::distances(plan, outputs, &refs);
    let rows = rows::Rows {
        exp,
        plan,
        outputs,
        distances: &distances,
    };
    let generations = rows.generations();
    let selected = rows.selected()?;
    let objectives: Vec<(String, Vec<crate::model::Metric>)> = exp
        .variants
        .iter()
        .map(|v| (v.name.clone(), v.objectives.clone()))
        .collect();
    let generalisation = if exp.variants.iter().any(|v| v.validation.is_some()) {
        rows.generalisation()?
    } else {
        Vec::new()
    };
    let comparisons =
        rows::comparisons::compare(&generations, &selected, &generalisation, &objectives);
    let car = exp
        .variants
        .iter()
        .any(|v| v.car().is_some())
        .then(|| (rows.timeseries(), rows.designs()));
    let model = match (&car, exp.main().car()) {
        (Some(_), Some(_)) => Some((rows.responses()?, rows.speed_class()?)),
        _ => None,
    };
    Ok(Tables {
        fronts: rows.fronts(),
        generations,
        selected,
        comparisons,
        car,
        model,
        generalisation,
        verdict_set: rows.verdict_set()?,
        knees: rows.knee_rows()?,
        tolerance: rows.tolerance()?,
        linearised: rows.linearised(),
        scenarios: rows.scenarios(),
        // No row where no grid point nor run was feasible: the file is left out.
        reference: rows.reference(&refs),
        population: opts.history.then(|| rows.population()),
    })
}

impl Tables {
    /// Writes every file the tables hold into `dir`, in the manifest's order;
    /// returns their names.
    fn write(&self, dir: &Path) -> Result<Vec<String>> {
        let mut files = vec![
            results::write(dir, &self.fronts)?,
            results::write(dir, &self.generations)?,
            results::write(dir, &self.selected)?,
        ];
        if !self.comparisons.is_empty() {
            files.push(results::write(dir, &self.comparisons)?);
        }
        if let Some((timeseries, designs)) = &self.car {
            files.push(results::write(dir, timeseries)?);
            files.push(results::write(dir, designs)?);
        }
        if let Some((responses, speed_class)) = &self.model {
            files.push(results::write(dir, responses)?);
            files.push(results::write(dir, speed_class)?);
        }
        if !self.generalisation.is_empty() {
            files.push(results::write(dir, &self.generalisation)?);
        }
        if !self.verdict_set.is_empty() {
            files.push(results::write(dir, &self.verdict_set)?);
        }
        if !self.knees.is_empty() {
            files.push(results::write(dir, &self.knees)?);
        }
        if !self.tolerance.is_empty() {
            files.push(results::write(dir, &self.tolerance)?);
        }
        if !self.scenarios.is_empty() {
            files.push(results::write(dir, &self.scenarios)?);
        }
        if !self.linearised.is_empty() {
            files.push(results::write(dir, &self.linearised)?);
        }
        if !self.reference.is_empty() {
            files.push(results::write(dir, &self.reference)?);
        }
        if let Some(population) = &self.population {
            files.push(results::write(dir, population)?);
        }
        Ok(files)
    }
}

/// Writes `results/<name>/` from every run of the plan: the post stages'
/// tables, the timings and the manifest, staged beside the folder and
/// swapped in whole (a shards folder already there is kept).
pub(super) fn write_results(
    exp: &Experiment,
    plan: &Plan,
    outputs: &[(RunResult, f64)],
    opts: &RunOptions,
    made: Stamp,
    finish: super::Finish,
) -> Result<f64> {
    let tables = post(exp, plan, outputs, opts)?;
    let target = opts.results_root.join(&exp.name);
    let staging = Staging::new(&target)?;
    let dir = &staging.dir;
    let mut files = tables.write(dir)?;
    let runs: Vec<RunTiming> = plan
        .jobs
        .iter()
        .zip(outputs)
        .map(|(j, (_, t))| RunTiming {
            variant: j.key.group.variant.clone(),
            algorithm: j.key.group.algorithm,
            road: j.key.group.road.clone(),
            seed: j.key.seed,
            wall_time_s: *t,
        })
        .collect();
    let timings = serde_json::to_string_pretty(&runs).expect("serialisable");
    std::fs::write(dir.join(TIMINGS), timings).map_err(|e| Error::io(dir.join(TIMINGS), e))?;
    files.push(TIMINGS.into());
    // Finished runs of a sharded study stay with the results (links, not copies).
    let old_shards = shards::dir(&target);
    if old_shards.is_dir() {
        let new_shards = shards::dir(dir);
        std::fs::create_dir_all(&new_shards).map_err(|e| Error::io(&new_shards, e))?;
        for e in std::fs::read_dir(&old_shards).map_err(|e| Error::io(&old_shards, e))? {
            let e = e.map_err(|e| Error::io(&old_shards, e))?;
            // Only the runs' files: a folder or anything else someone put
            // there is not a finished run and is not carried over.
            if !e.file_type().is_ok_and(|t| t.is_file()) {
                continue;
            }
            let to = new_shards.join(e.file_name());
            std::fs::hard_link(e.path(), &to)
                .or_else(|_| std::fs::copy(e.path(), &to).map(|_| ()))
                .map_err(|err| Error::io(&to, err))?;
        }
    }
    let mut sha256 = std::collections::BTreeMap::new();
    for f in &files {
        sha256.insert(f.clone(), manifest::sha256_of(&dir.join(f))?);
    }
    let seconds = made.clock.elapsed().as_secs_f64();
    // What the runs spent: a run a `termination:` rule stopped made fewer
    // evaluations than its budget.
    let total: u64 = outputs
        .iter()
        .map(|(r, _)| r.history.last().map_or(0, |h| h.evaluations))
        .sum();
    let manifest = Manifest {
        name: exp.name.clone(),
        spec_file: exp.path.display().to_string(),
        spec_hash: made.hash,
        resolved: serde_json::to_value(&exp.variants).expect("serialisable, checked by the hash"),
        crate_version: env!("CARGO_PKG_VERSION").to_string(),
        git_commit: provenance::git_commit(),
        git_dirty: provenance::git_dirty(),
        binary_sha256: made.binary,
        threads: rayon::current_num_threads(),
        cores: std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
        kernel_isa: format!("{:?}", crate::model::isa()),
        started: made.started,
        finished: humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string(),
        wall_time_s: seconds,
        runs: plan.jobs.len(),
        evaluations: total,
        files,
        sha256,
        sealed: String::new(),
    };
    let mpath = staging.dir.join(MANIFEST);
    std::fs::write(&mpath, manifest.sealed_json()).map_err(|e| Error::io(&mpath, e))?;
    finish(&staging.dir)?;
    staging.commit()?;
    Ok(seconds)
}
