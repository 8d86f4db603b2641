//! `fronts.parquet`: one row per final non-dominated design of each run.

use crate::error::Result;

use super::columns::{is_metric, is_objective, is_variable, Column, Kind};
use super::key::{col, KeyColumns, RunKey};
use super::table::{Builder, Columns};
use super::values::{write_variables, DesignColumns, Scores};
use super::Record;

/// Column names of this file besides the key, variables and scores.
pub mod cols {
    /// Index of the design within its run's front.
    pub const POINT: &str = "point";
}

/// One design of a run's final front.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontRow {
    /// The run.
    pub key: RunKey,
    /// Its index within the run's front.
    pub point: usize,
    /// The design variables, named by the run's grouping.
    pub variables: Vec<f64>,
    /// Every metric (car) or objective (benchmark).
    pub scores: Scores,
    /// Within every limit.
    pub feasible: bool,
    /// Total constraint violation (0 when feasible).
    pub violation: f64,
}

impl Record for FrontRow {
    const FILE: &'static str = "fronts.parquet";
    const KEYED: bool = true;
    const COLUMNS: &'static [Column] = &[
        Column::named(&[cols::POINT], Kind::I64, "", "index within its run's front"),
        Column::family("design variables (`front_stiffness`, …; `x1`, … for benchmarks)", is_variable, Kind::F64, "N/m, Ns/m", "the design; variables of another grouping than the row's are NaN"),
        Column::family("every metric by name (`J1`, `J2`, `J3`, …: [the list](spec.md#metrics))", is_metric, Kind::F64, "", "every metric of the design on its road (car problems); an [extended metric](spec.md#extended-metrics-objectives-and-limits) (`dlc`, `lift_off`, `seat_wk`, …) only where the spec measured it"),
        Column::family("`f1`, `f2`, …", is_objective, Kind::F64, "", "objectives (benchmark problems), each multiplied by its `objective_scale` factor where the spec gives one"),
        Column::named(&[col::FEASIBLE], Kind::Bool, "", "finite, and every peak at or below its limit ([the one rule](spec.md#feasibility))"),
        Column::named(&[col::VIOLATION], Kind::F64, "", "total constraint violation (0 exactly when feasible)"),
    ];

    fn write(&self, b: &mut Builder) {
        self.key.write(b);
        b.i(cols::POINT, self.point as i64);
        write_variables(b, &self.key.group, &self.variables);
        self.scores.write(b);
        b.b(col::FEASIBLE, self.feasible);
        b.f(col::VIOLATION, self.violation);
        b.end();
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let keys = KeyColumns::new(c)?;
        let mut designs = DesignColumns::new(c)?;
        let point = c.count(cols::POINT)?;
        let feasible = c.bool(col::FEASIBLE)?;
        let violation = c.f64(col::VIOLATION)?;
        (0..c.height())
            .map(|i| {
                let key = keys.get(i)?;
                Ok(FrontRow {
                    variables: designs.variables(&key.group, i)?,
                    scores: designs.scores(&key.group, i)?,
                    point: point[i] as usize,
                    feasible: feasible[i],
                    violation: violation[i],
                    key,
                })
            })
            .collect()
    }
}
