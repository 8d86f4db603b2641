//! `generations.parquet`: one row per generation of each run.

use std::collections::BTreeMap;

use crate::error::Result;

use super::codec::Part;
use super::columns::{is_score, Column, Kind};
use super::key::{col, Key, RunKey, RUN_KEY};
use super::table::{Builder, Columns};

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

crate::record! {
    GenerationRow => "generations.parquet";
    [key] = part(Key, (), &RUN_KEY),
    [generation] = cell(col::GENERATION, "", "0 is the initial population"),
    [evaluations] = cell(cols::EVALUATIONS, "", "evaluations so far"),
    [hypervolume] = cell(cols::HYPERVOLUME, "", "of the feasible non-dominated set, baseline-normalised objectives, reference `hypervolume_reference` (1.5 each by default)"),
    [feasible_fraction] = cell(cols::FEASIBLE_FRACTION, "", "of the whole population the algorithm carries"),
    [hv_fraction] = cell(cols::HV_FRACTION, "", "`hypervolume` over the hypervolume of the run's reference front (same reference point); NaN where the variant has no `reference:`"),
    [igd_plus] = cell(cols::IGD_PLUS, "", "IGD+ (Ishibuchi et al. 2015) of the population's feasible non-dominated set to the reference front, baseline-normalised objectives (raw for benchmarks): the mean over reference points z of the distance to the nearest front point a counting only max(a − z, 0); NaN without a reference, infinite where no member is feasible"),
    [best] = part(Best, (), &[Column::family("`best_J1`, … (`best_f1`, …)", is_best, Kind::F64, "", "the smallest value of each objective among the feasible members of the whole population (for the weighted sum, all its sub-populations); NaN when none is feasible, and in the rows of a variant without that objective")]),
}

/// The best value of each objective, `best_<objective>`, in the order written.
pub struct Best;

impl Part for Best {
    type Value = Vec<(String, f64)>;
    type Ctx = ();
    type Reader<'c> = Vec<(String, &'c [f64])>;
    fn put(v: &Vec<(String, f64)>, b: &mut Builder, _: ()) {
        for (name, x) in v {
            b.f(&format!("{}{name}", cols::BEST_PREFIX), *x);
        }
    }
    fn reader(c: &Columns) -> Result<Self::Reader<'_>> {
        c.f64_where(|n| n.starts_with(cols::BEST_PREFIX))
    }
    fn get<'c>(r: &mut Self::Reader<'c>, _: &'c Columns, i: usize, _: ()) -> Result<Self::Value> {
        Ok(r.iter()
            .map(|(n, v)| (n[cols::BEST_PREFIX.len()..].to_string(), v[i]))
            .collect())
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
