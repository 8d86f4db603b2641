//! A table of named, typed columns: the one place polars meets the rest of the
//! program. [`Builder`] appends typed rows column by column; [`Columns`] reads
//! a file's columns back and turns a missing or mistyped one into an error that
//! names the file and the column.

use std::fs::File;
use std::path::{Path, PathBuf};

use polars::prelude::*;

use crate::error::{Error, Result};

/// The values of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Floating-point numbers.
    F64(Vec<f64>),
    /// Integers.
    I64(Vec<i64>),
    /// Integers where some cells hold none (null in the file).
    OptI64(Vec<Option<i64>>),
    /// Text.
    Str(Vec<String>),
    /// Booleans.
    Bool(Vec<bool>),
}

impl Values {
    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            Values::F64(v) => v.len(),
            Values::I64(v) => v.len(),
            Values::OptI64(v) => v.len(),
            Values::Str(v) => v.len(),
            Values::Bool(v) => v.len(),
        }
    }

    /// True when the column has no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The type's name, for error messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            Values::F64(_) => "f64",
            Values::I64(_) => "int64",
            Values::OptI64(_) => "int64 with nulls",
            Values::Str(_) => "string",
            Values::Bool(_) => "bool",
        }
    }
}

/// A table of named, typed columns of equal length: what the runner writes and
/// the report reads, with polars only at the file boundary.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// The columns in order.
    pub columns: Vec<(String, Values)>,
}

impl Table {
    /// Number of rows.
    pub fn height(&self) -> usize {
        self.columns.first().map(|c| c.1.len()).unwrap_or(0)
    }

    /// Adds a column (replacing one of the same name).
    pub fn push(&mut self, name: &str, values: Values) {
        self.columns.retain(|c| c.0 != name);
        self.columns.push((name.to_string(), values));
    }

    /// A column by name, of any type.
    pub fn get(&self, name: &str) -> Option<&Values> {
        self.columns.iter().find(|c| c.0 == name).map(|c| &c.1)
    }

    /// A float column by name.
    pub fn f64(&self, name: &str) -> Option<&[f64]> {
        match self.get(name)? {
            Values::F64(v) => Some(v),
            _ => None,
        }
    }

    /// An integer column by name.
    pub fn i64(&self, name: &str) -> Option<&[i64]> {
        match self.get(name)? {
            Values::I64(v) => Some(v),
            _ => None,
        }
    }

    /// A text column by name.
    pub fn str(&self, name: &str) -> Option<&[String]> {
        match self.get(name)? {
            Values::Str(v) => Some(v),
            _ => None,
        }
    }

    /// A boolean column by name.
    pub fn bool(&self, name: &str) -> Option<&[bool]> {
        match self.get(name)? {
            Values::Bool(v) => Some(v),
            _ => None,
        }
    }

    /// The column names in order.
    pub fn names(&self) -> Vec<&str> {
        self.columns.iter().map(|c| c.0.as_str()).collect()
    }

    /// Writes the table as Parquet (zstd-compressed).
    pub fn write_parquet(&self, path: &Path) -> Result<()> {
        let err = |e: PolarsError| Error::Results {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let cols: Vec<Column> = self
            .columns
            .iter()
            .map(|(name, v)| match v {
                Values::F64(x) => Column::new(name.as_str().into(), x),
                Values::I64(x) => Column::new(name.as_str().into(), x),
                Values::OptI64(x) => Column::new(name.as_str().into(), x),
                Values::Str(x) => Column::new(name.as_str().into(), x),
                Values::Bool(x) => Column::new(name.as_str().into(), x),
            })
            .collect();
        let mut df = DataFrame::new(self.height(), cols).map_err(err)?;
        let file = File::create(path).map_err(|e| Error::io(path, e))?;
        ParquetWriter::new(file)
            .with_compression(ParquetCompression::Zstd(None))
            .finish(&mut df)
            .map_err(err)?;
        Ok(())
    }

    /// Reads a Parquet file written by [`Table::write_parquet`] (or any file with
    /// float, integer, text and boolean columns).
    pub fn read_parquet(path: &Path) -> Result<Table> {
        let err = |e: PolarsError| Error::Results {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let file = crate::road::file::open_regular(path, "a Parquet file this tool wrote")?;
        let size = file.metadata().map_err(|e| Error::io(path, e))?.len();
        if size > super::manifest::MAX_FILE_BYTES {
            return Err(Error::Results {
                path: path.to_path_buf(),
                message: format!(
                    "larger than {} GiB: not a results file this tool wrote",
                    super::manifest::MAX_FILE_BYTES >> 30
                ),
            });
        }
        let df = ParquetReader::new(file).finish().map_err(err)?;
        let mut t = Table::default();
        for c in df.columns() {
            let name = c.name().to_string();
            let values = match c.dtype() {
                DataType::Float64 | DataType::Float32 => {
                    let s = c.cast(&DataType::Float64).map_err(err)?;
                    Values::F64(
                        s.f64()
                            .map_err(err)?
                            .iter()
                            .map(|v| v.unwrap_or(f64::NAN))
                            .collect(),
                    )
                }
                DataType::Int64 | DataType::Int32 | DataType::UInt32 | DataType::UInt64 => {
                    let s = c.cast(&DataType::Int64).map_err(err)?;
                    let v: Vec<Option<i64>> = s.i64().map_err(err)?.iter().collect();
                    if v.iter().any(Option::is_none) {
                        Values::OptI64(v)
                    } else {
                        Values::I64(v.into_iter().map(|x| x.unwrap_or(0)).collect())
                    }
                }
                DataType::Boolean => Values::Bool(
                    c.bool()
                        .map_err(err)?
                        .iter()
                        .map(|v| v.unwrap_or(false))
                        .collect(),
                ),
                DataType::String => Values::Str(
                    c.str()
                        .map_err(err)?
                        .iter()
                        .map(|v| v.unwrap_or("").to_string())
                        .collect(),
                ),
                other => {
                    return Err(Error::Results {
                        path: path.to_path_buf(),
                        message: format!("column `{name}` has unsupported type {other}"),
                    })
                }
            };
            t.columns.push((name, values));
        }
        Ok(t)
    }
}

/// Appends rows of mixed types by column name, keeping the columns in order of
/// first appearance. A column a row does not set (another grouping's design
/// variables, say) gets NaN, 0, "" or false in that row.
#[derive(Debug, Default)]
pub struct Builder {
    table: Table,
    n: usize,
}

fn pad(v: &mut Values, n: usize) {
    match v {
        Values::F64(c) => c.resize(n, f64::NAN),
        Values::I64(c) => c.resize(n, 0),
        Values::OptI64(c) => c.resize(n, None),
        Values::Str(c) => c.resize(n, String::new()),
        Values::Bool(c) => c.resize(n, false),
    }
}

impl Builder {
    fn col(&mut self, name: &str, make: fn() -> Values) -> &mut Values {
        if !self.table.columns.iter().any(|c| c.0 == name) {
            self.table.columns.push((name.to_string(), make()));
        }
        let n = self.n;
        let v = &mut self
            .table
            .columns
            .iter_mut()
            .find(|c| c.0 == name)
            .expect("just added")
            .1;
        pad(v, n);
        v
    }

    /// Sets a float cell of the current row.
    pub fn f(&mut self, name: &str, v: f64) {
        if let Values::F64(c) = self.col(name, || Values::F64(Vec::new())) {
            c.push(v)
        }
    }

    /// Sets an integer cell of the current row.
    pub fn i(&mut self, name: &str, v: i64) {
        if let Values::I64(c) = self.col(name, || Values::I64(Vec::new())) {
            c.push(v)
        }
    }

    /// Sets an integer cell of the current row that may hold none (null in the file).
    pub fn oi(&mut self, name: &str, v: Option<i64>) {
        if let Values::OptI64(c) = self.col(name, || Values::OptI64(Vec::new())) {
            c.push(v)
        }
    }

    /// Sets a text cell of the current row.
    pub fn s(&mut self, name: &str, v: &str) {
        if let Values::Str(c) = self.col(name, || Values::Str(Vec::new())) {
            c.push(v.to_string())
        }
    }

    /// Sets a boolean cell of the current row.
    pub fn b(&mut self, name: &str, v: bool) {
        if let Values::Bool(c) = self.col(name, || Values::Bool(Vec::new())) {
            c.push(v)
        }
    }

    /// Ends the current row.
    pub fn end(&mut self) {
        self.n += 1;
    }

    /// The table, every column padded to the full height.
    pub fn finish(mut self) -> Table {
        for (_, v) in &mut self.table.columns {
            pad(v, self.n);
        }
        self.table
    }
}

/// A results file's columns, read with the file's path at hand so that a
/// missing or mistyped column is an error naming both.
#[derive(Debug)]
pub struct Columns {
    /// The file the table was read from.
    pub path: PathBuf,
    /// The table.
    pub table: Table,
}

impl Columns {
    /// Reads a Parquet file.
    pub fn read(path: &Path) -> Result<Columns> {
        Ok(Columns {
            table: Table::read_parquet(path)?,
            path: path.to_path_buf(),
        })
    }

    /// Number of rows.
    pub fn height(&self) -> usize {
        self.table.height()
    }

    /// An error about this file.
    pub fn error(&self, message: impl Into<String>) -> Error {
        Error::Results {
            path: self.path.clone(),
            message: message.into(),
        }
    }

    fn typed<'a, T>(
        &'a self,
        name: &str,
        want: &str,
        pick: impl Fn(&'a Values) -> Option<&'a [T]>,
    ) -> Result<&'a [T]> {
        match self.table.get(name) {
            // A file written with no rows has no columns either: every column is empty.
            None if self.table.names().is_empty() => Ok(&[]),
            None => Err(self.error(format!(
                "column `{name}` is missing (expected {want}); the file was not written by this version: rerun with --force"
            ))),
            Some(v) => pick(v).ok_or_else(|| {
                self.error(format!(
                    "column `{name}` has type {}, expected {want}",
                    v.type_name()
                ))
            }),
        }
    }

    /// A required float column.
    pub fn f64(&self, name: &str) -> Result<&[f64]> {
        self.typed(name, "f64", |v| match v {
            Values::F64(x) => Some(x.as_slice()),
            _ => None,
        })
    }

    /// A float column that older files and runs without it leave out: a
    /// missing one is `None`, a mistyped one an error naming it.
    pub fn f64_opt(&self, name: &str) -> Result<Option<&[f64]>> {
        match self.table.get(name) {
            None => Ok(None),
            Some(_) => self.f64(name).map(Some),
        }
    }

    /// True when the file has column `name` (of any type).
    pub fn has(&self, name: &str) -> bool {
        self.table.get(name).is_some()
    }

    /// A required integer column.
    pub fn i64(&self, name: &str) -> Result<&[i64]> {
        self.typed(name, "int64", |v| match v {
            Values::I64(x) => Some(x.as_slice()),
            _ => None,
        })
    }

    /// A required integer column whose cells may be null (a column without
    /// nulls reads as one whose every cell holds a value).
    pub fn opt_i64(&self, name: &str) -> Result<Vec<Option<i64>>> {
        match self.table.get(name) {
            Some(Values::I64(x)) => Ok(x.iter().copied().map(Some).collect()),
            _ => self
                .typed(name, "int64", |v| match v {
                    Values::OptI64(x) => Some(x.as_slice()),
                    _ => None,
                })
                .map(<[Option<i64>]>::to_vec),
        }
    }

    /// A required text column.
    pub fn str(&self, name: &str) -> Result<&[String]> {
        self.typed(name, "string", |v| match v {
            Values::Str(x) => Some(x.as_slice()),
            _ => None,
        })
    }

    /// A required boolean column.
    pub fn bool(&self, name: &str) -> Result<&[bool]> {
        self.typed(name, "bool", |v| match v {
            Values::Bool(x) => Some(x.as_slice()),
            _ => None,
        })
    }

    /// The float columns whose names satisfy `keep`, in file order.
    pub fn f64_where(&self, keep: impl Fn(&str) -> bool) -> Result<Vec<(String, &[f64])>> {
        self.table
            .names()
            .into_iter()
            .filter(|n| keep(n))
            .map(|n| Ok((n.to_string(), self.f64(n)?)))
            .collect()
    }

    /// A required non-negative integer column.
    pub fn count(&self, name: &str) -> Result<Vec<u64>> {
        self.i64(name)?
            .iter()
            .map(|&v| {
                u64::try_from(v).map_err(|_| {
                    self.error(format!(
                        "column `{name}`: expected a non-negative integer, got {v}"
                    ))
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_or_mistyped_column_names_the_file_and_the_column() {
        let dir = tempfile::tempdir().unwrap();
        let mut b = Builder::default();
        b.s("variant", "v");
        b.i("seed", 1);
        b.end();
        let p = dir.path().join("x.parquet");
        b.finish().write_parquet(&p).unwrap();
        let c = Columns::read(&p).unwrap();
        let e = c.f64("J1").unwrap_err().to_string();
        assert!(
            e.contains("x.parquet") && e.contains("`J1` is missing"),
            "{e}"
        );
        let e = c.f64("seed").unwrap_err().to_string();
        assert!(e.contains("`seed` has type int64, expected f64"), "{e}");
        assert_eq!(c.count("seed").unwrap(), vec![1]);
    }

    #[test]
    fn the_builder_pads_columns_a_row_does_not_set() {
        let mut b = Builder::default();
        b.f("a", 1.0);
        b.end();
        b.s("s", "x");
        b.end();
        let t = b.finish();
        assert_eq!(t.names(), vec!["a", "s"]);
        assert!(t.f64("a").unwrap()[1].is_nan());
        assert_eq!(t.str("s").unwrap(), &["".to_string(), "x".to_string()]);
    }

    #[test]
    fn parquet_round_trip_keeps_types_and_values() {
        let dir = tempfile::tempdir().unwrap();
        let mut t = Table::default();
        t.push("a", Values::F64(vec![1.5, f64::NAN, -0.0]));
        t.push("b", Values::I64(vec![1, 2, 3]));
        t.push("c", Values::Str(vec!["x".into(), "y".into(), "z".into()]));
        t.push("d", Values::Bool(vec![true, false, true]));
        let p = dir.path().join("t.parquet");
        t.write_parquet(&p).unwrap();
        let r = Table::read_parquet(&p).unwrap();
        assert_eq!(r.names(), vec!["a", "b", "c", "d"]);
        assert_eq!(r.f64("a").unwrap()[0], 1.5);
        assert!(r.f64("a").unwrap()[1].is_nan());
        assert_eq!(r.i64("b").unwrap(), &[1, 2, 3]);
        assert_eq!(r.str("c").unwrap()[2], "z");
        assert_eq!(r.bool("d").unwrap(), &[true, false, true]);
    }

    #[test]
    fn null_integers_survive_the_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let mut b = Builder::default();
        b.oi("seed", Some(3));
        b.end();
        b.oi("seed", None);
        b.end();
        let p = dir.path().join("n.parquet");
        b.finish().write_parquet(&p).unwrap();
        let c = Columns::read(&p).unwrap();
        assert_eq!(c.opt_i64("seed").unwrap(), vec![Some(3), None]);
        // Without nulls the column is a plain integer column, read either way.
        let mut b = Builder::default();
        b.oi("seed", Some(4));
        b.end();
        b.finish().write_parquet(&p).unwrap();
        let c = Columns::read(&p).unwrap();
        assert_eq!(c.opt_i64("seed").unwrap(), vec![Some(4)]);
        assert_eq!(c.i64("seed").unwrap(), &[4]);
    }
}
