//! The runner: expands an experiment into runs (variant × algorithm × road set
//! × seed), executes them in parallel with progress bars, and writes the
//! results folder atomically with its manifest.

pub mod evaluate;
pub mod provenance;
mod rows;

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::optim::{self, Control, GenerationStats, Problem, RunResult};
use crate::problems::{Benchmark, FullCar};
use crate::results::manifest::{MANIFEST, TIMINGS};
use crate::results::{self, spec_hash, Manifest, RunGroup, RunKey, RunTiming, Staging};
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
            Problems::Car(v) => v.iter().map(|p| p.inputs.name.clone()).collect(),
            Problems::Bench(_) => vec!["none".into()],
        }
    }
}

/// Wheel inputs of every road set of a spec, built once per distinct road,
/// vehicle and time grid and shared between variants.
#[derive(Default)]
pub struct RoadCache {
    map: HashMap<String, Arc<WheelInputs>>,
}

impl RoadCache {
    /// The wheel inputs of each of the variant's road sets.
    pub fn inputs(&mut self, exp: &Experiment, v: &Variant) -> Result<Vec<Arc<WheelInputs>>> {
        let s = &v.spec;
        let mut out = Vec::new();
        for (i, r) in s.roads.iter().enumerate() {
            let key =
                serde_json::to_string(&(r, s.vehicle.speed, s.vehicle.wheelbase(), s.simulation))
                    .expect("serialisable");
            if let Some(w) = self.map.get(&key) {
                out.push(w.clone());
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
            self.map.insert(key, w.clone());
            out.push(w);
        }
        Ok(out)
    }
}

/// The full-car problem of a variant on one road set.
pub fn car_problem(exp: &Experiment, v: &Variant, inputs: Arc<WheelInputs>) -> Result<FullCar> {
    let s = &v.spec;
    Ok(FullCar::new(
        s.vehicle,
        s.simulation.dt,
        inputs,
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
                let inputs = cache.inputs(exp, v)?;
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

/// Runs every variant × algorithm × road set × seed of the experiment and writes
/// `results/<name>/`; returns [`Outcome::UpToDate`] without work when the results
/// there came from the same resolved spec and the same binary.
pub fn run(exp: &Experiment, opts: &RunOptions) -> Result<Outcome> {
    let name = &exp.spec.name;
    let target = opts.results_root.join(name);
    let hash = spec_hash(exp, opts.history)?;
    let binary = provenance::binary_sha256();
    if !opts.force {
        if let Ok(m) = Manifest::read(&target.join(MANIFEST)) {
            if m.spec_hash == hash
                && m.binary_sha256 == binary
                && m.files.iter().all(|f| target.join(f).exists())
            {
                return Ok(Outcome::UpToDate);
            }
        }
    }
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
    let started = humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string();
    let clock = Instant::now();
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
    let budget = |j: &Job| {
        let p = problems[j.variant].get(j.road);
        exp.variants[j.variant].spec.algorithms[j.algorithm].budget(p.n_obj())
    };
    let total: u64 = jobs.iter().map(budget).sum();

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
    overall.set_prefix(name.clone());
    let done = std::sync::atomic::AtomicUsize::new(0);
    overall.set_message(format!("runs 0/{}", jobs.len()));
    let run_style =
        ProgressStyle::with_template("  {prefix:<40} {bar:30} {pos:>6}/{len} {per_sec}")
            .expect("valid template");

    let outputs: Vec<std::result::Result<(RunResult, f64), optim::Stopped>> = jobs
        .par_iter()
        .map(|job| {
            let v = &exp.variants[job.variant];
            let problem = problems[job.variant].get(job.road);
            let alg = &v.spec.algorithms[job.algorithm];
            let bar = mp.add(ProgressBar::new(budget(job)));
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
            overall.set_message(format!("runs {n}/{}", jobs.len()));
            r.map(|r| (r, t.elapsed().as_secs_f64()))
        })
        .collect();
    overall.finish_and_clear();
    if STOP.load(Ordering::SeqCst) || outputs.iter().any(|o| o.is_err()) {
        return Err(Error::Interrupted);
    }
    let outputs: Vec<(RunResult, f64)> = outputs.into_iter().map(|o| o.expect("checked")).collect();

    let staging = Staging::new(&target)?;
    let rows = rows::Rows {
        exp,
        problems: &problems,
        jobs: &jobs,
        outputs: &outputs,
    };
    let dir = &staging.dir;
    let generations = rows.generations();
    let selected = rows.selected()?;
    let objectives: Vec<(String, Vec<crate::model::Metric>)> = exp
        .variants
        .iter()
        .map(|v| (v.name.clone(), v.spec.objectives.clone()))
        .collect();
    let comparisons = results::comparisons::compare(&generations, &selected, &objectives);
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
    }
    if opts.history {
        files.push(results::write(dir, &rows.population())?);
    }
    let runs: Vec<RunTiming> = jobs
        .iter()
        .zip(&outputs)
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
    let seconds = clock.elapsed().as_secs_f64();
    let manifest = Manifest {
        name: name.clone(),
        spec_file: exp.path.display().to_string(),
        spec_hash: hash,
        resolved: serde_json::to_value(&exp.variants).expect("serialisable, checked by the hash"),
        crate_version: env!("CARGO_PKG_VERSION").to_string(),
        git_commit: provenance::git_commit(),
        git_dirty: provenance::git_dirty(),
        binary_sha256: binary,
        threads: rayon::current_num_threads(),
        cores: std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
        kernel_isa: format!("{:?}", crate::model::isa()),
        started,
        finished: humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string(),
        wall_time_s: seconds,
        runs: jobs.len(),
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
    Ok(Outcome::Ran {
        runs: jobs.len(),
        seconds,
    })
}
