//! One design for many conditions: the statistic that turns a design's
//! indices over a run's scenarios (road realisations × loads × speeds) into
//! the objectives the optimiser sees, and the rule that says when the design
//! is feasible over them.

use serde::{Deserialize, Serialize};

use crate::model::{Extended, Limits, Metric, Metrics};

/// How one index over the scenarios becomes one objective (`scenarios.statistic`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Statistic {
    /// The weighted mean.
    #[default]
    Mean,
    /// The square root of the weighted mean of the square.
    Rms,
    /// `{cvar: α}`: the weighted mean of the worst (1 − α) share of the weight.
    Cvar(f64),
    /// The largest value.
    Worst,
}

impl Statistic {
    /// The statistic of `values` under `weights` (which sum to 1); NaN when
    /// any value is NaN, and a single value is returned as it is.
    pub fn of(self, values: &[f64], weights: &[f64]) -> f64 {
        debug_assert_eq!(values.len(), weights.len());
        if values.len() == 1 {
            return values[0];
        }
        if values.iter().any(|v| v.is_nan()) {
            return f64::NAN;
        }
        match self {
            Statistic::Mean => values.iter().zip(weights).map(|(v, w)| v * w).sum(),
            Statistic::Rms => values
                .iter()
                .zip(weights)
                .map(|(v, w)| v * v * w)
                .sum::<f64>()
                .sqrt(),
            Statistic::Worst => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            Statistic::Cvar(alpha) => {
                let tail = 1.0 - alpha;
                let mut order: Vec<usize> = (0..values.len()).collect();
                // Worst first; equal values in scenario order, so the result
                // does not depend on how the sort breaks ties.
                order.sort_by(|&a, &b| values[b].total_cmp(&values[a]).then(a.cmp(&b)));
                if tail <= 0.0 {
                    return values[order[0]];
                }
                let (mut taken, mut sum) = (0.0, 0.0);
                for k in order {
                    let w = weights[k].min(tail - taken);
                    if w <= 0.0 {
                        break;
                    }
                    sum += w * values[k];
                    taken += w;
                }
                sum / taken
            }
        }
    }

    /// The statistic's name in reports: `mean`, `rms`, `CVaR 0.8`, `worst`.
    pub fn label(self) -> String {
        match self {
            Statistic::Mean => "mean".into(),
            Statistic::Rms => "rms".into(),
            Statistic::Cvar(a) => format!("CVaR {a}"),
            Statistic::Worst => "worst".into(),
        }
    }
}

/// When a design is feasible over the scenarios (`scenarios.constraints`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Feasibility {
    /// Every scenario within every limit.
    #[default]
    All,
    /// `{probability: p}`: the weighted share of scenarios within every limit at least p.
    Probability(f64),
}

impl Feasibility {
    /// The weighted share of scenarios a design must keep within every
    /// limit; `None` for `all`.
    pub fn share(self) -> Option<f64> {
        match self {
            Feasibility::All => None,
            Feasibility::Probability(p) => Some(p),
        }
    }
}

/// The statistic and the feasibility rule of a run's scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Aggregate {
    /// How each index over the scenarios becomes one value.
    pub statistic: Statistic,
    /// When the design counts as within the limits.
    pub feasibility: Feasibility,
}

impl Aggregate {
    /// One design's metrics over the scenarios: every RMS index (J1–J3, the
    /// RMS travel, Wk) is the statistic of its values; the peaks are, under
    /// `all`, each peak's largest value, and under `{probability: p}` the
    /// peaks of the scenario at the weighted p-quantile of the largest peak
    /// to limit ratio, so that `limits.feasible` of the result is the rule's
    /// verdict either way. A diverged scenario makes every value NaN; one
    /// scenario is returned as it is.
    pub fn metrics(&self, cases: &[Metrics], weights: &[f64], limits: &Limits) -> Metrics {
        if cases.len() == 1 {
            return cases[0];
        }
        if cases.iter().any(|m| !m.finite) {
            return Metrics::nan();
        }
        let stat = |f: fn(&Metrics) -> f64| {
            let v: Vec<f64> = cases.iter().map(f).collect();
            self.statistic.of(&v, weights)
        };
        let most = |f: fn(&Metrics) -> f64| cases.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
        // The scenario whose peaks stand for the design under
        // `{probability: p}`; `None` under `all`, where each peak is its largest.
        let at = match self.feasibility {
            Feasibility::All => None,
            Feasibility::Probability(p) => {
                let ratio = |m: &Metrics| limits.ratio(m);
                let mut order: Vec<usize> = (0..cases.len()).collect();
                order.sort_by(|&a, &b| {
                    ratio(&cases[a])
                        .total_cmp(&ratio(&cases[b]))
                        .then(a.cmp(&b))
                });
                let mut share = 0.0;
                let mut at = *order.last().expect("at least one scenario");
                for k in order {
                    share += weights[k];
                    // The tolerance keeps weights like 0.1 × 3 from missing 0.3.
                    if share >= p - 1e-12 {
                        at = k;
                        break;
                    }
                }
                Some(at)
            }
        };
        let peak = |f: fn(&Metrics) -> f64| match at {
            None => most(f),
            Some(k) => f(&cases[k]),
        };
        let (travel, roll, pitch) = (
            peak(|m| m.max_suspension_travel),
            peak(|m| m.max_roll),
            peak(|m| m.max_pitch),
        );
        // An extended metric under a limit is a peak like the others, so that
        // the result's feasibility is the rule's; the travel from the design
        // position is a peak anyway; the rest are the statistic.
        let limited: Vec<Metric> = limits.extended().iter().map(|l| l.0).collect();
        let extended = |metric: Metric, f: fn(&Metrics) -> f64| {
            if cases.iter().all(|m| f(m).is_nan()) {
                f64::NAN
            } else if limited.contains(&metric)
                || matches!(metric, Metric::MaxBumpTravel | Metric::MaxReboundTravel)
            {
                peak(f)
            } else {
                stat(f)
            }
        };
        Metrics {
            j1: stat(|m| m.j1),
            j2: stat(|m| m.j2),
            j3: stat(|m| m.j3),
            rms_suspension_travel: stat(|m| m.rms_suspension_travel),
            wk_accel: stat(|m| m.wk_accel),
            max_suspension_travel: travel,
            max_roll: roll,
            max_pitch: pitch,
            extended: Extended {
                dlc: extended(Metric::Dlc, |m| m.extended.dlc),
                lift_off: extended(Metric::LiftOff, |m| m.extended.lift_off),
                max_bump_travel: extended(Metric::MaxBumpTravel, |m| m.extended.max_bump_travel),
                max_rebound_travel: extended(Metric::MaxReboundTravel, |m| {
                    m.extended.max_rebound_travel
                }),
                seat_accel: extended(Metric::SeatAccel, |m| m.extended.seat_accel),
                seat_wk: extended(Metric::SeatWk, |m| m.extended.seat_wk),
                seat_vdv: extended(Metric::SeatVdv, |m| m.extended.seat_vdv),
                seat_crest_factor: extended(Metric::SeatCrestFactor, |m| {
                    m.extended.seat_crest_factor
                }),
            },
            finite: true,
        }
    }

    /// The weighted share of scenarios within every limit.
    pub fn feasible_share(cases: &[Metrics], weights: &[f64], limits: &Limits) -> f64 {
        cases
            .iter()
            .zip(weights)
            .filter(|(m, _)| limits.feasible(m))
            .map(|(_, w)| w)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_of_a_known_sample() {
        let x = [1.0, 4.0, 2.0, 3.0];
        let w = [0.25; 4];
        assert_eq!(Statistic::Mean.of(&x, &w), 2.5);
        assert!((Statistic::Rms.of(&x, &w) - (30.0f64 / 4.0).sqrt()).abs() < 1e-15);
        assert_eq!(Statistic::Worst.of(&x, &w), 4.0);
        // The worst half: 4 and 3.
        assert_eq!(Statistic::Cvar(0.5).of(&x, &w), 3.5);
        // The worst 10 %: inside the largest value's weight.
        assert!((Statistic::Cvar(0.9).of(&x, &w) - 4.0).abs() < 1e-12);
        // The worst 60 %: 4 and 3 whole, a fifth of 2's weight... (0.25+0.25+0.1).
        let c = Statistic::Cvar(0.4).of(&x, &w);
        assert!(
            (c - (0.25 * 4.0 + 0.25 * 3.0 + 0.1 * 2.0) / 0.6).abs() < 1e-12,
            "{c}"
        );
        // CVaR at 0 is the mean, and it never falls below the mean nor above the worst.
        assert!((Statistic::Cvar(0.0).of(&x, &w) - 2.5).abs() < 1e-12);
    }

    #[test]
    fn weights_count_and_one_value_stays_itself() {
        let x = [1.0, 3.0];
        assert_eq!(Statistic::Mean.of(&x, &[0.75, 0.25]), 1.5);
        // Worst 25 % by weight is all of the value 3.
        assert_eq!(Statistic::Cvar(0.75).of(&x, &[0.75, 0.25]), 3.0);
        for s in [
            Statistic::Mean,
            Statistic::Rms,
            Statistic::Cvar(0.8),
            Statistic::Worst,
        ] {
            assert_eq!(s.of(&[0.1234567], &[1.0]).to_bits(), 0.1234567f64.to_bits());
            assert!(s.of(&[1.0, f64::NAN], &[0.5, 0.5]).is_nan());
        }
    }

    fn m(j1: f64, travel: f64, roll: f64) -> Metrics {
        Metrics {
            j1,
            j2: 0.01,
            j3: 0.002,
            rms_suspension_travel: 0.01,
            wk_accel: f64::NAN,
            max_suspension_travel: travel,
            max_roll: roll,
            max_pitch: 0.001,
            extended: Extended::NONE,
            finite: true,
        }
    }

    #[test]
    fn feasibility_rules_agree_with_the_share_of_feasible_scenarios() {
        let limits = Limits::default();
        let t = limits.max_suspension_travel;
        // Scenario 2 (weight 0.2) breaks the travel limit, scenario 3 (0.1) roll.
        let cases = [
            m(1.0, 0.5 * t, 0.0),
            m(1.0, 0.6 * t, 0.0),
            m(1.0, 1.2 * t, 0.0),
            m(1.0, 0.1 * t, 2.0 * limits.max_roll),
        ];
        let w = [0.4, 0.3, 0.2, 0.1];
        let share = Aggregate::feasible_share(&cases, &w, &limits);
        assert!((share - 0.7).abs() < 1e-12);
        let all = Aggregate::default().metrics(&cases, &w, &limits);
        assert!(!limits.feasible(&all));
        assert_eq!(all.max_suspension_travel, 1.2 * t);
        assert_eq!(all.max_roll, 2.0 * limits.max_roll);
        for (p, ok) in [(0.5, true), (0.7, true), (0.71, false), (0.95, false)] {
            let a = Aggregate {
                statistic: Statistic::Mean,
                feasibility: Feasibility::Probability(p),
            };
            let agg = a.metrics(&cases, &w, &limits);
            assert_eq!(limits.feasible(&agg), ok, "p = {p}: {agg:?}");
            assert_eq!(ok, share >= p);
        }
    }

    #[test]
    fn a_diverged_scenario_makes_the_design_nan() {
        let mut bad = m(1.0, 0.01, 0.0);
        bad.finite = false;
        let agg = Aggregate::default().metrics(
            &[m(1.0, 0.01, 0.0), bad],
            &[0.5, 0.5],
            &Limits::default(),
        );
        assert!(!agg.finite && agg.j1.is_nan());
    }
}
