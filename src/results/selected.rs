//! `selected.parquet`: one row per run, the design its selection rule picks.

use crate::model::Metric;

use super::columns::{is_improvement, is_score, is_variable, Column, Kind};
use super::key::{col, Key, RunKey, RUN_KEY};
use super::values::{CarImprovements, Scores, ScoresPart, Variables};

/// Column names of this file besides the key, variables and scores.
pub mod cols {
    /// The selection rule.
    pub const SELECTION: &str = "selection";
    /// The generation the run stopped at.
    pub const STOPPED_AT: &str = "stopped_at";
    /// Suffix of the improvement columns (`J1_improvement`, …).
    pub const IMPROVEMENT_SUFFIX: &str = "_improvement";
}

/// The name of a metric's improvement column.
pub fn improvement_column(m: Metric) -> String {
    format!("{}{}", m.name(), cols::IMPROVEMENT_SUFFIX)
}

/// The design one run's selection rule picked.
#[derive(Debug, Clone, PartialEq)]
pub struct SelectedRow {
    /// The run.
    pub key: RunKey,
    /// The rule, as the spec writes it (`balanced`, …).
    pub selection: String,
    /// The run's last generation: its budget's, or where its `termination:`
    /// stopped it (for the random search, its last batch, counted from 0).
    pub stopped_at: usize,
    /// The design variables (NaN when no design is feasible).
    pub variables: Vec<f64>,
    /// Its metrics or objectives (NaN when no design is feasible).
    pub scores: Scores,
    /// False when the front has no feasible design.
    pub feasible: bool,
    /// Car runs: `100·(baseline − design)/baseline` of every metric, in
    /// [`Metric::ALL`]'s order (positive is better).
    pub improvement: Option<[f64; Metric::COUNT]>,
}

impl SelectedRow {
    /// The improvement of one metric in %, NaN where there is none.
    pub fn improvement_of(&self, m: Metric) -> f64 {
        let k = Metric::ALL
            .iter()
            .position(|x| *x == m)
            .expect("every metric");
        self.improvement.map(|v| v[k]).unwrap_or(f64::NAN)
    }
}

crate::record! {
    SelectedRow => "selected.parquet";
    [key] = part(Key, (), &RUN_KEY),
    [selection] = cell(cols::SELECTION, "", "the rule"),
    [stopped_at] = cell(cols::STOPPED_AT, "", "the run's last generation (0 is the initial population): its budget's, or where its `termination:` stopped it; for `random_search`, its last batch"),
    [variables] = part(Variables, key.group.grouping, &[Column::family("design variables", is_variable, Kind::F64, "N/m, Ns/m", "as in `fronts.parquet` (NaN when no design is feasible)")]),
    [scores] = part(ScoresPart, key.group.is_car(), &[Column::family("metrics (`J1`, …; `f1`, … for benchmarks)", is_score, Kind::F64, "", "as in `fronts.parquet` (NaN when no design is feasible)")]),
    [feasible] = cell(col::FEASIBLE, "", "false when the front has no feasible design (the report counts such seeds in \"k of n seeds\" and leaves them out of the means)"),
    [improvement] = part(CarImprovements, key.group.is_car(), &[Column::family("`J1_improvement`, … (every metric)", is_improvement, Kind::F64, "%", "`100·(baseline − design)/baseline`: positive is better")]),
}
