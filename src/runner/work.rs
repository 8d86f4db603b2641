//! Work bounded by time: before anything runs, what a command will cost on
//! this machine, from the resolved plan and a measured simulation; a study
//! estimated above the limit (`--max-hours`, one hour by default) is refused
//! naming the key that drives it.
//!
//! The estimate counts simulations (one design on one case, timed here on
//! each road set's first case), the exact hypervolumes of the generations
//! (front points to the power of the objectives less one, at a measured
//! speed) and the reference grid with its refinement, divided by the threads.
//! It is an estimate, not a promise: its parts are what the command does,
//! each at this machine's speed, and the closing line of a run prints it
//! beside the time taken.

use std::time::Instant;

use super::plan::{Job, RoadCache};
use crate::algorithms::AlgorithmKind;
use crate::error::{Error, Result};
use crate::model::{Suspension, Vehicle, LANES};
use crate::optim::hypervolume::hypervolume;
use crate::optim::reference::{grid_size, MIN_REFINE_BUDGET};
use crate::optim::Problem;
use crate::problems::{Case, Excitation};
use crate::spec::{CarSetup, CarVariant, Experiment, RoadSet, Setup, Variant};

/// One hour: the estimated work a command does without `--max-hours`.
pub const DEFAULT_MAX_HOURS: f64 = 1.0;

/// One part of a command's work: the key that drives it, what it is, and its
/// CPU seconds on this machine.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The spec key that sets its size (`algorithms[0].nsga2.generations`, `reference.grid`).
    pub key: String,
    /// What it is, for the message: `30150 evaluations × 5 seeds × 1 case`.
    pub what: String,
    /// Its CPU seconds at this machine's measured speed.
    pub cpu_seconds: f64,
    /// Other spec keys its size grows with (the tolerance draws are
    /// simulated on every validation realisation).
    pub also: Vec<String>,
}

/// What a command is estimated to cost: its parts and the threads that share them.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Every part, in the plan's order.
    pub parts: Vec<Part>,
    /// Threads the work is shared by.
    pub threads: usize,
}

impl Estimate {
    /// The estimated wall time in s: every part's CPU time shared by the threads.
    pub fn seconds(&self) -> f64 {
        self.parts.iter().map(|p| p.cpu_seconds).sum::<f64>() / self.threads.max(1) as f64
    }

    /// The key that drives the most work (summed over every part whose size
    /// grows with it), the CPU seconds that grow with it and the largest of
    /// those parts; `None` if there is no finite work.
    fn driver(&self) -> Option<(&str, f64, &Part)> {
        let finite = || self.parts.iter().filter(|p| p.cpu_seconds.is_finite());
        let grows = |p: &Part, key: &str| p.key == key || p.also.iter().any(|k| k == key);
        let mut best: Option<(&str, f64)> = None;
        for key in finite().flat_map(|p| std::iter::once(&p.key).chain(&p.also)) {
            let total: f64 = finite()
                .filter(|p| grows(p, key))
                .map(|p| p.cpu_seconds)
                .sum();
            if best.is_none_or(|(_, b)| total > b) {
                best = Some((key, total));
            }
        }
        let (key, total) = best?;
        let largest = finite()
            .filter(|p| grows(p, key))
            .max_by(|a, b| a.cpu_seconds.total_cmp(&b.cpu_seconds))?;
        Some((key, total, largest))
    }

    /// Refuses a command estimated above `max_hours` of wall time, naming the
    /// spec file and the key of its largest part.
    pub fn within(&self, exp: &Experiment, max_hours: f64) -> Result<()> {
        let seconds = self.seconds();
        if seconds <= max_hours * 3600.0 {
            return Ok(());
        }
        let threads = self.threads.max(1) as f64;
        let (key, share) = match self.driver() {
            Some((key, total, largest)) => (
                Some(key),
                if largest.key == key && largest.cpu_seconds == total {
                    format!(", {} of it for {}", duration(total / threads), largest.what)
                } else {
                    format!(
                        ", {} of it growing with `{key}`, the most ({}) for {}",
                        duration(total / threads),
                        duration(largest.cpu_seconds / threads),
                        largest.what
                    )
                },
            ),
            None => (None, String::new()),
        };
        Err(Error::input(
            &exp.path,
            key,
            format!(
                "this is about {} of work on this machine ({} threads){share}; the limit is {}: make it smaller, or pass --max-hours {} to run it anyway",
                duration(seconds),
                self.threads,
                duration(max_hours * 3600.0),
                (seconds / 3600.0).ceil().max(1.0)
            ),
        ))
    }

    /// Refuses the estimate above `opts.max_hours` and, where progress is
    /// shown, prints it; the estimated wall time in s.
    pub(super) fn checked(&self, exp: &Experiment, opts: &super::RunOptions) -> Result<f64> {
        self.within(exp, opts.max_hours)?;
        if !super::execute::hidden(opts.quiet) {
            eprintln!("{}: {}", exp.name, self.line());
        }
        Ok(self.seconds())
    }

    /// One line for the terminal: `about 2.1 min of work on 2 threads`.
    pub fn line(&self) -> String {
        format!(
            "about {} of work on {} threads",
            duration(self.seconds()),
            self.threads
        )
    }
}

/// A duration as a person reads it: `40 ms`, `12 s`, `3.5 min`, `2.1 h`.
pub fn duration(seconds: f64) -> String {
    if !seconds.is_finite() {
        "more than anyone waits".into()
    } else if seconds < 1.0 {
        format!("{:.0} ms", 1000.0 * seconds)
    } else if seconds < 90.0 {
        format!("{seconds:.0} s")
    } else if seconds < 5400.0 {
        format!("{:.1} min", seconds / 60.0)
    } else if seconds < 3.6e6 {
        format!("{:.1} h", seconds / 3600.0)
    } else {
        format!("{:.0e} h", seconds / 3600.0)
    }
}

/// CPU seconds of one simulation (one design in one case), timed on one
/// thread: [`LANES`] copies of `design` at once, as the kernel simulates them,
/// the faster of two tries.
fn simulation_seconds(
    excitation: &Excitation,
    vehicle: &Vehicle,
    dt: f64,
    design: Suspension,
    extended: bool,
) -> f64 {
    let designs = vec![design; LANES];
    let written = extended.then_some(vehicle);
    (0..2)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(excitation.metrics(vehicle, dt, &designs, false, written));
            t.elapsed().as_secs_f64() / LANES as f64
        })
        .fold(f64::INFINITY, f64::min)
}

/// CPU seconds of one benchmark evaluation, from 64 at the box's centre.
fn benchmark_seconds(p: &dyn Problem) -> f64 {
    let centre: Vec<f64> = p
        .lower()
        .iter()
        .zip(p.upper())
        .map(|(l, h)| 0.5 * (l + h))
        .collect();
    let xs = vec![centre; 64];
    let t = Instant::now();
    std::hint::black_box(p.evaluate(&xs));
    t.elapsed().as_secs_f64() / 64.0
}

/// CPU seconds of one unit of exact-hypervolume work (a front of `n` points
/// in `m` objectives costs about `n^(m−1)` of them): timed on 150 points of a
/// three-objective simplex front.
fn hypervolume_unit_seconds() -> f64 {
    let n = 150usize;
    let points: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let a = (i as f64 + 0.5) / n as f64;
            let b = ((i * 37) % n) as f64 / n as f64 * (1.0 - a);
            vec![a, b, 1.0 - a - b]
        })
        .collect();
    let t = Instant::now();
    std::hint::black_box(hypervolume(&points, &[1.1, 1.1, 1.1]));
    t.elapsed().as_secs_f64() / (n * n) as f64
}

/// The exact-hypervolume work of one front of `n` points in `m` objectives,
/// in the units [`hypervolume_unit_seconds`] times.
fn hypervolume_work(n: f64, m: usize) -> f64 {
    if m <= 2 {
        n * n.max(2.0).log2() / 150.0
    } else {
        n.powi(m as i32 - 1)
    }
}

/// Points of the reference search: the grid, then its refinement, bounded
/// by as many designs as the grid (at least 20 000) and counted at 50 000
/// at most, as measured (48 495 after the paper's 20⁴, 28 040 after 56⁴,
/// 21 000 to 32 000 after 6⁴).
fn reference_points(grid: usize, n_var: usize) -> f64 {
    let points = grid_size(grid, n_var).map_or(f64::INFINITY, |n| n as f64);
    points + points.max(MIN_REFINE_BUDGET as f64).min(REFINE_COUNTED)
}

/// The refinement's designs the estimate counts at most.
const REFINE_COUNTED: f64 = 50_000.0;

/// What one road set of a car variant costs: building what drives the car in
/// one case (a realisation's profile and wheel inputs, or a stationary road's
/// quadrature) and simulating one design in it, each in CPU seconds.
#[derive(Debug, Clone, Copy)]
struct RoadCost {
    build: f64,
    simulation: f64,
    /// Scenario realisations its runs are evaluated on (1 unless random).
    training: f64,
    /// A realisation of it is a new road (a random sampled road set).
    random: bool,
}

/// A design in the bounds with every variable at its own fraction of its
/// range, so that a per-wheel grouping is timed on an asymmetric car (the
/// kernel's slower path) as its runs mostly are.
fn probe(car: &CarSetup) -> Suspension {
    let g = car.grouping;
    let n = g.variables().len();
    let names = g.variables();
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let f = [0.31, 0.67, 0.43, 0.59][i % 4];
            let [lo, hi] = car.bounds.of_variable(&names[i]).0;
            lo + f * (hi - lo)
        })
        .collect();
    g.suspension(&x)
}

/// The cost of one road set of a car, measured: the inputs of its
/// realisation 0 are built in `roads` (where the plan finds them again) and
/// one simulation is timed on them (with the extended metrics' pass where
/// the variant `v` asks for them).
fn road_cost(
    exp: &Experiment,
    v: &Variant,
    car: &CarSetup,
    r: &RoadSet,
    roads: &RoadCache,
) -> Result<RoadCost> {
    let t = Instant::now();
    let excitation = roads.excitation(exp, car, r, 0, &car.vehicle)?;
    let build = t.elapsed().as_secs_f64();
    let extended = crate::model::needs_extended(&v.objectives, &v.constraints);
    Ok(RoadCost {
        build,
        simulation: simulation_seconds(
            &excitation,
            &car.vehicle,
            car.simulation.dt,
            probe(car),
            extended,
        ),
        training: RoadCache::training(car, r, 0).len() as f64,
        random: r.stationary().is_none() && r.description.is_random(),
    })
}

/// The front a run's generations take the exact hypervolume of: a GA's
/// population, or a random search's archive front, counted as the expected
/// size of the non-dominated set of its `n` draws, (ln n)^(m−1), and at least
/// a batch.
fn hypervolume_front(random: bool, n: f64, population: usize, n_obj: usize) -> f64 {
    if random {
        n.min(n.ln().powi(n_obj as i32 - 1).max(population as f64))
    } else {
        population as f64
    }
}

/// The key of a variant's algorithm `a` in messages.
fn algorithm_key(exp: &Experiment, v: &Variant, a: usize, what: &str) -> String {
    v.field(
        exp.declares_variants(),
        &format!("algorithms[{a}].{}.{what}", v.algorithms[a].name()),
    )
}

/// Which command the estimate is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Stage {
    /// `run`: the runs, then what the results need after them.
    Run,
    /// `run --shard`: only the runs.
    Shard,
    /// `merge`: the shards' runs checked again, then what the results need.
    Merge,
}

/// The cases of a variant's scenarios on one realisation, each counted as
/// long as its run lasts (every speed drives the same distance).
fn cases_of(cv: CarVariant) -> f64 {
    let sim = &cv.car.simulation;
    let written = cv.car.vehicle.speed;
    cv.car
        .scenarios
        .conditions(&[0])
        .iter()
        .map(|c| sim.steps_at(written, c.vehicle.speed) as f64 / sim.steps() as f64)
        .sum()
}

/// One realisation of the report's road set under `cv`'s conditions, for
/// the verdict's stages: the seconds to simulate one design in every case,
/// to build those cases, and how many cases; `None` without a report road.
fn report_road_cost(
    exp: &Experiment,
    cv: CarVariant,
    roads: &RoadCache,
) -> Result<Option<(f64, f64, f64)>> {
    let Some(r) = exp
        .shown_road
        .as_ref()
        .and_then(|shown| exp.base.car().and_then(|b| b.road(shown)))
    else {
        return Ok(None);
    };
    let c = road_cost(exp, cv.variant, cv.car, r, roads)?;
    let cases = cases_of(cv);
    Ok(Some((c.simulation * cases, c.build * cases, cases)))
}

/// What a command will cost over the plan's jobs `which`: building the
/// cases, the runs' evaluations and hypervolumes (not for a merge), the
/// shards' fronts evaluated again (a merge), then the reference grids and
/// the validation (not for a shard). Realisation 0 of every road set is
/// built here, in `roads`, and timed.
pub(super) fn estimate(
    exp: &Experiment,
    jobs: &[Job],
    which: &[usize],
    roads: &RoadCache,
    stage: Stage,
) -> Result<Estimate> {
    let unit = hypervolume_unit_seconds();
    let mut parts = Vec::new();
    for (vi, v) in exp.variants.iter().enumerate() {
        // Per road set: the seconds of one evaluation (every case) and the cases.
        let (per_road, costs, cases): (Vec<f64>, Vec<RoadCost>, f64) = match &v.problem {
            Setup::Car(car) => {
                let cv = CarVariant { variant: v, car };
                let costs = cv
                    .car
                    .roads
                    .iter()
                    .map(|r| road_cost(exp, v, cv.car, r, roads))
                    .collect::<Result<Vec<_>>>()?;
                // Each load and speed a case, as long as its run lasts.
                let cases = cases_of(cv);
                let per_road = costs
                    .iter()
                    .map(|c| c.simulation * c.training * cases)
                    .collect();
                // Building every training case of every road set, before any run.
                let build: f64 = costs
                    .iter()
                    .map(|c| c.build * if c.random { c.training * cases } else { 1.0 })
                    .sum();
                if build > 1.0 {
                    let key = v.field(exp.declares_variants(), "scenarios.realisations");
                    parts.push(Part {
                        what: format!(
                            "`{key}` (building {:.0} cases of {} road sets)",
                            costs.iter().map(|c| c.training).sum::<f64>() * cases,
                            costs.len()
                        ),
                        key,
                        cpu_seconds: build,
                        also: Vec::new(),
                    });
                }
                (per_road, costs, cases)
            }
            Setup::Benchmark(b) => (vec![benchmark_seconds(b)], Vec::new(), 1.0),
        };
        for (a, alg) in v.algorithms.iter().enumerate() {
            let mine: Vec<&Job> = which
                .iter()
                .map(|&k| &jobs[k])
                .filter(|j| j.variant == vi && j.algorithm == a)
                .collect();
            if mine.is_empty() {
                continue;
            }
            let (population, generations) = alg.shape();
            let random = alg.kind() == AlgorithmKind::RandomSearch;
            let size = if random { "evaluations" } else { "generations" };
            if stage == Stage::Merge {
                // Every front point and selectable design of each run, at most
                // twice its population, evaluated again.
                let designs = 2.0 * population as f64;
                let key = algorithm_key(exp, v, a, "population");
                parts.push(Part {
                    what: format!(
                        "checking `{key}`'s fronts again ({} runs, up to {designs:.0} designs each)",
                        mine.len()
                    ),
                    cpu_seconds: mine.iter().map(|j| designs * per_road[j.road]).sum(),
                    key,
                    also: Vec::new(),
                });
                continue;
            }
            let (mut cpu, mut evaluations, mut hv) = (0.0, 0.0, 0.0);
            for j in &mine {
                let n = super::plan::budget(exp, j) as f64;
                evaluations += n;
                cpu += n * per_road[j.road];
                let front = hypervolume_front(random, n, population, v.n_obj());
                hv += (generations as f64 + 1.0) * hypervolume_work(front, v.n_obj()) * unit;
            }
            let key = algorithm_key(exp, v, a, size);
            parts.push(Part {
                what: format!(
                    "`{key}` ({evaluations:.0} evaluations over {} runs{})",
                    mine.len(),
                    if cases > 1.0 {
                        format!(", {cases:.0} cases each")
                    } else {
                        String::new()
                    }
                ),
                key,
                cpu_seconds: cpu,
                also: Vec::new(),
            });
            if hv > 0.01 * cpu {
                let key =
                    algorithm_key(exp, v, a, if random { "evaluations" } else { "population" });
                parts.push(Part {
                    what: format!(
                        "`{key}`'s exact hypervolumes ({} objectives, fronts of up to {:.0} points)",
                        v.n_obj(),
                        hypervolume_front(
                            random,
                            evaluations / mine.len() as f64,
                            population,
                            v.n_obj()
                        )
                    ),
                    key,
                    cpu_seconds: hv,
                    also: Vec::new(),
                });
            }
        }
        if stage == Stage::Shard {
            continue;
        }
        if let Some(r) = v.reference {
            let n_var = match v.benchmark() {
                Some(b) => b.n_var,
                None => v.car().map_or(0, |c| c.grouping.variables().len()),
            };
            let points = reference_points(r.grid, n_var);
            let key = v.field(exp.declares_variants(), "reference.grid");
            parts.push(Part {
                what: format!(
                    "`{key}` ({}^{n_var} grid points and their refinement, {} road sets)",
                    r.grid,
                    per_road.len()
                ),
                key,
                cpu_seconds: per_road.iter().map(|s| points * s).sum(),
                also: Vec::new(),
            });
        }
        if let (Some(val), Some(car)) = (&v.validation, v.car()) {
            let runs = jobs.iter().filter(|j| j.variant == vi).count() as f64;
            let designs = car.evaluated().len() as f64 + runs;
            // Each road set tuned on is validated on itself, or on every
            // road set `on` names (the base spec's, timed here too); a road
            // set that is not random has one realisation only.
            let on: Vec<RoadCost> = if val.on.is_empty() {
                costs.clone()
            } else {
                let base = exp
                    .base
                    .car()
                    .expect("validated on the base spec's road sets");
                let named: Vec<RoadCost> = val
                    .on
                    .iter()
                    .filter_map(|n| base.road(n))
                    .map(|r| road_cost(exp, v, car, r, roads))
                    .collect::<Result<_>>()?;
                (0..per_road.len()).flat_map(|_| named.clone()).collect()
            };
            let k = val.realisations as f64;
            let cpu: f64 = on
                .iter()
                .map(|c| {
                    // A fresh road per realisation and case, each simulated
                    // with every design.
                    let (k, build) = if c.random { (k, c.build) } else { (1.0, 0.0) };
                    k * cases * (designs * c.simulation + build)
                })
                .sum();
            let key = v.field(exp.declares_variants(), "validation.realisations");
            parts.push(Part {
                what: format!(
                    "`{key}` ({} realisations × {designs:.0} designs × {} road sets{}, each realisation a new road)",
                    val.realisations,
                    on.len(),
                    if cases > 1.0 {
                        format!(" × {cases:.0} cases")
                    } else {
                        String::new()
                    }
                ),
                key,
                cpu_seconds: cpu,
                also: Vec::new(),
            });
        }
    }
    // The verdict's common evaluation set: every design of every run, the
    // baseline and the named designs on the report road's realisations
    // under its loads and speeds.
    let conditions = exp.evaluation();
    if let (false, Some(val), Some(main), Some(cv)) = (
        stage == Stage::Shard,
        &exp.main().validation,
        exp.main().car(),
        conditions,
    ) {
        if let Some((per_design, build, cases)) = report_road_cost(exp, cv, roads)? {
            let designs = (main.evaluated().len() + jobs.len()) as f64;
            let key = exp
                .main()
                .field(exp.declares_variants(), "validation.realisations");
            parts.push(Part {
                what: format!(
                    "the verdict's evaluation set ({} realisations × {designs:.0} designs × {cases:.0} cases of `{}`)",
                    val.realisations,
                    exp.evaluation.as_ref().map_or(String::new(), |e| e.name())
                ),
                key,
                cpu_seconds: val.realisations as f64 * (designs * per_design + build),
                also: Vec::new(),
            });
        }
    }
    // The tolerance draws and the rounded designs: every variant's
    // median-seed pick per algorithm and road set, drawn `draws` times and
    // rounded to the catalogue steps, on the report road's realisations
    // (under the conditions above where a variant has them).
    let eval = conditions.or_else(|| exp.main().as_car());
    let draws = match (exp.tolerances, exp.round) {
        (None, None) => None,
        (t, r) => Some(t.map_or(0, |t| t.draws) + u64::from(r.is_some())),
    };
    if let (false, Some(n), Some(val), Some(cv)) =
        (stage == Stage::Shard, draws, &exp.main().validation, eval)
    {
        if let Some((per_design, build, cases)) = report_road_cost(exp, cv, roads)? {
            let picks: usize = exp
                .variants
                .iter()
                .filter_map(|v| v.car().map(|c| v.algorithms.len() * c.roads.len()))
                .sum();
            // Each pick and, at most, its run's two knees.
            let designs = (3 * picks * (n as usize + 1) + 1) as f64;
            let key = if exp.tolerances.is_some() {
                "tolerances.draws"
            } else {
                "round"
            };
            parts.push(Part {
                what: format!(
                    "`{key}` ({} × {picks} candidates × {} realisations × {cases:.0} cases)",
                    match (exp.tolerances, exp.round) {
                        (Some(t), Some(_)) => format!("{} draws and the rounded design", t.draws),
                        (Some(t), None) => format!("{} draws", t.draws),
                        _ => "the rounded design".to_string(),
                    },
                    val.realisations
                ),
                key: key.into(),
                cpu_seconds: val.realisations as f64 * (designs * per_design + build),
                also: vec![exp
                    .main()
                    .field(exp.declares_variants(), "validation.realisations")],
            });
        }
    }
    // The runs' knees: two designs a run on the report road's realisations,
    // under the evaluation set's conditions, else each validating variant's.
    if let (false, Some(val)) = (stage == Stage::Shard, &exp.main().validation) {
        let evaluators: Vec<(CarVariant, usize)> = match conditions {
            Some(cv) => vec![(cv, jobs.len())],
            None => exp
                .variants
                .iter()
                .enumerate()
                .filter(|(_, v)| v.validation.is_some())
                .filter_map(|(i, v)| {
                    v.as_car()
                        .map(|cv| (cv, jobs.iter().filter(|j| j.variant == i).count()))
                })
                .collect(),
        };
        let mut cpu = 0.0;
        let mut knees = 0;
        for (cv, runs) in evaluators {
            if let Some((per_design, build, _)) = report_road_cost(exp, cv, roads)? {
                let designs = (2 * runs + 1) as f64;
                cpu += val.realisations as f64 * (designs * per_design + build);
                knees += 2 * runs;
            }
        }
        if knees > 0 {
            parts.push(Part {
                what: format!(
                    "the runs' knees ({} realisations × {knees} designs)",
                    val.realisations
                ),
                key: exp
                    .main()
                    .field(exp.declares_variants(), "validation.realisations"),
                cpu_seconds: cpu,
                also: Vec::new(),
            });
        }
    }
    Ok(Estimate {
        parts,
        threads: rayon::current_num_threads(),
    })
}

/// What `evaluate` will cost: every named design and the baseline on every
/// road set of the base spec, one simulation each.
pub fn estimate_evaluate(design: Suspension, designs: usize, cases: &[Case], dt: f64) -> Estimate {
    let cpu: f64 = cases
        .iter()
        .map(|c| simulation_seconds(&c.excitation, &c.vehicle, dt, design, true) * designs as f64)
        .sum();
    Estimate {
        parts: vec![Part {
            key: "designs".into(),
            what: format!("`designs` ({designs} designs × {} road sets)", cases.len()),
            cpu_seconds: cpu,
            also: Vec::new(),
        }],
        threads: rayon::current_num_threads(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_a_person_says_them() {
        assert_eq!(duration(0.04), "40 ms");
        assert_eq!(duration(12.2), "12 s");
        assert_eq!(duration(210.0), "3.5 min");
        assert_eq!(duration(7560.0), "2.1 h");
        assert_eq!(duration(f64::INFINITY), "more than anyone waits");
    }

    #[test]
    fn hypervolume_work_grows_with_the_objectives_as_the_slicing_method_does() {
        assert_eq!(hypervolume_work(100.0, 3), 1e4);
        assert_eq!(hypervolume_work(100.0, 5), 1e8);
        assert!(hypervolume_work(100.0, 2) < 10.0);
    }

    #[test]
    fn the_reference_search_counts_its_grid_and_its_refinements_bound() {
        assert_eq!(reference_points(20, 4), 210_000.0);
        assert_eq!(reference_points(2, 2), 20_004.0);
        assert_eq!(reference_points(56, 4), 9_834_496.0 + 50_000.0);
        assert!(reference_points(usize::MAX, 40).is_infinite());
    }

    fn part(key: &str, cpu_seconds: f64, also: &[&str]) -> Part {
        Part {
            key: key.into(),
            what: format!("`{key}`"),
            cpu_seconds,
            also: also.iter().map(|k| k.to_string()).collect(),
        }
    }

    #[test]
    fn the_key_named_is_the_one_most_work_grows_with_not_the_largest_part() {
        // The tolerance draws are the largest single part, but they and the
        // validation both grow with the realisations: the realisations drive.
        let e = Estimate {
            parts: vec![
                part("validation.realisations", 3.0, &[]),
                part("tolerances.draws", 4.0, &["validation.realisations"]),
                part("algorithms[0].nsga2.generations", 2.0, &[]),
            ],
            threads: 2,
        };
        let (key, total, largest) = e.driver().unwrap();
        assert_eq!(
            (key, total, largest.key.as_str()),
            ("validation.realisations", 7.0, "tolerances.draws")
        );
        // Without the shared key the largest part names itself.
        let e = Estimate {
            parts: vec![
                part("a", 3.0, &[]),
                part("b", 4.0, &[]),
                part("c", f64::INFINITY, &[]),
            ],
            threads: 1,
        };
        let (key, total, _) = e.driver().unwrap();
        assert_eq!((key, total), ("b", 4.0));
        assert!(Estimate {
            parts: Vec::new(),
            threads: 1
        }
        .driver()
        .is_none());
    }
}
