//! The rows the model alone fills, no road sample: each model design's gains
//! against frequency and its expected improvements over speed × ISO class.

use rayon::prelude::*;

use super::Rows;
use crate::error::Result;
use crate::model::stationary::{expected_with, gains, Quadrature, StationaryRoad};
use crate::model::{Metrics, Suspension, Vehicle};
use crate::optim::select::{improvement, median_pick};
use crate::results::{DesignId, ResponseRow, SpeedClassRow};
use crate::road::iso8608;

use super::super::plan::Problems;

impl Rows<'_> {
    /// Per algorithm of variant `vi`, the selected design of the median seed on
    /// its road set `ri` (by the balanced score), labelled `<variant>/<algorithm>`.
    pub(super) fn median_picks(
        &self,
        vi: usize,
        ri: usize,
        choices: &[Option<usize>],
    ) -> Vec<(DesignId, Suspension)> {
        self.median_seeds(vi, ri, choices)
            .into_iter()
            .map(|(id, s, _)| (id, s))
            .collect()
    }

    /// The same with each pick's job (its run, so its seed).
    pub(super) fn median_seeds(
        &self,
        vi: usize,
        ri: usize,
        choices: &[Option<usize>],
    ) -> Vec<(DesignId, Suspension, usize)> {
        let v = &self.exp.variants[vi];
        let Problems::Car(ps) = &self.plan.problems[vi] else {
            return Vec::new();
        };
        let p = &ps[ri];
        let mut out = Vec::new();
        for (ai, alg) in v.algorithms.iter().enumerate() {
            let mut picks: Vec<(f64, (Vec<f64>, usize))> = Vec::new();
            for (k, j) in self.plan.jobs.iter().enumerate() {
                if j.variant == vi && j.algorithm == ai && j.road == ri {
                    if let Some(c) = choices[k] {
                        let f = &self.outputs[k].0.selectable[c].eval.objectives;
                        let base = self.plan.car_of(j).map_or(&p.baseline, |q| &q.baseline);
                        let score = f
                            .iter()
                            .zip(base)
                            .map(|(v, b)| improvement(*b, *v))
                            .fold(f64::INFINITY, f64::min);
                        picks.push((score, (self.outputs[k].0.selectable[c].x.clone(), k)));
                    }
                }
            }
            if let Some(((x, k), _)) = median_pick(picks) {
                out.push((
                    DesignId::representative(&v.name, alg.kind()),
                    p.grouping.suspension(&x),
                    k,
                ));
            }
        }
        out
    }

    /// The designs the model-only files describe: the baseline, the named
    /// designs, and the median seed's selected design of every algorithm of
    /// the main variant on the report's road set and of every variant
    /// optimised on a stationary road set.
    fn model_designs(&self) -> Vec<(DesignId, Suspension)> {
        let Some(main) = self.exp.main().car() else {
            return Vec::new();
        };
        let mut designs = main.evaluated();
        let choices = self.choices();
        for (vi, v) in self.exp.variants.iter().enumerate() {
            let ri = if vi == 0 {
                self.exp
                    .shown_road
                    .as_ref()
                    .and_then(|r| main.roads.iter().position(|x| x.name() == r))
                    .unwrap_or(0)
            } else {
                let roads = v.car().map(|c| c.roads.as_slice()).unwrap_or_default();
                match roads.iter().position(|r| r.stationary().is_some()) {
                    Some(ri) => ri,
                    None => continue,
                }
            };
            designs.extend(self.median_picks(vi, ri, &choices));
        }
        designs
    }

    /// `frequency_response.parquet`: every model design's gains on 241
    /// log-spaced frequencies from 0.5 to 30 Hz, for the main variant's vehicle.
    pub fn responses(&self) -> Result<Vec<ResponseRow>> {
        let Some(car) = self.exp.main().car() else {
            return Ok(Vec::new());
        };
        let vehicle = car.vehicle;
        let n = 240;
        let freqs: Vec<f64> = (0..=n)
            .map(|k| 0.5 * 60f64.powf(k as f64 / n as f64))
            .collect();
        let mut out = Vec::new();
        for (name, d) in self.model_designs() {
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
        let Some(main) = self.exp.main().car() else {
            return Ok(Vec::new());
        };
        let limits = self.exp.main().constraints;
        let roads = self.exp.base.car().map(|c| c.roads.as_slice());
        let st = roads
            .unwrap_or_default()
            .iter()
            .find_map(|r| r.stationary());
        let (band, waviness, peak, coherence) = match st {
            Some((s, peak)) => (s.band, s.waviness, peak, s.coherence),
            None => ([iso8608::N_LOW, iso8608::N_HIGH], 2.0, 3.0, None),
        };
        let designs = self.model_designs();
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
                            feasible: limits.feasible(&e),
                            baseline_feasible: limits.feasible(&base),
                        });
                    }
                }
                rows
            })
            .collect();
        Ok(per_speed.into_iter().flatten().collect())
    }
}
