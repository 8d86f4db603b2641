//! Results on disk: Parquet tables written and read through polars, the run
//! manifest, and atomic replacement of a results folder, so that a failed or
//! interrupted run never leaves half-written files in place of good ones.

use std::fs::File;
use std::path::{Path, PathBuf};

use polars::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The values of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Floating-point numbers.
    F64(Vec<f64>),
    /// Integers.
    I64(Vec<i64>),
    /// Text.
    Str(Vec<String>),
    /// Booleans.
    Bool(Vec<bool>),
}

impl Values {
    fn len(&self) -> usize {
        match self {
            Values::F64(v) => v.len(),
            Values::I64(v) => v.len(),
            Values::Str(v) => v.len(),
            Values::Bool(v) => v.len(),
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

    fn get(&self, name: &str) -> Option<&Values> {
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
        let file = File::open(path).map_err(|e| Error::io(path, e))?;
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
                    Values::I64(
                        s.i64()
                            .map_err(err)?
                            .iter()
                            .map(|v| v.unwrap_or(0))
                            .collect(),
                    )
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

/// What `results/<name>/manifest.json` records about a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The experiment's name.
    pub name: String,
    /// The spec file it came from.
    pub spec_file: String,
    /// SHA-256 of the resolved spec and the road files it reads.
    pub spec_hash: String,
    /// The resolved variants, as the runner ran them.
    pub resolved: serde_json::Value,
    /// The crate's version.
    pub crate_version: String,
    /// The git commit the binary was built from, when known.
    pub git_commit: Option<String>,
    /// Whether the work tree had uncommitted changes at build time.
    pub git_dirty: Option<bool>,
    /// SHA-256 of the executable that wrote the results: the code's exact identity.
    pub binary_sha256: String,
    /// Threads the run used.
    pub threads: usize,
    /// Cores the machine has.
    pub cores: usize,
    /// The instruction set of the simulation kernel.
    pub kernel_isa: String,
    /// Start time, RFC 3339.
    pub started: String,
    /// End time, RFC 3339.
    pub finished: String,
    /// Wall time of the whole run in s.
    pub wall_time_s: f64,
    /// Number of optimisation runs.
    pub runs: usize,
    /// Total evaluations.
    pub evaluations: u64,
    /// The result files written.
    pub files: Vec<String>,
}

impl Manifest {
    /// Reads a manifest.
    pub fn read(path: &Path) -> Result<Manifest> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        serde_json::from_str(&text)
            .map_err(|e| Error::input(path, None, format!("not a manifest this tool wrote: {e}")))
    }
}

/// A folder being filled next to its final place; [`Staging::commit`] swaps it in
/// whole, and dropping it uncommitted removes it, leaving earlier results alone.
#[derive(Debug)]
pub struct Staging {
    /// The folder being written.
    pub dir: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl Staging {
    /// Creates an empty staging folder beside `target`.
    pub fn new(target: &Path) -> Result<Staging> {
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
        let name = target
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("results");
        let dir = parent.join(format!(".{name}.staging-{}", std::process::id()));
        if dir.exists() {
            std::fs::remove_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        }
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        Ok(Staging {
            dir,
            target: target.to_path_buf(),
            committed: false,
        })
    }

    /// Replaces the target folder with the staged one: two renames, so a reader
    /// sees either the old folder or the new one.
    pub fn commit(mut self) -> Result<()> {
        let old = self.dir.with_file_name(format!(
            ".{}.old-{}",
            self.target
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or("results"),
            std::process::id()
        ));
        if self.target.exists() {
            std::fs::rename(&self.target, &old).map_err(|e| Error::io(&self.target, e))?;
        }
        std::fs::rename(&self.dir, &self.target).map_err(|e| Error::io(&self.target, e))?;
        self.committed = true;
        if old.exists() {
            std::fs::remove_dir_all(&old).map_err(|e| Error::io(&old, e))?;
        }
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn an_uncommitted_staging_leaves_the_old_folder() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("res");
        std::fs::create_dir_all(&target).unwrap();
        std::fs::write(target.join("keep.txt"), "old").unwrap();
        {
            let s = Staging::new(&target).unwrap();
            std::fs::write(s.dir.join("keep.txt"), "new").unwrap();
        }
        assert_eq!(
            std::fs::read_to_string(target.join("keep.txt")).unwrap(),
            "old"
        );
        let s = Staging::new(&target).unwrap();
        std::fs::write(s.dir.join("keep.txt"), "new").unwrap();
        s.commit().unwrap();
        assert_eq!(
            std::fs::read_to_string(target.join("keep.txt")).unwrap(),
            "new"
        );
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no staging or old folder left"
        );
    }
}
