//! The experiment spec: the YAML schema with its defaults, `--set` overrides,
//! variants, and validation with errors that name the file, the field (with
//! line and column where known) and what was expected.

mod locate;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_yaml::{Mapping, Value};

use crate::error::{Error, Result};
use crate::model::{Limits, Metric, Suspension, Vehicle};
use crate::optim::nsga2::GaParams;
use crate::optim::select::SelectionRule;
use crate::optim::weighted_sum::WeightedSumParams;
use crate::problems::benchmark::BenchmarkKind;
use crate::problems::Grouping;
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

/// One optimiser of the comparison, with its parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum AlgorithmSpec {
    /// NSGA-II.
    Nsga2(GaParams),
    /// The weighted-sum GA at the same budget.
    WeightedSumGa(WeightedSumParams),
}

impl AlgorithmSpec {
    /// The name results and reports use.
    pub fn name(&self) -> &'static str {
        match self {
            AlgorithmSpec::Nsga2(_) => "nsga2",
            AlgorithmSpec::WeightedSumGa(_) => "weighted_sum_ga",
        }
    }

    /// Evaluations the run will make: population × (generations + 1).
    pub fn budget(&self, n_obj: usize) -> u64 {
        match self {
            AlgorithmSpec::Nsga2(p) => (p.population * (p.generations + 1)) as u64,
            AlgorithmSpec::WeightedSumGa(p) => {
                let k = p.weight_vectors(n_obj).len().max(1);
                ((p.population / k) * k * (p.generations + 1)) as u64
            }
        }
    }
}

/// The paper's published Table 1, shown beside the regenerated one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperTable {
    /// Published baseline values by metric.
    pub baseline: BTreeMap<String, f64>,
    /// Published optimised values by metric.
    pub optimized: BTreeMap<String, f64>,
    /// Published improvements in % by metric.
    pub improvement: BTreeMap<String, f64>,
}

impl Default for PaperTable {
    fn default() -> Self {
        let m = |a: f64, b: f64, c: f64| {
            BTreeMap::from([
                ("J1".to_string(), a),
                ("J2".to_string(), b),
                ("J3".to_string(), c),
            ])
        };
        PaperTable {
            baseline: m(1.83, 0.019, 0.034),
            optimized: m(1.47, 0.016, 0.031),
            improvement: m(19.7, 15.8, 8.82),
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
    /// The paper's published Table 1.
    #[serde(default)]
    pub paper: PaperTable,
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
        // Parse once straight from the text so that errors carry line and column.
        let spec: Spec = parse_str(text).map_err(|e| yaml_error(path, e, None))?;
        let mut value: Value = serde_yaml::from_str(text).map_err(|e| yaml_error(path, e, None))?;
        let spec = if overrides.is_empty() {
            spec
        } else {
            for o in overrides {
                apply_override(&mut value, o)
                    .map_err(|m| Error::input(path, Some(&format!("--set {o}")), m))?;
            }
            parse_value(value.clone()).map_err(|e| yaml_error(path, e, Some("after --set: ")))?
        };
        validate(&spec, path, text)?;
        if let Some(r) = &spec.report.road {
            if !spec.roads.iter().any(|x| &x.name == r) {
                return Err(Error::input(
                    path,
                    Some("report.road"),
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
                    return Err(Error::input(
                        path,
                        Some(&field),
                        "expected a name of letters, digits, `_` and `-`",
                    ));
                }
                let mut merged = base.clone();
                match v {
                    Value::Mapping(over) => {
                        if over.contains_key("variants") || over.contains_key("name") {
                            return Err(Error::input(
                                path,
                                Some(&field),
                                "a variant may not set `name` or `variants`",
                            ));
                        }
                        let mut over = over.clone();
                        resolve_road_names(&base, &mut over)
                            .map_err(|m| Error::input(path, Some(&format!("{field}.roads")), m))?;
                        merge(&mut merged, &Value::Mapping(over));
                    }
                    Value::Null => {}
                    _ => {
                        return Err(Error::input(
                            path,
                            Some(&field),
                            "expected a mapping of keys to override",
                        ))
                    }
                }
                let vspec: Spec = parse_value(merged)
                    .map_err(|e| yaml_error(path, e, Some(&format!("{field}: "))))?;
                validate(&vspec, path, text).map_err(|e| match e {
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

/// In a variant, `roads: [a, b]` names road sets of the base spec: replace the
/// names by those road sets' definitions.
fn resolve_road_names(base: &Value, over: &mut Mapping) -> std::result::Result<(), String> {
    let Some(Value::Sequence(list)) = over.get_mut("roads") else {
        return Ok(());
    };
    let defined = base
        .get("roads")
        .and_then(Value::as_sequence)
        .cloned()
        .unwrap_or_default();
    for item in list.iter_mut() {
        if let Value::String(name) = item {
            let found = defined
                .iter()
                .find(|r| r.get("name").and_then(Value::as_str) == Some(name.as_str()));
            *item = found.cloned().ok_or_else(|| {
                let names: Vec<&str> = defined
                    .iter()
                    .filter_map(|r| r.get("name").and_then(Value::as_str))
                    .collect();
                format!(
                    "`{name}` is not a road set of the spec; expected one of {}",
                    names.join(", ")
                )
            })?;
        }
    }
    Ok(())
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

/// Checks every value serde cannot: signs, ranges, consistency.
fn validate(spec: &Spec, path: &Path, text: &str) -> Result<()> {
    // The number of objectives the optimisers will see.
    let n_obj = match spec.problem.benchmark() {
        None => spec.objectives.len(),
        Some(kind) => spec
            .n_obj
            .unwrap_or(crate::problems::Benchmark::standard(kind).n_obj),
    };
    let err = |field: &str, msg: String| {
        let at = locate::locate(text, field)
            .map(|(l, c)| format!("{field} (line {l} column {c})"))
            .unwrap_or_else(|| field.to_string());
        Err(Error::input(path, Some(&at), msg))
    };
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
        let r = match a {
            AlgorithmSpec::Nsga2(p) => p.validate(),
            AlgorithmSpec::WeightedSumGa(p) => p.validate(n_obj),
        };
        if let Err(m) = r {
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
            }
            spec.baseline_design(path)?;
            spec.named_designs(path)?;
        }
        kind => {
            let b = crate::problems::Benchmark::standard(kind.benchmark().expect("benchmark"));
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
                "stiffness of wheel 1",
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
}
