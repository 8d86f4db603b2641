//! `population.parquet` (with `--history`): every design each run evaluated.

use crate::error::Result;
use crate::model::Metric;

use super::codec::Part;
use super::columns::{is_score, is_variable, Column, Kind};
use super::key::{col, Key, RunKey, RUN_KEY};
use super::table::{Builder, Columns};
use super::values::Variables;

/// One evaluated design.
#[derive(Debug, Clone, PartialEq)]
pub struct PopulationRow {
    /// The run.
    pub key: RunKey,
    /// The generation that produced it (0: the initial population).
    pub generation: usize,
    /// The design variables.
    pub variables: Vec<f64>,
    /// Its objective values, by objective name (`J1`, … or `f1`, …).
    pub objectives: Vec<(String, f64)>,
    /// Total constraint violation.
    pub violation: f64,
    /// Within every limit.
    pub feasible: bool,
}

crate::record! {
    PopulationRow => "population.parquet";
    [key] = part(Key, (), &RUN_KEY),
    [generation] = cell(col::GENERATION, "", "the generation that evaluated the design"),
    [variables] = part(Variables, key.group.grouping, &[Column::family("design variables", is_variable, Kind::F64, "N/m, Ns/m", "the design")]),
    [objectives] = part(Objectives, key.group.is_car(), &[Column::family("objectives (`J1`, …; `f1`, …)", is_score, Kind::F64, "", "what the optimiser saw")]),
    [violation] = cell(col::VIOLATION, "", "total constraint violation"),
    [feasible] = cell(col::FEASIBLE, "", ""),
}

/// The objectives the optimiser saw, by name: the car's metrics present in
/// the row (the ctx says it is a car's), or a benchmark's `f1`, `f2`, ….
pub struct Objectives;

impl Part for Objectives {
    type Value = Vec<(String, f64)>;
    type Ctx = bool;
    type Reader<'c> = Vec<(String, &'c [f64])>;
    fn put(v: &Vec<(String, f64)>, b: &mut Builder, _: bool) {
        for (n, x) in v {
            b.f(n, *x);
        }
    }
    fn reader(c: &Columns) -> Result<Self::Reader<'_>> {
        c.f64_where(|n| {
            Metric::from_name(n).is_some()
                || (n.starts_with('f') && n[1..].parse::<usize>().is_ok())
        })
    }
    fn get<'c>(
        r: &mut Self::Reader<'c>,
        _: &'c Columns,
        i: usize,
        car: bool,
    ) -> Result<Self::Value> {
        Ok(r.iter()
            .filter(|(n, v)| car == Metric::from_name(n).is_some() && !v[i].is_nan())
            .map(|(n, v)| (n.clone(), v[i]))
            .collect())
    }
}
