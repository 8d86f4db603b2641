//! The paper's design problem: choose spring and damper values (grouped, e.g.
//! in front and rear pairs) to minimise the chosen metrics over one road set,
//! within limits on suspension travel, roll and pitch.

use std::sync::Arc;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::model::stationary::Prepared;
use crate::model::vehicle::AntiRollBar;
use crate::model::{Limits, Metric, Metrics, Simulator, Suspension, Vehicle, LANES};
use crate::optim::{Evaluation, Problem};
use crate::road::WheelInputs;

use super::scenarios::Aggregate;

/// How the eight springs and dampers pair into design variables.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum Pairs {
    /// One spring and one damper for all four wheels: 2 variables.
    Uniform,
    /// The paper's pairs: front and rear springs and dampers, 4 variables.
    #[default]
    FrontRear,
    /// Left and right pairs: 4 variables.
    LeftRight,
    /// Every wheel its own spring and damper: 8 variables.
    PerWheel,
}

impl Pairs {
    /// Every pairing, simplest first.
    pub const ALL: [Pairs; 4] = [
        Pairs::Uniform,
        Pairs::FrontRear,
        Pairs::LeftRight,
        Pairs::PerWheel,
    ];

    /// The spec name of the pairing (`grouping:`'s value).
    pub fn name(self) -> &'static str {
        match self {
            Pairs::Uniform => "uniform",
            Pairs::FrontRear => "front_rear",
            Pairs::LeftRight => "left_right",
            Pairs::PerWheel => "per_wheel",
        }
    }
}

/// The two anti-roll bar variables, after the springs and dampers when a
/// grouping has them.
pub const BAR_VARIABLES: [&str; 2] = ["front_anti_roll_bar", "rear_anti_roll_bar"];

/// The two rebound-ratio variables, last when a grouping has them.
pub const REBOUND_VARIABLES: [&str; 2] = ["front_rebound_ratio", "rear_rebound_ratio"];

/// How a design's values are tied to design variables: the springs' and
/// dampers' pairing and, when `bounds.anti_roll_bar` or
/// `bounds.rebound_ratio` is given, the front and rear anti-roll bars or the
/// front and rear dampers' rebound ratios.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Grouping {
    /// How the springs and dampers pair.
    pub pairs: Pairs,
    /// True when the front and rear bars are design variables too.
    pub anti_roll_bar: bool,
    /// True when the front and rear rebound ratios are design variables too.
    pub rebound_ratio: bool,
}

impl Grouping {
    /// One spring and one damper for all four wheels.
    pub const UNIFORM: Grouping = Grouping::of(Pairs::Uniform);
    /// The paper's front and rear pairs.
    pub const FRONT_REAR: Grouping = Grouping::of(Pairs::FrontRear);
    /// Left and right pairs.
    pub const LEFT_RIGHT: Grouping = Grouping::of(Pairs::LeftRight);
    /// Every wheel its own spring and damper.
    pub const PER_WHEEL: Grouping = Grouping::of(Pairs::PerWheel);

    /// The pairing's springs and dampers alone, the vehicle's bars kept.
    pub const fn of(pairs: Pairs) -> Grouping {
        Grouping {
            pairs,
            anti_roll_bar: false,
            rebound_ratio: false,
        }
    }

    /// The design variables' names, springs first, then dampers, then the
    /// bars, as results columns name them.
    pub fn variables(self) -> Vec<String> {
        let s: &[&str] = match self.pairs {
            Pairs::Uniform => &["stiffness", "damping"],
            Pairs::FrontRear => &[
                "front_stiffness",
                "rear_stiffness",
                "front_damping",
                "rear_damping",
            ],
            Pairs::LeftRight => &[
                "left_stiffness",
                "right_stiffness",
                "left_damping",
                "right_damping",
            ],
            Pairs::PerWheel => &[
                "stiffness_1",
                "stiffness_2",
                "stiffness_3",
                "stiffness_4",
                "damping_1",
                "damping_2",
                "damping_3",
                "damping_4",
            ],
        };
        let bars: &[&str] = if self.anti_roll_bar {
            &BAR_VARIABLES
        } else {
            &[]
        };
        let ratios: &[&str] = if self.rebound_ratio {
            &REBOUND_VARIABLES
        } else {
            &[]
        };
        s.iter()
            .chain(bars)
            .chain(ratios)
            .map(|v| v.to_string())
            .collect()
    }

    /// Every grouping, for looking a design up by its variable names:
    /// the four pairings, each alone, with the bars, with the rebound
    /// ratios and with both.
    pub const ALL: [Grouping; 16] = {
        let pairs = [
            Pairs::Uniform,
            Pairs::FrontRear,
            Pairs::LeftRight,
            Pairs::PerWheel,
        ];
        let mut all = [Grouping::UNIFORM; 16];
        let mut i = 0;
        while i < 16 {
            all[i] = Grouping {
                pairs: pairs[i % 4],
                anti_roll_bar: (i / 4) % 2 == 1,
                rebound_ratio: i / 8 == 1,
            };
            i += 1;
        }
        all
    };

    /// The same pairing with the bars as design variables.
    pub const fn with_bars(self) -> Grouping {
        Grouping {
            anti_roll_bar: true,
            ..self
        }
    }

    /// The same pairing with the rebound ratios as design variables.
    pub const fn with_rebound_ratios(self) -> Grouping {
        Grouping {
            rebound_ratio: true,
            ..self
        }
    }

    /// The name results files give the grouping: the pairing's, with
    /// `+anti_roll_bar` and `+rebound_ratio` where those are variables
    /// (`front_rear+anti_roll_bar`).
    pub fn name(self) -> String {
        let mut name = self.pairs.name().to_string();
        if self.anti_roll_bar {
            name.push_str("+anti_roll_bar");
        }
        if self.rebound_ratio {
            name.push_str("+rebound_ratio");
        }
        name
    }

    /// The grouping a results column names, if any.
    pub fn from_name(name: &str) -> Option<Grouping> {
        Self::ALL.into_iter().find(|g| g.name() == name)
    }

    /// Number of stiffness variables (the damping variables follow them).
    pub fn springs(self) -> usize {
        match self.pairs {
            Pairs::Uniform => 1,
            Pairs::FrontRear | Pairs::LeftRight => 2,
            Pairs::PerWheel => 4,
        }
    }

    /// The suspension these variable values describe.
    pub fn suspension(self, x: &[f64]) -> Suspension {
        let mut s = match self.pairs {
            Pairs::Uniform => Suspension::uniform(x[0], x[1]),
            Pairs::FrontRear => Suspension::front_rear(x[0], x[1], x[2], x[3]),
            // Wheels 1 and 4 are on the left, 2 and 3 on the right.
            Pairs::LeftRight => Suspension {
                stiffness: [x[0], x[1], x[1], x[0]],
                damping: [x[2], x[3], x[3], x[2]],
                anti_roll_bar: None,
                rebound_ratio: None,
            },
            Pairs::PerWheel => Suspension {
                stiffness: [x[0], x[1], x[2], x[3]],
                damping: [x[4], x[5], x[6], x[7]],
                anti_roll_bar: None,
                rebound_ratio: None,
            },
        };
        let mut n = 2 * self.springs();
        if self.anti_roll_bar {
            s.anti_roll_bar = Some(AntiRollBar {
                front: x[n],
                rear: x[n + 1],
            });
            n += 2;
        }
        if self.rebound_ratio {
            s.rebound_ratio = Some([x[n], x[n + 1]]);
        }
        s
    }

    /// The simplest grouping that writes a design (every design fits
    /// `per_wheel`, with bars where it has its own).
    pub fn native(s: &Suspension) -> Grouping {
        Self::ALL
            .into_iter()
            .find(|g| g.variables_of(s).is_some())
            .unwrap_or(Grouping {
                pairs: Pairs::PerWheel,
                anti_roll_bar: s.anti_roll_bar.is_some(),
                rebound_ratio: s.rebound_ratio.is_some(),
            })
    }

    /// This grouping's variables of a design, or the variables of the
    /// simplest grouping that writes it where this one cannot.
    pub fn variables_or_native(self, s: &Suspension) -> (Grouping, Vec<f64>) {
        match self.variables_of(s) {
            Some(x) => (self, x),
            None => {
                let g = Grouping::native(s);
                let x = g.variables_of(s).unwrap_or_default();
                (g, x)
            }
        }
    }

    /// The variable values of a suspension under this grouping, when it fits
    /// it (a grouping with bars fits only a design with its own bars).
    pub fn variables_of(self, s: &Suspension) -> Option<Vec<f64>> {
        let mut x = match self.pairs {
            Pairs::Uniform => vec![s.stiffness[0], s.damping[0]],
            Pairs::FrontRear => vec![s.stiffness[0], s.stiffness[2], s.damping[0], s.damping[2]],
            Pairs::LeftRight => vec![s.stiffness[0], s.stiffness[1], s.damping[0], s.damping[1]],
            Pairs::PerWheel => s.stiffness.iter().chain(&s.damping).copied().collect(),
        };
        if self.anti_roll_bar {
            let bars = s.anti_roll_bar?;
            x.extend([bars.front, bars.rear]);
        }
        if self.rebound_ratio {
            x.extend(s.rebound_ratio?);
        }
        (self.suspension(&x) == *s).then_some(x)
    }
}

/// What a road set drives the car with.
#[derive(Debug, Clone)]
pub enum Excitation {
    /// A sampled road: wheel inputs simulated in the time domain.
    Sampled(Arc<WheelInputs>),
    /// A stationary road: expected values from the frequency response, no
    /// simulation (the optimiser sees noise-free objectives).
    Stationary(Arc<Prepared>),
}

impl Excitation {
    /// The road set's name.
    pub fn name(&self) -> &str {
        match self {
            Excitation::Sampled(w) => &w.name,
            Excitation::Stationary(p) => &p.name,
        }
    }

    /// The wheel inputs of a sampled road set, `None` for a stationary one.
    pub fn sampled(&self) -> Option<&Arc<WheelInputs>> {
        match self {
            Excitation::Sampled(w) => Some(w),
            Excitation::Stationary(_) => None,
        }
    }

    /// Every metric of each design (the Wk filter run when `wk`, the
    /// extended metrics measured when `extended` gives the vehicle as
    /// written, whose design position a load's sag counts from), in
    /// parallel; result `i` is design `i`'s.
    pub fn metrics(
        &self,
        vehicle: &Vehicle,
        dt: f64,
        designs: &[Suspension],
        wk: bool,
        extended: Option<&Vehicle>,
    ) -> Vec<Metrics> {
        match self {
            Excitation::Sampled(w) => {
                let mut sim = Simulator::new(*vehicle, dt, &w.u, wk);
                if let Some(written) = extended {
                    sim = sim.with_extended(*written);
                }
                designs
                    .par_chunks(LANES)
                    .flat_map_iter(|c| sim.evaluate(c))
                    .collect()
            }
            Excitation::Stationary(p) => designs
                .par_iter()
                .map(|d| match extended {
                    Some(written) => p.metrics_extended(vehicle, written, d),
                    None => p.metrics(vehicle, d),
                })
                .collect(),
        }
    }
}

/// One condition a design is evaluated in: a road set's realisation (or its
/// stationary expectation) at one speed, under one load.
#[derive(Debug, Clone)]
pub struct Case {
    /// What the road drives the car with at this case's speed.
    pub excitation: Excitation,
    /// The vehicle under this case's load, at its speed.
    pub vehicle: Vehicle,
    /// Its weight among the run's cases (they sum to 1).
    pub weight: f64,
}

/// The full-car problem on one road set, over one or many conditions.
#[derive(Debug, Clone)]
pub struct FullCar {
    /// The vehicle of the first case (the spec's, without `scenarios:`).
    pub vehicle: Vehicle,
    /// Time step in s.
    pub dt: f64,
    /// The first case's road: the road set as written (its name names the problem).
    pub road: Excitation,
    /// Every condition a design is evaluated in; one without `scenarios:`.
    pub cases: Vec<Case>,
    /// How the cases' metrics become one design's.
    pub aggregate: Aggregate,
    /// How variables map to the suspension.
    pub grouping: Grouping,
    /// Lower bound of each variable.
    pub lower: Vec<f64>,
    /// Upper bound of each variable.
    pub upper: Vec<f64>,
    /// The metrics minimised, in order.
    pub objectives: Vec<Metric>,
    /// Limits on the peaks.
    pub limits: Limits,
    /// The baseline design's objective values: the normalisation of weighted sums
    /// and hypervolumes.
    pub baseline: Vec<f64>,
    /// Hypervolume reference point in baseline-normalised units.
    pub reference: Vec<f64>,
    /// The vehicle as written, when the objectives or the limits need the
    /// extended metrics (a load's sag counts from its design position).
    pub extended: Option<Vehicle>,
}

impl FullCar {
    /// The problem for a road set over its cases (never empty), within
    /// `bounds` (each variable's lower and upper bound, in `grouping`'s
    /// order); the baseline's objectives are simulated here.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        cases: Vec<Case>,
        aggregate: Aggregate,
        dt: f64,
        grouping: Grouping,
        bounds: (Vec<f64>, Vec<f64>),
        objectives: Vec<Metric>,
        limits: Limits,
        baseline: &Suspension,
        reference: Option<Vec<f64>>,
        written: Vehicle,
    ) -> Self {
        let (lower, upper) = bounds;
        let n_obj = objectives.len();
        let extended = crate::model::needs_extended(&objectives, &limits).then_some(written);
        let mut p = FullCar {
            vehicle: cases[0].vehicle,
            dt,
            road: cases[0].excitation.clone(),
            cases,
            aggregate,
            grouping,
            lower,
            upper,
            objectives,
            limits,
            baseline: Vec::new(),
            reference: reference.unwrap_or_else(|| vec![1.5; n_obj]),
            extended,
        };
        let base = p.simulate(std::slice::from_ref(baseline)).remove(0);
        p.baseline = p.objectives.iter().map(|o| o.of(&base)).collect();
        p
    }

    /// True when an objective needs the ISO 2631 filter in the time loop.
    fn needs_wk(&self) -> bool {
        self.objectives.contains(&Metric::WkAccel)
    }

    /// Evaluates suspensions in parallel (simulated, [`LANES`] per task, or
    /// expected values), over every case; result `i` is design `i`'s.
    pub fn simulate(&self, designs: &[Suspension]) -> Vec<Metrics> {
        self.over_cases(designs, self.needs_wk())
    }

    /// Every metric of each design, the Wk-weighted acceleration included.
    pub fn all_metrics(&self, designs: &[Suspension]) -> Vec<Metrics> {
        self.over_cases(designs, true)
    }

    /// Every metric of each design in each case, Wk included: result `[c][i]`
    /// is design `i` in case `c`.
    pub fn case_metrics(&self, designs: &[Suspension]) -> Vec<Vec<Metrics>> {
        self.cases
            .par_iter()
            .map(|c| {
                c.excitation
                    .metrics(&c.vehicle, self.dt, designs, true, self.extended.as_ref())
            })
            .collect()
    }

    /// The cases' weights, in order.
    pub fn weights(&self) -> Vec<f64> {
        self.cases.iter().map(|c| c.weight).collect()
    }

    fn over_cases(&self, designs: &[Suspension], wk: bool) -> Vec<Metrics> {
        if let [c] = self.cases.as_slice() {
            return c
                .excitation
                .metrics(&c.vehicle, self.dt, designs, wk, self.extended.as_ref());
        }
        let per: Vec<Vec<Metrics>> = self
            .cases
            .par_iter()
            .map(|c| {
                c.excitation
                    .metrics(&c.vehicle, self.dt, designs, wk, self.extended.as_ref())
            })
            .collect();
        let weights = self.weights();
        (0..designs.len())
            .map(|i| {
                let of: Vec<Metrics> = per.iter().map(|c| c[i]).collect();
                self.aggregate.metrics(&of, &weights, &self.limits)
            })
            .collect()
    }

    /// Simulates variable vectors of this problem's grouping.
    pub fn simulate_variables(&self, xs: &[Vec<f64>]) -> Vec<Metrics> {
        let designs: Vec<Suspension> = xs.iter().map(|x| self.grouping.suspension(x)).collect();
        self.simulate(&designs)
    }
}

impl Problem for FullCar {
    fn n_var(&self) -> usize {
        self.lower.len()
    }
    fn n_obj(&self) -> usize {
        self.objectives.len()
    }
    fn lower(&self) -> Vec<f64> {
        self.lower.clone()
    }
    fn upper(&self) -> Vec<f64> {
        self.upper.clone()
    }
    fn evaluate(&self, xs: &[Vec<f64>]) -> Vec<Evaluation> {
        self.simulate_variables(xs)
            .iter()
            .map(|m| Evaluation {
                objectives: self
                    .objectives
                    .iter()
                    .map(|o| if m.finite { o.of(m) } else { f64::INFINITY })
                    .collect(),
                violations: self.limits.violations(m),
            })
            .collect()
    }
    fn normalise(&self, f: &[f64]) -> Vec<f64> {
        f.iter().zip(&self.baseline).map(|(v, b)| v / b).collect()
    }
    fn reference_point(&self) -> Vec<f64> {
        self.reference.clone()
    }
}
