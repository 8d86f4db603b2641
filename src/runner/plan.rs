//! The plan: every run of an experiment (variant × algorithm × road set ×
//! seed) in the order results are written, the problems they run on, and the
//! one cache of what road sets drive the car with.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use crate::error::{Error, Result};
use crate::model::stationary::Prepared;
use crate::model::Vehicle;
use crate::optim::Problem;
use crate::problems::{Benchmark, Case, Excitation, FullCar};
use crate::results::{RunGroup, RunKey};
use crate::road::WheelInputs;
use crate::spec::{
    CarSetup, CarVariant, Condition, Experiment, RoadKind, RoadSet, Scenarios, Setup, Variant,
};

/// One optimisation run of the plan: where its pieces are, and its identity.
#[derive(Debug, Clone)]
pub(super) struct Job {
    pub variant: usize,
    pub algorithm: usize,
    pub road: usize,
    pub key: RunKey,
}

/// A variant's problems, one per road set (or one benchmark problem).
pub(super) enum Problems {
    Car(Vec<FullCar>),
    Benchmark(Benchmark),
}

impl Problems {
    pub fn get(&self, road: usize) -> &dyn Problem {
        match self {
            Problems::Car(v) => &v[road],
            Problems::Benchmark(b) => b,
        }
    }

    pub fn road_names(&self) -> Vec<String> {
        match self {
            Problems::Car(v) => v.iter().map(|p| p.road.name().to_string()).collect(),
            Problems::Benchmark(_) => vec![crate::results::key::NONE.into()],
        }
    }
}

/// What road sets drive the car with (wheel inputs of a realisation, or a
/// stationary road's quadrature), built once per distinct road, realisation,
/// vehicle and time grid and shared between variants, runs and validation.
#[derive(Default)]
pub struct RoadCache {
    map: Mutex<HashMap<String, Excitation>>,
}

impl RoadCache {
    /// The wheel inputs of each of the variant's road sets; a stationary road
    /// set is an error naming it (it has no profile).
    pub fn inputs(&self, exp: &Experiment, v: &Variant) -> Result<Vec<Arc<WheelInputs>>> {
        let Some(car) = v.car() else {
            return Ok(Vec::new());
        };
        car.roads
            .iter()
            .map(|r| self.realisation(exp, car, r, 0))
            .collect()
    }

    /// What each of the variant's road sets drives the car with.
    pub fn excitations(&self, exp: &Experiment, v: &Variant) -> Result<Vec<Excitation>> {
        self.excitations_at(exp, v, 0)
    }

    /// The same at realisation `r` of every sampled road set (stationary road
    /// sets have no realisations and stay as they are), for the variant's
    /// vehicle as written.
    pub fn excitations_at(
        &self,
        exp: &Experiment,
        v: &Variant,
        realisation: u64,
    ) -> Result<Vec<Excitation>> {
        let Some(car) = v.car() else {
            return Ok(Vec::new());
        };
        car.roads
            .iter()
            .map(|r| self.excitation(exp, car, r, realisation, &car.vehicle))
            .collect()
    }

    /// What road set `road` drives `vehicle` with at road realisation `r`
    /// (stationary: its expectation, whatever `r`).
    pub fn excitation(
        &self,
        exp: &Experiment,
        car: &CarSetup,
        road: &RoadSet,
        r: u64,
        vehicle: &Vehicle,
    ) -> Result<Excitation> {
        match &road.kind {
            RoadKind::Stationary {
                road: st,
                peak_factor,
                ..
            } => {
                let key = self.key(car, road, 0, vehicle);
                let mut map = self.map.lock().expect("unpoisoned");
                Ok(map
                    .entry(key)
                    .or_insert_with(|| {
                        Excitation::Stationary(Arc::new(Prepared::new(
                            road.name(),
                            *st,
                            *peak_factor,
                            vehicle,
                        )))
                    })
                    .clone())
            }
            RoadKind::Sampled { .. } => Ok(Excitation::Sampled(
                self.inputs_for(exp, car, road, r, vehicle)?,
            )),
        }
    }

    /// The wheel inputs of realisation `r` of a sampled road set (0: the road
    /// as written) under the car's vehicle and time grid; a stationary road
    /// set is an error naming it.
    pub fn realisation(
        &self,
        exp: &Experiment,
        car: &CarSetup,
        road: &RoadSet,
        r: u64,
    ) -> Result<Arc<WheelInputs>> {
        self.inputs_for(exp, car, road, r, &car.vehicle)
    }

    /// The same for another vehicle (a load, a speed) on the car's time grid,
    /// over the same distance (at another speed the run lasts
    /// `distance / speed`).
    pub fn inputs_for(
        &self,
        exp: &Experiment,
        car: &CarSetup,
        road: &RoadSet,
        r: u64,
        vehicle: &Vehicle,
    ) -> Result<Arc<WheelInputs>> {
        let key = self.key(car, road, r, vehicle);
        if let Some(Excitation::Sampled(w)) = self.map.lock().expect("unpoisoned").get(&key) {
            return Ok(w.clone());
        }
        // Built outside the lock: two threads may build the same inputs, both identical.
        let spec = road.description.realisation(r);
        let profile = spec.profile(&exp.base_dir(), &exp.path, road.index)?;
        let w = Arc::new(WheelInputs::new(
            road.name(),
            &profile,
            vehicle.speed,
            vehicle.wheelbase(),
            car.simulation.dt,
            // Every speed drives the road as written: the same distance.
            car.simulation.steps_at(car.vehicle.speed, vehicle.speed),
            road.source().unwrap_or(&exp.path),
        )?);
        self.map
            .lock()
            .expect("unpoisoned")
            .insert(key, Excitation::Sampled(w.clone()));
        Ok(w)
    }

    /// The variant's scenarios of one road set on scenario realisations
    /// `realisations` (each with the road realisation it is), every one with
    /// what drives the car in it. A road too short for a speed of
    /// `scenarios.speeds` is an error naming that key.
    pub fn cases(
        &self,
        exp: &Experiment,
        cv: CarVariant,
        road: &RoadSet,
        realisations: &[(u64, u64)],
    ) -> Result<(Vec<Case>, Vec<Condition>)> {
        let (v, car) = (cv.variant, cv.car);
        let sc = &car.scenarios;
        let labels: Vec<u64> = realisations.iter().map(|r| r.0).collect();
        let conditions = sc.conditions(&labels);
        let cases = conditions
            .iter()
            .map(|c| {
                let r = realisations
                    .iter()
                    .find(|x| x.0 == c.realisation)
                    .expect("one of them")
                    .1;
                // A road too short names the key whose speed drove too far:
                // a scenario speed, or a load's own speed.
                let key = match sc.speeds[c.speed].index {
                    Some(i) => Some(format!("scenarios.speeds[{i}]")),
                    None if c.vehicle.speed != car.vehicle.speed => {
                        Some(format!("scenarios.loads[{}].vehicle.speed", c.load))
                    }
                    None => None,
                };
                let excitation = self
                    .excitation(exp, car, road, r, &c.vehicle)
                    .map_err(|e| match &key {
                        Some(key) => Error::input(
                            &exp.path,
                            Some(&v.field(exp.declares_variants(), key)),
                            format!(
                                "road set `{}` at {} m/s: {}",
                                road.name(),
                                c.vehicle.speed,
                                match &e {
                                    Error::Input { message, .. } => message.clone(),
                                    other => other.to_string(),
                                }
                            ),
                        ),
                        None => e,
                    })?;
                Ok(Case {
                    excitation,
                    vehicle: c.vehicle,
                    weight: c.weight,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok((cases, conditions))
    }

    /// The scenario realisations a run of `seed` on `road` is evaluated on,
    /// each labelled by its road realisation: with K = 1, or a road set that
    /// is not random and sampled, only the road as written (0); with K ≥ 2,
    /// the seed's own K realisations of the scenarios' stream
    /// ([`Scenarios::road_realisation`]), which no other seed draws.
    pub fn training(car: &CarSetup, road: &RoadSet, seed: u64) -> Vec<(u64, u64)> {
        let k = car.scenarios.realisations;
        if k <= 1 || road.stationary().is_some() || !road.description.is_random() {
            return vec![(0, 0)];
        }
        (0..k)
            .map(|k| {
                let r = Scenarios::road_realisation(seed, k);
                (r, r)
            })
            .collect()
    }

    /// True when runs of different seeds on `road` train on different
    /// realisations (K ≥ 2 of a random sampled road set).
    pub fn per_seed(car: &CarSetup, road: &RoadSet) -> bool {
        Self::training(car, road, 0) != Self::training(car, road, 1)
    }

    fn key(&self, car: &CarSetup, road: &RoadSet, r: u64, vehicle: &Vehicle) -> String {
        serde_json::to_string(&(road.description.realisation(r), vehicle, car.simulation))
            .expect("serialisable")
    }
}

/// The full-car problem of a variant on one road set as written (the
/// vehicle as written, one case).
pub fn car_problem(cv: CarVariant, road: Excitation) -> FullCar {
    let case = Case {
        excitation: road,
        vehicle: cv.car.vehicle,
        weight: 1.0,
    };
    problem_over(cv, vec![case])
}

/// The full-car problem of a variant on one road set over its cases, with
/// the variant's statistic and feasibility rule.
pub fn problem_over(cv: CarVariant, cases: Vec<Case>) -> FullCar {
    let (v, car) = (cv.variant, cv.car);
    FullCar::new(
        cases,
        car.scenarios.aggregate,
        car.simulation.dt,
        car.grouping,
        car.bounds.of_variables(&car.grouping.variables()),
        v.objectives.clone(),
        v.constraints,
        &car.baseline,
        car.reference_point.clone(),
        car.vehicle,
    )
}

/// The runs of an experiment: every variant × algorithm × road set × seed, in
/// the order results are written, with the problems they run on.
pub(super) struct Plan {
    /// Each variant's problems, one per road set: on the realisations its
    /// first seed trains on (the road as written with K = 1).
    pub problems: Vec<Problems>,
    pub jobs: Vec<Job>,
    /// The road inputs the runs drive the car with, shared by the validation.
    pub roads: RoadCache,
    /// The problems of the other seeds where each seed trains on its own
    /// realisations, by (variant, road set, seed).
    pub own: HashMap<(usize, usize, u64), FullCar>,
}

impl Plan {
    /// Every run of the experiment, in the order results are written, before
    /// any problem is built (what the work estimate counts).
    pub fn jobs(exp: &Experiment) -> Result<Vec<Job>> {
        exp.runnable()?;
        let mut jobs = Vec::new();
        for (vi, v) in exp.variants.iter().enumerate() {
            let names: Vec<String> = match v.car() {
                Some(car) => car.roads.iter().map(|r| r.name().to_string()).collect(),
                None => vec![crate::results::key::NONE.into()],
            };
            for (ai, alg) in v.algorithms.iter().enumerate() {
                for (ri, road) in names.iter().enumerate() {
                    for &seed in &v.seeds {
                        jobs.push(Job {
                            variant: vi,
                            algorithm: ai,
                            road: ri,
                            key: RunKey {
                                group: RunGroup {
                                    variant: v.name.clone(),
                                    grouping: v.grouping(),
                                    algorithm: alg.kind(),
                                    road: road.clone(),
                                },
                                seed,
                            },
                        });
                    }
                }
            }
        }
        Ok(jobs)
    }

    /// The plan's problems over `jobs`, their road inputs built in (or taken
    /// from) `roads`.
    pub fn of(exp: &Experiment, jobs: Vec<Job>, roads: RoadCache) -> Result<Plan> {
        let problems = exp
            .variants
            .iter()
            .map(|v| match &v.problem {
                Setup::Car(car) => Ok(Problems::Car(
                    car.roads
                        .iter()
                        .map(|r| {
                            let cv = CarVariant { variant: v, car };
                            let first = v.seeds.first().copied().unwrap_or(0);
                            let (cases, _) =
                                roads.cases(exp, cv, r, &RoadCache::training(car, r, first))?;
                            Ok(problem_over(cv, cases))
                        })
                        .collect::<Result<Vec<_>>>()?,
                )),
                Setup::Benchmark(b) => Ok(Problems::Benchmark(b.clone())),
            })
            .collect::<Result<Vec<_>>>()?;
        // Every other seed's own training set, where seeds have their own.
        let mut own = HashMap::new();
        for j in &jobs {
            let v = &exp.variants[j.variant];
            let Setup::Car(car) = &v.problem else {
                continue;
            };
            let r = &car.roads[j.road];
            let key = (j.variant, j.road, j.key.seed);
            if v.seeds.first() == Some(&j.key.seed)
                || !RoadCache::per_seed(car, r)
                || own.contains_key(&key)
            {
                continue;
            }
            let cv = CarVariant { variant: v, car };
            let (cases, _) = roads.cases(exp, cv, r, &RoadCache::training(car, r, j.key.seed))?;
            own.insert(key, problem_over(cv, cases));
        }
        Ok(Plan {
            problems,
            jobs,
            roads,
            own,
        })
    }

    /// The car problem a run trains on: its seed's own where seeds have
    /// their own realisations, else its variant's for the road set; `None`
    /// for a benchmark.
    pub fn car_of(&self, j: &Job) -> Option<&FullCar> {
        self.own
            .get(&(j.variant, j.road, j.key.seed))
            .or(match &self.problems[j.variant] {
                Problems::Car(v) => Some(&v[j.road]),
                Problems::Benchmark(_) => None,
            })
    }

    /// The problem a run optimises: [`Plan::car_of`], or the benchmark.
    pub fn problem_of(&self, j: &Job) -> &dyn Problem {
        match self.car_of(j) {
            Some(p) => p,
            None => self.problems[j.variant].get(j.road),
        }
    }

    pub fn budget(&self, exp: &Experiment, j: &Job) -> u64 {
        budget(exp, j)
    }
}

/// Evaluations run `j` will make at most.
pub(super) fn budget(exp: &Experiment, j: &Job) -> u64 {
    let v = &exp.variants[j.variant];
    v.algorithms[j.algorithm].budget(v.n_obj())
}
