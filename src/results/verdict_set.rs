//! `verdict_set.parquet`: the verdict's common evaluation set, written where a
//! variant runs loads or speeds (`scenarios:`) and the main variant
//! validates: every variant's selected designs (every seed), the named
//! designs and the baseline on realisations 1 … R of the report's road set
//! under that variant's loads and speeds, each row its statistic over them,
//! so candidates tuned to different conditions are weighed on the same ones.

use crate::error::Result;

use super::columns::Column;
use super::generalisation::GeneralisationRow;
use super::table::{Builder, Columns};
use super::Record;

/// One design on one realisation of the evaluation set: a generalisation row
/// (`variant` the variant the design comes from, `road` the report's road
/// set) in a file of its own.
#[derive(Debug, Clone, PartialEq)]
pub struct VerdictSetRow(pub GeneralisationRow);

impl Record for VerdictSetRow {
    const FILE: &'static str = "verdict_set.parquet";

    fn columns() -> Vec<Column> {
        GeneralisationRow::columns()
    }

    fn write(&self, b: &mut Builder) {
        self.0.write(b);
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        Ok(GeneralisationRow::read(c)?
            .into_iter()
            .map(VerdictSetRow)
            .collect())
    }
}
