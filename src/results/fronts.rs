//! `fronts.parquet`: one row per final non-dominated design of each run.

use super::columns::{is_metric, is_objective, is_variable, Column, Kind};
use super::key::{col, Key, RunKey, RUN_KEY};
use super::values::{Scores, ScoresPart, Variables};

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

crate::record! {
    FrontRow => "fronts.parquet";
    [key] = part(Key, (), &RUN_KEY),
    [point] = cell(cols::POINT, "", "index within its run's front"),
    [variables] = part(Variables, key.group.grouping, &[Column::family("design variables (`front_stiffness`, …; `x1`, … for benchmarks)", is_variable, Kind::F64, "N/m, Ns/m", "the design; variables of another grouping than the row's are NaN")]),
    [scores] = part(ScoresPart, key.group.is_car(), &[
        Column::family("every metric by name (`J1`, `J2`, `J3`, …: [the list](spec.md#metrics))", is_metric, Kind::F64, "", "every metric of the design on its road (car problems); an [extended metric](spec.md#extended-metrics-objectives-and-limits) (`dlc`, `lift_off`, `seat_wk`, …) only where the spec measured it"),
        Column::family("`f1`, `f2`, …", is_objective, Kind::F64, "", "objectives (benchmark problems), each multiplied by its `objective_scale` factor where the spec gives one"),
    ]),
    [feasible] = cell(col::FEASIBLE, "", "finite, and every peak at or below its limit ([the one rule](spec.md#feasibility))"),
    [violation] = cell(col::VIOLATION, "", "total constraint violation (0 exactly when feasible)"),
}
