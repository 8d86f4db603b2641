//! Turns finished runs into the typed rows of every results file: here the
//! fronts with every car metric, the generations, the selected designs with
//! their improvements and the evaluated population; the files the model
//! alone fills (frequency responses, the speed × class map) in [`model`], and
//! those that simulate the named and selected designs again (designs, time
//! histories, out-of-sample validation) in [`simulated`].

pub(super) mod comparisons;
mod model;
mod simulated;

use super::plan::{Job, Plan, Problems};
use crate::error::Result;
use crate::model::{Metric, Metrics};
use crate::optim::select::{improvement, select};
use crate::optim::RunResult;
use crate::results::{FrontRow, GenerationRow, PopulationRow, ReferenceRow, Scores, SelectedRow};
use crate::spec::Experiment;

/// The finished runs of an experiment, in plan order, with what they ran on.
pub(in crate::runner) struct Rows<'a> {
    pub exp: &'a Experiment,
    pub plan: &'a Plan,
    pub outputs: &'a [(RunResult, f64)],
    /// Each run's `(hv_fraction, igd_plus)` per generation, in plan order.
    pub distances: &'a [Vec<(f64, f64)>],
}

impl Rows<'_> {
    fn runs(&self) -> impl Iterator<Item = (&Job, &RunResult)> {
        self.plan.jobs.iter().zip(self.outputs.iter().map(|o| &o.0))
    }

    /// Every metric of designs of a car problem (the optimiser kept only the
    /// objectives); `None` for a benchmark.
    fn car_metrics(&self, j: &Job, xs: &[Vec<f64>]) -> Option<Vec<Metrics>> {
        let p = self.plan.car_of(j)?;
        let designs: Vec<crate::model::Suspension> =
            xs.iter().map(|x| p.grouping.suspension(x)).collect();
        Some(p.all_metrics(&designs))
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
        match &self.plan.problems[j.variant] {
            Problems::Car(_) => self.exp.variants[j.variant]
                .objectives
                .iter()
                .map(|m| m.name().to_string())
                .collect(),
            Problems::Benchmark(b) => (1..=b.n_obj).map(|k| format!("f{k}")).collect(),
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
        for ((j, r), d) in self.runs().zip(self.distances) {
            let names = self.objective_names(j);
            for (g, &(hv_fraction, igd_plus)) in r.history.iter().zip(d) {
                rows.push(GenerationRow {
                    key: j.key.clone(),
                    generation: g.generation,
                    evaluations: g.evaluations,
                    hypervolume: g.hypervolume,
                    feasible_fraction: g.feasible_fraction,
                    hv_fraction,
                    igd_plus,
                    best: names.iter().cloned().zip(g.best.iter().copied()).collect(),
                });
            }
        }
        rows
    }

    /// The baseline's objectives of a run's problem (ones for a benchmark).
    fn baseline_objectives(&self, j: &Job) -> Vec<f64> {
        match (self.plan.car_of(j), &self.plan.problems[j.variant]) {
            (Some(p), _) => p.baseline.clone(),
            (None, Problems::Benchmark(b)) => vec![1.0; b.n_obj],
            // `car_of` has every car run's problem.
            (None, Problems::Car(_)) => Vec::new(),
        }
    }

    /// Index of the chosen design among each run's selectable designs.
    fn choices(&self) -> Vec<Option<usize>> {
        self.runs()
            .map(|(j, r)| {
                let v = &self.exp.variants[j.variant];
                let objs: Vec<Vec<f64>> = r
                    .selectable
                    .iter()
                    .map(|i| i.eval.objectives.clone())
                    .collect();
                let feas: Vec<bool> = r.selectable.iter().map(|i| i.eval.feasible()).collect();
                select(&v.selection, &objs, &feas, &self.baseline_objectives(j))
            })
            .collect()
    }

    /// Each run's knees, `[comfort first, road holding first]`: among its
    /// feasible selectable designs no worse than the baseline on every other
    /// objective, the index of the best on J1 and on J2; `None` where the
    /// variant does not minimise that index or no design qualifies.
    fn knees(&self) -> Vec<[Option<usize>; 2]> {
        self.runs()
            .map(|(j, r)| {
                let v = &self.exp.variants[j.variant];
                let base = self.baseline_objectives(j);
                [Metric::J1, Metric::J2].map(|m| {
                    let k = v.objectives.iter().position(|o| *o == m)?;
                    r.selectable
                        .iter()
                        .enumerate()
                        .filter(|(_, i)| i.eval.feasible())
                        .map(|(n, i)| {
                            let gains: Vec<f64> = i
                                .eval
                                .objectives
                                .iter()
                                .zip(&base)
                                .map(|(x, b)| improvement(*b, *x))
                                .collect();
                            (n, gains)
                        })
                        .filter(|(_, g)| {
                            g.iter().enumerate().all(|(o, x)| o == k || *x >= 0.0)
                                && g[k].is_finite()
                        })
                        .fold(None, |best: Option<(usize, f64)>, (n, g)| match best {
                            Some((_, b)) if b >= g[k] => best,
                            _ => Some((n, g[k])),
                        })
                        .map(|(n, _)| n)
                })
            })
            .collect()
    }

    /// `selected.parquet`.
    pub fn selected(&self) -> Result<Vec<SelectedRow>> {
        let mut rows = Vec::new();
        for ((j, r), choice) in self.runs().zip(self.choices()) {
            let v = &self.exp.variants[j.variant];
            let selection = serde_json::to_string(&v.selection)
                .unwrap_or_default()
                .replace('"', "");
            let n_var = match &self.plan.problems[j.variant] {
                Problems::Car(_) => v.grouping().map_or(0, |g| g.variables().len()),
                Problems::Benchmark(b) => b.n_var,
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
            let car = self.exp.variants[j.variant].car();
            let (scores, improvement_values) = match (self.plan.car_of(j), car) {
                (Some(p), Some(car)) => {
                    let base = p.all_metrics(&[car.baseline])[0];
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
                _ => (Scores::Benchmark(objectives), None),
            };
            rows.push(SelectedRow {
                key: j.key.clone(),
                selection,
                stopped_at: r.history.last().map_or(0, |h| h.generation),
                variables: x,
                scores,
                feasible,
                improvement: improvement_values,
            });
        }
        Ok(rows)
    }

    /// `reference.parquet`: every point of every reference front, with every
    /// car metric simulated again (the search kept only the objectives).
    pub fn reference(&self, refs: &[super::reference::Reference]) -> Vec<ReferenceRow> {
        let mut rows = Vec::new();
        for x in refs {
            let v = &self.exp.variants[x.variant];
            let (grouping, road) = match &self.plan.problems[x.variant] {
                Problems::Car(p) => (v.grouping(), p[x.road].road.name().to_string()),
                Problems::Benchmark(_) => (None, crate::results::key::NONE.to_string()),
            };
            let metrics = match &self.plan.problems[x.variant] {
                Problems::Car(p) => {
                    let p = &p[x.road];
                    let designs: Vec<crate::model::Suspension> = x
                        .points
                        .iter()
                        .map(|(_, i)| p.grouping.suspension(&i.x))
                        .collect();
                    Some(p.all_metrics(&designs))
                }
                Problems::Benchmark(_) => None,
            };
            for (k, (source, ind)) in x.points.iter().enumerate() {
                rows.push(ReferenceRow {
                    variant: v.name.clone(),
                    grouping,
                    road: road.clone(),
                    source: *source,
                    variables: ind.x.clone(),
                    scores: Self::scores(metrics.as_ref().map(|m| &m[k]), &ind.eval.objectives),
                    feasible: ind.eval.feasible(),
                    search: x.search,
                });
            }
        }
        rows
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
}
