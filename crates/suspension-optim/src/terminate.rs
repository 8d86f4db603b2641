//! Budgets that stop when the front stops moving: `termination: {hv_tol,
//! window}` in a GA's block ends the run after the first generation at which
//! the population's hypervolume grew by less than `hv_tol` (relative) over
//! the last `window` generations, or at the budget.
//!
//! pymoo's default multi-objective termination is the anchor: a sliding
//! window (its `period`) over a relative tolerance (its `ftol`), and no stop
//! while the constraints are not yet met (its `cvtol`): here a run whose
//! population has no feasible design yet has a hypervolume of 0 and never
//! stops early. What is not taken: pymoo watches the movement of the front
//! (an IGD between successive fronts) and of the designs (`xtol`); this
//! watches the hypervolume, the quantity the study's comparisons and budget
//! curves are stated in, so "stopped" and "reached 99 % of the reference
//! hypervolume" speak of the same number. The rule reads nothing but the
//! history's hypervolumes, so it stops at the same generation whatever the
//! thread count or the shard.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

/// When a GA stops before its budget.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Termination {
    /// The relative hypervolume growth over `window` generations below which
    /// the run stops (1e-3: less than 0.1 %).
    pub hv_tol: f64,
    /// How many generations the growth is taken over.
    pub window: usize,
}

impl Termination {
    /// Checks the values against a budget of `generations`, naming the first bad one.
    pub fn validate(&self, generations: usize) -> Result<(), String> {
        if !(self.hv_tol.is_finite() && self.hv_tol >= 0.0) {
            return Err(format!(
                "termination.hv_tol: expected a non-negative relative growth (1e-3 is 0.1 %), got {}",
                self.hv_tol
            ));
        }
        if self.window == 0 || self.window > generations {
            return Err(format!(
                "termination.window: expected 1 to the generations ({generations}), got {}",
                self.window
            ));
        }
        Ok(())
    }
}

/// The relative growth from `old` to `new`: `(new − old)/old`; infinite from
/// no front to one, and none while there is no feasible front at all.
pub fn relative_growth(old: f64, new: f64) -> Option<f64> {
    if old > 0.0 {
        Some((new - old) / old)
    } else if new > 0.0 {
        Some(f64::INFINITY)
    } else {
        None
    }
}

/// Follows one run's hypervolumes for a [`Termination`].
#[derive(Debug, Clone)]
pub struct Watch {
    rule: Termination,
    recent: VecDeque<f64>,
}

impl Watch {
    /// A watch with no generation seen.
    pub fn new(rule: Termination) -> Self {
        Watch {
            rule,
            recent: VecDeque::with_capacity(rule.window + 1),
        }
    }

    /// Records the next generation's hypervolume; returns its relative growth
    /// over the last `window` generations, once that many came before it
    /// (and a front exists).
    pub fn push(&mut self, hypervolume: f64) -> Option<f64> {
        self.recent.push_back(hypervolume);
        if self.recent.len() > self.rule.window + 1 {
            self.recent.pop_front();
        }
        if self.recent.len() <= self.rule.window {
            return None;
        }
        relative_growth(self.recent[0], hypervolume)
    }

    /// Whether a generation with this growth ends the run.
    pub fn converged(&self, growth: Option<f64>) -> bool {
        growth.is_some_and(|g| g < self.rule.hv_tol)
    }
}

/// The generation at which a run with this `history` of hypervolumes (one
/// per generation, from 0) stops under `rule`: the first whose growth over
/// the window is below `hv_tol`, else the last. Written apart from [`Watch`]
/// as the rule reads, for tests and for the budget curves' "what setting
/// would have stopped where".
pub fn stop_generation(rule: Termination, history: &[f64]) -> Option<usize> {
    let last = history.len().checked_sub(1)?;
    Some(
        (rule.window..history.len())
            .find(|&g| {
                relative_growth(history[g - rule.window], history[g])
                    .is_some_and(|x| x < rule.hv_tol)
            })
            .unwrap_or(last),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_watch_stops_where_the_rule_written_out_does() {
        let rule = Termination {
            hv_tol: 0.01,
            window: 3,
        };
        // No front for two generations, then growth that slows.
        let hv = [0.0, 0.0, 0.5, 0.8, 0.9, 0.95, 0.97, 0.975, 0.978, 0.979];
        let mut w = Watch::new(rule);
        let growth: Vec<Option<f64>> = hv.iter().map(|&h| w.push(h)).collect();
        // Nothing until three generations came before; then from nothing to a
        // front is infinite growth, not a stop.
        assert_eq!(&growth[..3], &[None, None, None]);
        assert_eq!(growth[3], Some(f64::INFINITY));
        assert!((growth[5].unwrap() - (0.95 - 0.5) / 0.5).abs() < 1e-15);
        let first = growth.iter().position(|g| w.converged(*g)).unwrap();
        // 0.975 → 0.979 over 7..=9 is the first growth under 1 %: (0.979 − 0.97)/0.97
        // at 9 is 0.93 %, at 8 (0.978 − 0.95)/0.95 = 2.9 %.
        assert_eq!(first, 9);
        assert_eq!(stop_generation(rule, &hv), Some(9));
        // Without a stop, the last generation; a run that never found a
        // feasible design never stops early.
        assert_eq!(stop_generation(rule, &hv[..9]), Some(8));
        assert_eq!(stop_generation(rule, &[0.0; 12]), Some(11));
        assert_eq!(stop_generation(rule, &[]), None);
        // A hypervolume that fell over the window is growth below any tolerance.
        assert_eq!(stop_generation(rule, &[0.5, 0.6, 0.7, 0.6, 0.4]), Some(4));
    }

    #[test]
    fn bad_settings_are_named() {
        let t = |hv_tol, window| Termination { hv_tol, window }.validate(200);
        assert!(t(1e-3, 20).is_ok());
        assert!(t(-1e-3, 20).unwrap_err().contains("hv_tol"));
        assert!(t(f64::NAN, 20).unwrap_err().contains("hv_tol"));
        assert!(t(1e-3, 0).unwrap_err().contains("window"));
        let e = t(1e-3, 201).unwrap_err();
        assert!(e.contains("window") && e.contains("200"), "{e}");
    }
}
