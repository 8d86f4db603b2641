//! `tolerance.parquet` (with `tolerances:` or `round:`): each verdict
//! candidate's design as picked, drawn within its manufacturing tolerances
//! and rounded to the catalogue steps, each one's delivered gain on the
//! verdict's evaluation set (the report road's fresh realisations, under the
//! conditions the verdict weighs), paired with the baseline on each.

use crate::algorithms::AlgorithmKind;
use crate::model::Metric;

use super::columns::{is_improvement, Column, Kind};
use super::generalisation::cols::TUNED_ON;
use super::key::col;
use super::values::Improvements;

/// Column names of this file besides the shared ones.
pub mod cols {
    /// The draw: 0 is the design as picked, 1 … N the draws.
    pub const DRAW: &str = "draw";
    /// The share of the realisations on which the drawn design is within every limit.
    pub const FEASIBLE_SHARE: &str = "feasible_share";
    /// True for the design rounded to the catalogue steps.
    pub const ROUNDED: &str = "rounded";
    /// The knee the candidate is, or `""` for the pick by the rule.
    pub const KNEE: &str = "knee";
}

/// One draw of one candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct ToleranceRow {
    /// The variant the candidate comes from.
    pub variant: String,
    /// The road set evaluated on (the report's).
    pub road: String,
    /// The road set the candidate was tuned on.
    pub tuned_on: String,
    /// Its algorithm.
    pub algorithm: AlgorithmKind,
    /// The run (seed) whose selected design it is: the median seed's.
    pub seed: u64,
    /// `None`: the run's pick by the selection rule; `Some(J1)`, `Some(J2)`:
    /// its comfort-first or road-holding-first knee.
    pub knee: Option<Metric>,
    /// 0: the design as picked (or, `rounded`, rounded); 1 … N: a draw
    /// within the tolerances.
    pub draw: u64,
    /// True for the design rounded to the catalogue steps (`round:`), draw 0.
    pub rounded: bool,
    /// The mean over the realisations of `100·(baseline − design)/baseline`,
    /// in [`Metric::ALL`]'s order.
    pub delivered: [f64; Metric::COUNT],
    /// The share of the realisations within every limit.
    pub feasible_share: f64,
}

impl ToleranceRow {
    /// The delivered gain of one metric.
    pub fn delivered_of(&self, m: Metric) -> f64 {
        let k = Metric::ALL
            .iter()
            .position(|x| *x == m)
            .expect("every metric");
        self.delivered[k]
    }
}

crate::record! {
    ToleranceRow => "tolerance.parquet";
    [variant] = cell(col::VARIANT, "", "the candidate's variant; `road`: the road set evaluated on (the report's)"),
    [road] = cell(col::ROAD, "", "the candidate's variant; `road`: the road set evaluated on (the report's)"),
    [tuned_on] = cell(TUNED_ON, "", "the road set the candidate was tuned on"),
    [algorithm] = cell(col::ALGORITHM, "", "the candidate's algorithm"),
    [seed] = cell(col::SEED, "", "the run whose selected design it is (the median seed's)"),
    [knee] = cell(cols::KNEE, "", "`\"\"`: the run's pick by the selection rule; `J1`, `J2`: its comfort-first or road-holding-first knee (as in `knees.parquet`); absent from files written before it: every row a pick"),
    [draw] = cell(cols::DRAW, "", "0: the design as picked; 1 … N: a draw, every variable times an independent uniform factor in 1 ± its tolerance"),
    [rounded] = cell(cols::ROUNDED, "", "true: the design as picked rounded to the catalogue steps (`round:`), draw 0"),
    [delivered] = part(Improvements, (), &[Column::family("`J1_improvement`, … (every metric)", is_improvement, Kind::F64, "%", "mean over the fresh realisations of the gain over the baseline on the same realisation")]),
    [feasible_share] = cell(cols::FEASIBLE_SHARE, "", "share of the realisations within every limit"),
}
