//! `selected.parquet`: one row per run, the design its selection rule picks.

use crate::error::Result;
use crate::model::Metric;

use super::columns::{is_improvement, is_score, is_variable, Column, Kind};
use super::key::{col, KeyColumns, RunKey};
use super::table::{Builder, Columns};
use super::values::{
    per_metric_columns, per_metric_row, write_per_metric, write_variables, DesignColumns, Scores,
};
use super::Record;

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

impl Record for SelectedRow {
    const FILE: &'static str = "selected.parquet";
    const KEYED: bool = true;
    const COLUMNS: &'static [Column] = &[
        Column::named(&[cols::SELECTION], Kind::Str, "", "the rule"),
        Column::named(&[cols::STOPPED_AT], Kind::I64, "", "the run's last generation (0 is the initial population): its budget's, or where its `termination:` stopped it; for `random_search`, its last batch"),
        Column::family("design variables", is_variable, Kind::F64, "N/m, Ns/m", "as in `fronts.parquet` (NaN when no design is feasible)"),
        Column::family("metrics (`J1`, …; `f1`, … for benchmarks)", is_score, Kind::F64, "", "as in `fronts.parquet` (NaN when no design is feasible)"),
        Column::named(&[col::FEASIBLE], Kind::Bool, "", "false when the front has no feasible design (the report counts such seeds in \"k of n seeds\" and leaves them out of the means)"),
        Column::family("`J1_improvement`, … (every metric)", is_improvement, Kind::F64, "%", "`100·(baseline − design)/baseline`: positive is better"),
    ];

    fn write(&self, b: &mut Builder) {
        self.key.write(b);
        b.s(cols::SELECTION, &self.selection);
        b.i(cols::STOPPED_AT, self.stopped_at as i64);
        write_variables(b, &self.key.group, &self.variables);
        self.scores.write(b);
        b.b(col::FEASIBLE, self.feasible);
        if let Some(imp) = &self.improvement {
            write_per_metric(b, imp, improvement_column);
        }
        b.end();
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let keys = KeyColumns::new(c)?;
        let mut designs = DesignColumns::new(c)?;
        let selection = c.str(cols::SELECTION)?;
        let stopped_at = c.count(cols::STOPPED_AT)?;
        let feasible = c.bool(col::FEASIBLE)?;
        let mut improvements: Option<Vec<Option<&[f64]>>> = None;
        (0..c.height())
            .map(|i| {
                let key = keys.get(i)?;
                let improvement = if key.group.is_car() {
                    if improvements.is_none() {
                        improvements = Some(per_metric_columns(c, improvement_column)?);
                    }
                    let cols = improvements.as_ref().expect("just set");
                    Some(per_metric_row(cols, i))
                } else {
                    None
                };
                Ok(SelectedRow {
                    variables: designs.variables(&key.group, i)?,
                    scores: designs.scores(&key.group, i)?,
                    selection: selection[i].clone(),
                    stopped_at: stopped_at[i] as usize,
                    feasible: feasible[i],
                    improvement,
                    key,
                })
            })
            .collect()
    }
}
