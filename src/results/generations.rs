//! `generations.parquet`: one row per generation of each run.

use std::collections::BTreeMap;

use crate::error::Result;

use super::columns::{is_score, Column, Kind};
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
    /// The hypervolume over the reference front's (NaN without a reference).
    pub const HV_FRACTION: &str = "hv_fraction";
    /// IGD+ to the reference front, normalised space (NaN without a
    /// reference, infinite where no member is feasible).
    pub const IGD_PLUS: &str = "igd_plus";
    /// Prefix of the best-value columns (`best_J1`, `best_f1`, …).
    pub const BEST_PREFIX: &str = "best_";
}

/// A best-value column (`best_J1`, `best_f1`, …).
fn is_best(name: &str) -> bool {
    name.strip_prefix(cols::BEST_PREFIX).is_some_and(is_score)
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
    /// `hypervolume` over the reference front's, same reference point (NaN
    /// where the variant has no reference).
    pub hv_fraction: f64,
    /// IGD+ of the feasible non-dominated set to the reference front (NaN
    /// without a reference; infinite where no member is feasible).
    pub igd_plus: f64,
    /// Best feasible value of each objective in the population, by objective name
    /// (NaN where none is feasible). Read back, every `best_*` column of the file.
    pub best: Vec<(String, f64)>,
}

impl Record for GenerationRow {
    const FILE: &'static str = "generations.parquet";
    const KEYED: bool = true;
    const COLUMNS: &'static [Column] = &[
        Column::named(&[col::GENERATION], Kind::I64, "", "0 is the initial population"),
        Column::named(&[cols::EVALUATIONS], Kind::I64, "", "evaluations so far"),
        Column::named(&[cols::HYPERVOLUME], Kind::F64, "", "of the feasible non-dominated set, baseline-normalised objectives, reference `hypervolume_reference` (1.5 each by default)"),
        Column::named(&[cols::FEASIBLE_FRACTION], Kind::F64, "", "of the whole population the algorithm carries"),
        Column::named(&[cols::HV_FRACTION], Kind::F64, "", "`hypervolume` over the hypervolume of the run's reference front (same reference point); NaN where the variant has no `reference:`"),
        Column::named(&[cols::IGD_PLUS], Kind::F64, "", "IGD+ (Ishibuchi et al. 2015) of the population's feasible non-dominated set to the reference front, baseline-normalised objectives (raw for benchmarks): the mean over reference points z of the distance to the nearest front point a counting only max(a − z, 0); NaN without a reference, infinite where no member is feasible"),
        Column::family("`best_J1`, … (`best_f1`, …)", is_best, Kind::F64, "", "the smallest value of each objective among the feasible members of the whole population (for the weighted sum, all its sub-populations); NaN when none is feasible, and in the rows of a variant without that objective"),
    ];

    fn write(&self, b: &mut Builder) {
        self.key.write(b);
        b.i(col::GENERATION, self.generation as i64);
        b.i(cols::EVALUATIONS, self.evaluations as i64);
        b.f(cols::HYPERVOLUME, self.hypervolume);
        b.f(cols::FEASIBLE_FRACTION, self.feasible_fraction);
        b.f(cols::HV_FRACTION, self.hv_fraction);
        b.f(cols::IGD_PLUS, self.igd_plus);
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
        let (hvf, igd) = (c.f64(cols::HV_FRACTION)?, c.f64(cols::IGD_PLUS)?);
        let best = c.f64_where(|n| n.starts_with(cols::BEST_PREFIX))?;
        (0..c.height())
            .map(|i| {
                Ok(GenerationRow {
                    key: keys.get(i)?,
                    generation: generation[i] as usize,
                    evaluations: evaluations[i],
                    hypervolume: hv[i],
                    feasible_fraction: ff[i],
                    hv_fraction: hvf[i],
                    igd_plus: igd[i],
                    best: best
                        .iter()
                        .map(|(n, v)| (n[cols::BEST_PREFIX.len()..].to_string(), v[i]))
                        .collect(),
                })
            })
            .collect()
    }
}

/// The row of each seed's last generation of a group, by seed: where a run's
/// final hypervolume and evaluation count are read.
pub fn final_generations<'a>(
    rows: impl Iterator<Item = &'a GenerationRow>,
) -> BTreeMap<u64, &'a GenerationRow> {
    let mut finals: BTreeMap<u64, &GenerationRow> = BTreeMap::new();
    for r in rows {
        let e = finals.entry(r.key.seed).or_insert(r);
        if r.generation >= e.generation {
            *e = r;
        }
    }
    finals
}
