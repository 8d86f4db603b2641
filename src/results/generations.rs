//! `generations.parquet`: one row per generation of each run.

use crate::error::Result;

use super::key::{col, KeyColumns, RunKey};
use super::table::{Builder, Columns};
use super::Record;

/// Column names of this file besides the key.
pub mod cols {
    /// Evaluations so far.
    pub const EVALUATIONS: &str = "evaluations";
    /// Hypervolume of the population's feasible non-dominated set.
    pub const HYPERVOLUME: &str = "hypervolume";
    /// Fraction of the population that is feasible.
    pub const FEASIBLE_FRACTION: &str = "feasible_fraction";
    /// Prefix of the best-value columns (`best_J1`, `best_f1`, …).
    pub const BEST_PREFIX: &str = "best_";
}

/// What a run recorded after one generation.
#[derive(Debug, Clone, PartialEq)]
pub struct GenerationRow {
    /// The run.
    pub key: RunKey,
    /// Generation number; 0 is the initial population.
    pub generation: usize,
    /// Evaluations so far.
    pub evaluations: u64,
    /// Hypervolume of the feasible non-dominated set, normalised space.
    pub hypervolume: f64,
    /// Fraction of the population that is feasible.
    pub feasible_fraction: f64,
    /// Best feasible value of each objective in the population, by objective name
    /// (NaN where none is feasible). Read back, every `best_*` column of the file.
    pub best: Vec<(String, f64)>,
}

impl Record for GenerationRow {
    const FILE: &'static str = "generations.parquet";

    fn write(&self, b: &mut Builder) {
        self.key.write(b);
        b.i(col::GENERATION, self.generation as i64);
        b.i(cols::EVALUATIONS, self.evaluations as i64);
        b.f(cols::HYPERVOLUME, self.hypervolume);
        b.f(cols::FEASIBLE_FRACTION, self.feasible_fraction);
        for (name, v) in &self.best {
            b.f(&format!("{}{name}", cols::BEST_PREFIX), *v);
        }
        b.end();
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let keys = KeyColumns::new(c)?;
        let generation = c.count(col::GENERATION)?;
        let evaluations = c.count(cols::EVALUATIONS)?;
        let hv = c.f64(cols::HYPERVOLUME)?;
        let ff = c.f64(cols::FEASIBLE_FRACTION)?;
        let best = c.f64_where(|n| n.starts_with(cols::BEST_PREFIX))?;
        (0..c.height())
            .map(|i| {
                Ok(GenerationRow {
                    key: keys.get(i)?,
                    generation: generation[i] as usize,
                    evaluations: evaluations[i],
                    hypervolume: hv[i],
                    feasible_fraction: ff[i],
                    best: best
                        .iter()
                        .map(|(n, v)| (n[cols::BEST_PREFIX.len()..].to_string(), v[i]))
                        .collect(),
                })
            })
            .collect()
    }
}
