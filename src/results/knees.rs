//! `knees.parquet` (with validation): each run's two knee designs, the
//! front's best on comfort (J1) and on road holding (J2) among the designs
//! no worse than the baseline on the other objectives, on the verdict's
//! evaluation set: realisations 1 … R of the report's road set under the set's
//! loads and speeds where there is one, else under the run's own variant's,
//! paired with the baseline on each. The verdict weighs them beside the
//! balanced picks.

use crate::error::Result;
use crate::model::Metric;

use super::columns::{is_variable, Column, Kind};
use super::generalisation::GeneralisationRow;
use super::table::{Builder, Columns};
use super::Record;

/// Column names of this file besides a generalisation row's.
pub mod cols {
    /// The index the knee is best on: `J1` (comfort first) or `J2` (road holding first).
    pub const KNEE: &str = "knee";
}

/// One knee design of one run on one realisation: a generalisation row
/// (`design` the run's `<variant>/<algorithm>/seed<seed>`) and the index it
/// is best on.
#[derive(Debug, Clone, PartialEq)]
pub struct KneeRow {
    /// The index the design is best on among the front's designs no worse
    /// than the baseline on the other objectives.
    pub knee: Metric,
    /// Its design variables by name (its variant's grouping).
    pub variables: Vec<(String, f64)>,
    /// The design on the realisation.
    pub row: GeneralisationRow,
}

impl Record for KneeRow {
    const FILE: &'static str = "knees.parquet";

    fn columns() -> Vec<Column> {
        std::iter::once(Column::named(
            &[cols::KNEE],
            Kind::Str,
            "",
            "`J1`: the comfort-first knee, `J2`: the road-holding-first one (the best on that index among the run's front designs no worse than the baseline on its other objectives)",
        ))
        .chain(std::iter::once(Column::family(
            "design variables (`front_stiffness`, …)",
            is_variable,
            Kind::F64,
            "N/m, Ns/m",
            "the knee design; variables of another grouping than the row's are NaN",
        )))
        .chain(GeneralisationRow::columns())
        .collect()
    }

    fn write(&self, b: &mut Builder) {
        b.s(cols::KNEE, self.knee.name());
        for (name, v) in &self.variables {
            b.f(name, *v);
        }
        self.row.write(b);
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let knees = c.str(cols::KNEE)?;
        let variables = c.f64_where(is_variable)?;
        let rows = GeneralisationRow::read(c)?;
        knees
            .iter()
            .zip(rows)
            .enumerate()
            .map(|(i, (k, row))| {
                let knee = Metric::from_name(k)
                    .filter(|m| matches!(m, Metric::J1 | Metric::J2))
                    .ok_or_else(|| {
                        c.error(format!("column `knee`: expected J1 or J2, got `{k}`"))
                    })?;
                Ok(KneeRow {
                    knee,
                    variables: variables
                        .iter()
                        .filter(|(_, v)| !v[i].is_nan())
                        .map(|(n, v)| (n.clone(), v[i]))
                        .collect(),
                    row,
                })
            })
            .collect()
    }
}
