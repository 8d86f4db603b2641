//! The `scenarios:` block: one design for many conditions. As written
//! ([`ScenariosSpec`]), checked ([`check`]) and resolved ([`Scenarios`]):
//! realisations of each sampled road set from a stream the validation never
//! uses, named loads with their vehicles, speeds, all weighted, and the
//! statistic and feasibility rule that turn a design's indices over them into
//! its objectives.

use serde::{Deserialize, Serialize};
use serde_yaml::{Mapping, Value};

use crate::model::Vehicle;
use crate::problems::{Aggregate, Feasibility, Statistic};

/// Most scenarios (realisations × loads × speeds) one road set may have.
pub const MAX_SCENARIOS: u64 = 10_000;

/// The scenarios' stream starts at the road's realisation `TRAINING_STREAM`:
/// far above any the validation draws (at most
/// [`super::limits::MAX_REALISATIONS`]), so the two never share a road.
pub const TRAINING_STREAM: u64 = 1 << 62;

/// The name of the load that is the vehicle as written.
pub const AS_WRITTEN: &str = "vehicle";

/// The `scenarios:` block as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenariosSpec {
    /// Realisations K each sampled road set stands for (1: the road as written).
    #[serde(default = "one")]
    pub realisations: u64,
    /// Named loads, each the vehicle with some parameters overridden.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub loads: Vec<LoadSpec>,
    /// Speeds, each replacing every load's speed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub speeds: Vec<SpeedSpec>,
    /// How each index over the scenarios becomes one objective.
    #[serde(default)]
    pub statistic: Statistic,
    /// When a design is feasible over the scenarios.
    #[serde(default)]
    pub constraints: Feasibility,
}

/// One entry of `scenarios.loads`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// Its name in results and reports.
    pub name: String,
    /// Its weight (the loads' weights are normalised to sum to 1).
    #[serde(default = "unit")]
    pub weight: f64,
    /// Vehicle parameters that differ from the variant's `vehicle:`.
    #[serde(default, skip_serializing_if = "Mapping::is_empty")]
    pub vehicle: Mapping,
}

/// One entry of `scenarios.speeds`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedSpec {
    /// Speed in m/s.
    pub speed: f64,
    /// Its weight (normalised like the loads').
    #[serde(default = "unit")]
    pub weight: f64,
}

fn one() -> u64 {
    1
}

fn unit() -> f64 {
    1.0
}

/// A load resolved: its name, normalised weight and vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Load {
    /// Its name (`vehicle` for the vehicle as written).
    pub name: String,
    /// Its weight among the loads (they sum to 1).
    pub weight: f64,
    /// The vehicle under this load, at its own speed.
    pub vehicle: Vehicle,
}

/// A speed resolved: the value (`None`: each load's own) and normalised weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Speed {
    /// In m/s; `None` keeps each load's speed.
    pub speed: Option<f64>,
    /// Its weight among the speeds (they sum to 1).
    pub weight: f64,
    /// Its index in `scenarios.speeds` (errors name it), `None` for the default.
    pub index: Option<usize>,
}

/// The `scenarios:` block resolved: what every design of a variant's runs is evaluated in.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenarios {
    /// Realisations K of each random sampled road set.
    pub realisations: u64,
    /// The loads, never empty.
    pub loads: Vec<Load>,
    /// The speeds, never empty.
    pub speeds: Vec<Speed>,
    /// The statistic and the feasibility rule.
    pub aggregate: Aggregate,
}

/// One scenario of a road set: which realisation, load and speed, and its weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Condition {
    /// The realisation of the road set (its number in results: 0 … K − 1 of
    /// the scenarios' stream, or the validation's r).
    pub realisation: u64,
    /// The index of its load.
    pub load: usize,
    /// The index of its speed.
    pub speed: usize,
    /// The vehicle: the load's, at the speed.
    pub vehicle: Vehicle,
    /// Its weight (all of a road set's scenarios sum to 1).
    pub weight: f64,
}

impl Scenarios {
    /// The conditions of the spec as written: the vehicle alone, at its speed,
    /// on the road as written.
    pub fn single(vehicle: Vehicle) -> Scenarios {
        Scenarios {
            realisations: 1,
            loads: vec![Load {
                name: AS_WRITTEN.into(),
                weight: 1.0,
                vehicle,
            }],
            speeds: vec![Speed {
                speed: None,
                weight: 1.0,
                index: None,
            }],
            aggregate: Aggregate::default(),
        }
    }

    /// The scenarios on the given realisations (equally weighted) × loads ×
    /// speeds, realisation first, then load, then speed.
    pub fn conditions(&self, realisations: &[u64]) -> Vec<Condition> {
        let mut out = Vec::new();
        let share = 1.0 / realisations.len() as f64;
        for &r in realisations {
            for (li, l) in self.loads.iter().enumerate() {
                for (si, s) in self.speeds.iter().enumerate() {
                    let mut vehicle = l.vehicle;
                    if let Some(v) = s.speed {
                        vehicle.speed = v;
                    }
                    out.push(Condition {
                        realisation: r,
                        load: li,
                        speed: si,
                        vehicle,
                        weight: share * l.weight * s.weight,
                    });
                }
            }
        }
        out
    }

    /// The road realisation that scenario realisation `k` (0 … K − 1) of a
    /// run of `seed` is, with K ≥ 2: the seed's own block of the scenarios'
    /// stream, 2²⁰ realisations a seed (K is at most [`MAX_SCENARIOS`]), so
    /// that no two seeds below 2⁴⁰ share one and none is the validation's.
    pub fn road_realisation(seed: u64, k: u64) -> u64 {
        TRAINING_STREAM + (seed % (1 << 40)) * (1 << 20) + k + 1
    }

    /// The union of several variants' conditions, `(variant, scenarios)` in
    /// the spec's order: every load and every speed any of them runs (a load
    /// by its name and vehicle, a speed by its value), each weighted by the
    /// mean of its normalised weights over them (zero where one lacks it),
    /// with the first's statistic and feasibility rule. A load named alike
    /// with another vehicle is called `name (variant)`; the speeds of all but
    /// the first lose their index, which errors name.
    pub fn union(of: &[(&str, &Scenarios)]) -> Scenarios {
        let n = of.len().max(1) as f64;
        let mut loads: Vec<Load> = Vec::new();
        // Each union load's name as its variant wrote it.
        let mut written: Vec<&str> = Vec::new();
        let mut speeds: Vec<Speed> = Vec::new();
        for (i, (variant, s)) in of.iter().enumerate() {
            for l in &s.loads {
                let same = (0..loads.len())
                    .find(|&u| written[u] == l.name && loads[u].vehicle == l.vehicle);
                match same {
                    Some(u) => loads[u].weight += l.weight / n,
                    None => {
                        let name = if written.contains(&l.name.as_str()) {
                            format!("{} ({variant})", l.name)
                        } else {
                            l.name.clone()
                        };
                        written.push(&l.name);
                        loads.push(Load {
                            name,
                            weight: l.weight / n,
                            vehicle: l.vehicle,
                        });
                    }
                }
            }
            for v in &s.speeds {
                match speeds.iter_mut().find(|u| u.speed == v.speed) {
                    Some(u) => u.weight += v.weight / n,
                    None => speeds.push(Speed {
                        speed: v.speed,
                        weight: v.weight / n,
                        index: if i == 0 { v.index } else { None },
                    }),
                }
            }
        }
        Scenarios {
            realisations: 1,
            loads,
            speeds,
            aggregate: of.first().map(|o| o.1.aggregate).unwrap_or_default(),
        }
    }

    /// True when there is more than one condition or a statistic to apply.
    pub fn is_many(&self) -> bool {
        self.realisations > 1 || self.loads.len() > 1 || self.speeds.len() > 1
    }
}

/// The vehicle of a load: the variant's, with the load's keys written over it.
pub fn load_vehicle(base: &Vehicle, over: &Mapping) -> Result<Vehicle, String> {
    let mut v = match serde_yaml::to_value(base) {
        Ok(Value::Mapping(m)) => m,
        _ => unreachable!("a vehicle serialises to a mapping"),
    };
    for (k, x) in over {
        v.insert(k.clone(), x.clone());
    }
    let vehicle: Vehicle = serde_yaml::from_value(Value::Mapping(v))
        .map_err(|e| format!("expected vehicle parameters as numbers: {e}"))?;
    vehicle
        .validate()
        .map_err(|(f, why)| format!("`{f}`: {why}"))?;
    Ok(vehicle)
}

/// The largest weight a load or a speed may have: weights are relative, and
/// their sum must stay finite.
pub const MAX_WEIGHT: f64 = 1e300;

/// The smallest: below it a weight is lost in the normalised sum.
pub const MIN_WEIGHT: f64 = 1e-300;

/// Most time steps one scenario's run may take (as `simulation` is limited).
const MAX_STEPS: f64 = 1e8;

/// The steps a run at `speed` takes over the spec's distance, refused above
/// [`MAX_STEPS`]: a slow speed drives the same road for longer.
fn steps_within(
    vehicle: &Vehicle,
    simulation: &super::schema::Simulation,
    speed: f64,
) -> Result<(), String> {
    let steps = simulation.steps_at(vehicle.speed, speed) as f64;
    if steps > MAX_STEPS {
        return Err(format!(
            "at {speed} m/s the spec's {} m (vehicle.speed × simulation.duration) take {:.3e} steps of {} s, more than this tool simulates (10⁸)",
            vehicle.speed * simulation.duration,
            steps,
            simulation.dt
        ));
    }
    Ok(())
}

/// Checks the block against the variant's vehicle and time grid: the field
/// at fault and why.
pub fn check(
    s: &ScenariosSpec,
    vehicle: &Vehicle,
    simulation: &super::schema::Simulation,
) -> Result<(), (String, String)> {
    // Weights are relative; bounded so that their sum cannot overflow (a
    // thousand weights of 1e300 still sum to a finite number) and so that
    // none is so small that dividing by the sum loses it entirely.
    let weight = |v: f64| v.is_finite() && (MIN_WEIGHT..=MAX_WEIGHT).contains(&v);
    let fail = |f: &str, m: String| Err((format!("scenarios.{f}"), m));
    if s.realisations == 0 {
        return fail(
            "realisations",
            "expected at least 1 realisation (1: the road as written)".into(),
        );
    }
    let mut names = std::collections::BTreeSet::new();
    for (i, l) in s.loads.iter().enumerate() {
        if !super::validate::valid_name(&l.name) {
            return fail(
                &format!("loads[{i}].name"),
                format!(
                    "expected a name of {}, got `{}`",
                    super::validate::name_rule(),
                    crate::error::token(&l.name)
                ),
            );
        }
        if !names.insert(l.name.as_str()) {
            return fail(
                &format!("loads[{i}].name"),
                format!("`{}` names two loads", l.name),
            );
        }
        if !weight(l.weight) {
            return fail(
                &format!("loads[{i}].weight"),
                format!(
                    "expected a finite positive weight from {MIN_WEIGHT:e} to {MAX_WEIGHT:e}, got {}",
                    l.weight
                ),
            );
        }
        match load_vehicle(vehicle, &l.vehicle) {
            Err(m) => return fail(&format!("loads[{i}].vehicle"), m),
            Ok(lv) => {
                if let Err(m) = steps_within(vehicle, simulation, lv.speed) {
                    return fail(&format!("loads[{i}].vehicle.speed"), m);
                }
            }
        }
    }
    let (_, lo, hi, _) = Vehicle::RANGES[Vehicle::RANGES.len() - 1];
    for (i, v) in s.speeds.iter().enumerate() {
        if !(v.speed.is_finite() && (lo..=hi).contains(&v.speed)) {
            return fail(
                &format!("speeds[{i}].speed"),
                format!(
                    "expected a finite positive speed from {lo:e} to {hi:e} m/s, got {}",
                    v.speed
                ),
            );
        }
        if let Err(m) = steps_within(vehicle, simulation, v.speed) {
            return fail(&format!("speeds[{i}].speed"), m);
        }
        if !weight(v.weight) {
            return fail(
                &format!("speeds[{i}].weight"),
                format!(
                    "expected a finite positive weight from {MIN_WEIGHT:e} to {MAX_WEIGHT:e}, got {}",
                    v.weight
                ),
            );
        }
    }
    if let Statistic::Cvar(a) = s.statistic {
        if !(a.is_finite() && (0.0..1.0).contains(&a)) {
            return fail(
                "statistic.cvar",
                format!("expected α with 0 ≤ α < 1 (the mean of the worst 1 − α), got {a}"),
            );
        }
    }
    if let Feasibility::Probability(p) = s.constraints {
        if !(p.is_finite() && p > 0.0 && p <= 1.0) {
            return fail(
                "constraints.probability",
                format!("expected a share p with 0 < p ≤ 1, got {p}"),
            );
        }
    }
    let n =
        (s.realisations as u128) * (s.loads.len().max(1) as u128) * (s.speeds.len().max(1) as u128);
    if n > MAX_SCENARIOS as u128 {
        return fail(
            "realisations",
            format!(
                "{} realisations × {} loads × {} speeds is {n} scenarios a road set, more than {MAX_SCENARIOS}",
                s.realisations,
                s.loads.len().max(1),
                s.speeds.len().max(1)
            ),
        );
    }
    Ok(())
}

/// The block resolved against the variant's vehicle (checked by [`check`]).
pub fn resolve(s: &ScenariosSpec, vehicle: &Vehicle) -> Scenarios {
    let loads = if s.loads.is_empty() {
        Scenarios::single(*vehicle).loads
    } else {
        let total: f64 = s.loads.iter().map(|l| l.weight).sum();
        s.loads
            .iter()
            .map(|l| Load {
                name: l.name.clone(),
                weight: l.weight / total,
                vehicle: load_vehicle(vehicle, &l.vehicle).expect("checked"),
            })
            .collect()
    };
    let speeds = if s.speeds.is_empty() {
        Scenarios::single(*vehicle).speeds
    } else {
        let total: f64 = s.speeds.iter().map(|v| v.weight).sum();
        s.speeds
            .iter()
            .enumerate()
            .map(|(i, v)| Speed {
                speed: Some(v.speed),
                weight: v.weight / total,
                index: Some(i),
            })
            .collect()
    };
    Scenarios {
        realisations: s.realisations,
        loads,
        speeds,
        aggregate: Aggregate {
            statistic: s.statistic,
            feasibility: s.constraints,
        },
    }
}
