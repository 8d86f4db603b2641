//! The experiment spec: the YAML schema with its defaults, `--set` overrides,
//! variants, and validation with errors that name the file, the field (with
//! line and column where known) and what was expected.

mod locate;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_yaml::{Mapping, Value};

pub use crate::algorithms::AlgorithmSpec;
use crate::error::{Error, Result};
use crate::model::{Limits, Metric, Suspension, Vehicle};
use crate::optim::select::SelectionRule;
use crate::problems::benchmark::BenchmarkKind;
use crate::problems::{Benchmark, Grouping};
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
}

/// Bounds of the design variables by kind.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Bounds {
    /// Spring stiffness range `[low, high]` in N/m.
    pub stiffness: [f64; 2],
    /// Damping range `[low, high]` in Ns/m.
    pub damping: [f64; 2],
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds {
            stiffness: [20_000.0, 60_000.0],
            damping: [1_000.0, 5_000.0],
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
    /// Realisations r = 1 … R of each road set, each random segment re-seeded
    /// with its seed + r.
    pub realisations: u64,
    /// Road sets of the spec (by name) to validate on instead of the ones
    /// optimised on: how a design tuned to a stationary road set meets
    /// sampled ones. Empty: each road set optimised on (stationary ones skipped).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub on: Vec<String>,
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
    /// Vehicle parameters; omitted ones keep the paper's values.
    #[serde(default)]
    pub vehicle: Vehicle,
    /// Duration and time step.
    #[serde(default)]
    pub simulation: Simulation,
    /// The road sets.
    #[serde(default)]
    pub roads: Vec<RoadSpec>,
    /// How springs and dampers are grouped into design variables.
    #[serde(default)]
    pub grouping: Grouping,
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

/// One variant of an experiment, fully resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Variant {
    /// The variant's name (`main` when the spec declares none).
    pub name: String,
    /// The spec with the variant's overrides applied (and no variants of its own).
    pub spec: Spec,
}

/// A named design resolved to a suspension.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedDesign {
    /// Its name in the spec.
    pub name: String,
    /// The spring and damper values.
    pub suspension: Suspension,
}

/// A loaded experiment: where it came from, the base spec and its variants.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// The spec file.
    pub path: PathBuf,
    /// The spec as loaded (after `--set`).
    pub spec: Spec,
    /// The variants to run, in the spec's order.
    pub variants: Vec<Variant>,
}

impl Experiment {
    /// Loads, overrides, validates and expands a spec file.
    pub fn load(path: &Path, overrides: &[String]) -> Result<Experiment> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::from_text(path, &text, overrides)
    }

    /// The same from the file's text (`path` names it in errors and anchors relative paths).
    pub fn from_text(path: &Path, text: &str, overrides: &[String]) -> Result<Experiment> {
        let mut sources = Sources::default();
        let mut value = resolve(path, text, &mut sources)?;
        let spec: Spec = if overrides.is_empty() {
            parse_value(value.clone()).map_err(|e| yaml_error(path, e, None))?
        } else {
            for o in overrides {
                apply_override(&mut value, o)
                    .map_err(|m| Error::input(path, Some(&format!("--set {o}")), m))?;
            }
            parse_value(value.clone()).map_err(|e| yaml_error(path, e, Some("after --set: ")))?
        };
        validate(&spec, &sources)?;
        if let Some(r) = &spec.report.road {
            if !spec.roads.iter().any(|x| &x.name == r) {
                return Err(sources.error(
                    "report.road",
                    format!("expected the name of a road set, got `{r}`"),
                ));
            }
        }
        let mut variants = Vec::new();
        if spec.variants.is_empty() {
            variants.push(Variant {
                name: "main".into(),
                spec: spec.clone(),
            });
        } else {
            let mut base = value.clone();
            if let Value::Mapping(m) = &mut base {
                m.remove("variants");
            }
            for (k, v) in &spec.variants {
                let name = k
                    .as_str()
                    .ok_or_else(|| {
                        Error::input(path, Some("variants"), "expected variant names as strings")
                    })?
                    .to_string();
                let field = format!("variants.{name}");
                if !valid_name(&name) {
                    return Err(sources.error(
                        &field,
                        "expected a name of letters, digits, `_` and `-`".into(),
                    ));
                }
                let mut merged = base.clone();
                match v {
                    Value::Mapping(over) => {
                        if over.contains_key("variants")
                            || over.contains_key("name")
                            || over.contains_key("extends")
                        {
                            return Err(sources.error(
                                &field,
                                "a variant may not set `name`, `extends` or `variants`".into(),
                            ));
                        }
                        let mut over = over.clone();
                        resolve_names(&base, &mut over, "roads", "road set", |r| {
                            r.get("name").and_then(Value::as_str).map(str::to_owned)
                        })
                        .map_err(|m| sources.error(&format!("{field}.roads"), m))?;
                        resolve_names(&base, &mut over, "algorithms", "algorithm", |a| {
                            a.as_mapping()
                                .filter(|m| m.len() == 1)
                                .and_then(|m| m.keys().next())
                                .and_then(Value::as_str)
                                .map(str::to_owned)
                        })
                        .map_err(|m| sources.error(&format!("{field}.algorithms"), m))?;
                        merge(&mut merged, &Value::Mapping(over));
                    }
                    Value::Null => {}
                    _ => {
                        return Err(
                            sources.error(&field, "expected a mapping of keys to override".into())
                        )
                    }
                }
                let vspec: Spec = parse_value(merged)
                    .map_err(|e| yaml_error(path, e, Some(&format!("{field}: "))))?;
                validate(&vspec, &sources).map_err(|e| match e {
                    Error::Input {
                        file,
                        field: f,
                        message,
                    } => Error::Input {
                        file,
                        field: Some(format!("{field} → {}", f.unwrap_or_default())),
                        message,
                    },
                    other => other,
                })?;
                variants.push(Variant { name, spec: vspec });
            }
        }
        for v in &variants {
            let Some(val) = &v.spec.validation else {
                continue;
            };
            let field = if spec.variants.is_empty() {
                "validation.on".to_string()
            } else {
                format!("variants.{} → validation.on", v.name)
            };
            for name in &val.on {
                match spec.roads.iter().find(|r| &r.name == name) {
                    None => {
                        let names: Vec<&str> = spec.roads.iter().map(|r| r.name.as_str()).collect();
                        return Err(sources.error(
                            &field,
                            format!(
                                "`{name}` is not a road set of the spec; expected one of {}",
                                names.join(", ")
                            ),
                        ));
                    }
                    Some(r) if r.stationary.is_some() => {
                        return Err(sources.error(
                            &field,
                            format!(
                                "`{name}` is stationary: it has no realisations to validate on; \
                                 expected a sampled road set"
                            ),
                        ))
                    }
                    Some(_) => {}
                }
            }
        }
        Ok(Experiment {
            path: path.to_path_buf(),
            spec,
            variants,
        })
    }

    /// The folder relative paths in the spec are taken from.
    pub fn base_dir(&self) -> PathBuf {
        self.path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
    }

    /// The expectations file `check` reads.
    pub fn expectations_path(&self) -> PathBuf {
        match &self.spec.expectations {
            Some(p) => self.base_dir().join(p),
            None => self
                .base_dir()
                .join(format!("{}.expected.yaml", self.spec.name)),
        }
    }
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
        })
    }

    /// The paper's published design's name, when the spec names one (`paper.design`).
    pub fn published_design(&self) -> Option<&str> {
        self.paper.as_ref()?.design.as_deref()
    }

    /// The baseline design: the spec's `baseline`, or the paper's 35 000 N/m and 1 500 Ns/m.
    pub fn baseline_design(&self, path: &Path) -> Result<Suspension> {
        match &self.baseline {
            None => Ok(Suspension::baseline()),
            Some(m) => design_from_map(m, path, "baseline"),
        }
    }

    /// The named designs in the spec's order.
    pub fn named_designs(&self, path: &Path) -> Result<Vec<NamedDesign>> {
        let mut out = Vec::new();
        for (k, v) in &self.designs {
            let name = k.as_str().ok_or_else(|| {
                Error::input(path, Some("designs"), "expected design names as strings")
            })?;
            let field = format!("designs.{name}");
            let map: BTreeMap<String, f64> = serde_yaml::from_value(v.clone()).map_err(|e| {
                Error::input(
                    path,
                    Some(&field),
                    format!("expected a mapping of variable names to numbers: {e}"),
                )
            })?;
            out.push(NamedDesign {
                name: name.to_string(),
                suspension: design_from_map(&map, path, &field)?,
            });
        }
        Ok(out)
    }
}

/// Deserialises YAML text with enums written as one-key mappings (`- flat: {length: 3}`).
pub fn parse_str<T: serde::de::DeserializeOwned>(
    text: &str,
) -> std::result::Result<T, serde_yaml::Error> {
    serde_yaml::with::singleton_map_recursive::deserialize(serde_yaml::Deserializer::from_str(text))
}

/// The same from a YAML tree.
pub fn parse_value<T: serde::de::DeserializeOwned>(
    value: Value,
) -> std::result::Result<T, serde_yaml::Error> {
    serde_yaml::with::singleton_map_recursive::deserialize(value)
}

fn valid_name(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// A design from variable values, by matching its keys to a grouping's variables.
fn design_from_map(map: &BTreeMap<String, f64>, path: &Path, field: &str) -> Result<Suspension> {
    let keys: Vec<&String> = map.keys().collect();
    for g in Grouping::ALL {
        let mut vars = g.variables();
        vars.sort();
        if vars.iter().collect::<Vec<_>>() == keys {
            let x: Vec<f64> = g.variables().iter().map(|v| map[v]).collect();
            let s = g.suspension(&x);
            s.validate()
                .map_err(|m| Error::input(path, Some(field), m))?;
            return Ok(s);
        }
    }
    Err(Error::input(
        path,
        Some(field),
        format!(
            "expected the variables of one grouping, e.g. front_stiffness, rear_stiffness, front_damping, rear_damping \
             (or stiffness, damping; left_…/right_…; stiffness_1…4, damping_1…4); got {}",
            keys.iter().map(|k| k.as_str()).collect::<Vec<_>>().join(", ")
        ),
    ))
}

/// Turns a YAML error into an input error naming the file, with its line and column.
fn yaml_error(path: &Path, e: serde_yaml::Error, prefix: Option<&str>) -> Error {
    let field = e
        .location()
        .map(|l| format!("line {} column {}", l.line(), l.column()));
    let msg = e.to_string();
    // The parser appends " at line L column C"; the field already says it.
    let msg = match msg.rfind(" at line ") {
        Some(i) if field.is_some() => msg[..i].to_string(),
        _ => msg,
    };
    Error::input(
        path,
        field.as_deref(),
        format!("{}{msg}", prefix.unwrap_or("")),
    )
}

/// Sets `key.path=value` in a YAML tree; numeric segments index sequences.
pub fn apply_override(root: &mut Value, assignment: &str) -> std::result::Result<(), String> {
    let (path, raw) = assignment
        .split_once('=')
        .ok_or("expected key.path=value")?;
    if path.is_empty() {
        return Err("expected key.path=value".into());
    }
    let value: Value = serde_yaml::from_str(raw)
        .map_err(|e| format!("the value `{raw}` is not valid YAML: {e}"))?;
    let mut cur = root;
    let segments: Vec<&str> = path.split('.').collect();
    for (i, seg) in segments.iter().enumerate() {
        let last = i + 1 == segments.len();
        if cur.is_null() {
            // A key that is not written yet: make room for it.
            *cur = Value::Mapping(Mapping::new());
        }
        cur = match cur {
            Value::Sequence(s) => {
                let idx: usize = seg
                    .parse()
                    .map_err(|_| format!("`{seg}` indexes a list: expected a number"))?;
                let len = s.len();
                s.get_mut(idx)
                    .ok_or_else(|| format!("index {idx} is past the end of a list of {len}"))?
            }
            Value::Mapping(m) => {
                if !m.contains_key(*seg) {
                    m.insert(
                        Value::String(seg.to_string()),
                        if last {
                            Value::Null
                        } else {
                            Value::Mapping(Mapping::new())
                        },
                    );
                }
                m.get_mut(*seg).expect("just inserted")
            }
            _ => {
                return Err(format!(
                    "`{}` is a value, not a mapping or list",
                    segments[..i].join(".")
                ))
            }
        };
    }
    *cur = value;
    Ok(())
}

/// In a variant, `roads: [a, b]` names road sets of the base spec and
/// `algorithms: [nsga2]` its algorithms (with their budgets): replace each name
/// by the base's entry of that name, so budgets and roads are written once.
fn resolve_names(
    base: &Value,
    over: &mut Mapping,
    key: &str,
    what: &str,
    name_of: impl Fn(&Value) -> Option<String>,
) -> std::result::Result<(), String> {
    let Some(Value::Sequence(list)) = over.get_mut(key) else {
        return Ok(());
    };
    let defined = base
        .get(key)
        .and_then(Value::as_sequence)
        .cloned()
        .unwrap_or_default();
    for item in list.iter_mut() {
        if let Value::String(name) = item {
            let found = defined
                .iter()
                .find(|r| name_of(r).as_deref() == Some(name.as_str()));
            *item = found.cloned().ok_or_else(|| {
                let names: Vec<String> = defined.iter().filter_map(&name_of).collect();
                format!(
                    "`{name}` is not {} {what} of the spec; expected one of {}",
                    if what.starts_with('a') { "an" } else { "a" },
                    names.join(", ")
                )
            })?;
        }
    }
    Ok(())
}

/// The spec files an experiment was read from, the extending file first, so
/// that an error found after merging names the file and line that wrote the key.
#[derive(Debug, Default)]
struct Sources {
    files: Vec<(PathBuf, String)>,
}

impl Sources {
    /// An input error at `field`, located in the first file that writes it.
    fn error(&self, field: &str, message: String) -> Error {
        for (path, text) in &self.files {
            if let Some((l, c)) = locate::locate(text, field) {
                return Error::input(
                    path,
                    Some(&format!("{field} (line {l} column {c})")),
                    message,
                );
            }
        }
        let path = self.files.first().map(|f| f.0.clone()).unwrap_or_default();
        Error::input(path, Some(field), message)
    }
}

/// Reads a spec's text as YAML, checks it on its own (so errors carry its line
/// and column), and merges it over the spec it `extends`, recursively.
fn resolve(path: &Path, text: &str, sources: &mut Sources) -> Result<Value> {
    // Parse once straight from the text so that errors carry line and column.
    let own: Spec = parse_str(text).map_err(|e| yaml_error(path, e, None))?;
    let mut value: Value = serde_yaml::from_str(text).map_err(|e| yaml_error(path, e, None))?;
    sources.files.push((path.to_path_buf(), text.to_string()));
    let Some(parent) = own.extends else {
        return Ok(value);
    };
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let base_path = dir.join(&parent);
    let field = || {
        locate::locate(text, "extends")
            .map(|(l, c)| format!("extends (line {l} column {c})"))
            .unwrap_or_else(|| "extends".into())
    };
    let canonical = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    if sources
        .files
        .iter()
        .any(|(p, _)| canonical(p) == canonical(&base_path))
    {
        return Err(Error::input(
            path,
            Some(&field()),
            format!("`{}` extends itself through a cycle", parent.display()),
        ));
    }
    let base_text = std::fs::read_to_string(&base_path).map_err(|e| {
        Error::input(
            path,
            Some(&field()),
            format!("cannot read `{}`: {e}", base_path.display()),
        )
    })?;
    let mut base = resolve(&base_path, &base_text, sources)?;
    let base_dir = base_path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    if let Value::Mapping(m) = &mut base {
        // The extending spec is its own experiment: its own name and expectations.
        m.remove("name");
        m.remove("expectations");
        m.remove("extends");
        // Road files stay relative to the spec that names them.
        if canonical(&base_dir) != canonical(&dir) {
            if let Some(Value::Sequence(roads)) = m.get_mut("roads") {
                for r in roads {
                    if let Some(Value::String(f)) = r.get_mut("file") {
                        if Path::new(f.as_str()).is_relative() {
                            *f = canonical(&base_dir).join(&*f).display().to_string();
                        }
                    }
                }
            }
        }
    }
    if let Value::Mapping(m) = &mut value {
        m.remove("extends");
        // An extending spec that lists variants runs those, not the base's too.
        if m.contains_key("variants") {
            if let Value::Mapping(b) = &mut base {
                b.remove("variants");
            }
        }
    }
    merge(&mut base, &value);
    Ok(base)
}

/// Merges `over` into `base`: mappings key by key, anything else replaced.
fn merge(base: &mut Value, over: &Value) {
    match (base, over) {
        (Value::Mapping(b), Value::Mapping(o)) => {
            for (k, v) in o {
                match b.get_mut(k) {
                    Some(bv) => merge(bv, v),
                    None => {
                        b.insert(k.clone(), v.clone());
                    }
                }
            }
        }
        (b, o) => *b = o.clone(),
    }
}

/// A spring or damper value must be a finite positive number.
fn check_design_value(var: &str, v: f64) -> std::result::Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        let unit = if var.contains("damping") {
            "Ns/m"
        } else {
            "N/m"
        };
        Err(format!("expected a finite positive {unit} value, got {v}"))
    }
}

/// Checks every value serde cannot: signs, ranges, consistency.
fn validate(spec: &Spec, sources: &Sources) -> Result<()> {
    let path = sources.files[0].0.as_path();
    // The number of objectives the optimisers will see.
    let n_obj = match spec.problem.benchmark() {
        None => spec.objectives.len(),
        Some(kind) => spec.n_obj.unwrap_or(Benchmark::standard(kind).n_obj),
    };
    let err = |field: &str, msg: String| Err(sources.error(field, msg));
    if !valid_name(&spec.name) {
        return err(
            "name",
            format!(
                "expected a name of letters, digits, `_` and `-` (it names folders), got `{}`",
                spec.name
            ),
        );
    }
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if let Err((field, v)) = spec.vehicle.validate() {
        return err(
            &format!("vehicle.{field}"),
            format!("expected a finite positive number, got {v}"),
        );
    }
    for (f, v) in [
        ("simulation.duration", spec.simulation.duration),
        ("simulation.dt", spec.simulation.dt),
    ] {
        if !positive(v) {
            return err(
                f,
                format!("expected a finite positive number of seconds, got {v}"),
            );
        }
    }
    if spec.simulation.dt > spec.simulation.duration {
        return err(
            "simulation.dt",
            format!(
                "expected a step no longer than the duration ({} s), got {} s",
                spec.simulation.duration, spec.simulation.dt
            ),
        );
    }
    let steps = spec.simulation.duration / spec.simulation.dt;
    if (steps - steps.round()).abs() > 1e-6 * steps {
        return err(
            "simulation.dt",
            format!(
                "expected a step that divides the duration ({} s) into whole steps, got {} s",
                spec.simulation.duration, spec.simulation.dt
            ),
        );
    }
    if steps > 1e8 {
        return err(
            "simulation.dt",
            format!("{steps:.0} steps is more than this tool simulates (10⁸)"),
        );
    }
    for (kind, b) in [
        ("stiffness", spec.bounds.stiffness),
        ("damping", spec.bounds.damping),
    ] {
        if !(positive(b[0]) && positive(b[1]) && b[0] < b[1]) {
            return err(
                &format!("bounds.{kind}"),
                format!(
                    "expected [low, high] with 0 < low < high, got [{}, {}]",
                    b[0], b[1]
                ),
            );
        }
    }
    let l = &spec.constraints;
    for (f, v) in [
        ("max_suspension_travel", l.max_suspension_travel),
        ("max_roll", l.max_roll),
        ("max_pitch", l.max_pitch),
    ] {
        if !positive(v) {
            return err(
                &format!("constraints.{f}"),
                format!("expected a finite positive limit, got {v}"),
            );
        }
    }
    if spec.seeds.is_empty() {
        return err("seeds", "expected at least one seed".into());
    }
    let mut seen = std::collections::BTreeSet::new();
    for s in &spec.seeds {
        if !seen.insert(s) {
            return err("seeds", format!("seed {s} appears twice"));
        }
    }
    for (i, a) in spec.algorithms.iter().enumerate() {
        if let Err(m) = a.validate(n_obj) {
            return err(&format!("algorithms[{i}].{}", a.name()), m);
        }
    }
    let mut names = std::collections::BTreeSet::new();
    for a in &spec.algorithms {
        if !names.insert(a.name()) {
            return err(
                "algorithms",
                format!("`{}` appears twice; give one entry per algorithm", a.name()),
            );
        }
    }
    if let SelectionRule::Weights(w) = &spec.selection {
        if w.len() != n_obj || w.iter().any(|v| !v.is_finite() || *v < 0.0) {
            return err(
                "selection.weights",
                format!("expected {} non-negative weights, one per objective", n_obj),
            );
        }
    }
    if spec.problem != ProblemKind::FullCar && spec.hypervolume_reference.is_some() {
        return err(
            "hypervolume_reference",
            "benchmark problems use the standard reference point, 1.1 in every objective".into(),
        );
    }
    if let Some(r) = &spec.hypervolume_reference {
        if r.len() != n_obj || r.iter().any(|v| !positive(*v)) {
            return err(
                "hypervolume_reference",
                format!("expected {} positive numbers, one per objective", n_obj),
            );
        }
    }
    match spec.problem {
        ProblemKind::FullCar => {
            if spec.objectives.is_empty() {
                return err("objectives", "expected at least one objective".into());
            }
            let mut seen = std::collections::BTreeSet::new();
            for o in &spec.objectives {
                if !seen.insert(o.name()) {
                    return err("objectives", format!("`{}` appears twice", o.name()));
                }
            }
            if spec.roads.is_empty() {
                return err(
                    "roads",
                    "expected at least one road set for the full-car problem".into(),
                );
            }
            let mut seen = std::collections::BTreeSet::new();
            for (i, r) in spec.roads.iter().enumerate() {
                if !valid_name(&r.name) {
                    return err(
                        &format!("roads[{i}].name"),
                        format!(
                            "expected a name of letters, digits, `_` and `-`, got `{}`",
                            r.name
                        ),
                    );
                }
                if !seen.insert(r.name.as_str()) {
                    return err(
                        &format!("roads[{i}].name"),
                        format!("`{}` names two road sets", r.name),
                    );
                }
                if let Some(st) = &r.stationary {
                    if r.file.is_some() || !r.segments.is_empty() || !r.events.is_empty() {
                        return err(
                            &format!("roads[{i}].stationary"),
                            "a stationary road set stands alone: expected no `file`, `segments` or `events` beside it".into(),
                        );
                    }
                    if let Err(Error::Input { field, message, .. }) = st.road(path, i) {
                        return err(&field.unwrap_or_default(), message);
                    }
                }
            }
            // Every design value, named as the user wrote it.
            let mut designs: Vec<(String, &Value)> = Vec::new();
            if let Some(b) = &spec.baseline {
                for (k, v) in b {
                    check_design_value(k, *v).or_else(|m| err(&format!("baseline.{k}"), m))?;
                }
            }
            for (name, d) in &spec.designs {
                if let (Some(name), Value::Mapping(vars)) = (name.as_str(), d) {
                    for (k, v) in vars {
                        if let Some(k) = k.as_str() {
                            designs.push((format!("designs.{name}.{k}"), v));
                        }
                    }
                }
            }
            for (field, v) in designs {
                let var = field.rsplit('.').next().unwrap_or_default();
                if let Some(x) = v.as_f64() {
                    check_design_value(var, x).or_else(|m| err(&field, m))?;
                }
            }
            spec.baseline_design(path)?;
            spec.named_designs(path)?;
            if let Some(p) = &spec.paper {
                if let Some(d) = &p.design {
                    if !spec.designs.contains_key(d.as_str()) {
                        let names: Vec<&str> =
                            spec.designs.keys().filter_map(Value::as_str).collect();
                        return err(
                            "paper.design",
                            format!(
                                "expected the name of one of `designs:` ({}), got `{d}`",
                                if names.is_empty() {
                                    "none given".to_string()
                                } else {
                                    names.join(", ")
                                }
                            ),
                        );
                    }
                }
            }
        }
        kind => {
            let b = Benchmark::standard(kind.benchmark().expect("benchmark"));
            let n_var = spec.n_var.unwrap_or(b.n_var);
            let n_obj = spec.n_obj.unwrap_or(b.n_obj);
            if kind != ProblemKind::Dtlz2 && spec.n_obj.is_some_and(|m| m != 2) {
                return err("n_obj", "ZDT problems have exactly 2 objectives".into());
            }
            if n_obj < 2 || n_var < n_obj {
                return err(
                    "n_var",
                    format!("expected at least {n_obj} variables and 2 objectives"),
                );
            }
            if kind != ProblemKind::Dtlz2 && n_var < 2 {
                return err("n_var", "ZDT problems need at least 2 variables".into());
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(text: &str) -> Result<Experiment> {
        Experiment::from_text(Path::new("exp.yaml"), text, &[])
    }

    const MIN: &str = "name: t\nroads:\n  - name: r\n    segments:\n      - flat: {length: 300}\n";

    #[test]
    fn defaults_are_the_papers_study() {
        let e = load(MIN).unwrap();
        let s = &e.spec;
        assert_eq!(s.vehicle, Vehicle::default());
        assert_eq!(
            s.simulation,
            Simulation {
                duration: 15.0,
                dt: 0.001
            }
        );
        assert_eq!(s.grouping, Grouping::FrontRear);
        assert_eq!(s.bounds, Bounds::default());
        assert_eq!(s.objectives, vec![Metric::J1, Metric::J2, Metric::J3]);
        assert_eq!(s.constraints, Limits::default());
        assert_eq!(e.variants.len(), 1);
        assert_eq!(e.expectations_path(), Path::new("t.expected.yaml"));
    }

    #[test]
    fn unknown_keys_name_line_and_column() {
        let e = load("name: t\nsimulation: {dtt: 0.1}\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("exp.yaml") && e.contains("line 2") && e.contains("unknown field `dtt`"),
            "{e}"
        );
    }

    #[test]
    fn impossible_values_are_named() {
        let cases = [
            ("vehicle: {sprung_mass: -3}", "vehicle.sprung_mass"),
            ("vehicle: {speed: .nan}", "vehicle.speed"),
            ("simulation: {dt: 0}", "simulation.dt"),
            ("simulation: {dt: 20}", "no longer than the duration"),
            ("simulation: {duration: .inf}", "simulation.duration"),
            ("bounds: {damping: [5000, 1000]}", "bounds.damping"),
            ("constraints: {max_roll: 0}", "constraints.max_roll"),
            ("designs: {x: {front_stiffness: 1}}", "designs.x"),
            (
                "designs: {x: {stiffness: -1, damping: 1000}}",
                "designs.x.stiffness (line 6 column 15): expected a finite positive N/m value, got -1",
            ),
            (
                "algorithms: [{nsga2: {population: 2, generations: 3}}]",
                "population",
            ),
            ("seeds: []", "seeds"),
        ];
        for (extra, needle) in cases {
            let e = load(&format!("{MIN}{extra}\n")).unwrap_err().to_string();
            assert!(e.contains("exp.yaml") && e.contains(needle), "{extra}: {e}");
        }
        // A semantic error still points at the line.
        let e = load(&format!("{MIN}vehicle:\n  sprung_mass: 0\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 7"), "{e}");
        let e = load("name: t\n").unwrap_err().to_string();
        assert!(e.contains("roads"), "{e}");
        let e = load("roads: []\n").unwrap_err().to_string();
        assert!(e.contains("missing field `name`"), "{e}");
    }

    #[test]
    fn overrides_and_variants() {
        let text = format!("{MIN}algorithms:\n  - nsga2: {{population: 10, generations: 5}}\nvariants:\n  base: {{}}\n  uni: {{grouping: uniform, seeds: [4, 5]}}\n");
        let e = Experiment::from_text(
            Path::new("exp.yaml"),
            &text,
            &[
                "algorithms.0.nsga2.population=20".into(),
                "vehicle.speed=20".into(),
            ],
        )
        .unwrap();
        assert_eq!(e.variants.len(), 2);
        assert_eq!(e.variants[1].name, "uni");
        assert_eq!(e.variants[1].spec.grouping, Grouping::Uniform);
        assert_eq!(e.variants[1].spec.seeds, vec![4, 5]);
        assert_eq!(e.variants[0].spec.vehicle.speed, 20.0);
        match &e.variants[1].spec.algorithms[0] {
            AlgorithmSpec::Nsga2(p) => assert_eq!(p.population, 20),
            _ => panic!(),
        }
        let bad = Experiment::from_text(
            Path::new("exp.yaml"),
            &text,
            &["algorithms.3.nsga2.population=20".into()],
        )
        .unwrap_err()
        .to_string();
        assert!(
            bad.contains("--set") && bad.contains("past the end"),
            "{bad}"
        );
        let bad = Experiment::from_text(Path::new("exp.yaml"), &text, &["vehicle.sped=20".into()])
            .unwrap_err()
            .to_string();
        assert!(bad.contains("unknown field `sped`"), "{bad}");
        let e = load(&format!("{MIN}  - name: q\n    segments: [{{flat: {{length: 400}}}}]\nvariants:\n  only_q: {{roads: [q]}}\n")).unwrap();
        assert_eq!(e.variants[0].spec.roads.len(), 1);
        assert_eq!(e.variants[0].spec.roads[0].name, "q");
        let bad = load(&format!("{MIN}variants:\n  v: {{roads: [nope]}}\n"))
            .unwrap_err()
            .to_string();
        assert!(
            bad.contains("variants.v.roads")
                && bad.contains("`nope`")
                && bad.contains("expected one of r"),
            "{bad}"
        );
        let bad = load(&format!("{MIN}variants:\n  v: {{grouping: diagonal}}\n"))
            .unwrap_err()
            .to_string();
        assert!(
            bad.contains("variants.v") && bad.contains("diagonal"),
            "{bad}"
        );
    }

    #[test]
    fn designs_resolve_by_their_variable_names() {
        let e = load(&format!("{MIN}designs:\n  p: {{front_stiffness: 27800, rear_stiffness: 32150, front_damping: 3650, rear_damping: 4050}}\n  u: {{stiffness: 30000, damping: 2000}}\n")).unwrap();
        let d = e.spec.named_designs(&e.path).unwrap();
        assert_eq!(d[0].suspension, Suspension::paper_optimized());
        assert_eq!(d[1].suspension, Suspension::uniform(30000.0, 2000.0));
    }

    /// Writes files into a fresh folder and loads `main` from it.
    fn load_files(files: &[(&str, &str)], main: &str) -> (tempfile::TempDir, Result<Experiment>) {
        let dir = tempfile::tempdir().unwrap();
        for (name, text) in files {
            let p = dir.path().join(name);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(p, text).unwrap();
        }
        let e = Experiment::load(&dir.path().join(main), &[]);
        (dir, e)
    }

    const BASE: &str = "name: base\nroads:\n  - name: r\n    segments: [{flat: {length: 300}}]\n  - name: q\n    segments: [{flat: {length: 400}}]\nalgorithms:\n  - nsga2: {population: 150, generations: 200}\n  - weighted_sum_ga: {population: 150, generations: 200}\nseeds: [1, 2, 3]\nvehicle: {speed: 20}\nexpectations: base.expected.yaml\nvariants:\n  main: {roads: [r]}\n  other: {roads: [q], algorithms: [nsga2]}\n";

    #[test]
    fn a_spec_extends_another_and_overrides_what_it_writes() {
        let child = "extends: base.yaml\nname: small\nalgorithms:\n  - nsga2: {population: 10, generations: 2}\n  - weighted_sum_ga: {population: 10, generations: 2}\nseeds: [7]\nvehicle: {sprung_mass: 1400}\n";
        let (_d, e) = load_files(&[("base.yaml", BASE), ("small.yaml", child)], "small.yaml");
        let e = e.unwrap();
        assert_eq!(e.spec.name, "small");
        // Its own expectations, not the base's.
        assert!(e.expectations_path().ends_with("small.expected.yaml"));
        assert_eq!(e.variants.len(), 2);
        let (main, other) = (&e.variants[0].spec, &e.variants[1].spec);
        // Mappings merge key by key: the base's speed stays, the mass is new.
        assert_eq!(main.vehicle.speed, 20.0);
        assert_eq!(main.vehicle.sprung_mass, 1400.0);
        assert_eq!(main.seeds, vec![7]);
        assert_eq!(main.roads.len(), 1);
        assert_eq!(main.algorithms.len(), 2);
        // A variant that names an algorithm gets the extending spec's budget.
        assert_eq!(other.algorithms.len(), 1);
        match &other.algorithms[0] {
            AlgorithmSpec::Nsga2(p) => assert_eq!((p.population, p.generations), (10, 2)),
            a => panic!("{a:?}"),
        }
        assert_eq!(other.roads[0].name, "q");
        // Variants it lists replace the base's as a whole.
        let child = "extends: base.yaml\nname: one\nvariants:\n  other: {roads: [q], algorithms: [weighted_sum_ga]}\n";
        let (_d, e) = load_files(&[("base.yaml", BASE), ("one.yaml", child)], "one.yaml");
        let e = e.unwrap();
        assert_eq!(e.variants.len(), 1);
        assert_eq!(e.variants[0].spec.algorithms[0].name(), "weighted_sum_ga");
    }

    #[test]
    fn errors_in_an_extended_spec_name_the_file_that_wrote_the_key() {
        // An unknown key in the extending file: its own line and column.
        let child = "extends: base.yaml\nname: small\nseedz: [1]\n";
        let (_d, e) = load_files(&[("base.yaml", BASE), ("small.yaml", child)], "small.yaml");
        let msg = e.unwrap_err().to_string();
        assert!(
            msg.contains("small.yaml") && msg.contains("line 3") && msg.contains("seedz"),
            "{msg}"
        );
        // A bad value the base wrote: the base's file and line.
        let bad_base = BASE.replace("vehicle: {speed: 20}", "vehicle: {speed: -20}");
        let child = "extends: base.yaml\nname: small\n";
        let (_d, e) = load_files(
            &[("base.yaml", &bad_base), ("small.yaml", child)],
            "small.yaml",
        );
        let msg = e.unwrap_err().to_string();
        assert!(
            msg.contains("base.yaml") && msg.contains("vehicle.speed (line 11 column 11)"),
            "{msg}"
        );
        // A missing base, a cycle, and no name of its own.
        let (_d, e) = load_files(
            &[("small.yaml", "extends: nope.yaml\nname: s\n")],
            "small.yaml",
        );
        let msg = e.unwrap_err().to_string();
        assert!(
            msg.contains("small.yaml: extends (line 1 column 1)") && msg.contains("nope.yaml"),
            "{msg}"
        );
        let (_d, e) = load_files(
            &[
                ("a.yaml", "extends: b.yaml\nname: a\n"),
                ("b.yaml", "extends: a.yaml\nname: b\n"),
            ],
            "a.yaml",
        );
        assert!(e.unwrap_err().to_string().contains("cycle"));
        let (_d, e) = load_files(
            &[("base.yaml", BASE), ("s.yaml", "extends: base.yaml\n")],
            "s.yaml",
        );
        assert!(e.unwrap_err().to_string().contains("missing field `name`"));
    }

    #[test]
    fn road_files_of_a_base_in_another_folder_stay_relative_to_it() {
        let base = "name: base\nroads:\n  - name: f\n    file: road.csv\n";
        let (d, e) = load_files(
            &[
                ("lib/base.yaml", base),
                ("lib/road.csv", "x,left,right\n0,0,0\n300,0,0\n"),
                ("exp/child.yaml", "extends: ../lib/base.yaml\nname: child\n"),
            ],
            "exp/child.yaml",
        );
        let e = e.unwrap();
        let file = e.variants[0].spec.roads[0].file.clone().unwrap();
        assert_eq!(
            std::fs::canonicalize(e.base_dir().join(file)).unwrap(),
            std::fs::canonicalize(d.path().join("lib/road.csv")).unwrap()
        );
    }

    #[test]
    fn a_variant_names_only_algorithms_and_designs_the_spec_has() {
        let bad = format!("{MIN}algorithms: [{{nsga2: {{population: 10, generations: 1}}}}]\nvariants:\n  v: {{algorithms: [nsga3]}}\n");
        let msg = load(&bad).unwrap_err().to_string();
        assert!(
            msg.contains("variants.v.algorithms")
                && msg.contains("`nsga3` is not an algorithm")
                && msg.contains("expected one of nsga2"),
            "{msg}"
        );
        let msg = load(&format!("{MIN}paper: {{design: nope}}\n"))
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("paper.design") && msg.contains("`nope`"),
            "{msg}"
        );
    }
}
