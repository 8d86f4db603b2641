//! Turns finished runs into the typed rows of every results file: the fronts
//! with every car metric, the generations, the selected designs with their
//! improvements, the named designs and the time histories the report draws.

use rayon::prelude::*;

use super::{Job, Problems};
use crate::error::Result;
use crate::model::stationary::{expected_with, gains, Quadrature, StationaryRoad};
use crate::model::{Metric, Metrics, Simulator, Suspension, Vehicle};
use crate::optim::select::{improvement, select};
use crate::optim::RunResult;
use crate::results::generalisation::selected_name;
use crate::results::timeseries::selected_label;
use crate::results::{
    DesignRow, FrontRow, GeneralisationRow, GenerationRow, PopulationRow, ResponseRow, Scores,
    SelectedRow, SpeedClassRow, TraceRecord,
};
use crate::road::iso8608;
use std::sync::Arc;

use crate::road::{RoadSpec, WheelInputs};
use crate::spec::Experiment;

/// The finished runs of an experiment, in plan order, with what they ran on.
pub(super) struct Rows<'a> {
    pub exp: &'a Experiment,
    pub problems: &'a [Problems],
    pub jobs: &'a [Job],
    pub outputs: &'a [(RunResult, f64)],
}

impl Rows<'_> {
    fn runs(&self) -> impl Iterator<Item = (&Job, &RunResult)> {
        self.jobs.iter().zip(self.outputs.iter().map(|o| &o.0))
    }

    /// Every metric of designs of a car problem (the optimiser kept only the
    /// objectives); `None` for a benchmark.
    fn car_metrics(&self, j: &Job, xs: &[Vec<f64>]) -> Option<Vec<Metrics>> {
        match &self.problems[j.variant] {
            Problems::Car(v) => {
                let p = &v[j.road];
                let designs: Vec<Suspension> =
                    xs.iter().map(|x| p.grouping.suspension(x)).collect();
                Some(p.all_metrics(&designs))
            }
            Problems::Bench(_) => None,
        }
    }

    /// What a design scored: every car metric, or the benchmark's objectives.
    fn scores(metrics: Option<&Metrics>, objectives: &[f64]) -> Scores {
        match metrics {
            Some(m) => Scores::Car(*m),
            None => Scores::Benchmark(objectives.to_vec()),
        }
    }

    /// The names of a run's objectives (`J1`, … or `f1`, …).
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

    /// `fronts.parquet`.
    pub fn fronts(&self) -> Vec<FrontRow> {
        let mut rows = Vec::new();
        for (j, r) in self.runs() {
            let xs: Vec<Vec<f64>> = r.front.iter().map(|i| i.x.clone()).collect();
            let metrics = self.car_metrics(j, &xs);
            for (k, ind) in r.front.iter().enumerate() {
                rows.push(FrontRow {
                    key: j.key.clone(),
                    point: k,
                    variables: ind.x.clone(),
                    scores: Self::scores(metrics.as_ref().map(|m| &m[k]), &ind.eval.objectives),
                    feasible: ind.eval.feasible(),
                    violation: ind.eval.total_violation(),
                });
            }
        }
        rows
    }

    /// `generations.parquet`.
    pub fn generations(&self) -> Vec<GenerationRow> {
        let mut rows = Vec::new();
        for (j, r) in self.runs() {
            let names = self.objective_names(j);
            for g in &r.history {
                rows.push(GenerationRow {
                    key: j.key.clone(),
                    generation: g.generation,
                    evaluations: g.evaluations,
                    hypervolume: g.hypervolume,
                    feasible_fraction: g.feasible_fraction,
                    best: names.iter().cloned().zip(g.best.iter().copied()).collect(),
                });
            }
        }
        rows
    }

    /// The baseline's objectives of a run's problem (ones for a benchmark).
    fn baseline_objectives(&self, j: &Job) -> Vec<f64> {
        match &self.problems[j.variant] {
            Problems::Car(v) => v[j.road].baseline.clone(),
            Problems::Bench(b) => vec![1.0; b.n_obj],
        }
    }

    /// Index of the chosen design among each run's selectable designs.
    fn choices(&self) -> Vec<Option<usize>> {
        self.runs()
            .map(|(j, r)| {
                let spec = &self.exp.variants[j.variant].spec;
                let objs: Vec<Vec<f64>> = r
                    .selectable
                    .iter()
                    .map(|i| i.eval.objectives.clone())
                    .collect();
                let feas: Vec<bool> = r.selectable.iter().map(|i| i.eval.feasible()).collect();
                select(&spec.selection, &objs, &feas, &self.baseline_objectives(j))
            })
            .collect()
    }

    /// `selected.parquet`.
    pub fn selected(&self) -> Result<Vec<SelectedRow>> {
        let mut rows = Vec::new();
        for ((j, r), choice) in self.runs().zip(self.choices()) {
            let spec = &self.exp.variants[j.variant].spec;
            let selection = serde_json::to_string(&spec.selection)
                .unwrap_or_default()
                .replace('"', "");
            let n_var = match &self.problems[j.variant] {
                Problems::Car(_) => spec.grouping.variables().len(),
                Problems::Bench(b) => b.n_var,
            };
            let (x, objectives, feasible) = match choice {
                Some(c) => (
                    r.selectable[c].x.clone(),
                    r.selectable[c].eval.objectives.clone(),
                    true,
                ),
                None => (
                    vec![f64::NAN; n_var],
                    vec![f64::NAN; self.objective_names(j).len()],
                    false,
                ),
            };
            let (scores, improvement_values) = match &self.problems[j.variant] {
                Problems::Car(v) => {
                    let p = &v[j.road];
                    let base = p.all_metrics(&[spec.baseline_design(&self.exp.path)?])[0];
                    let m = if feasible {
                        self.car_metrics(j, std::slice::from_ref(&x))
                            .map(|m| m[0])
                            .unwrap_or_else(Metrics::nan)
                    } else {
                        Metrics::nan()
                    };
                    let imp =
                        Metric::ALL.map(|metric| improvement(metric.of(&base), metric.of(&m)));
                    (Scores::Car(m), Some(imp))
                }
                Problems::Bench(_) => (Scores::Benchmark(objectives), None),
            };
            rows.push(SelectedRow {
                key: j.key.clone(),
                selection,
                variables: x,
                scores,
                feasible,
                improvement: improvement_values,
            });
        }
        Ok(rows)
    }

    /// Per algorithm of variant `vi`, the selected design of the median seed on
    /// its road set `ri` (by the balanced score), labelled `<variant>/<algorithm>`.
    fn median_picks(
        &self,
        vi: usize,
        ri: usize,
        choices: &[Option<usize>],
    ) -> Vec<(String, Suspension)> {
        let v = &self.exp.variants[vi];
        let Problems::Car(ps) = &self.problems[vi] else {
            return Vec::new();
        };
        let p = &ps[ri];
        let mut out = Vec::new();
        for (ai, alg) in v.spec.algorithms.iter().enumerate() {
            let mut picks: Vec<(f64, Vec<f64>)> = Vec::new();
            for (k, j) in self.jobs.iter().enumerate() {
                if j.variant == vi && j.algorithm == ai && j.road == ri {
                    if let Some(c) = choices[k] {
                        let f = &self.outputs[k].0.selectable[c].eval.objectives;
                        let score = f
                            .iter()
                            .zip(&p.baseline)
                            .map(|(v, b)| improvement(*b, *v))
                            .fold(f64::INFINITY, f64::min);
                        picks.push((score, self.outputs[k].0.selectable[c].x.clone()));
                    }
                }
            }
            picks.sort_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((_, x)) = picks.get(picks.len().saturating_sub(1) / 2) {
                out.push((
                    selected_label(&v.name, alg.kind()),
                    p.grouping.suspension(x),
                ));
            }
        }
        out
    }

    /// The designs the model-only files describe: the baseline, the named
    /// designs, and the median seed's selected design of every algorithm of
    /// the main variant on the report's road set and of every variant
    /// optimised on a stationary road set.
    fn model_designs(&self) -> Result<Vec<(String, Suspension)>> {
        let main = &self.exp.variants[0].spec;
        let mut designs = vec![(
            "baseline".to_string(),
            main.baseline_design(&self.exp.path)?,
        )];
        for d in main.named_designs(&self.exp.path)? {
            designs.push((d.name, d.suspension));
        }
        let choices = self.choices();
        for (vi, v) in self.exp.variants.iter().enumerate() {
            let ri = if vi == 0 {
                main.report
                    .road
                    .as_ref()
                    .and_then(|r| v.spec.roads.iter().position(|x| &x.name == r))
                    .unwrap_or(0)
            } else {
                match v.spec.roads.iter().position(|r| r.stationary.is_some()) {
                    Some(ri) => ri,
                    None => continue,
                }
            };
            designs.extend(self.median_picks(vi, ri, &choices));
        }
        Ok(designs)
    }

    /// `frequency_response.parquet`: every model design's gains on 241
    /// log-spaced frequencies from 0.5 to 30 Hz, for the main variant's vehicle.
    pub fn responses(&self) -> Result<Vec<ResponseRow>> {
        let vehicle = self.exp.variants[0].spec.vehicle;
        let n = 240;
        let freqs: Vec<f64> = (0..=n)
            .map(|k| 0.5 * 60f64.powf(k as f64 / n as f64))
            .collect();
        let mut out = Vec::new();
        for (name, d) in self.model_designs()? {
            for &f in &freqs {
                out.push(ResponseRow {
                    design: name.clone(),
                    frequency: f,
                    gains: gains(&vehicle, &d, f),
                });
            }
        }
        Ok(out)
    }

    /// `speed_class.parquet`: every model design but the baseline on
    /// stationary ISO classes A–E at 5, 7.5, … 35 m/s, against the baseline on
    /// the same road; band, waviness and peak factor those of the spec's first
    /// stationary road set (the defaults without one), limits the main
    /// variant's.
    pub fn speed_class(&self) -> Result<Vec<SpeedClassRow>> {
        let main = &self.exp.variants[0].spec;
        let st = self.exp.spec.roads.iter().find_map(|r| r.stationary);
        let (band, waviness, peak, coherence) = match &st {
            Some(s) => (s.band, s.waviness, s.peak_factor, s.coherence),
            None => ([iso8608::N_LOW, iso8608::N_HIGH], 2.0, 3.0, None),
        };
        let designs = self.model_designs()?;
        let speeds: Vec<f64> = (0..=12).map(|k| 5.0 + 2.5 * k as f64).collect();
        let per_speed: Vec<Vec<SpeedClassRow>> = speeds
            .par_iter()
            .map(|&speed| {
                let vehicle = Vehicle {
                    speed,
                    ..main.vehicle
                };
                let mut rows = Vec::new();
                for class in ['A', 'B', 'C', 'D', 'E'] {
                    let road = StationaryRoad {
                        gd0: iso8608::class_gd0(class).expect("a class"),
                        band,
                        waviness,
                        coherence,
                    };
                    let quad = Quadrature::new(&vehicle, &road);
                    let m = |d: &Suspension| expected_with(&quad, &vehicle, d).metrics(peak);
                    let base = m(&designs[0].1);
                    let j = |x: &Metrics| [x.j1, x.j2, x.j3];
                    for (name, d) in &designs[1..] {
                        let e = m(d);
                        rows.push(SpeedClassRow {
                            design: name.clone(),
                            speed,
                            class,
                            baseline: j(&base),
                            values: j(&e),
                            improvement: std::array::from_fn(|k| {
                                improvement(j(&base)[k], j(&e)[k])
                            }),
                            feasible: main.constraints.feasible(&e),
                            baseline_feasible: main.constraints.feasible(&base),
                        });
                    }
                }
                rows
            })
            .collect();
        Ok(per_speed.into_iter().flatten().collect())
    }

    /// `timeseries.parquet`: for each road set, the baseline, the named designs
    /// and, per variant and algorithm, the selected design of the median seed
    /// (by the balanced score).
    pub fn timeseries(&self) -> Result<Vec<TraceRecord>> {
        let mut rows = Vec::new();
        let choices = self.choices();
        let mut traced: std::collections::BTreeSet<(String, String)> = Default::default();
        for (vi, v) in self.exp.variants.iter().enumerate() {
            let Problems::Car(ps) = &self.problems[vi] else {
                continue;
            };
            for (ri, p) in ps.iter().enumerate() {
                // A stationary road set has expected values, no time history.
                let Some(inputs) = p.road.sampled() else {
                    continue;
                };
                let mut designs: Vec<(String, Suspension)> =
                    vec![("baseline".into(), v.spec.baseline_design(&self.exp.path)?)];
                for d in v.spec.named_designs(&self.exp.path)? {
                    designs.push((d.name, d.suspension));
                }
                designs.extend(self.median_picks(vi, ri, &choices));
                let sim = Simulator::new(p.vehicle, p.dt, &inputs.u, false);
                for (label, d) in designs {
                    if !traced.insert((inputs.name.clone(), label.clone())) {
                        continue;
                    }
                    let (_, trace) = sim.trace(&d);
                    rows.push(TraceRecord {
                        variant: v.name.clone(),
                        road: inputs.name.clone(),
                        design: label,
                        trace,
                    });
                }
            }
        }
        Ok(rows)
    }

    /// `designs.parquet`: the baseline and the named designs on every road set
    /// of every variant.
    pub fn designs(&self) -> Result<Vec<DesignRow>> {
        let mut rows = Vec::new();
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
                let suspensions: Vec<Suspension> = designs.iter().map(|d| d.1).collect();
                for ((name, d), m) in designs.iter().zip(p.all_metrics(&suspensions)) {
                    rows.push(DesignRow {
                        variant: v.name.clone(),
                        road: p.road.name().to_string(),
                        design: name.clone(),
                        suspension: *d,
                        feasible: p.limits.feasible(&m),
                        metrics: m,
                    });
                }
            }
        }
        Ok(rows)
    }

    /// `population.parquet`: every evaluated design.
    pub fn population(&self) -> Vec<PopulationRow> {
        let mut rows = Vec::new();
        for (j, r) in self.runs() {
            let names = self.objective_names(j);
            for (g, ind) in &r.all {
                rows.push(PopulationRow {
                    key: j.key.clone(),
                    generation: *g,
                    variables: ind.x.clone(),
                    objectives: names
                        .iter()
                        .cloned()
                        .zip(ind.eval.objectives.iter().copied())
                        .collect(),
                    violation: ind.eval.total_violation(),
                    feasible: ind.eval.feasible(),
                });
            }
        }
        rows
    }

    /// `generalisation.parquet`: for each variant with `validation:`, the
    /// baseline, the named designs and every run's selected design on
    /// realisations 0 … R of each road set validated on (only 0 for a road set
    /// with nothing random), simulated exactly as `evaluate` simulates. The
    /// road sets validated on are those optimised on (stationary ones
    /// skipped), or the spec's road sets `validation.on` names.
    pub fn generalisation(&self) -> Result<Vec<GeneralisationRow>> {
        let choices = self.choices();
        let mut out = Vec::new();
        let realised: std::sync::Mutex<std::collections::HashMap<String, Arc<WheelInputs>>> =
            Default::default();
        for (vi, v) in self.exp.variants.iter().enumerate() {
            let (Some(val), Problems::Car(ps)) = (&v.spec.validation, &self.problems[vi]) else {
                continue;
            };
            let mut named = vec![(
                "baseline".to_string(),
                None,
                v.spec.baseline_design(&self.exp.path)?,
            )];
            for d in v.spec.named_designs(&self.exp.path)? {
                named.push((d.name, None, d.suspension));
            }
            // Road sets validated on, each with its index in the spec that
            // declares it (for errors), the inputs of realisation 0 when they
            // are at hand, and the designs: (name, selected, tuned on, suspension).
            type Entry = (
                String,
                Option<(crate::algorithms::AlgorithmKind, u64)>,
                String,
                Suspension,
            );
            type Target = (RoadSpec, usize, Option<Arc<WheelInputs>>, Vec<Entry>);
            let mut targets: Vec<Target> = Vec::new();
            for (ri, p) in ps.iter().enumerate() {
                let tuned_on = p.road.name().to_string();
                let on: Vec<(RoadSpec, usize, Option<Arc<WheelInputs>>)> = if val.on.is_empty() {
                    p.road
                        .sampled()
                        .map(|w| (v.spec.roads[ri].clone(), ri, Some(w.clone())))
                        .into_iter()
                        .collect()
                } else {
                    val.on
                        .iter()
                        .map(|n| {
                            let (bi, r) = self
                                .exp
                                .spec
                                .roads
                                .iter()
                                .enumerate()
                                .find(|(_, r)| &r.name == n)
                                .expect("validated on load");
                            (r.clone(), bi, None)
                        })
                        .collect()
                };
                for (road, index, r0) in on {
                    let at = match targets.iter().position(|t| t.0.name == road.name) {
                        Some(k) => k,
                        None => {
                            let designs = named
                                .iter()
                                .map(|(n, s, d)| (n.clone(), *s, road.name.clone(), *d))
                                .collect();
                            targets.push((road, index, r0, designs));
                            targets.len() - 1
                        }
                    };
                    for (k, j) in self.jobs.iter().enumerate() {
                        if j.variant == vi && j.road == ri {
                            if let Some(c) = choices[k] {
                                let g = &j.key.group;
                                targets[at].3.push((
                                    selected_name(&g.variant, g.algorithm, j.key.seed),
                                    Some((g.algorithm, j.key.seed)),
                                    tuned_on.clone(),
                                    p.grouping.suspension(&self.outputs[k].0.selectable[c].x),
                                ));
                            }
                        }
                    }
                }
            }
            let (vehicle, dt) = (v.spec.vehicle, v.spec.simulation.dt);
            let limits = v.spec.constraints;
            for (road, index, r0, designs) in targets {
                let last = if road.is_random() {
                    val.realisations
                } else {
                    0
                };
                let suspensions: Vec<Suspension> = designs.iter().map(|d| d.3).collect();
                let per_realisation: Vec<Result<Vec<GeneralisationRow>>> = (0..=last)
                    .into_par_iter()
                    .map(|r| {
                        // Variants validated on the same road set share its
                        // realisations: each is generated once.
                        let key = serde_json::to_string(&(
                            road.realisation(r),
                            vehicle,
                            v.spec.simulation,
                        ))
                        .expect("serialisable");
                        let cached = realised.lock().expect("unpoisoned").get(&key).cloned();
                        let inputs = match (&r0, r, cached) {
                            (Some(w), 0, _) => w.clone(),
                            (_, _, Some(w)) => w,
                            _ => {
                                let profile = road.realisation(r).profile(
                                    &self.exp.base_dir(),
                                    &self.exp.path,
                                    index,
                                )?;
                                let w = Arc::new(WheelInputs::new(
                                    &road.name,
                                    &profile,
                                    vehicle.speed,
                                    vehicle.wheelbase(),
                                    dt,
                                    v.spec.simulation.steps(),
                                    &self.exp.path,
                                )?);
                                realised.lock().expect("unpoisoned").insert(key, w.clone());
                                w
                            }
                        };
                        let sim = Simulator::new(vehicle, dt, &inputs.u, true);
                        let metrics: Vec<Metrics> = suspensions
                            .chunks(crate::model::LANES)
                            .flat_map(|c| sim.evaluate(c))
                            .collect();
                        let base = metrics[0];
                        Ok(designs
                            .iter()
                            .zip(&metrics)
                            .map(|((name, selected, tuned_on, _), m)| GeneralisationRow {
                                variant: v.name.clone(),
                                road: road.name.clone(),
                                tuned_on: tuned_on.clone(),
                                design: name.clone(),
                                selected: *selected,
                                realisation: r,
                                metrics: *m,
                                feasible: limits.feasible(m),
                                improvement: Metric::ALL.map(|x| improvement(x.of(&base), x.of(m))),
                            })
                            .collect())
                    })
                    .collect();
                for rows in per_realisation {
                    out.extend(rows?);
                }
            }
        }
        Ok(out)
    }
}
