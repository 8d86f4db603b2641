//! The runner: expands an experiment into runs (variant × algorithm × road set
//! × seed), executes them in parallel with progress bars, and writes the
//! results folder atomically with its manifest.

pub mod evaluate;
pub mod provenance;

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::model::{Metric, Metrics, Simulator, Suspension, Trace};
use crate::optim::select::{improvement, select};
use crate::optim::{self, Control, GenerationStats, Problem, RunResult};
use crate::problems::{Benchmark, FullCar};
use crate::results::{Manifest, Staging, Table, Values};
use crate::road::WheelInputs;
use crate::spec::{AlgorithmSpec, Experiment, ProblemKind, Variant};

/// The flag Ctrl-C sets; every run checks it once per generation.
pub static STOP: AtomicBool = AtomicBool::new(false);

/// The metrics recorded for every car design, in column order.
pub const CAR_METRICS: [Metric; 8] = [
    Metric::J1,
    Metric::J2,
    Metric::J3,
    Metric::RmsSuspensionTravel,
    Metric::WkAccel,
    Metric::MaxSuspensionTravel,
    Metric::MaxRoll,
    Metric::MaxPitch,
];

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

/// One optimisation run of the plan.
#[derive(Debug, Clone)]
struct Job {
    variant: usize,
    algorithm: usize,
    road: usize,
    seed: u64,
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

/// The benchmark a variant names, at the size the spec gives.
pub fn benchmark_of(v: &Variant) -> Option<Benchmark> {
    let kind = v.spec.problem.benchmark()?;
    let std = Benchmark::standard(kind);
    Some(Benchmark {
        kind,
        n_var: v.spec.n_var.unwrap_or(std.n_var),
        n_obj: v.spec.n_obj.unwrap_or(std.n_obj),
    })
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
            _ => Ok(Problems::Bench(benchmark_of(v).expect("benchmark"))),
        })
        .collect()
}

/// SHA-256 of the resolved variants, the road files they read and the options
/// that change what is written.
pub fn spec_hash(exp: &Experiment, history: bool) -> Result<String> {
    use sha2::{Digest, Sha256};
    let mut h = Sha256::new();
    let json = serde_json::to_string(&exp.variants)
        .map_err(|e| Error::input(&exp.path, None, format!("the spec cannot be recorded: {e}")))?;
    h.update(json.as_bytes());
    h.update([history as u8]);
    for v in &exp.variants {
        for r in &v.spec.roads {
            if let Some(f) = &r.file {
                let p = exp.base_dir().join(f);
                h.update(std::fs::read(&p).map_err(|e| Error::io(&p, e))?);
            }
        }
    }
    Ok(format!("{:x}", h.finalize()))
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
        if let Ok(m) = Manifest::read(&target.join("manifest.json")) {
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
                        seed,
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
            bar.set_prefix(format!(
                "{} {} {} seed {}",
                v.name,
                alg.name(),
                problems[job.variant].road_names()[job.road],
                job.seed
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
            let r = match alg {
                AlgorithmSpec::Nsga2(p) => optim::nsga2::run(problem, p, job.seed, &control),
                AlgorithmSpec::WeightedSumGa(p) => {
                    optim::weighted_sum::run(problem, p, job.seed, &control)
                }
            };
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
    let mut files = Vec::new();
    let w = Writer {
        exp,
        problems: &problems,
        jobs: &jobs,
        outputs: &outputs,
    };
    for (file, table) in [
        ("fronts.parquet", w.fronts()),
        ("generations.parquet", w.generations()),
        ("selected.parquet", w.selected()?),
    ] {
        table.write_parquet(&staging.dir.join(file))?;
        files.push(file.to_string());
    }
    if exp
        .variants
        .iter()
        .any(|v| v.spec.problem == ProblemKind::FullCar)
    {
        w.timeseries()?
            .write_parquet(&staging.dir.join("timeseries.parquet"))?;
        files.push("timeseries.parquet".into());
        w.designs()?
            .write_parquet(&staging.dir.join("designs.parquet"))?;
        files.push("designs.parquet".into());
    }
    if opts.history {
        w.population()
            .write_parquet(&staging.dir.join("population.parquet"))?;
        files.push("population.parquet".into());
    }
    let runs: Vec<RunTiming> = jobs
        .iter()
        .zip(&outputs)
        .map(|(j, (_, t))| RunTiming {
            variant: exp.variants[j.variant].name.clone(),
            algorithm: exp.variants[j.variant].spec.algorithms[j.algorithm]
                .name()
                .to_string(),
            road: problems[j.variant].road_names()[j.road].clone(),
            seed: j.seed,
            wall_time_s: *t,
        })
        .collect();
    let timings = serde_json::to_string_pretty(&runs).expect("serialisable");
    std::fs::write(staging.dir.join("timings.json"), timings)
        .map_err(|e| Error::io(staging.dir.join("timings.json"), e))?;
    files.push("timings.json".into());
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
    let mpath = staging.dir.join("manifest.json");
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

/// Wall time of one run, kept out of the Parquet files so that those are
/// identical whatever the thread count.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct RunTiming {
    /// Variant name.
    pub variant: String,
    /// Algorithm name.
    pub algorithm: String,
    /// Road set name.
    pub road: String,
    /// Seed.
    pub seed: u64,
    /// Wall time in s.
    pub wall_time_s: f64,
}

/// Builds the results tables from the finished runs.
struct Writer<'a> {
    exp: &'a Experiment,
    problems: &'a [Problems],
    jobs: &'a [Job],
    outputs: &'a [(RunResult, f64)],
}

/// Column builder: appends rows of mixed types, by column name. A column a row
/// does not set (another variant's design variables, say) gets NaN, 0, "" or
/// false in that row.
#[derive(Default)]
struct Rows {
    table: Table,
    n: usize,
}

fn pad(v: &mut Values, n: usize) {
    match v {
        Values::F64(c) => c.resize(n, f64::NAN),
        Values::I64(c) => c.resize(n, 0),
        Values::Str(c) => c.resize(n, String::new()),
        Values::Bool(c) => c.resize(n, false),
    }
}

impl Rows {
    fn col(&mut self, name: &str, make: fn() -> Values) -> &mut Values {
        if !self.table.columns.iter().any(|c| c.0 == name) {
            self.table.columns.push((name.to_string(), make()));
        }
        let n = self.n;
        let v = &mut self
            .table
            .columns
            .iter_mut()
            .find(|c| c.0 == name)
            .expect("just added")
            .1;
        pad(v, n);
        v
    }
    fn f(&mut self, name: &str, v: f64) {
        if let Values::F64(c) = self.col(name, || Values::F64(Vec::new())) {
            c.push(v)
        }
    }
    fn i(&mut self, name: &str, v: i64) {
        if let Values::I64(c) = self.col(name, || Values::I64(Vec::new())) {
            c.push(v)
        }
    }
    fn s(&mut self, name: &str, v: &str) {
        if let Values::Str(c) = self.col(name, || Values::Str(Vec::new())) {
            c.push(v.to_string())
        }
    }
    fn b(&mut self, name: &str, v: bool) {
        if let Values::Bool(c) = self.col(name, || Values::Bool(Vec::new())) {
            c.push(v)
        }
    }
    /// Ends the current row.
    fn end(&mut self) {
        self.n += 1;
    }
    /// The table, every column padded to the full height.
    fn finish(mut self) -> Table {
        for (_, v) in &mut self.table.columns {
            pad(v, self.n);
        }
        self.table
    }
}

impl Writer<'_> {
    fn key(&self, rows: &mut Rows, j: &Job) {
        let v = &self.exp.variants[j.variant];
        rows.s("variant", &v.name);
        rows.s(
            "grouping",
            if v.spec.problem == ProblemKind::FullCar {
                v.spec.grouping.name()
            } else {
                "none"
            },
        );
        rows.s("algorithm", v.spec.algorithms[j.algorithm].name());
        rows.s("road", &self.problems[j.variant].road_names()[j.road]);
        rows.i("seed", j.seed as i64);
    }

    fn variable_names(&self, j: &Job) -> Vec<String> {
        match &self.problems[j.variant] {
            Problems::Car(_) => self.exp.variants[j.variant].spec.grouping.variables(),
            Problems::Bench(b) => (1..=b.n_var).map(|i| format!("x{i}")).collect(),
        }
    }

    /// Every metric of designs of a car problem (the optimiser kept only the objectives).
    fn car_metrics(&self, j: &Job, xs: &[Vec<f64>]) -> Option<Vec<Metrics>> {
        match &self.problems[j.variant] {
            Problems::Car(v) => {
                let p = &v[j.road];
                let designs: Vec<Suspension> =
                    xs.iter().map(|x| p.grouping.suspension(x)).collect();
                let sim = Simulator::new(p.vehicle, p.dt, &p.inputs.u, true);
                Some(
                    designs
                        .par_chunks(crate::model::LANES)
                        .flat_map_iter(|c| sim.evaluate(c))
                        .collect(),
                )
            }
            Problems::Bench(_) => None,
        }
    }

    fn design_rows(
        &self,
        rows: &mut Rows,
        j: &Job,
        x: &[f64],
        objectives: &[f64],
        metrics: Option<&Metrics>,
        feasible: bool,
    ) {
        for (name, v) in self.variable_names(j).iter().zip(x) {
            rows.f(name, *v);
        }
        match metrics {
            Some(m) => {
                for metric in CAR_METRICS {
                    rows.f(metric.name(), metric.of(m));
                }
            }
            None => {
                for (k, v) in objectives.iter().enumerate() {
                    rows.f(&format!("f{}", k + 1), *v);
                }
            }
        }
        rows.b("feasible", feasible);
    }

    fn fronts(&self) -> Table {
        let mut rows = Rows::default();
        for (j, (r, _)) in self.jobs.iter().zip(self.outputs) {
            let xs: Vec<Vec<f64>> = r.front.iter().map(|i| i.x.clone()).collect();
            let metrics = self.car_metrics(j, &xs);
            for (k, ind) in r.front.iter().enumerate() {
                self.key(&mut rows, j);
                rows.i("point", k as i64);
                self.design_rows(
                    &mut rows,
                    j,
                    &ind.x,
                    &ind.eval.objectives,
                    metrics.as_ref().map(|m| &m[k]),
                    ind.eval.feasible(),
                );
                rows.f("violation", ind.eval.total_violation());
                rows.end();
            }
        }
        rows.finish()
    }

    fn generations(&self) -> Table {
        let mut rows = Rows::default();
        for (j, (r, _)) in self.jobs.iter().zip(self.outputs) {
            let names = self.objective_names(j);
            for g in &r.history {
                self.key(&mut rows, j);
                rows.i("generation", g.generation as i64);
                rows.i("evaluations", g.evaluations as i64);
                rows.f("hypervolume", g.hypervolume);
                rows.f("feasible_fraction", g.feasible_fraction);
                for (n, b) in names.iter().zip(&g.best) {
                    rows.f(&format!("best_{n}"), *b);
                }
                rows.end();
            }
        }
        rows.finish()
    }

    fn objective_names(&self, j: &Job) -> Vec<String> {
        match &self.problems[j.variant] {
            Problems::Car(_) => self.exp.variants[j.variant]
                .spec
                .objectives
                .iter()
                .map(|m| m.name().to_string())
                .collect(),
            Problems::Bench(b) => (1..=b.n_obj).map(|k| format!("f{k}")).collect(),
        }
    }

    /// Index of the chosen design in each run's front.
    fn choices(&self) -> Vec<Option<usize>> {
        self.jobs
            .iter()
            .zip(self.outputs)
            .map(|(j, (r, _))| {
                let spec = &self.exp.variants[j.variant].spec;
                let objs: Vec<Vec<f64>> =
                    r.front.iter().map(|i| i.eval.objectives.clone()).collect();
                let feas: Vec<bool> = r.front.iter().map(|i| i.eval.feasible()).collect();
                let baseline = match &self.problems[j.variant] {
                    Problems::Car(v) => v[j.road].baseline.clone(),
                    Problems::Bench(b) => vec![1.0; b.n_obj],
                };
                select(&spec.selection, &objs, &feas, &baseline)
            })
            .collect()
    }

    fn selected(&self) -> Result<Table> {
        let mut rows = Rows::default();
        for ((j, (r, _)), choice) in self.jobs.iter().zip(self.outputs).zip(self.choices()) {
            let spec = &self.exp.variants[j.variant].spec;
            self.key(&mut rows, j);
            rows.s(
                "selection",
                &serde_json::to_string(&spec.selection)
                    .unwrap_or_default()
                    .replace('"', ""),
            );
            let n_var = self.variable_names(j).len();
            let (x, objectives, feasible) = match choice {
                Some(c) => (
                    r.front[c].x.clone(),
                    r.front[c].eval.objectives.clone(),
                    true,
                ),
                None => (
                    vec![f64::NAN; n_var],
                    vec![f64::NAN; self.objective_names(j).len()],
                    false,
                ),
            };
            match &self.problems[j.variant] {
                Problems::Car(v) => {
                    let p = &v[j.road];
                    let base = Simulator::new(p.vehicle, p.dt, &p.inputs.u, true)
                        .evaluate(&[spec.baseline_design(&self.exp.path)?])[0];
                    let m = if feasible {
                        self.car_metrics(j, std::slice::from_ref(&x)).map(|m| m[0])
                    } else {
                        None
                    };
                    self.design_rows(
                        &mut rows,
                        j,
                        &x,
                        &objectives,
                        m.as_ref().or(Some(&Metrics::nan())),
                        feasible,
                    );
                    for metric in CAR_METRICS {
                        let value = m.as_ref().map(|m| metric.of(m)).unwrap_or(f64::NAN);
                        rows.f(
                            &format!("{}_improvement", metric.name()),
                            improvement(metric.of(&base), value),
                        );
                    }
                }
                Problems::Bench(_) => {
                    self.design_rows(&mut rows, j, &x, &objectives, None, feasible)
                }
            }
            rows.end();
        }
        Ok(rows.finish())
    }

    /// For each road set: the baseline, the named designs and, per variant and
    /// algorithm, the selected design of the median seed (by the balanced score).
    fn timeseries(&self) -> Result<Table> {
        let mut rows = Rows::default();
        let choices = self.choices();
        let mut traced: std::collections::BTreeSet<(String, String)> = Default::default();
        for (vi, v) in self.exp.variants.iter().enumerate() {
            let Problems::Car(ps) = &self.problems[vi] else {
                continue;
            };
            for (ri, p) in ps.iter().enumerate() {
                let mut designs: Vec<(String, Suspension)> =
                    vec![("baseline".into(), v.spec.baseline_design(&self.exp.path)?)];
                for d in v.spec.named_designs(&self.exp.path)? {
                    designs.push((d.name, d.suspension));
                }
                for ai in 0..v.spec.algorithms.len() {
                    let mut picks: Vec<(f64, Vec<f64>)> = Vec::new();
                    for (k, j) in self.jobs.iter().enumerate() {
                        if j.variant == vi && j.algorithm == ai && j.road == ri {
                            if let Some(c) = choices[k] {
                                let f = &self.outputs[k].0.front[c].eval.objectives;
                                let score = f
                                    .iter()
                                    .zip(&p.baseline)
                                    .map(|(v, b)| improvement(*b, *v))
                                    .fold(f64::INFINITY, f64::min);
                                picks.push((score, self.outputs[k].0.front[c].x.clone()));
                            }
                        }
                    }
                    picks.sort_by(|a, b| a.0.total_cmp(&b.0));
                    if let Some((_, x)) = picks.get(picks.len().saturating_sub(1) / 2) {
                        designs.push((
                            format!("{}/{}", v.name, v.spec.algorithms[ai].name()),
                            p.grouping.suspension(x),
                        ));
                    }
                }
                let sim = Simulator::new(p.vehicle, p.dt, &p.inputs.u, false);
                for (label, d) in designs {
                    if !traced.insert((p.inputs.name.clone(), label.clone())) {
                        continue;
                    }
                    let (_, t) = sim.trace(&d);
                    push_trace(&mut rows, &v.name, &p.inputs.name, &label, &t);
                }
            }
        }
        Ok(rows.finish())
    }

    /// The baseline and the named designs on every road set of every variant.
    fn designs(&self) -> Result<Table> {
        let mut rows = Rows::default();
        for (vi, v) in self.exp.variants.iter().enumerate() {
            let Problems::Car(ps) = &self.problems[vi] else {
                continue;
            };
            let mut designs = vec![(
                "baseline".to_string(),
                v.spec.baseline_design(&self.exp.path)?,
            )];
            designs.extend(
                v.spec
                    .named_designs(&self.exp.path)?
                    .into_iter()
                    .map(|d| (d.name, d.suspension)),
            );
            for p in ps {
                let sim = Simulator::new(p.vehicle, p.dt, &p.inputs.u, true);
                let suspensions: Vec<Suspension> = designs.iter().map(|d| d.1).collect();
                for ((name, d), m) in designs.iter().zip(sim.evaluate(&suspensions)) {
                    rows.s("variant", &v.name);
                    rows.s("road", &p.inputs.name);
                    rows.s("design", name);
                    for w in 0..4 {
                        rows.f(&format!("stiffness_{}", w + 1), d.stiffness[w]);
                    }
                    for w in 0..4 {
                        rows.f(&format!("damping_{}", w + 1), d.damping[w]);
                    }
                    for metric in CAR_METRICS {
                        rows.f(metric.name(), metric.of(&m));
                    }
                    rows.b("feasible", p.limits.feasible(&m));
                    rows.end();
                }
            }
        }
        Ok(rows.finish())
    }

    fn population(&self) -> Table {
        let mut rows = Rows::default();
        for (j, (r, _)) in self.jobs.iter().zip(self.outputs) {
            let names = self.objective_names(j);
            for (g, ind) in &r.all {
                self.key(&mut rows, j);
                rows.i("generation", *g as i64);
                for (n, v) in self.variable_names(j).iter().zip(&ind.x) {
                    rows.f(n, *v);
                }
                for (n, v) in names.iter().zip(&ind.eval.objectives) {
                    rows.f(n, *v);
                }
                rows.f("violation", ind.eval.total_violation());
                rows.b("feasible", ind.eval.feasible());
                rows.end();
            }
        }
        rows.finish()
    }
}

fn push_trace(rows: &mut Rows, variant: &str, road: &str, design: &str, t: &Trace) {
    for k in 0..t.time.len() {
        rows.s("variant", variant);
        rows.s("road", road);
        rows.s("design", design);
        rows.f("t", t.time[k]);
        for w in 0..4 {
            rows.f(&format!("road_{}", w + 1), t.road[w][k]);
        }
        rows.f("heave", t.heave[k]);
        rows.f("roll", t.roll[k]);
        rows.f("pitch", t.pitch[k]);
        rows.f("accel", t.accel[k]);
        for w in 0..4 {
            rows.f(
                &format!("tire_deflection_{}", w + 1),
                t.tire_deflection[w][k],
            );
        }
        for w in 0..4 {
            rows.f(
                &format!("suspension_deflection_{}", w + 1),
                t.suspension_deflection[w][k],
            );
        }
        rows.end();
    }
}
