//! How the verdict's built (or closest) design survives manufacture: its
//! gains under its tolerance draws and rounded to the catalogue steps, read
//! from `tolerance.parquet` for that very design.

use crate::results::Results;
use crate::spec::Experiment;

use super::decision::Decision;

/// A candidate rounded to the catalogue steps (`round:`).
#[derive(Debug, Clone, PartialEq)]
pub struct Rounded {
    /// Its design variables by name, rounded.
    pub variables: Vec<(String, f64)>,
    /// Per objective: the mean gain over the baseline on the evaluation set, %.
    pub delivered: Vec<f64>,
    /// The share of the realisations within every limit.
    pub feasible_share: f64,
}

/// How a candidate's gains survive its manufacturing tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToleranceShare {
    /// The tolerances drawn within (relative, springs and dampers).
    pub stiffness: f64,
    /// The dampers' tolerance.
    pub damping: f64,
    /// How many draws.
    pub draws: usize,
    /// The share of the draws whose delivered gain is positive on every
    /// objective.
    pub every_index_better: f64,
    /// The share of the draws whose delivered gain clears the margin on
    /// every objective.
    pub clears_margin: f64,
}

/// The built (or closest) candidate's tolerance draws, where the run drew
/// them (`tolerance.parquet`) for that very design.
pub(super) fn tolerance_share(
    exp: &Experiment,
    res: &Results,
    d: &Decision,
) -> Option<ToleranceShare> {
    let t = exp.tolerances?;
    let c = d.built().or(d.best())?;
    let (a, seed) = (c.algorithm?, c.seed?);
    let rows: Vec<_> = res
        .tolerance
        .iter()
        .filter(|r| {
            r.variant == c.variant
                && r.tuned_on == c.tuned_on
                && r.algorithm == a
                && r.seed == seed
                && r.knee == c.knee()
                && r.road == d.road
                && r.draw > 0
        })
        .collect();
    if rows.is_empty() {
        return None;
    }
    let share = |pass: &dyn Fn(f64) -> bool| {
        rows.iter()
            .filter(|r| d.objectives.iter().all(|m| pass(r.delivered_of(*m))))
            .count() as f64
            / rows.len() as f64
    };
    Some(ToleranceShare {
        stiffness: t.stiffness,
        damping: t.damping,
        draws: rows.len(),
        every_index_better: share(&|g| g > 0.0),
        clears_margin: share(&|g| g >= d.margin),
    })
}

/// The built (or closest) candidate rounded to the catalogue steps, where
/// the run evaluated it (`tolerance.parquet`'s rounded row for that design).
pub(super) fn rounded(exp: &Experiment, res: &Results, d: &Decision) -> Option<Rounded> {
    let r = exp.round?;
    let c = d.built().or(d.best())?;
    let (a, seed) = (c.algorithm?, c.seed?);
    let row = res.tolerance.iter().find(|t| {
        t.rounded
            && t.variant == c.variant
            && t.tuned_on == c.tuned_on
            && t.algorithm == a
            && t.seed == seed
            && t.knee == c.knee()
            && t.road == d.road
    })?;
    let names: Vec<String> = c.variables.iter().map(|(n, _)| n.clone()).collect();
    let x: Vec<f64> = c.variables.iter().map(|(_, v)| *v).collect();
    Some(Rounded {
        variables: names.iter().cloned().zip(r.round(&names, &x)).collect(),
        delivered: d.objectives.iter().map(|m| row.delivered_of(*m)).collect(),
        feasible_share: row.feasible_share,
    })
}
