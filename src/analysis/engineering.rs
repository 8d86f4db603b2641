//! What a suspension engineer reads first of each design: the ride (heave,
//! pitch, roll) and wheel-hop modes with their damping ratios, from the
//! model's eigenvalues, the springs' static deflection under the body's
//! weight, and on the report's road set the ISO 2631-1 comfort band, the
//! peaks as shares of their limits, the limits that bind and the variables
//! that sit on a bound.

use crate::algorithms::AlgorithmKind;
use crate::model::modes::{modes, static_deflection, Mode};
use crate::model::modes::{per_axle, PerAxle};
use crate::model::seats::SeatComfort;
use crate::model::statics::{DesignPosition, TyresAndTravel};
use crate::model::{Limits, Metric, Metrics, Suspension};
use crate::optim::select::median_pick;
use crate::problems::Grouping;
use crate::results::{DesignId, Results, Scores, SelectedRow};
use crate::spec::schema::Bounds;
use crate::spec::Experiment;

/// A design's figures on the report's road set.
#[derive(Debug, Clone, PartialEq)]
pub struct Margins {
    /// The road set.
    pub road: String,
    /// ISO 2631-1 frequency-weighted RMS vertical acceleration (Wk), m/s².
    pub wk_accel: f64,
    /// Its comfort reaction by ISO 2631-1 Annex C ([`comfort_band`]).
    pub comfort: String,
    /// Peak suspension travel, roll and pitch as % of their limits.
    pub shares: [f64; 3],
    /// The limits a peak reaches within 1 %: they bind.
    pub binding: Vec<&'static str>,
    /// Design variables within 1 % of the bounds' span from a bound (or
    /// beyond it), as "front_stiffness at the lower bound".
    pub at_bounds: Vec<String>,
}

impl Margins {
    /// A design's margins on `road` from its metrics there: its Wk and comfort
    /// band, its peaks as shares of the limits, the limits that bind, and the
    /// variables on a bound.
    pub fn of(
        road: &str,
        m: &Metrics,
        l: &crate::model::Limits,
        suspension: &Suspension,
        grouping: Grouping,
        bounds: &Bounds,
    ) -> Margins {
        Margins {
            road: road.to_string(),
            wk_accel: m.wk_accel,
            comfort: comfort_band(m.wk_accel),
            shares: [
                100.0 * m.max_suspension_travel / l.max_suspension_travel,
                100.0 * m.max_roll / l.max_roll,
                100.0 * m.max_pitch / l.max_pitch,
            ],
            binding: binding(m, l),
            at_bounds: at_bounds(suspension, grouping, bounds),
        }
    }
}

/// ISO 2631-1 Annex C's comfort reactions for a frequency-weighted RMS
/// acceleration (m/s²); the standard's bands overlap, so a value in two is
/// "a little uncomfortable to fairly uncomfortable".
pub fn comfort_band(a: f64) -> String {
    const BANDS: [(f64, f64, &str); 6] = [
        (0.0, 0.315, "not uncomfortable"),
        (0.315, 0.63, "a little uncomfortable"),
        (0.5, 1.0, "fairly uncomfortable"),
        (0.8, 1.6, "uncomfortable"),
        (1.25, 2.5, "very uncomfortable"),
        (2.0, f64::INFINITY, "extremely uncomfortable"),
    ];
    if !a.is_finite() {
        return "–".into();
    }
    let hit: Vec<&str> = BANDS
        .iter()
        .filter(|(lo, hi, _)| a >= *lo && a < *hi)
        .map(|b| b.2)
        .collect();
    match hit.as_slice() {
        [one] => one.to_string(),
        [first, second] => format!("{first} to {second}"),
        _ => "–".into(),
    }
}

/// The limits a design's peaks reach within 1 %.
pub fn binding(m: &Metrics, limits: &Limits) -> Vec<&'static str> {
    [
        (
            "travel",
            m.max_suspension_travel,
            limits.max_suspension_travel,
        ),
        ("roll", m.max_roll, limits.max_roll),
        ("pitch", m.max_pitch, limits.max_pitch),
    ]
    .into_iter()
    .filter(|(_, v, l)| *v >= 0.99 * l)
    .map(|x| x.0)
    .collect()
}

/// The design variables (in `grouping`'s names, per wheel where the design
/// does not fit it) within 1 % of the bounds' span from a bound, or beyond it.
pub fn at_bounds(s: &Suspension, grouping: Grouping, bounds: &Bounds) -> Vec<String> {
    let (g, x) = grouping.variables_or_native(s);
    g.variables()
        .iter()
        .zip(&x)
        .filter_map(|(name, &v)| {
            let [lo, hi] = bounds.of_variable(name).0;
            let near = 0.01 * (hi - lo);
            if v <= lo + near {
                Some(format!("{name} at the lower bound"))
            } else if v >= hi - near {
                Some(format!("{name} at the upper bound"))
            } else {
                None
            }
        })
        .collect()
}

/// An algorithm's representative run on one road set of a variant: of its
/// seeds' feasible selected designs, the median by the balanced score
/// ([`median_pick`], the rule the runner's model files use too), with the
/// number of seeds it is the median of. The report's time
/// histories, frequency responses, modes and verdict all show this design.
pub fn median_seed<'a>(
    res: &'a Results,
    variant: &str,
    road: &str,
    algorithm: AlgorithmKind,
    objectives: &[Metric],
) -> Option<(&'a SelectedRow, usize)> {
    let picks: Vec<(f64, &SelectedRow)> = res
        .selected
        .iter()
        .filter(|s| {
            let g = &s.key.group;
            g.variant == variant
                && g.road == road
                && g.algorithm == algorithm
                && s.feasible
                && g.grouping.is_some()
        })
        .map(|s| {
            let score = objectives
                .iter()
                .map(|m| s.improvement_of(*m))
                .fold(f64::INFINITY, f64::min);
            (score, s)
        })
        .collect();
    median_pick(picks)
}

/// The targets a design's per-axle quantities miss, each stated with its
/// value and its range.
// Axle loops index the names and two quantities at once.
#[allow(clippy::needless_range_loop)]
pub fn missed_targets(p: &PerAxle, t: &crate::spec::Targets) -> Vec<String> {
    let mut out = Vec::new();
    let outside = |v: f64, r: [f64; 2]| !(v >= r[0] && v <= r[1]);
    let axle = ["front", "rear"];
    if let Some(r) = t.ride_frequency {
        for a in 0..2 {
            if outside(p.ride_frequency[a], r) {
                out.push(format!(
                    "{} ride frequency {:.3} Hz, target {}–{}",
                    axle[a], p.ride_frequency[a], r[0], r[1]
                ));
            }
        }
    }
    if let Some(r) = t.damping_ratio {
        for a in 0..2 {
            if outside(p.damping_ratio[a], r) {
                out.push(format!(
                    "{} damping ratio {:.3}, target {}–{}",
                    axle[a], p.damping_ratio[a], r[0], r[1]
                ));
            }
        }
    }
    if let Some(r) = t.frequency_ratio {
        if outside(p.frequency_ratio, r) {
            out.push(format!(
                "rear/front frequency ratio {:.3}, target {}–{}",
                p.frequency_ratio, r[0], r[1]
            ));
        }
    }
    out
}

/// One design's modes and static deflections.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignModes {
    /// The design: the baseline, a named one, or an algorithm's selected
    /// design of its median seed (`<variant>/<algorithm>`).
    pub design: DesignId,
    /// Its springs and dampers.
    pub suspension: Suspension,
    /// Its oscillatory modes, lowest frequency first.
    pub modes: Vec<Mode>,
    /// Static deflection of the front and the rear springs, m.
    pub static_deflection: (f64, f64),
    /// On the report's road set, where the results have the design there.
    pub margins: Option<Margins>,
    /// Its design position under gravity (static tyre loads, compressions).
    pub position: DesignPosition,
    /// Its per-axle quantities (ride frequencies, damping ratios, roll shares).
    pub axles: PerAxle,
    /// The spec's `targets:` it misses, each as the report states it
    /// (`front ride frequency 1.04 Hz, target 1.1–1.5`); empty when it meets
    /// them all or there are none.
    pub missed: Vec<String>,
    /// What its tyres and travel do on the report's road set, from its time
    /// history there (none where the results hold none: a stationary road set).
    pub tyres: Option<TyresAndTravel>,
    /// ISO 2631-1 comfort at each of the vehicle's seats on the report's
    /// road set, from the same time history (empty without `vehicle.seats`).
    pub seats: Vec<(String, SeatComfort)>,
}

/// The modes of the baseline, every named design and, per algorithm of the
/// main variant, the selected design of its median seed on the report's road
/// set by the balanced score (the worst of its objectives' improvements; the
/// lower middle for an even count), the rule the frequency responses use.
pub fn design_modes(exp: &Experiment, res: &Results) -> Vec<DesignModes> {
    let Some(car) = exp.main().car() else {
        return Vec::new();
    };
    let vehicle = car.vehicle;
    let objectives: &[Metric] = &exp.main().objectives;
    let main = &exp.main().name;
    let shown = exp.shown_road.clone().unwrap_or_default();
    let mut designs: Vec<(DesignId, Suspension, Option<Metrics>)> = car
        .evaluated()
        .into_iter()
        .map(|(id, s)| {
            let m = res
                .designs
                .iter()
                .find(|d| &d.variant == main && d.road == shown && d.design == id)
                .map(|d| d.metrics);
            (id, s, m)
        })
        .collect();
    for a in exp.main().algorithms.iter().map(|a| a.kind()) {
        if let Some((s, _)) = median_seed(res, main, &shown, a, objectives) {
            let metrics = match &s.scores {
                Scores::Car(m) => Some(*m),
                Scores::Benchmark(_) => None,
            };
            if let Some(grouping) = s.key.group.grouping {
                designs.push((
                    DesignId::representative(main, a),
                    grouping.suspension(&s.variables),
                    metrics,
                ));
            }
        }
    }
    let constraints = &exp.main().constraints;
    designs
        .into_iter()
        .map(|(design, suspension, metrics)| {
            // Its time history on the report's road set, where the results
            // hold one: what the tyres and the seats are read from.
            let trace = res
                .timeseries
                .iter()
                .find(|t| &t.variant == main && t.road == shown && t.design == design)
                .map(|t| &t.trace);
            let position = DesignPosition::of(&vehicle, &suspension);
            let axles = per_axle(&vehicle, &suspension);
            DesignModes {
                seats: trace.map_or_else(Vec::new, |t| {
                    vehicle
                        .seats
                        .iter()
                        .map(|s| {
                            (
                                s.name().to_string(),
                                SeatComfort::at(t, s, car.simulation.dt),
                            )
                        })
                        .collect()
                }),
                missed: missed_targets(&axles, &car.targets),
                axles,
                tyres: trace.map(|t| TyresAndTravel::of(t, &position, &vehicle, [0.0; 4])),
                position,
                modes: modes(&vehicle, &suspension),
                static_deflection: static_deflection(&vehicle, &suspension),
                margins: metrics.map(|m| {
                    Margins::of(
                        &shown,
                        &m,
                        constraints,
                        &suspension,
                        car.grouping,
                        &car.bounds,
                    )
                }),
                design,
                suspension,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_missed_are_named_with_their_value_and_range() {
        let v = crate::model::Vehicle::default();
        let p = per_axle(
            &v,
            &Suspension::front_rear(20_254.0, 31_133.0, 2_000.0, 2_400.0),
        );
        let none = crate::spec::Targets::default();
        assert!(missed_targets(&p, &none).is_empty());
        let t = crate::spec::Targets {
            ride_frequency: Some([1.1, 1.5]),
            damping_ratio: Some([0.2, 0.4]),
            frequency_ratio: Some([1.0, 1.2]),
        };
        let missed = missed_targets(&p, &t);
        // 1.04 Hz front is below 1.1; the rear rides 1.47 Hz, within; the
        // ratio 1.41 is above 1.2; the dampers are within 0.2–0.4 both.
        assert_eq!(
            missed,
            vec![
                "front ride frequency 1.036 Hz, target 1.1–1.5".to_string(),
                "rear/front frequency ratio 1.419, target 1–1.2".to_string(),
            ],
            "{p:?}"
        );
    }

    #[test]
    fn comfort_bands_follow_iso_2631_annex_c_overlaps_included() {
        assert_eq!(comfort_band(0.2), "not uncomfortable");
        assert_eq!(comfort_band(0.4), "a little uncomfortable");
        assert_eq!(
            comfort_band(0.55),
            "a little uncomfortable to fairly uncomfortable"
        );
        assert_eq!(comfort_band(0.7), "fairly uncomfortable");
        assert_eq!(comfort_band(0.9), "fairly uncomfortable to uncomfortable");
        assert_eq!(comfort_band(1.4), "uncomfortable to very uncomfortable");
        assert_eq!(
            comfort_band(2.2),
            "very uncomfortable to extremely uncomfortable"
        );
        assert_eq!(comfort_band(3.0), "extremely uncomfortable");
        assert_eq!(comfort_band(f64::NAN), "–");
    }

    #[test]
    fn a_bound_within_one_percent_of_the_span_is_flagged_and_so_is_a_limit() {
        let b = Bounds {
            stiffness: [20_000.0, 60_000.0],
            damping: [1_000.0, 5_000.0],
            anti_roll_bar: Some([0.0, 40_000.0]),
            rebound_ratio: None,
        };
        // The weighted sum's front stiffness is exactly the lower bound; a
        // damper at 4 994 of 5 000 is within 1 % (40 Ns/m) of the upper one;
        // 20 401 N/m is 1.0025 % of the span above the lower bound: not flagged.
        let s = Suspension::front_rear(20_000.0, 20_401.0, 4_994.0, 3_000.0);
        assert_eq!(
            at_bounds(&s, Grouping::FRONT_REAR, &b),
            vec![
                "front_stiffness at the lower bound".to_string(),
                "front_damping at the upper bound".to_string()
            ]
        );
        // A design that does not fit the grouping is read per wheel.
        let odd = Suspension {
            stiffness: [30_000.0, 31_000.0, 40_000.0, 70_000.0],
            damping: [2_000.0; 4],
            anti_roll_bar: None,
            rebound_ratio: None,
        };
        assert_eq!(
            at_bounds(&odd, Grouping::FRONT_REAR, &b),
            vec!["stiffness_4 at the upper bound".to_string()]
        );
        // A design's own bars are read against their own bounds.
        let barred = Suspension {
            anti_roll_bar: Some(crate::model::vehicle::AntiRollBar {
                front: 39_900.0,
                rear: 20_000.0,
            }),
            rebound_ratio: None,
            ..Suspension::front_rear(30_000.0, 30_000.0, 3_000.0, 3_000.0)
        };
        assert_eq!(
            at_bounds(&barred, Grouping::FRONT_REAR.with_bars(), &b),
            vec!["front_anti_roll_bar at the upper bound".to_string()]
        );
        let limits = Limits::default();
        let mut m = Metrics::from_values([0.0; Metric::COUNT]);
        m.max_suspension_travel = 0.149;
        m.max_roll = 0.09;
        assert_eq!(binding(&m, &limits), vec!["travel"]);
    }
}
