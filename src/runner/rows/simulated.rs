//! The rows that simulate the baseline, the named designs and the selected
//! designs again: every design on every road set, the time histories the
//! report draws, and the out-of-sample validation on fresh realisations.

use rayon::prelude::*;

use super::Rows;
use crate::error::Result;
use crate::model::{Metric, Metrics, Simulator, Suspension};
use crate::optim::select::improvement;
use crate::results::{
    DesignId, DesignRow, GeneralisationRow, KneeRow, LinearisedRow, ScenarioRow, ToleranceRow,
    TraceRecord, VerdictSetRow,
};
use crate::spec::{CarVariant, RoadSet};

use super::super::plan::{problem_over, Problems, RoadCache};

/// A design validated on a road set: its identity, the road set it was tuned
/// on, and its springs and dampers.
type Validated = (DesignId, String, Suspension);

impl Rows<'_> {
    /// `timeseries.parquet`: for each road set, the baseline, the named designs
    /// and, per variant and algorithm, the selected design of the median seed
    /// (by the balanced score).
    pub fn timeseries(&self) -> Vec<TraceRecord> {
        let mut rows = Vec::new();
        let choices = self.choices();
        let mut traced: std::collections::BTreeSet<(String, DesignId)> = Default::default();
        for (vi, v) in self.exp.variants.iter().enumerate() {
            let (Problems::Car(ps), Some(car)) = (&self.plan.problems[vi], v.car()) else {
                continue;
            };
            for (ri, p) in ps.iter().enumerate() {
                // A stationary road set has expected values, no time history.
                let Some(inputs) = p.road.sampled() else {
                    continue;
                };
                let mut designs = car.evaluated();
                designs.extend(self.median_picks(vi, ri, &choices));
                let sim = Simulator::new(p.vehicle, p.dt, &inputs.u, false);
                for (id, d) in designs {
                    if !traced.insert((inputs.name.clone(), id.clone())) {
                        continue;
                    }
                    let (_, trace) = sim.trace(&d);
                    rows.push(TraceRecord {
                        variant: v.name.clone(),
                        road: inputs.name.clone(),
                        design: id,
                        trace,
                    });
                }
            }
        }
        rows
    }

    /// `linearised.parquet`: for each car variant with one scenario and a
    /// nonlinear design, the baseline, the named designs and each
    /// algorithm's median-seed pick on each sampled road set as written,
    /// under the car as specified and under its linearisation (the design's
    /// own rebound ratios dropped with the vehicle's nonlinear elements).
    pub fn linearised(&self) -> Vec<LinearisedRow> {
        let choices = self.choices();
        let mut rows = Vec::new();
        for (vi, v) in self.exp.variants.iter().enumerate() {
            let (Problems::Car(ps), Some(car)) = (&self.plan.problems[vi], v.car()) else {
                continue;
            };
            for (ri, p) in ps.iter().enumerate() {
                let ([case], Some(_)) = (p.cases.as_slice(), p.road.sampled()) else {
                    continue;
                };
                let mut designs = car.evaluated();
                designs.extend(self.median_picks(vi, ri, &choices));
                if !designs.iter().any(|(_, d)| case.vehicle.nonlinear_for(d)) {
                    continue;
                }
                let as_specified: Vec<Suspension> = designs.iter().map(|d| d.1).collect();
                let linear: Vec<Suspension> = as_specified
                    .iter()
                    .map(|d| Suspension {
                        rebound_ratio: None,
                        ..*d
                    })
                    .collect();
                let reference = p.extended.map(|e| e.linearised());
                let cars = [
                    (
                        false,
                        case.excitation.metrics(
                            &case.vehicle,
                            p.dt,
                            &as_specified,
                            true,
                            p.extended.as_ref(),
                        ),
                    ),
                    (
                        true,
                        case.excitation.metrics(
                            &case.vehicle.linearised(),
                            p.dt,
                            &linear,
                            true,
                            reference.as_ref(),
                        ),
                    ),
                ];
                for (linearised, metrics) in cars {
                    for ((id, _), m) in designs.iter().zip(metrics) {
                        rows.push(LinearisedRow {
                            variant: v.name.clone(),
                            road: p.road.name().to_string(),
                            design: id.clone(),
                            linearised,
                            metrics: m,
                        });
                    }
                }
            }
        }
        rows
    }

    /// `designs.parquet`: the baseline and the named designs on every road set
    /// of every variant.
    pub fn designs(&self) -> Vec<DesignRow> {
        let mut rows = Vec::new();
        for (vi, v) in self.exp.variants.iter().enumerate() {
            let (Problems::Car(ps), Some(car)) = (&self.plan.problems[vi], v.car()) else {
                continue;
            };
            let designs = car.evaluated();
            let suspensions: Vec<Suspension> = designs.iter().map(|d| d.1).collect();
            for p in ps {
                for ((id, d), m) in designs.iter().zip(p.all_metrics(&suspensions)) {
                    rows.push(DesignRow {
                        variant: v.name.clone(),
                        road: p.road.name().to_string(),
                        design: id.clone(),
                        suspension: *d,
                        feasible: p.limits.feasible(&m),
                        metrics: m,
                    });
                }
            }
        }
        rows
    }

    /// `scenarios.parquet`: for each variant with more than one scenario, the
    /// baseline, the named designs and every run's selected design in each
    /// scenario of each road set it runs on (the values its statistic was
    /// taken over).
    pub fn scenarios(&self) -> Vec<ScenarioRow> {
        let choices = self.choices();
        let mut rows = Vec::new();
        for (vi, v) in self.exp.variants.iter().enumerate() {
            let (Problems::Car(ps), Some(car)) = (&self.plan.problems[vi], v.car()) else {
                continue;
            };
            if !car.scenarios.is_many() {
                continue;
            }
            for (ri, shared) in ps.iter().enumerate() {
                let road = &car.roads[ri];
                // One training set for every seed, or each seed's own: the
                // baseline and the named designs on each, every run on its own.
                let per_seed = RoadCache::per_seed(car, road);
                let first = v.seeds.first().copied().unwrap_or(0);
                let sets: Vec<u64> = if per_seed {
                    v.seeds.clone()
                } else {
                    vec![first]
                };
                for seed in sets {
                    let p = self.plan.own.get(&(vi, ri, seed)).unwrap_or(shared);
                    let mut designs = car.evaluated();
                    for (k, j) in self.plan.jobs.iter().enumerate() {
                        let mine =
                            j.variant == vi && j.road == ri && (!per_seed || j.key.seed == seed);
                        if let (true, Some(c)) = (mine, choices[k]) {
                            let g = &j.key.group;
                            designs.push((
                                DesignId::seed(&g.variant, g.algorithm, j.key.seed),
                                p.grouping.suspension(&self.outputs[k].0.selectable[c].x),
                            ));
                        }
                    }
                    let suspensions: Vec<Suspension> = designs.iter().map(|d| d.1).collect();
                    let labels: Vec<u64> = RoadCache::training(car, road, seed)
                        .iter()
                        .map(|r| r.0)
                        .collect();
                    let conditions = car.scenarios.conditions(&labels);
                    let per_case = p.case_metrics(&suspensions);
                    for (i, (id, _)) in designs.iter().enumerate() {
                        for (c, m) in conditions.iter().zip(&per_case) {
                            let m = m[i];
                            rows.push(ScenarioRow {
                                variant: v.name.clone(),
                                road: road.name().to_string(),
                                design: id.clone(),
                                realisation: road.stationary().is_none().then_some(c.realisation),
                                load: car.scenarios.loads[c.load].name.clone(),
                                speed: c.vehicle.speed,
                                duration: car
                                    .simulation
                                    .duration_at(car.vehicle.speed, c.vehicle.speed),
                                weight: c.weight,
                                feasible: p.limits.feasible(&m),
                                metrics: m,
                            });
                        }
                    }
                }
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
        for (vi, v) in self.exp.variants.iter().enumerate() {
            let (Some(val), Problems::Car(ps), Some(car)) =
                (&v.validation, &self.plan.problems[vi], v.car())
            else {
                continue;
            };
            let Some(base) = self.exp.base.car() else {
                continue;
            };
            let cv = CarVariant { variant: v, car };
            // Road sets validated on, each with its designs: (identity, tuned
            // on, suspension); the baseline and the named designs first.
            let mut targets: Vec<(&RoadSet, Vec<Validated>)> = Vec::new();
            for (ri, p) in ps.iter().enumerate() {
                let tuned_on = p.road.name().to_string();
                let on: Vec<&RoadSet> = if val.on.is_empty() {
                    p.road
                        .sampled()
                        .map(|_| &car.roads[ri])
                        .into_iter()
                        .collect()
                } else {
                    val.on
                        .iter()
                        .map(|n| base.road(n).expect("validated on load"))
                        .collect()
                };
                for road in on {
                    let at = match targets.iter().position(|t| t.0.name() == road.name()) {
                        Some(k) => k,
                        None => {
                            let designs = car
                                .evaluated()
                                .into_iter()
                                .map(|(id, d)| (id, road.name().to_string(), d))
                                .collect();
                            targets.push((road, designs));
                            targets.len() - 1
                        }
                    };
                    for (k, j) in self.plan.jobs.iter().enumerate() {
                        if j.variant == vi && j.road == ri {
                            if let Some(c) = choices[k] {
                                let g = &j.key.group;
                                targets[at].1.push((
                                    DesignId::seed(&g.variant, g.algorithm, j.key.seed),
                                    tuned_on.clone(),
                                    p.grouping.suspension(&self.outputs[k].0.selectable[c].x),
                                ));
                            }
                        }
                    }
                }
            }
            let limits = v.constraints;
            for (road, designs) in targets {
                let last = if road.description.is_random() {
                    val.realisations
                } else {
                    0
                };
                let suspensions: Vec<Suspension> = designs.iter().map(|d| d.2).collect();
                // Variants validated on the same road set share its
                // realisations, and realisation 0 is the road the runs saw.
                // With `scenarios:`, each realisation is taken under every
                // load and speed, by the same statistic.
                for (r, metrics) in self.on_realisations(cv, road, 0..=last, &suspensions)? {
                    out.extend(designs.iter().zip(&metrics).map(|((id, tuned_on, _), m)| {
                        validated(&v.name, road, tuned_on, id, r, m, &metrics[0], &limits)
                    }));
                }
            }
        }
        Ok(out)
    }

    /// The main variant's validation and the report's road set, where the
    /// verdict's stages can draw fresh realisations of it (it validates, and
    /// the road set is random and sampled); `None` otherwise.
    fn verdict_road(&self) -> Option<(&crate::spec::Validation, &RoadSet)> {
        let val = self.exp.main().validation.as_ref()?;
        let shown = self.exp.shown_road.as_ref()?;
        let road = self.exp.base.car().and_then(|b| b.road(shown))?;
        (road.description.is_random() && road.stationary().is_none()).then_some((val, road))
    }

    /// `verdict_set.parquet`: where the experiment has an evaluation set
    /// ([`crate::spec::Evaluation`]) and the main variant validates, the
    /// baseline, the named designs and every variant's selected design of
    /// every run on realisations 1 … R of the report's road set under its
    /// loads and speeds, by its statistic: one evaluation set for every candidate, paired
    /// with the baseline on each realisation. Empty otherwise.
    pub fn verdict_set(&self) -> Result<Vec<VerdictSetRow>> {
        let main = self.exp.main();
        let (Some((val, road)), Some(main_car), Some(cv)) =
            (self.verdict_road(), main.car(), self.exp.evaluation())
        else {
            return Ok(Vec::new());
        };
        let choices = self.choices();
        // (identity, its variant, tuned on, suspension): the baseline and
        // the named designs as the main variant writes them, then every run.
        let mut designs: Vec<(DesignId, String, String, Suspension)> = main_car
            .evaluated()
            .into_iter()
            .map(|(id, d)| (id, main.name.clone(), road.name().to_string(), d))
            .collect();
        for (k, j) in self.plan.jobs.iter().enumerate() {
            let (Problems::Car(ps), Some(c)) = (&self.plan.problems[j.variant], choices[k]) else {
                continue;
            };
            let p = &ps[j.road];
            let g = &j.key.group;
            designs.push((
                DesignId::seed(&g.variant, g.algorithm, j.key.seed),
                g.variant.clone(),
                p.road.name().to_string(),
                p.grouping.suspension(&self.outputs[k].0.selectable[c].x),
            ));
        }
        let suspensions: Vec<Suspension> = designs.iter().map(|d| d.3).collect();
        let limits = main.constraints;
        let mut out = Vec::new();
        for (r, metrics) in self.on_realisations(cv, road, 1..=val.realisations, &suspensions)? {
            out.extend(
                designs
                    .iter()
                    .zip(&metrics)
                    .map(|((id, variant, tuned_on, _), m)| {
                        VerdictSetRow(validated(
                            variant,
                            road,
                            tuned_on,
                            id,
                            r,
                            m,
                            &metrics[0],
                            &limits,
                        ))
                    }),
            );
        }
        Ok(out)
    }

    /// `knees.parquet`: with the main variant validating, every run's two
    /// knees ([`Rows::knees`]) on realisations 1 … R of the report's road set,
    /// under the verdict's evaluation set where there is one, else under
    /// their own variant's conditions (variants that validate), each row's
    /// gains against the baseline under the same conditions.
    pub fn knee_rows(&self) -> Result<Vec<KneeRow>> {
        let main = self.exp.main();
        let Some((val, road)) = self.verdict_road() else {
            return Ok(Vec::new());
        };
        let common = self.exp.evaluation.is_some();
        let knees = self.knees();
        // (the variant whose conditions evaluate it, the index, its row
        // identity, its suspension).
        type Knee = (
            Option<usize>,
            Metric,
            (DesignId, String, String),
            Suspension,
            Vec<(String, f64)>,
        );
        let mut all: Vec<Knee> = Vec::new();
        for (k, j) in self.plan.jobs.iter().enumerate() {
            let v = &self.exp.variants[j.variant];
            let Problems::Car(ps) = &self.plan.problems[j.variant] else {
                continue;
            };
            if !common && v.validation.is_none() {
                continue;
            }
            let p = &ps[j.road];
            let g = &j.key.group;
            for (m, c) in [Metric::J1, Metric::J2].into_iter().zip(knees[k]) {
                let Some(c) = c else { continue };
                let x = &self.outputs[k].0.selectable[c].x;
                all.push((
                    (!common).then_some(j.variant),
                    m,
                    (
                        DesignId::seed(&g.variant, g.algorithm, j.key.seed),
                        g.variant.clone(),
                        p.road.name().to_string(),
                    ),
                    p.grouping.suspension(x),
                    p.grouping
                        .variables()
                        .into_iter()
                        .zip(x.iter().copied())
                        .collect(),
                ));
            }
        }
        let limits = main.constraints;
        let evaluators: Vec<Option<usize>> = crate::stats::distinct(all.iter().map(|c| &c.0))
            .into_iter()
            .copied()
            .collect();
        let mut out = Vec::new();
        for e in evaluators {
            let mine: Vec<&Knee> = all.iter().filter(|c| c.0 == e).collect();
            let designs: Vec<Suspension> = mine.iter().map(|c| c.3).collect();
            for (r, metrics) in self.with_baseline(e, road, val.realisations, &designs)? {
                for (c, m) in mine.iter().zip(&metrics[1..]) {
                    let (id, variant, tuned_on) = &c.2;
                    out.push(KneeRow {
                        knee: c.1,
                        variables: c.4.clone(),
                        row: validated(variant, road, tuned_on, id, r, m, &metrics[0], &limits),
                    });
                }
            }
        }
        Ok(out)
    }

    /// `tolerance.parquet`: with `tolerances:` or `round:` and the main variant
    /// validating, every variant's median-seed pick per algorithm and road
    /// set, as picked (draw 0), rounded to the catalogue steps (`round:`,
    /// `rounded`) and drawn `draws` times within the tolerances
    /// (every design variable times an independent uniform factor in 1 ± its
    /// tolerance; draw d's factors the same for every candidate), each on
    /// realisations 1 … R of the report's road set under the verdict's
    /// conditions (the evaluation set's, else the candidate's own variant's),
    /// its gain over the baseline there averaged over them.
    pub fn tolerance(&self) -> Result<Vec<ToleranceRow>> {
        use rand::{RngExt, SeedableRng};
        let main = self.exp.main();
        let Some((val, road)) = self.verdict_road() else {
            return Ok(Vec::new());
        };
        if self.exp.tolerances.is_none() && self.exp.round.is_none() {
            return Ok(Vec::new());
        }
        // Without `tolerances:` no draw; without `round:` no rounded design.
        let tol = self
            .exp
            .tolerances
            .unwrap_or(crate::spec::schema::Tolerances {
                stiffness: 0.0,
                damping: 0.0,
                draws: 0,
            });
        // `None` for the verdict's evaluation set, else the candidate's own variant.
        let common = self.exp.evaluation.is_some();
        let choices = self.choices();
        let knees = self.knees();
        // (the variant whose conditions evaluate it, the candidate's row
        // identity, its drawn suspensions: the pick first).
        type Drawn = (Option<usize>, ToleranceRow, Vec<Suspension>);
        let mut candidates: Vec<Drawn> = Vec::new();
        for (vi, v) in self.exp.variants.iter().enumerate() {
            let (Problems::Car(ps), Some(car)) = (&self.plan.problems[vi], v.car()) else {
                continue;
            };
            for (ri, p) in ps.iter().enumerate() {
                for (_, suspension, k) in self.median_seeds(vi, ri, &choices) {
                    let Some(pick) = p.grouping.variables_of(&suspension) else {
                        continue;
                    };
                    let names = p.grouping.variables();
                    // The pick, then the run's knees where they are other designs.
                    let mut designs: Vec<(Option<Metric>, Vec<f64>)> = vec![(None, pick.clone())];
                    for (m, c) in [Metric::J1, Metric::J2].into_iter().zip(knees[k]) {
                        let Some(c) = c else { continue };
                        let x = &self.outputs[k].0.selectable[c].x;
                        if *x != pick {
                            designs.push((Some(m), x.clone()));
                        }
                    }
                    for (knee, x) in designs {
                        let mut drawn = vec![p.grouping.suspension(&x)];
                        for d in 1..=tol.draws {
                            let mut rng = rand_pcg::Pcg64::seed_from_u64(0x746f_6c65_7261_6e63 ^ d);
                            let y: Vec<f64> = x
                                .iter()
                                .enumerate()
                                .map(|(i, v)| {
                                    // Springs and the bars (springs too) by the
                                    // stiffness tolerance, dampers and their
                                    // rebound ratios by the damping one.
                                    let n = &names[i];
                                    let t = if n.contains("damping") || n.contains("rebound_ratio")
                                    {
                                        tol.damping
                                    } else {
                                        tol.stiffness
                                    };
                                    v * (1.0 + t * (2.0 * rng.random::<f64>() - 1.0))
                                })
                                .collect();
                            drawn.push(p.grouping.suspension(&y));
                        }
                        // The rounded design last, after the draws.
                        if let Some(r) = &self.exp.round {
                            drawn.push(p.grouping.suspension(&r.round(&names, &x)));
                        }
                        let j = &self.plan.jobs[k];
                        candidates.push((
                            (!common).then_some(vi),
                            ToleranceRow {
                                variant: v.name.clone(),
                                road: road.name().to_string(),
                                tuned_on: car.roads[ri].name().to_string(),
                                algorithm: j.key.group.algorithm,
                                seed: j.key.seed,
                                knee,
                                draw: 0,
                                rounded: false,
                                delivered: [0.0; Metric::COUNT],
                                feasible_share: 0.0,
                            },
                            drawn,
                        ));
                    }
                }
            }
        }
        let limits = main.constraints;
        let draws = tol.draws as usize + 1 + usize::from(self.exp.round.is_some());
        let mut sums = vec![[0.0; Metric::COUNT]; candidates.len() * draws];
        let mut feasible = vec![0usize; candidates.len() * draws];
        let evaluators: Vec<Option<usize>> =
            crate::stats::distinct(candidates.iter().map(|c| &c.0))
                .into_iter()
                .copied()
                .collect();
        for e in evaluators {
            let mine: Vec<usize> = (0..candidates.len())
                .filter(|&i| candidates[i].0 == e)
                .collect();
            let designs: Vec<Suspension> = mine
                .iter()
                .flat_map(|&i| candidates[i].2.iter().copied())
                .collect();
            for (_, metrics) in self.with_baseline(e, road, val.realisations, &designs)? {
                let base = metrics[0];
                for (n, &i) in mine.iter().enumerate() {
                    for d in 0..draws {
                        let m = &metrics[1 + n * draws + d];
                        let at = i * draws + d;
                        for (k, x) in Metric::ALL.iter().enumerate() {
                            sums[at][k] += improvement(x.of(&base), x.of(m));
                        }
                        feasible[at] += limits.feasible(m) as usize;
                    }
                }
            }
        }
        let r = val.realisations as f64;
        let mut out = Vec::new();
        for (i, (_, row, _)) in candidates.iter().enumerate() {
            for d in 0..draws {
                let at = i * draws + d;
                // The last of a candidate's designs with `round:` is the rounded one.
                let rounded = self.exp.round.is_some() && d + 1 == draws;
                out.push(ToleranceRow {
                    draw: if rounded { 0 } else { d as u64 },
                    rounded,
                    delivered: sums[at].map(|s| s / r),
                    feasible_share: feasible[at] as f64 / r,
                    ..row.clone()
                });
            }
        }
        Ok(out)
    }

    /// The baseline (first) and `designs` on realisations 1 … R of the
    /// report's road set under a verdict stage's conditions: the evaluation
    /// set's (`None`), with the main variant's baseline as the set's rows
    /// write it, or variant `vi`'s own (`Some(vi)`) with its baseline; none
    /// where that variant is no car.
    fn with_baseline(
        &self,
        evaluator: Option<usize>,
        road: &RoadSet,
        realisations: u64,
        designs: &[Suspension],
    ) -> Result<Vec<(u64, Vec<Metrics>)>> {
        let (cv, baseline) = match evaluator {
            Some(vi) => match self.exp.variants[vi].as_car() {
                Some(cv) => (cv, cv.car.baseline),
                None => return Ok(Vec::new()),
            },
            None => match self.exp.evaluation() {
                Some(cv) => (
                    cv,
                    self.exp
                        .main()
                        .car()
                        .map_or(cv.car.baseline, |c| c.baseline),
                ),
                None => return Ok(Vec::new()),
            },
        };
        let all: Vec<Suspension> = std::iter::once(baseline)
            .chain(designs.iter().copied())
            .collect();
        self.on_realisations(cv, road, 1..=realisations, &all)
    }

    /// Every design's metrics on each realisation r of a road set under a
    /// variant's conditions (every load and speed, by its statistic), in r's
    /// order: what the validation, the verdict's set and the tolerance draws
    /// simulate.
    fn on_realisations(
        &self,
        cv: CarVariant,
        road: &RoadSet,
        realisations: std::ops::RangeInclusive<u64>,
        designs: &[Suspension],
    ) -> Result<Vec<(u64, Vec<Metrics>)>> {
        realisations
            .into_par_iter()
            .map(|r| {
                let (cases, _) = self.plan.roads.cases(self.exp, cv, road, &[(r, r)])?;
                Ok((r, problem_over(cv, cases).all_metrics(designs)))
            })
            .collect()
    }
}

/// A design's row on one realisation, its improvements against the
/// baseline's metrics `base` on the same realisation.
#[allow(clippy::too_many_arguments)]
fn validated(
    variant: &str,
    road: &RoadSet,
    tuned_on: &str,
    id: &DesignId,
    r: u64,
    m: &Metrics,
    base: &Metrics,
    limits: &crate::model::Limits,
) -> GeneralisationRow {
    GeneralisationRow {
        variant: variant.to_string(),
        road: road.name().to_string(),
        tuned_on: tuned_on.to_string(),
        design: id.clone(),
        realisation: r,
        metrics: *m,
        feasible: limits.feasible(m),
        improvement: Metric::ALL.map(|x| improvement(x.of(base), x.of(m))),
    }
}
