//! The runner: expands an experiment into runs (variant × algorithm × road set
//! × seed), executes them in parallel with progress bars, and writes the
//! results folder atomically with its manifest.

pub mod evaluate;
pub mod provenance;
mod rows;
pub mod slurm;

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::model::stationary::Prepared;
use crate::optim::{self, Control, GenerationStats, Problem, RunResult};
use crate::problems::{Benchmark, Excitation, FullCar};
use crate::results::manifest::{MANIFEST, TIMINGS};
use crate::results::{self, shards, spec_hash, Manifest, RunGroup, RunKey, RunTiming, Staging};
use crate::road::WheelInputs;
use crate::spec::{Experiment, ProblemKind, Variant};

/// The flag Ctrl-C sets; every run checks it once per generation.
pub static STOP: AtomicBool = AtomicBool::new(false);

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
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            force: false,
            quiet: false,
            history: false,
            results_root: PathBuf::from("results"),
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
    },
    /// Matching results existed; nothing was recomputed.
    UpToDate,
}

/// One optimisation run of the plan: where its pieces are, and its identity.
#[derive(Debug, Clone)]
struct Job {
    variant: usize,
    algorithm: usize,
    road: usize,
    key: RunKey,
}

/// A variant's problems, one per road set (or one benchmark problem).
enum Problems {
    Car(Vec<FullCar>),
    Bench(Benchmark),
}

impl Problems {
    fn get(&self, road: usize) -> &dyn Problem {
        match self {
            Problems::Car(v) => &v[road],
            Problems::Bench(b) => b,
        }
    }

    fn road_names(&self) -> Vec<String> {
        match self {
            Problems::Car(v) => v.iter().map(|p| p.road.name().to_string()).collect(),
            Problems::Bench(_) => vec!["none".into()],
        }
    }
}

/// What every road set of a spec drives the car with (wheel inputs, or a
/// stationary road's quadrature), built once per distinct road, vehicle and
/// time grid and shared between variants.
#[derive(Default)]
pub struct RoadCache {
    map: HashMap<String, Excitation>,
}

impl RoadCache {
    /// The wheel inputs of each of the variant's road sets; a stationary road
    /// set is an error naming it (it has no profile).
    pub fn inputs(&mut self, exp: &Experiment, v: &Variant) -> Result<Vec<Arc<WheelInputs>>> {
        self.excitations(exp, v)?
            .into_iter()
            .enumerate()
            .map(|(i, e)| match e {
                Excitation::Sampled(w) => Ok(w),
                Excitation::Stationary(_) => Err(Error::input(
                    &exp.path,
                    Some(&format!("roads[{i}].stationary")),
                    "a stationary road set has expected values, not wheel inputs",
                )),
            })
            .collect()
    }

    /// What each of the variant's road sets drives the car with.
    pub fn excitations(&mut self, exp: &Experiment, v: &Variant) -> Result<Vec<Excitation>> {
        let s = &v.spec;
        let mut out = Vec::new();
        for (i, r) in s.roads.iter().enumerate() {
            let key = serde_json::to_string(&(r, s.vehicle, s.simulation)).expect("serialisable");
            if let Some(w) = self.map.get(&key) {
                out.push(w.clone());
                continue;
            }
            if let Some(st) = &r.stationary {
                let e = Excitation::Stationary(Arc::new(Prepared::new(
                    &r.name,
                    st.road(&exp.path, i)?,
                    st.peak_factor,
                    &s.vehicle,
                )));
                self.map.insert(key, e.clone());
                out.push(e);
                continue;
            }
            let profile = r.profile(&exp.base_dir(), &exp.path, i)?;
            let source = r
                .file
                .as_ref()
                .map(|f| exp.base_dir().join(f))
                .unwrap_or_else(|| exp.path.clone());
            let w = Arc::new(WheelInputs::new(
                &r.name,
                &profile,
                s.vehicle.speed,
                s.vehicle.wheelbase(),
                s.simulation.dt,
                s.simulation.steps(),
                &source,
            )?);
            let e = Excitation::Sampled(w);
            self.map.insert(key, e.clone());
            out.push(e);
        }
        Ok(out)
    }
}

/// The full-car problem of a variant on one road set.
pub fn car_problem(exp: &Experiment, v: &Variant, road: Excitation) -> Result<FullCar> {
    let s = &v.spec;
    Ok(FullCar::new(
        s.vehicle,
        s.simulation.dt,
        road,
        s.grouping,
        (s.bounds.stiffness, s.bounds.damping),
        s.objectives.clone(),
        s.constraints,
        &s.baseline_design(&exp.path)?,
        s.hypervolume_reference.clone(),
    ))
}

fn build_problems(exp: &Experiment, cache: &mut RoadCache) -> Result<Vec<Problems>> {
    exp.variants
        .iter()
        .map(|v| match v.spec.problem {
            ProblemKind::FullCar => {
                let inputs = cache.excitations(exp, v)?;
                Ok(Problems::Car(
                    inputs
                        .into_iter()
                        .map(|w| car_problem(exp, v, w))
                        .collect::<Result<_>>()?,
                ))
            }
            _ => Ok(Problems::Bench(
                v.spec.benchmark().expect("a benchmark problem"),
            )),
        })
        .collect()
}

fn hidden(quiet: bool) -> bool {
    use std::io::IsTerminal;
    quiet || std::env::var_os("CI").is_some() || !std::io::stderr().is_terminal()
}

/// Installs the Ctrl-C handler once; a second Ctrl-C exits at once.
pub fn install_interrupt_handler() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            if STOP.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
            eprintln!("\nstopping after the current generation; earlier results stay as they were (Ctrl-C again to quit now)");
        });
    });
}

/// The runs of an experiment: every variant × algorithm × road set × seed, in
/// the order results are written, with the problems they run on.
struct Plan {
    problems: Vec<Problems>,
    jobs: Vec<Job>,
}

impl Plan {
    fn of(exp: &Experiment) -> Result<Plan> {
        for v in &exp.variants {
            if v.spec.algorithms.is_empty() {
                return Err(Error::input(
                    &exp.path,
                    Some(&if exp.spec.variants.is_empty() {
                        "algorithms".to_string()
                    } else {
                        format!("variants.{} → algorithms", v.name)
                    }),
                    "expected at least one algorithm to run",
                ));
            }
        }
        let mut cache = RoadCache::default();
        let problems = build_problems(exp, &mut cache)?;
        let mut jobs = Vec::new();
        for (vi, v) in exp.variants.iter().enumerate() {
            for ai in 0..v.spec.algorithms.len() {
                for ri in 0..problems[vi].road_names().len() {
                    for &seed in &v.spec.seeds {
                        jobs.push(Job {
                            variant: vi,
                            algorithm: ai,
                            road: ri,
                            key: RunKey {
                                group: RunGroup {
                                    variant: v.name.clone(),
                                    grouping: (v.spec.problem == ProblemKind::FullCar)
                                        .then_some(v.spec.grouping),
                                    algorithm: v.spec.algorithms[ai].kind(),
                                    road: problems[vi].road_names()[ri].clone(),
                                },
                                seed,
                            },
                        });
                    }
                }
            }
        }
        Ok(Plan { problems, jobs })
    }

    fn budget(&self, exp: &Experiment, j: &Job) -> u64 {
        let p = self.problems[j.variant].get(j.road);
        exp.variants[j.variant].spec.algorithms[j.algorithm].budget(p.n_obj())
    }
}

/// Runs the plan's jobs `which` in parallel with progress bars; `finished` is
/// called as each run completes (a shard writes its file there). Returns each
/// run's result and wall time, in the order of `which`.
fn execute(
    exp: &Experiment,
    plan: &Plan,
    which: &[usize],
    opts: &RunOptions,
    finished: &(dyn Fn(&Job, &RunResult, f64) -> Result<()> + Sync),
) -> Result<Vec<(RunResult, f64)>> {
    let total: u64 = which.iter().map(|&k| plan.budget(exp, &plan.jobs[k])).sum();
    let mp = MultiProgress::with_draw_target(if hidden(opts.quiet) {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    });
    let overall = mp.add(ProgressBar::new(total));
    overall.set_style(
        ProgressStyle::with_template("{prefix:>8} [{elapsed_precise}] {wide_bar} {pos}/{len} evaluations ({per_sec}, {eta} left) {msg}")
            .expect("valid template"),
    );
    overall.set_prefix(exp.spec.name.clone());
    let done = std::sync::atomic::AtomicUsize::new(0);
    overall.set_message(format!("runs 0/{}", which.len()));
    let run_style =
        ProgressStyle::with_template("  {prefix:<40} {bar:30} {pos:>6}/{len} {per_sec}")
            .expect("valid template");
    type Output = std::result::Result<Result<(RunResult, f64)>, optim::Stopped>;
    let outputs: Vec<Output> = which
        .par_iter()
        .map(|&k| {
            let job = &plan.jobs[k];
            let v = &exp.variants[job.variant];
            let problem = plan.problems[job.variant].get(job.road);
            let alg = &v.spec.algorithms[job.algorithm];
            let bar = mp.add(ProgressBar::new(plan.budget(exp, job)));
            bar.set_style(run_style.clone());
            let g = &job.key.group;
            bar.set_prefix(format!(
                "{} {} {} seed {}",
                g.variant,
                g.algorithm.name(),
                g.road,
                job.key.seed
            ));
            let last = std::sync::atomic::AtomicU64::new(0);
            let on_generation = |g: &GenerationStats| {
                let before = last.swap(g.evaluations, Ordering::Relaxed);
                overall.inc(g.evaluations - before);
                bar.set_position(g.evaluations);
            };
            let control = Control {
                on_generation: &on_generation,
                stop: &STOP,
                keep_all: opts.history,
            };
            let t = Instant::now();
            let r = alg.run(problem, job.key.seed, &control);
            bar.finish_and_clear();
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            overall.set_message(format!("runs {n}/{}", which.len()));
            r.map(|r| {
                let seconds = t.elapsed().as_secs_f64();
                finished(job, &r, seconds).map(|_| (r, seconds))
            })
        })
        .collect();
    overall.finish_and_clear();
    if STOP.load(Ordering::SeqCst) || outputs.iter().any(|o| o.is_err()) {
        return Err(Error::Interrupted);
    }
    outputs.into_iter().map(|o| o.expect("checked")).collect()
}

/// What every results folder records about how it was made.
struct Made {
    hash: String,
    binary: String,
    started: String,
    clock: Instant,
}

impl Made {
    fn now(exp: &Experiment, history: bool) -> Result<Made> {
        Ok(Made {
            hash: spec_hash(exp, history)?,
            binary: provenance::binary_sha256(),
            started: humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string(),
            clock: Instant::now(),
        })
    }
}

/// Writes `results/<name>/` from every run of the plan: the Parquet files, the
/// timings and the manifest, staged beside the folder and swapped in whole
/// (a shards folder already there is kept).
fn write_results(
    exp: &Experiment,
    plan: &Plan,
    outputs: &[(RunResult, f64)],
    opts: &RunOptions,
    made: Made,
) -> Result<f64> {
    let target = opts.results_root.join(&exp.spec.name);
    let staging = Staging::new(&target)?;
    let rows = rows::Rows {
        exp,
        problems: &plan.problems,
        jobs: &plan.jobs,
        outputs,
    };
    let dir = &staging.dir;
    let generations = rows.generations();
    let selected = rows.selected()?;
    let objectives: Vec<(String, Vec<crate::model::Metric>)> = exp
        .variants
        .iter()
        .map(|v| (v.name.clone(), v.spec.objectives.clone()))
        .collect();
    let generalisation = if exp.variants.iter().any(|v| v.spec.validation.is_some()) {
        rows.generalisation()?
    } else {
        Vec::new()
    };
    let comparisons =
        results::comparisons::compare(&generations, &selected, &generalisation, &objectives);
    let mut files = vec![
        results::write(dir, &rows.fronts())?,
        results::write(dir, &generations)?,
        results::write(dir, &selected)?,
    ];
    if !comparisons.is_empty() {
        files.push(results::write(dir, &comparisons)?);
    }
    if exp
        .variants
        .iter()
        .any(|v| v.spec.problem == ProblemKind::FullCar)
    {
        files.push(results::write(dir, &rows.timeseries()?)?);
        files.push(results::write(dir, &rows.designs()?)?);
        if exp.variants[0].spec.problem == ProblemKind::FullCar {
            files.push(results::write(dir, &rows.responses()?)?);
            files.push(results::write(dir, &rows.speed_class()?)?);
        }
    }
    if !generalisation.is_empty() {
        files.push(results::write(dir, &generalisation)?);
    }
    if opts.history {
        files.push(results::write(dir, &rows.population())?);
    }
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
            let to = new_shards.join(e.file_name());
            std::fs::hard_link(e.path(), &to)
                .or_else(|_| std::fs::copy(e.path(), &to).map(|_| ()))
                .map_err(|err| Error::io(&to, err))?;
        }
    }
    let seconds = made.clock.elapsed().as_secs_f64();
    let total: u64 = plan.jobs.iter().map(|j| plan.budget(exp, j)).sum();
    let manifest = Manifest {
        name: exp.spec.name.clone(),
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
    };
    let mpath = staging.dir.join(MANIFEST);
    std::fs::write(
        &mpath,
        serde_json::to_string_pretty(&manifest).expect("serialisable"),
    )
    .map_err(|e| Error::io(&mpath, e))?;
    staging.commit()?;
    Ok(seconds)
}

/// Runs every variant × algorithm × road set × seed of the experiment and writes
/// `results/<name>/`; returns [`Outcome::UpToDate`] without work when the results
/// there came from the same resolved spec and the same binary.
pub fn run(exp: &Experiment, opts: &RunOptions) -> Result<Outcome> {
    let target = opts.results_root.join(&exp.spec.name);
    let made = Made::now(exp, opts.history)?;
    if !opts.force {
        if let Ok(m) = Manifest::read(&target.join(MANIFEST)) {
            if m.spec_hash == made.hash
                && m.binary_sha256 == made.binary
                && m.files.iter().all(|f| target.join(f).exists())
            {
                return Ok(Outcome::UpToDate);
            }
        }
    }
    let plan = Plan::of(exp)?;
    let all: Vec<usize> = (0..plan.jobs.len()).collect();
    let outputs = execute(exp, &plan, &all, opts, &|_, _, _| Ok(()))?;
    let seconds = write_results(exp, &plan, &outputs, opts, made)?;
    Ok(Outcome::Ran {
        runs: plan.jobs.len(),
        seconds,
    })
}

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
pub fn merge(exp: &Experiment, opts: &RunOptions) -> Result<Outcome> {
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
    let seconds = write_results(exp, &plan, &outputs, opts, made)?;
    Ok(Outcome::Ran {
        runs: plan.jobs.len(),
        seconds,
    })
}
