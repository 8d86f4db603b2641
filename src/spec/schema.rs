//! The spec's schema: the serde types of every key as written, with their
//! defaults. Nothing here checks values ([`super::validate`]) or merges files
//! ([`super::layering`]); [`super::Experiment`] is what the rest of the program reads.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use serde_yaml::Mapping;

pub use crate::algorithms::AlgorithmSpec;
use crate::model::{Limits, Metric, Vehicle};
use crate::optim::select::SelectionRule;
use crate::problems::benchmark::BenchmarkKind;
use crate::problems::{Benchmark, Pairs};
use crate::road::RoadSpec;

/// Which problem a spec optimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProblemKind {
    /// The paper's full-car suspension design.
    #[default]
    FullCar,
    /// ZDT1 (30 variables, convex front).
    Zdt1,
    /// ZDT2 (30 variables, concave front).
    Zdt2,
    /// ZDT3 (30 variables, disconnected front).
    Zdt3,
    /// DTLZ2 (3 objectives, 12 variables).
    Dtlz2,
}

impl ProblemKind {
    /// The benchmark this names, or `None` for the full car.
    pub fn benchmark(self) -> Option<BenchmarkKind> {
        match self {
            ProblemKind::FullCar => None,
            ProblemKind::Zdt1 => Some(BenchmarkKind::Zdt1),
            ProblemKind::Zdt2 => Some(BenchmarkKind::Zdt2),
            ProblemKind::Zdt3 => Some(BenchmarkKind::Zdt3),
            ProblemKind::Dtlz2 => Some(BenchmarkKind::Dtlz2),
        }
    }
}

/// Duration and time step of every simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Simulation {
    /// Simulated time `T` in s.
    pub duration: f64,
    /// Time step in s.
    pub dt: f64,
}

impl Default for Simulation {
    fn default() -> Self {
        Simulation {
            duration: 15.0,
            dt: 0.001,
        }
    }
}

impl Simulation {
    /// Number of steps: `duration / dt`, rounded.
    pub fn steps(&self) -> usize {
        (self.duration / self.dt).round() as usize
    }

    /// Number of steps at `speed` for a car written at `written` m/s: every
    /// speed drives the same distance, `written × duration`, and lasts that
    /// distance over its speed, rounded to whole steps (CONTRACT.md, "The
    /// verdict, machine-readable"); at the written speed, [`Simulation::steps`].
    pub fn steps_at(&self, written: f64, speed: f64) -> usize {
        if speed == written {
            self.steps()
        } else {
            (written * self.duration / speed / self.dt).round() as usize
        }
    }

    /// How long a run at `speed` lasts, s: [`Simulation::steps_at`] × dt.
    pub fn duration_at(&self, written: f64, speed: f64) -> f64 {
        if speed == written {
            self.duration
        } else {
            self.steps_at(written, speed) as f64 * self.dt
        }
    }
}

/// Bounds of the design variables by kind.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Bounds {
    /// Spring stiffness range `[low, high]` in N/m.
    pub stiffness: [f64; 2],
    /// Damping range `[low, high]` in Ns/m.
    pub damping: [f64; 2],
    /// Anti-roll bar range `[low, high]` in N/m: given, the front and rear
    /// bars are design variables (`front_anti_roll_bar`, `rear_anti_roll_bar`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub anti_roll_bar: Option<[f64; 2]>,
    /// Rebound-ratio range `[low, high]`: given, the front and rear dampers'
    /// rebound ratios are design variables (`front_rebound_ratio`,
    /// `rear_rebound_ratio`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rebound_ratio: Option<[f64; 2]>,
}

impl Bounds {
    /// Each variable's lower and upper bound, in `variables`' order.
    pub fn of_variables(&self, variables: &[String]) -> (Vec<f64>, Vec<f64>) {
        variables
            .iter()
            .map(|v| {
                let [lo, hi] = self.of_variable(v).0;
                (lo, hi)
            })
            .unzip()
    }

    /// The range of a design variable by its name, and the `bounds` key that sets it.
    pub fn of_variable(&self, name: &str) -> ([f64; 2], &'static str) {
        if name.contains("rebound_ratio") {
            (
                self.rebound_ratio.unwrap_or([1.0, 1.0]),
                "bounds.rebound_ratio",
            )
        } else if name.contains("anti_roll_bar") {
            (
                self.anti_roll_bar.unwrap_or([0.0, 0.0]),
                "bounds.anti_roll_bar",
            )
        } else if name.contains("damping") {
            (self.damping, "bounds.damping")
        } else {
            (self.stiffness, "bounds.stiffness")
        }
    }
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds {
            stiffness: [20_000.0, 60_000.0],
            damping: [1_000.0, 5_000.0],
            anti_roll_bar: None,
            rebound_ratio: None,
        }
    }
}

/// The published study the experiment reproduces: which of `designs:` is its
/// published design, and its Table 1, shown beside the regenerated one.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperTable {
    /// The key of `designs:` that is the paper's published design.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design: Option<String>,
    /// Published baseline values by metric.
    #[serde(default)]
    pub baseline: BTreeMap<String, f64>,
    /// Published optimised values by metric.
    #[serde(default)]
    pub optimized: BTreeMap<String, f64>,
    /// Published improvements in % by metric.
    #[serde(default)]
    pub improvement: BTreeMap<String, f64>,
}

/// The `validation:` block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Validation {
    /// Realisations r = 1 … R of each road set, each random segment drawing
    /// its phases from the stream of (its seed, r).
    pub realisations: u64,
    /// Road sets of the spec (by name) to validate on instead of the ones
    /// optimised on: how a design tuned to a stationary road set meets
    /// sampled ones. Empty: each road set optimised on (stationary ones skipped).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub on: Vec<String>,
}

/// The `reference:` block: the reference front of each of a variant's road
/// sets, from a grid over the design variables' bounds, refined and joined
/// with every run's final front.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// Grid values per design variable, the bounds included (at least 2).
    pub grid: usize,
}

/// The `slurm:` block: `sbatch` settings of the job array (flags of `slurm`
/// take precedence).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlurmSpec {
    /// `--partition` of every job.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub partition: Option<String>,
    /// `--time` of every job (Slurm's format, `HH:MM:SS`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time: Option<String>,
    /// `--cpus-per-task` of each array task, and the threads it runs (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpus_per_task: Option<usize>,
    /// Further `#SBATCH` lines, verbatim (`--account=x`, `--mem=4G`).
    #[serde(default)]
    pub options: Vec<String>,
}

impl SlurmSpec {
    /// These settings where given, the spec's block's elsewhere; options of both.
    pub fn over(&self, spec: Option<&SlurmSpec>) -> SlurmSpec {
        let base = spec.cloned().unwrap_or_default();
        SlurmSpec {
            partition: self.partition.clone().or(base.partition),
            time: self.time.clone().or(base.time),
            cpus_per_task: self.cpus_per_task.or(base.cpus_per_task),
            options: base
                .options
                .into_iter()
                .chain(self.options.clone())
                .collect(),
        }
    }
}

/// Options of the report.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReportOptions {
    /// Time window `[start, end]` in s of Fig. 5's enlarged detail; omitted: around
    /// the baseline's largest tire deflection.
    pub detail: Option<[f64; 2]>,
    /// The road set the time-history figures show; omitted: the first.
    pub road: Option<String>,
}

/// Manufacturing tolerances of the design the verdict names (`tolerances:`):
/// each draw multiplies every design variable by an independent uniform factor
/// in 1 ± its tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerances {
    /// Relative tolerance of every spring (0.05: ±5 %).
    #[serde(default)]
    pub stiffness: f64,
    /// Relative tolerance of every damper.
    #[serde(default)]
    pub damping: f64,
    /// How many draws.
    #[serde(default = "default_draws")]
    pub draws: u64,
}

fn default_draws() -> u64 {
    200
}

/// Catalogue steps the verdict's candidates are rounded to (`round:`), each
/// variable to the nearest multiple of its step: what a supplier can build.
/// A step left out leaves those variables as they are.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rounding {
    /// Springs and anti-roll bars, N/m (500: to the nearest 500 N/m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// Dampers, Ns/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
    /// Rebound ratios (0.25: to the nearest quarter).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rebound_ratio: Option<f64>,
}

impl Rounding {
    /// The step of the design variable `name` (its grouping's name), if
    /// that kind of variable is rounded.
    pub fn step_of(&self, name: &str) -> Option<f64> {
        if name.contains("rebound_ratio") {
            self.rebound_ratio
        } else if name.contains("damping") {
            self.damping
        } else {
            self.stiffness
        }
    }

    /// `x` (the variables named `names`) rounded to the catalogue steps.
    pub fn round(&self, names: &[String], x: &[f64]) -> Vec<f64> {
        names
            .iter()
            .zip(x)
            .map(|(n, v)| match self.step_of(n) {
                Some(step) => (v / step).round() * step,
                None => *v,
            })
            .collect()
    }
}

/// How the verdict decides (`verdict:`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VerdictOptions {
    /// The practical margin, in %: a candidate is built only when every
    /// objective's delivered 95 % interval lies at least this far above zero.
    pub margin: f64,
    /// The variant whose loads and speeds every candidate is evaluated
    /// under; without it, the union of every variant's that has several.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub on: Option<String>,
}

impl Default for VerdictOptions {
    fn default() -> Self {
        VerdictOptions {
            margin: 0.5,
            on: None,
        }
    }
}

/// Engineering targets the report checks every design against, each a
/// range `[low, high]`: textbook guides, not laws, so only reported.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Targets {
    /// Each axle's ride frequency, Hz.
    pub ride_frequency: Option<[f64; 2]>,
    /// Each axle's damping ratio.
    pub damping_ratio: Option<[f64; 2]>,
    /// The rear's ride frequency over the front's.
    pub frequency_ratio: Option<[f64; 2]>,
}

/// A spec as written, after defaults: everything about one experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// Another spec this one extends, relative to this file: its keys, with this
    /// file's keys merged over them (mappings key by key, anything else replaced).
    #[serde(default, skip_serializing)]
    pub extends: Option<PathBuf>,
    /// Name of the experiment: results go to `results/<name>/`, the report to `reports/<name>/`.
    pub name: String,
    /// What the experiment is for.
    #[serde(default)]
    pub description: String,
    /// The problem.
    #[serde(default)]
    pub problem: ProblemKind,
    /// Number of variables of a benchmark problem (standard size if omitted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n_var: Option<usize>,
    /// Number of objectives of DTLZ2 (3 if omitted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n_obj: Option<usize>,
    /// A benchmark's factor per objective: each objective is multiplied by it
    /// before the optimiser sees it (all 1 if omitted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objective_scale: Option<Vec<f64>>,
    /// Vehicle parameters; omitted ones keep the paper's values.
    #[serde(default)]
    pub vehicle: Vehicle,
    /// Duration and time step.
    #[serde(default)]
    pub simulation: Simulation,
    /// The road sets.
    #[serde(default)]
    pub roads: Vec<RoadSpec>,
    /// How springs and dampers are paired into design variables.
    #[serde(default)]
    pub grouping: Pairs,
    /// Bounds of the design variables.
    #[serde(default)]
    pub bounds: Bounds,
    /// The metrics minimised, in order.
    #[serde(default = "default_objectives")]
    pub objectives: Vec<Metric>,
    /// Limits a feasible design respects.
    #[serde(default)]
    pub constraints: Limits,
    /// The optimisers compared.
    #[serde(default)]
    pub algorithms: Vec<AlgorithmSpec>,
    /// Random seeds; each algorithm runs once per seed on each road set.
    #[serde(default = "default_seeds")]
    pub seeds: Vec<u64>,
    /// How one design is chosen from each front.
    #[serde(default)]
    pub selection: SelectionRule,
    /// The design improvements are measured against (default: the paper's baseline).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub baseline: Option<BTreeMap<String, f64>>,
    /// Named designs to simulate and compare, by variable name of any grouping.
    #[serde(default)]
    pub designs: Mapping,
    /// The published study: its design's name and its Table 1 (none: no paper columns).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paper: Option<PaperTable>,
    /// Hypervolume reference point in baseline-normalised units (1.5 per objective if omitted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hypervolume_reference: Option<Vec<f64>>,
    /// The committed expectations `check` compares against, relative to the spec
    /// (default: `<spec name>.expected.yaml` beside the spec).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expectations: Option<PathBuf>,
    /// Report options.
    #[serde(default)]
    pub report: ReportOptions,
    /// Out-of-sample validation: every selected design, the baseline and every
    /// named design simulated on fresh realisations of each road set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<Validation>,
    /// Manufacturing tolerances the verdict's candidates are drawn within.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerances: Option<Tolerances>,
    /// Catalogue steps the verdict's candidates are rounded to and evaluated at.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub round: Option<Rounding>,
    /// How the verdict decides between building a candidate and keeping the
    /// baseline (not part of what results depend on, so not in the hash: the
    /// report decides again from the same results).
    #[serde(default, skip_serializing)]
    pub verdict: Option<VerdictOptions>,
    /// One design for many conditions: realisations, loads and speeds, and
    /// the statistic over them that the optimiser minimises.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenarios: Option<super::scenarios::ScenariosSpec>,
    /// The reference front each road set's runs are measured against.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<ReferenceSpec>,
    /// Engineering targets the report checks (ride frequency, damping ratio,
    /// frequency ratio per axle).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub targets: Option<Targets>,
    /// How `slurm` writes its job scripts (not part of what results depend on).
    #[serde(default, skip_serializing)]
    pub slurm: Option<SlurmSpec>,
    /// Named variants, each a mapping of keys that override this spec.
    #[serde(default, skip_serializing_if = "Mapping::is_empty")]
    pub variants: Mapping,
}

fn default_objectives() -> Vec<Metric> {
    vec![Metric::J1, Metric::J2, Metric::J3]
}

fn default_seeds() -> Vec<u64> {
    vec![1]
}

impl Spec {
    /// The benchmark problem this spec names, at the size it gives; `None` for the car.
    pub fn benchmark(&self) -> Option<Benchmark> {
        let kind = self.problem.benchmark()?;
        let std = Benchmark::standard(kind);
        Some(Benchmark {
            kind,
            n_var: self.n_var.unwrap_or(std.n_var),
            n_obj: self.n_obj.unwrap_or(std.n_obj),
            scale: self.objective_scale.clone().unwrap_or_default(),
        })
    }

    /// The paper's published design's name, when the spec names one (`paper.design`).
    pub fn published_design(&self) -> Option<&str> {
        self.paper.as_ref()?.design.as_deref()
    }
}
