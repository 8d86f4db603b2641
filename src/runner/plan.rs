//! The plan: every run of an experiment (variant × algorithm × road set ×
//! seed) in the order results are written, the problems they run on, and the
//! one cache of what road sets drive the car with.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use crate::error::Result;
use crate::model::stationary::Prepared;
use crate::optim::Problem;
use crate::problems::{Benchmark, Excitation, FullCar};
use crate::results::{RunGroup, RunKey};
use crate::road::WheelInputs;
use crate::spec::{Experiment, RoadKind, RoadSet, Setup, Variant};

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
    Bench(Benchmark),
}

impl Problems {
    pub fn get(&self, road: usize) -> &dyn Problem {
        match self {
            Problems::Car(v) => &v[road],
            Problems::Bench(b) => b,
        }
    }

    pub fn road_names(&self) -> Vec<String> {
        match self {
            Problems::Car(v) => v.iter().map(|p| p.road.name().to_string()).collect(),
            Problems::Bench(_) => vec![crate::results::key::NONE.into()],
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
        self.roads(v)
            .iter()
            .map(|r| self.realisation(exp, v, r, 0))
            .collect()
    }

    /// What each of the variant's road sets drives the car with.
    pub fn excitations(&self, exp: &Experiment, v: &Variant) -> Result<Vec<Excitation>> {
        self.excitations_at(exp, v, 0)
    }

    /// The same at realisation `r` of every sampled road set (stationary road
    /// sets have no realisations and stay as they are).
    pub fn excitations_at(
        &self,
        exp: &Experiment,
        v: &Variant,
        realisation: u64,
    ) -> Result<Vec<Excitation>> {
        self.roads(v)
            .iter()
            .map(|r| match &r.kind {
                RoadKind::Stationary {
                    road, peak_factor, ..
                } => {
                    let key = self.key(v, r, 0);
                    let mut map = self.map.lock().expect("unpoisoned");
                    Ok(map
                        .entry(key)
                        .or_insert_with(|| {
                            Excitation::Stationary(Arc::new(Prepared::new(
                                r.name(),
                                *road,
                                *peak_factor,
                                &v.spec.vehicle,
                            )))
                        })
                        .clone())
                }
                RoadKind::Sampled { .. } => Ok(Excitation::Sampled(self.realisation(
                    exp,
                    v,
                    r,
                    realisation,
                )?)),
            })
            .collect()
    }

    /// The wheel inputs of realisation `r` of a sampled road set (0: the road
    /// as written) under the variant's vehicle and time grid; a stationary
    /// road set is an error naming it.
    pub fn realisation(
        &self,
        exp: &Experiment,
        v: &Variant,
        road: &RoadSet,
        r: u64,
    ) -> Result<Arc<WheelInputs>> {
        let key = self.key(v, road, r);
        if let Some(Excitation::Sampled(w)) = self.map.lock().expect("unpoisoned").get(&key) {
            return Ok(w.clone());
        }
        // Built outside the lock: two threads may build the same inputs, both identical.
        let spec = road.spec.realisation(r);
        let profile = spec.profile(&exp.base_dir(), &exp.path, road.index)?;
        let s = &v.spec;
        let w = Arc::new(WheelInputs::new(
            road.name(),
            &profile,
            s.vehicle.speed,
            s.vehicle.wheelbase(),
            s.simulation.dt,
            s.simulation.steps(),
            road.source().unwrap_or(&exp.path),
        )?);
        self.map
            .lock()
            .expect("unpoisoned")
            .insert(key, Excitation::Sampled(w.clone()));
        Ok(w)
    }

    fn roads<'a>(&self, v: &'a Variant) -> &'a [RoadSet] {
        match &v.problem {
            Setup::Car(c) => &c.roads,
            Setup::Benchmark(_) => &[],
        }
    }

    fn key(&self, v: &Variant, road: &RoadSet, r: u64) -> String {
        let s = &v.spec;
        serde_json::to_string(&(road.spec.realisation(r), s.vehicle, s.simulation))
            .expect("serialisable")
    }
}

/// The full-car problem of a variant on one road set.
pub fn car_problem(v: &Variant, road: Excitation) -> FullCar {
    let s = &v.spec;
    let car = v.car().expect("a car variant");
    FullCar::new(
        car.vehicle,
        s.simulation.dt,
        road,
        s.grouping,
        (s.bounds.stiffness, s.bounds.damping),
        s.objectives.clone(),
        s.constraints,
        &car.baseline,
        car.reference_point.clone(),
    )
}

/// The runs of an experiment: every variant × algorithm × road set × seed, in
/// the order results are written, with the problems they run on.
pub(super) struct Plan {
    pub problems: Vec<Problems>,
    pub jobs: Vec<Job>,
    /// The road inputs the runs drive the car with, shared by the validation.
    pub roads: RoadCache,
}

impl Plan {
    pub fn of(exp: &Experiment) -> Result<Plan> {
        exp.runnable()?;
        let roads = RoadCache::default();
        let problems = exp
            .variants
            .iter()
            .map(|v| match &v.problem {
                Setup::Car(_) => Ok(Problems::Car(
                    roads
                        .excitations(exp, v)?
                        .into_iter()
                        .map(|w| car_problem(v, w))
                        .collect(),
                )),
                Setup::Benchmark(b) => Ok(Problems::Bench(b.clone())),
            })
            .collect::<Result<Vec<_>>>()?;
        let mut jobs = Vec::new();
        for (vi, v) in exp.variants.iter().enumerate() {
            let names = problems[vi].road_names();
            for (ai, alg) in v.spec.algorithms.iter().enumerate() {
                for (ri, road) in names.iter().enumerate() {
                    for &seed in &v.spec.seeds {
                        jobs.push(Job {
                            variant: vi,
                            algorithm: ai,
                            road: ri,
                            key: RunKey {
                                group: RunGroup {
                                    variant: v.name.clone(),
                                    grouping: v.car().map(|_| v.spec.grouping),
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
        Ok(Plan {
            problems,
            jobs,
            roads,
        })
    }

    pub fn budget(&self, exp: &Experiment, j: &Job) -> u64 {
        let p = self.problems[j.variant].get(j.road);
        exp.variants[j.variant].spec.algorithms[j.algorithm].budget(p.n_obj())
    }
}
