//! The `design` column: each cell a [`DesignId`] in its text form, read back
//! with an error naming the cell.

use crate::error::Result;
pub use crate::identity::DesignId;

use super::key::col;
use super::table::Columns;

/// Reads the `design` column of a file as identities; a cell that names no
/// design is an error naming the file, the column and the cell.
pub fn read_column(c: &Columns) -> Result<Vec<DesignId>> {
    c.str(col::DESIGN)?
        .iter()
        .map(|s| {
            s.parse()
                .map_err(|m| c.error(format!("column `{}`: {m}", col::DESIGN)))
        })
        .collect()
}
