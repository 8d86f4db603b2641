//! `population.parquet` (with `--history`): every design each run evaluated.

use crate::error::Result;
use crate::model::Metric;

use super::columns::{is_score, is_variable, Column, Kind};
use super::key::{col, KeyColumns, RunKey};
use super::table::{Builder, Columns};
use super::values::{write_variables, DesignColumns};
use super::Record;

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

impl Record for PopulationRow {
    const FILE: &'static str = "population.parquet";
    const KEYED: bool = true;
    const COLUMNS: &'static [Column] = &[
        Column::named(
            &[col::GENERATION],
            Kind::I64,
            "",
            "the generation that evaluated the design",
        ),
        Column::family(
            "design variables",
            is_variable,
            Kind::F64,
            "N/m, Ns/m",
            "the design",
        ),
        Column::family(
            "objectives (`J1`, …; `f1`, …)",
            is_score,
            Kind::F64,
            "",
            "what the optimiser saw",
        ),
        Column::named(
            &[col::VIOLATION],
            Kind::F64,
            "",
            "total constraint violation",
        ),
        Column::named(&[col::FEASIBLE], Kind::Bool, "", ""),
    ];

    fn write(&self, b: &mut Builder) {
        self.key.write(b);
        b.i(col::GENERATION, self.generation as i64);
        write_variables(b, &self.key.group, &self.variables);
        for (n, v) in &self.objectives {
            b.f(n, *v);
        }
        b.f(col::VIOLATION, self.violation);
        b.b(col::FEASIBLE, self.feasible);
        b.end();
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let keys = KeyColumns::new(c)?;
        let designs = DesignColumns::new(c)?;
        let generation = c.count(col::GENERATION)?;
        let violation = c.f64(col::VIOLATION)?;
        let feasible = c.bool(col::FEASIBLE)?;
        // Objectives: the car's metric columns present, or f1, f2, ….
        let objectives = c.f64_where(|n| {
            Metric::from_name(n).is_some()
                || (n.starts_with('f') && n[1..].parse::<usize>().is_ok())
        })?;
        (0..c.height())
            .map(|i| {
                let key = keys.get(i)?;
                Ok(PopulationRow {
                    variables: designs.variables(&key.group, i)?,
                    objectives: objectives
                        .iter()
                        .filter(|(n, v)| {
                            key.group.is_car() == Metric::from_name(n).is_some() && !v[i].is_nan()
                        })
                        .map(|(n, v)| (n.clone(), v[i]))
                        .collect(),
                    generation: generation[i] as usize,
                    violation: violation[i],
                    feasible: feasible[i],
                    key,
                })
            })
            .collect()
    }
}
