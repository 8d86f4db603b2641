//! What the linear model says of the model designs without a road sample:
//! each design's frequency-response summary (body-mode and wheel-hop peaks,
//! band gains against the baseline) and the selected design's expected
//! improvements over speed × ISO class.

use crate::algorithms::AlgorithmKind;
use crate::model::stationary::Gains;
use crate::results::{DesignId, Results, SpeedClassRow};
use crate::spec::Experiment;

use super::summary::distinct;

/// One design's frequency-response summary, from `frequency_response.parquet`.
#[derive(Debug, Clone, PartialEq)]
pub struct GainRow {
    /// The design.
    pub design: DesignId,
    /// Its body-mode acceleration gain peak in (m/s²)/m, 0.5–2 Hz.
    pub body_peak: f64,
    /// Where that peak is, Hz.
    pub body_frequency: f64,
    /// Its mean acceleration-gain ratio to the baseline's over 2–8 Hz.
    pub accel_ratio: f64,
    /// Its wheel-hop tire-deflection gain peak in m/m, 8–15 Hz.
    pub tire_peak: f64,
    /// Where that peak is, Hz.
    pub tire_frequency: f64,
    /// Its mean tire-gain ratio to the baseline's over 8–15 Hz.
    pub tire_ratio: f64,
}

/// The speed × class map of one selected design (`speed_class.parquet`).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedMap {
    /// The design shown: the main variant's first algorithm's selected design, median seed.
    pub design: DesignId,
    /// That algorithm.
    pub algorithm: AlgorithmKind,
    /// Its rows, one per speed and class.
    pub rows: Vec<SpeedClassRow>,
    /// The smallest and largest class.
    pub classes: (char, char),
    /// The lowest and highest speed, m/s.
    pub speeds: (f64, f64),
    /// Per objective J1–J3, the smallest and largest improvement over the map, %.
    pub ranges: [(f64, f64); 3],
    /// The largest difference of an improvement between classes at one speed, points.
    pub spread: f64,
    /// Per class in order, the speeds at which the design breaks a limit, and
    /// how many speeds the class has.
    pub broken: Vec<(char, Vec<f64>, usize)>,
    /// Cells where the design breaks a limit.
    pub cells: usize,
    /// Cells where the baseline breaks one.
    pub baseline_broken: usize,
    /// The speed the design was tuned at (the main variant's vehicle speed), m/s.
    pub tuned_speed: Option<f64>,
}

/// One design's curves: its identity and, per quantity, (frequency in Hz,
/// value) points.
pub type DesignCurves = (DesignId, [Vec<(f64, f64)>; 4]);

/// Curves of the four quantities the model figures show, per design: the
/// gains per unit road height, or the output PSDs under a stationary road set.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// The stationary road set and its ISO class for output PSDs; `None` for the gains.
    pub under: Option<(String, char)>,
    /// The speed they hold at, m/s.
    pub speed: f64,
    /// Per design, in the file's order: body acceleration, tire deflection
    /// (Σ wheels), pitch and roll, each as (frequency in Hz, value) points.
    pub designs: Vec<DesignCurves>,
}

/// The four quantities of the model figures, from a design's gains.
pub const QUANTITIES: [fn(&Gains) -> f64; 4] = [|g| g.accel, |g| g.tire, |g| g.pitch, |g| g.roll];

/// What the model says of the model designs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelStudy {
    /// Each model design's frequency-response summary, in the file's order.
    pub gains: Vec<GainRow>,
    /// The gains of every model design, when the results have them.
    pub responses: Option<Curves>,
    /// The outputs' cumulative RMS over frequency (from their PSDs) under
    /// each stationary road set a variant optimises on.
    pub psds: Vec<Curves>,
    /// The speed × class map, when there is one.
    pub speed_map: Option<SpeedMap>,
}

/// Each model design's curves, `map(frequency, gain)` of each quantity.
/// The cumulative RMS of a one-sided PSD sampled at increasing frequencies:
/// at each frequency, `(∫ PSD df)^½` from the first one (the trapezoidal
/// rule), so the curve's last value is the RMS over the band and its steps
/// show which frequencies carry it.
pub fn cumulative_rms(psd: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut sorted: Vec<(f64, f64)> = psd.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut total = 0.0;
    let mut out = Vec::with_capacity(sorted.len());
    for (k, &(f, p)) in sorted.iter().enumerate() {
        if k > 0 {
            let (f0, p0) = sorted[k - 1];
            total += 0.5 * (p + p0) * (f - f0);
        }
        out.push((f, total.max(0.0).sqrt()));
    }
    out
}

fn curves(res: &Results, map: &dyn Fn(f64, f64) -> f64) -> Vec<DesignCurves> {
    distinct(res.responses.iter().map(|r| &r.design))
        .into_iter()
        .map(|d| {
            let points = QUANTITIES.map(|value| {
                res.responses
                    .iter()
                    .filter(|r| &r.design == d)
                    .map(|r| (r.frequency, map(r.frequency, value(&r.gains))))
                    .collect()
            });
            (d.clone(), points)
        })
        .collect()
}

impl ModelStudy {
    /// Computes it from the results (empty for a benchmark).
    pub fn of(exp: &Experiment, res: &Results) -> ModelStudy {
        let gains = distinct(res.responses.iter().map(|r| &r.design))
            .into_iter()
            .map(|d| {
                let (accel_ratio, ..) = gain_summary(res, d, |g| g.accel, (2.0, 8.0));
                let (_, body_frequency, body_peak) = gain_summary(res, d, |g| g.accel, (0.5, 2.0));
                let (tire_ratio, tire_frequency, tire_peak) =
                    gain_summary(res, d, |g| g.tire, (8.0, 15.0));
                GainRow {
                    design: d.clone(),
                    body_peak,
                    body_frequency,
                    accel_ratio,
                    tire_peak,
                    tire_frequency,
                    tire_ratio,
                }
            })
            .collect();
        let car = exp.main().car();
        let (responses, psds) = if let (false, Some(car)) = (res.responses.is_empty(), car) {
            let speed = car.vehicle.speed;
            let roads = exp
                .base
                .car()
                .map(|c| c.roads.as_slice())
                .unwrap_or_default();
            // Only under a stationary road set some variant optimises on: a
            // road set the study declares but never tunes to gets no figure.
            let optimised = |name: &str| {
                exp.variants.iter().any(|v| {
                    v.car()
                        .is_some_and(|c| c.roads.iter().any(|x| x.name() == name))
                })
            };
            let psds = roads
                .iter()
                .filter(|r| optimised(r.name()))
                .filter_map(|r| {
                    let (road, _) = r.stationary()?;
                    // The gains are amplitude ratios; the PSD is gain² × the
                    // road's, and the figure shows its cumulative RMS.
                    let psd = curves(res, &|f, g| g * g * road.temporal_psd(f, speed));
                    Some(Curves {
                        under: Some((r.name().to_string(), r.class().unwrap_or('?'))),
                        speed,
                        designs: psd
                            .into_iter()
                            .map(|(id, q)| (id, q.map(|points| cumulative_rms(&points))))
                            .collect(),
                    })
                })
                .collect();
            let responses = Curves {
                under: None,
                speed,
                designs: curves(res, &|_, g| g),
            };
            (Some(responses), psds)
        } else {
            (None, Vec::new())
        };
        ModelStudy {
            gains,
            responses,
            psds,
            speed_map: speed_map(exp, res),
        }
    }
}

/// A design's mean gain ratio to the baseline's over `[f1, f2]` Hz, and its
/// peak gain there and where it is, of one quantity.
fn gain_summary(
    res: &Results,
    design: &DesignId,
    value: fn(&Gains) -> f64,
    band: (f64, f64),
) -> (f64, f64, f64) {
    let of = |d: &DesignId| -> Vec<(f64, f64)> {
        res.responses
            .iter()
            .filter(|r| &r.design == d)
            .map(|r| (r.frequency, value(&r.gains)))
            .collect()
    };
    let (mine, base) = (of(design), of(&DesignId::Baseline));
    let ratios: Vec<f64> = mine
        .iter()
        .zip(&base)
        .filter(|(m, _)| m.0 >= band.0 && m.0 <= band.1)
        .map(|(m, b)| m.1 / b.1)
        .collect();
    let peak = mine.iter().filter(|m| m.0 >= band.0 && m.0 <= band.1).fold(
        (f64::NAN, f64::NEG_INFINITY),
        |a, m| {
            if m.1 > a.1 {
                *m
            } else {
                a
            }
        },
    );
    (
        ratios.iter().sum::<f64>() / ratios.len().max(1) as f64,
        peak.0,
        peak.1,
    )
}

/// The speed × class map of the main variant's first algorithm's selected
/// design (median seed), if the results have one.
fn speed_map(exp: &Experiment, res: &Results) -> Option<SpeedMap> {
    let main = exp.main();
    let algorithm = main.algorithms.first()?.kind();
    let design = DesignId::representative(&main.name, algorithm);
    let rows: Vec<SpeedClassRow> = res
        .speed_class
        .iter()
        .filter(|r| r.design == design)
        .cloned()
        .collect();
    if rows.is_empty() {
        return None;
    }
    // Spread of each improvement across the classes at one speed.
    let mut spread = 0.0f64;
    let mut ranges = [(f64::INFINITY, f64::NEG_INFINITY); 3];
    for r in &rows {
        for (k, range) in ranges.iter_mut().enumerate() {
            range.0 = range.0.min(r.improvement[k]);
            range.1 = range.1.max(r.improvement[k]);
        }
        for o in rows.iter().filter(|o| o.speed == r.speed) {
            for k in 0..3 {
                spread = spread.max((o.improvement[k] - r.improvement[k]).abs());
            }
        }
    }
    // Broken limits, class by class.
    let mut classes: Vec<char> = rows.iter().map(|r| r.class).collect();
    classes.sort();
    classes.dedup();
    let broken = classes
        .into_iter()
        .map(|c| {
            let of: Vec<&SpeedClassRow> = rows.iter().filter(|r| r.class == c).collect();
            let speeds = of.iter().filter(|r| !r.feasible).map(|r| r.speed).collect();
            (c, speeds, of.len())
        })
        .collect();
    Some(SpeedMap {
        tuned_speed: main.car().map(|c| c.vehicle.speed),
        classes: (
            rows.iter().map(|r| r.class).min().unwrap_or('A'),
            rows.iter().map(|r| r.class).max().unwrap_or('E'),
        ),
        speeds: (
            rows.iter().map(|r| r.speed).fold(f64::INFINITY, f64::min),
            rows.iter()
                .map(|r| r.speed)
                .fold(f64::NEG_INFINITY, f64::max),
        ),
        cells: rows.iter().filter(|r| !r.feasible).count(),
        baseline_broken: rows.iter().filter(|r| !r.baseline_feasible).count(),
        design,
        algorithm,
        ranges,
        spread,
        broken,
        rows,
    })
}
