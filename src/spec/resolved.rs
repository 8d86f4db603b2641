//! What a spec means once it has been read, layered and validated: each
//! variant's problem as typed values (the car's vehicle, baseline, named and
//! published designs, reference point and road sets; or a benchmark), so that
//! nothing after loading reads the raw YAML or validates again.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Serialize, Serializer};
use serde_json::value::RawValue;

use super::scenarios::Scenarios;
use super::schema::{Bounds, ReferenceSpec, Simulation, Spec, Validation};
use super::validate::design_from_map;
use crate::algorithms::AlgorithmSpec;
use crate::error::{Error, Result};
use crate::model::stationary::StationaryRoad;
use crate::model::{Limits, Metric, Suspension, Vehicle};
use crate::optim::select::SelectionRule;
use crate::problems::{Benchmark, Grouping};
use crate::results::DesignId;
use crate::road::RoadSpec;

/// One variant of an experiment, fully resolved: everything the runner, the
/// analysis and the report read, typed. The spec it came from is kept only
/// as the record the manifest writes and the hash covers, never read again.
#[derive(Debug, Clone)]
pub struct Variant {
    /// The variant's name (`main` when the spec declares none).
    pub name: String,
    /// The optimisers it runs, in the spec's order.
    pub algorithms: Vec<AlgorithmSpec>,
    /// Its seeds: each algorithm runs once per seed on each road set.
    pub seeds: Vec<u64>,
    /// The metrics it minimises, in order.
    pub objectives: Vec<Metric>,
    /// The limits a feasible design respects.
    pub constraints: Limits,
    /// How one design is chosen from each front.
    pub selection: SelectionRule,
    /// Its out-of-sample validation, when asked for.
    pub validation: Option<Validation>,
    /// Its reference front's search, when asked for.
    pub reference: Option<ReferenceSpec>,
    /// What the variant optimises, typed.
    pub problem: Setup,
    /// The spec with the variant's overrides applied, as recorded (JSON).
    recorded: Box<RawValue>,
}

/// What the manifest records of a variant and the spec hash covers: its name
/// and its spec as written after layering, exactly as before the spec was
/// resolved into typed fields (so hashes of earlier results still match).
#[derive(Serialize)]
struct Recorded<'a> {
    name: &'a str,
    spec: &'a RawValue,
}

impl Serialize for Variant {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        Recorded {
            name: &self.name,
            spec: &self.recorded,
        }
        .serialize(s)
    }
}

/// A variant's problem: the car with its typed designs and road sets, or a benchmark.
#[derive(Debug, Clone)]
pub enum Setup {
    /// The full-car suspension design.
    Car(Box<CarSetup>),
    /// A benchmark problem with a known front, at its resolved size.
    Benchmark(Benchmark),
}

/// A car variant: the variant and its car, for everything only a car has
/// (road sets, scenarios, the full-car problem).
#[derive(Debug, Clone, Copy)]
pub struct CarVariant<'a> {
    /// The variant (its objectives, constraints, name).
    pub variant: &'a Variant,
    /// Its car.
    pub car: &'a CarSetup,
}

/// A named design resolved to a suspension.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedDesign {
    /// Its name in the spec.
    pub name: String,
    /// The spring and damper values.
    pub suspension: Suspension,
}

/// Everything typed about a car variant.
#[derive(Debug, Clone)]
pub struct CarSetup {
    /// The vehicle's parameters.
    pub vehicle: Vehicle,
    /// Duration and time step of every simulation.
    pub simulation: Simulation,
    /// How springs and dampers are grouped into design variables.
    pub grouping: Grouping,
    /// The design variables' bounds.
    pub bounds: Bounds,
    /// The time window of the report's enlarged details (`report.detail`).
    pub detail: Option<[f64; 2]>,
    /// The engineering targets the report checks (`targets:`), none by default.
    pub targets: super::schema::Targets,
    /// The design improvements are measured against.
    pub baseline: Suspension,
    /// The named designs of `designs:`, in the spec's order.
    pub designs: Vec<NamedDesign>,
    /// The paper's published design (`paper.design`), one of `designs`.
    pub published: Option<NamedDesign>,
    /// The hypervolume's reference point in baseline-normalised units, when given.
    pub reference_point: Option<Vec<f64>>,
    /// The variant's road sets, in its order.
    pub roads: Vec<RoadSet>,
    /// The conditions every design is evaluated in: `scenarios:`, or the
    /// vehicle as written on the road as written.
    pub scenarios: Scenarios,
}

impl CarSetup {
    /// The designs every car file evaluates without optimising: the baseline,
    /// then every named design in the spec's order.
    pub fn evaluated(&self) -> Vec<(DesignId, Suspension)> {
        std::iter::once((DesignId::Baseline, self.baseline))
            .chain(
                self.designs
                    .iter()
                    .map(|d| (DesignId::Named(d.name.clone()), d.suspension)),
            )
            .collect()
    }

    /// The road set of this name, if the variant runs it.
    pub fn road(&self, name: &str) -> Option<&RoadSet> {
        self.roads.iter().find(|r| r.name() == name)
    }
}

/// One road set of a variant, as written and as what it is.
#[derive(Debug, Clone)]
pub struct RoadSet {
    /// How it is described: its entry of the spec's `roads:` (the variant's list), typed.
    pub description: RoadSpec,
    /// Its position in that list (error messages name `roads[index]`).
    pub index: usize,
    /// Sampled or stationary.
    pub kind: RoadKind,
}

/// How a road set drives the car.
#[derive(Debug, Clone)]
pub enum RoadKind {
    /// A profile to simulate over (a file, or segments and events).
    Sampled {
        /// The file the profile comes from: the road file, or the spec that generates it.
        source: PathBuf,
    },
    /// An ISO class as a stationary random process: expected values, no simulation.
    Stationary {
        /// The ISO 8608 class it stands for.
        class: char,
        /// The road's PSD, band and coherence.
        road: StationaryRoad,
        /// Peaks are estimated as this many standard deviations.
        peak_factor: f64,
    },
}

impl RoadSet {
    /// Its name in results and reports.
    pub fn name(&self) -> &str {
        &self.description.name
    }

    /// The stationary road and its peak factor; `None` for a sampled road set.
    pub fn stationary(&self) -> Option<(&StationaryRoad, f64)> {
        match &self.kind {
            RoadKind::Stationary {
                road, peak_factor, ..
            } => Some((road, *peak_factor)),
            RoadKind::Sampled { .. } => None,
        }
    }

    /// The ISO class of a stationary road set; `None` for a sampled one.
    pub fn class(&self) -> Option<char> {
        match &self.kind {
            RoadKind::Stationary { class, .. } => Some(*class),
            RoadKind::Sampled { .. } => None,
        }
    }

    /// The peak factor of a stationary road set; `None` for a sampled one.
    pub fn peak_factor(&self) -> Option<f64> {
        self.stationary().map(|s| s.1)
    }

    /// The file its profile comes from (the spec itself for generated roads).
    pub fn source(&self) -> Option<&Path> {
        match &self.kind {
            RoadKind::Sampled { source } => Some(source),
            RoadKind::Stationary { .. } => None,
        }
    }
}

impl Variant {
    /// Resolves a validated variant's spec into its typed problem.
    pub(super) fn resolve(name: String, spec: Spec, path: &Path) -> Result<Variant> {
        let problem = match spec.benchmark() {
            Some(b) => Setup::Benchmark(b),
            None => Setup::Car(Box::new(car_setup(&spec, path)?)),
        };
        let recorded = serde_json::to_string(&spec)
            .and_then(RawValue::from_string)
            .map_err(|e| Error::input(path, None, format!("the spec cannot be recorded: {e}")))?;
        Ok(Variant {
            name,
            algorithms: spec.algorithms,
            seeds: spec.seeds,
            objectives: spec.objectives,
            constraints: spec.constraints,
            selection: spec.selection,
            validation: spec.validation,
            reference: spec.reference,
            problem,
            recorded,
        })
    }

    /// The number of objectives its runs minimise.
    pub fn n_obj(&self) -> usize {
        match &self.problem {
            Setup::Car(_) => self.objectives.len(),
            Setup::Benchmark(b) => b.n_obj,
        }
    }

    /// Its block of one algorithm, if it runs that algorithm.
    pub fn algorithm(&self, kind: crate::algorithms::AlgorithmKind) -> Option<&AlgorithmSpec> {
        self.algorithms.iter().find(|a| a.kind() == kind)
    }

    /// The car problem, or `None` for a benchmark.
    pub fn car(&self) -> Option<&CarSetup> {
        match &self.problem {
            Setup::Car(c) => Some(c),
            Setup::Benchmark(_) => None,
        }
    }

    /// The variant with its car, or `None` for a benchmark: what takes a
    /// [`CarVariant`] needs no check that it has a car.
    pub fn as_car(&self) -> Option<CarVariant<'_>> {
        self.car().map(|car| CarVariant { variant: self, car })
    }

    /// The car's grouping of springs and dampers into design variables, or
    /// `None` for a benchmark.
    pub fn grouping(&self) -> Option<Grouping> {
        self.car().map(|c| c.grouping)
    }

    /// The benchmark problem, or `None` for the car.
    pub fn benchmark(&self) -> Option<&Benchmark> {
        match &self.problem {
            Setup::Benchmark(b) => Some(b),
            Setup::Car(_) => None,
        }
    }

    /// The field path of a key of this variant in error messages: `key` for the
    /// only variant of a spec without `variants:`, else `variants.NAME → key`.
    pub fn field(&self, declared: bool, key: &str) -> String {
        if declared {
            format!("variants.{} → {key}", self.name)
        } else {
            key.to_string()
        }
    }
}

/// The named designs in the spec's order.
pub(super) fn named_designs(spec: &Spec, path: &Path) -> Result<Vec<NamedDesign>> {
    let mut out = Vec::new();
    for (k, v) in &spec.designs {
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

/// The baseline design: the spec's `baseline`, or the paper's 35 000 N/m and 1 500 Ns/m.
pub(super) fn baseline_design(spec: &Spec, path: &Path) -> Result<Suspension> {
    match &spec.baseline {
        None => Ok(Suspension::baseline()),
        Some(m) => design_from_map(m, path, "baseline"),
    }
}

fn car_setup(spec: &Spec, path: &Path) -> Result<CarSetup> {
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let designs = named_designs(spec, path)?;
    let published = spec
        .published_design()
        .and_then(|p| designs.iter().find(|d| d.name == p).cloned());
    let roads = spec
        .roads
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let kind = match &r.stationary {
                Some(st) => RoadKind::Stationary {
                    class: st.class,
                    road: st.road(path, i)?,
                    peak_factor: st.peak_factor,
                },
                None => RoadKind::Sampled {
                    source: r
                        .file
                        .as_ref()
                        .map(|f| base.join(f))
                        .unwrap_or_else(|| path.to_path_buf()),
                },
            };
            Ok(RoadSet {
                description: r.clone(),
                index: i,
                kind,
            })
        })
        .collect::<Result<_>>()?;
    Ok(CarSetup {
        vehicle: spec.vehicle,
        simulation: spec.simulation,
        grouping: Grouping {
            pairs: spec.grouping,
            anti_roll_bar: spec.bounds.anti_roll_bar.is_some(),
            rebound_ratio: spec.bounds.rebound_ratio.is_some(),
        },
        bounds: spec.bounds,
        detail: spec.report.detail,
        targets: spec.targets.unwrap_or_default(),
        baseline: baseline_design(spec, path)?,
        designs,
        published,
        reference_point: spec.hypervolume_reference.clone(),
        roads,
        scenarios: match &spec.scenarios {
            Some(s) => super::scenarios::resolve(s, &spec.vehicle),
            None => Scenarios::single(spec.vehicle),
        },
    })
}
