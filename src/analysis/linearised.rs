//! What a linear model misjudges of a nonlinear car: each of the report's
//! designs under the car as specified and under its linearisation (the
//! design's mean damping, linear in velocity, two-sided tyres, no stops) on
//! the road set the report shows, the error of each objective, and the
//! pairs of designs whose order the linear model reverses.

use crate::identity::DesignId;
use crate::model::Metric;
use crate::results::Results;
use crate::spec::Experiment;

/// One design under both cars.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearDesign {
    /// Who it is.
    pub design: DesignId,
    /// How the report names it.
    pub label: String,
    /// Each objective under the car as specified.
    pub car: Vec<f64>,
    /// Each objective under the linearised car.
    pub linear: Vec<f64>,
}

impl LinearDesign {
    /// The linear model's error on objective `k`, % of the car's value.
    pub fn error(&self, k: usize) -> f64 {
        100.0 * (self.linear[k] - self.car[k]) / self.car[k]
    }
}

/// The main variant's designs under both cars on one road set.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearCheck {
    /// The road set.
    pub road: String,
    /// What the car has that the linear model leaves out, in words.
    pub elements: String,
    /// The objectives, in the study's order.
    pub objectives: Vec<Metric>,
    /// Every design under both cars.
    pub designs: Vec<LinearDesign>,
    /// Per objective, the pairs `(better, worse)` by the car whose order
    /// the linear model reverses.
    pub reversed: Vec<(Metric, String, String)>,
}

impl LinearCheck {
    /// The check of the main variant on the report's road set (its
    /// `report.road`, else the first it has rows on); `None` for a linear car.
    pub fn of(exp: &Experiment, res: &Results) -> Option<LinearCheck> {
        let main = exp.main();
        let rows: Vec<_> = res
            .linearised
            .iter()
            .filter(|r| r.variant == main.name)
            .collect();
        let road = exp
            .shown_road
            .as_ref()
            .filter(|r| rows.iter().any(|x| &&x.road == r))
            .cloned()
            .or_else(|| rows.first().map(|r| r.road.clone()))?;
        let objectives = main.objectives.clone();
        let published = main
            .car()
            .and_then(|c| c.published.as_ref())
            .map(|p| p.name.clone());
        let mut designs: Vec<LinearDesign> = Vec::new();
        for r in rows.iter().filter(|r| r.road == road && !r.linearised) {
            let Some(lin) = rows
                .iter()
                .find(|x| x.road == road && x.linearised && x.design == r.design)
            else {
                continue;
            };
            designs.push(LinearDesign {
                label: label(&r.design, published.as_deref()),
                design: r.design.clone(),
                car: objectives.iter().map(|m| m.of(&r.metrics)).collect(),
                linear: objectives.iter().map(|m| m.of(&lin.metrics)).collect(),
            });
        }
        let reversed = reversals(&objectives, &designs);
        Some(LinearCheck {
            elements: main.car().map(elements).unwrap_or_default(),
            road,
            objectives,
            designs,
            reversed,
        })
    }

    /// The largest error of objective `k` over the designs, % (by size, with
    /// its sign).
    pub fn largest(&self, k: usize) -> f64 {
        self.designs
            .iter()
            .map(|d| d.error(k))
            .fold(0.0, |a: f64, e| if e.abs() > a.abs() { e } else { a })
    }
}

/// Per objective, the pairs `(better, worse)` by the car (lower is better)
/// whose order the linear model reverses.
fn reversals(objectives: &[Metric], designs: &[LinearDesign]) -> Vec<(Metric, String, String)> {
    let mut reversed = Vec::new();
    for (k, m) in objectives.iter().enumerate() {
        for (i, a) in designs.iter().enumerate() {
            for b in &designs[i + 1..] {
                let (car, linear) = (a.car[k] - b.car[k], a.linear[k] - b.linear[k]);
                if car * linear < 0.0 {
                    let (better, worse) = if car < 0.0 { (a, b) } else { (b, a) };
                    reversed.push((*m, better.label.clone(), worse.label.clone()));
                }
            }
        }
    }
    reversed
}

/// The car's nonlinear elements in words ("dampers 2.5 times firmer in
/// rebound than in bump, bump stops 50 mm from the design position and
/// one-sided tyres").
fn elements(car: &crate::spec::CarSetup) -> String {
    let v = &car.vehicle;
    let mut e: Vec<String> = Vec::new();
    if car.grouping.rebound_ratio {
        e.push("each axle's own rebound ratio".into());
    } else if v.dampers.rebound_ratio != 1.0 {
        e.push(format!(
            "dampers {} times firmer in rebound than in bump",
            v.dampers.rebound_ratio
        ));
    }
    if let (Some(k), Some(h)) = (v.dampers.knee, v.dampers.high_speed_ratio) {
        e.push(format!(
            "dampers digressive above {} / {} m/s (bump / rebound; the slope {} / {} of the low-speed one there)",
            k.bump(),
            k.rebound(),
            h.bump(),
            h.rebound()
        ));
    }
    if let Some(b) = v.bump_stops {
        e.push(format!(
            "bump stops {:.0} mm from the design position",
            1e3 * b.clearance
        ));
    }
    if let Some(b) = v.rebound_stops {
        e.push(format!("rebound stops {:.0} mm from it", 1e3 * b.clearance));
    }
    if !v.tyres.is_linear() {
        e.push("one-sided tyres".into());
    }
    match e.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// How the report names a design: `baseline`, its name (the published one
/// marked), or `<algorithm> selected`.
fn label(id: &DesignId, published: Option<&str>) -> String {
    match id {
        DesignId::Named(n) if Some(n.as_str()) == published => format!("{n} (published)"),
        DesignId::Selected { algorithm, .. } => format!("{} selected", algorithm.label()),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design(label: &str, car: [f64; 2], linear: [f64; 2]) -> LinearDesign {
        LinearDesign {
            design: DesignId::Named(label.into()),
            label: label.into(),
            car: car.to_vec(),
            linear: linear.to_vec(),
        }
    }

    #[test]
    fn the_error_is_the_linear_models_share_of_the_cars_value_and_the_largest_keeps_its_sign() {
        let c = LinearCheck {
            road: "r".into(),
            elements: String::new(),
            objectives: vec![Metric::J1, Metric::J2],
            designs: vec![
                design("a", [1.0, 2.0], [1.1, 1.9]),
                design("b", [2.0, 4.0], [1.5, 4.0]),
            ],
            reversed: Vec::new(),
        };
        assert!((c.designs[0].error(0) - 10.0).abs() < 1e-12);
        assert!((c.designs[0].error(1) + 5.0).abs() < 1e-12);
        assert!((c.largest(0) + 25.0).abs() < 1e-12, "{}", c.largest(0));
        assert!((c.largest(1) + 5.0).abs() < 1e-12);
    }

    #[test]
    fn a_pair_is_reversed_only_where_the_two_cars_order_it_differently() {
        let designs = [
            design("a", [1.0, 2.0], [1.2, 1.9]),
            design("b", [1.1, 3.0], [1.15, 2.5]),
            design("c", [3.0, 1.0], [3.1, 1.1]),
        ];
        // J1: a < b by the car, b < a linearised; J2: c < a < b under both.
        assert_eq!(
            reversals(&[Metric::J1, Metric::J2], &designs),
            vec![(Metric::J1, "a".to_string(), "b".to_string())]
        );
    }
}
