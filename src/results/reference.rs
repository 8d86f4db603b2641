//! `reference.parquet`: the reference front of each road set of a variant with
//! `reference:`, one row per point, with where the point came from and what
//! the search that made the front cost.

use crate::error::Result;
use crate::optim::reference::Stop;
use crate::problems::Grouping;

use super::codec::{Cell, Part};
use super::columns::{is_score, is_variable, Column, Kind};
use super::key::{col, parse_algorithm_in};
use super::table::{Builder, Columns};
use super::values::{Scores, ScoresPart, Variables};

/// Column names of this file besides the variables and scores.
pub mod cols {
    /// `grid` (the grid and its refinement) or the algorithm whose run found the point.
    pub const SOURCE: &str = "source";
    /// Grid values per design variable.
    pub const GRID: &str = "grid";
    /// Designs the grid and its refinement evaluated for this front.
    pub const EVALUATIONS: &str = "evaluations";
    /// Of them, on the grid.
    pub const GRID_EVALUATIONS: &str = "grid_evaluations";
    /// Refinement rounds.
    pub const ROUNDS: &str = "rounds";
    /// Hypervolume of the grid's front before refinement, normalised space.
    pub const GRID_HYPERVOLUME: &str = "grid_hypervolume";
    /// Hypervolume of the refined grid front, before the runs' fronts are joined.
    pub const REFINED_HYPERVOLUME: &str = "refined_hypervolume";
    /// Hypervolume of the whole reference front, normalised space (the
    /// denominator of `hv_fraction`).
    pub const HYPERVOLUME: &str = "hypervolume";
    /// The relative hypervolume growth of the refinement's last round.
    pub const LAST_GROWTH: &str = "last_growth";
    /// Why the refinement stopped: `converged`, `front_cap`, `evaluation_cap` or `round_cap`.
    pub const STOPPED: &str = "stopped";
    /// The `source` of a grid point.
    pub const GRID_SOURCE: &str = crate::identity::GRID_SOURCE;
}

pub use crate::identity::ReferenceSource;

/// What the search for one reference front cost and found (the same on
/// every row of that front).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSearch {
    /// Grid values per design variable.
    pub grid: usize,
    /// Designs evaluated, grid and refinement.
    pub evaluations: u64,
    /// Of them, on the grid.
    pub grid_evaluations: u64,
    /// Refinement rounds.
    pub rounds: usize,
    /// Hypervolume of the grid's front, normalised space.
    pub grid_hypervolume: f64,
    /// Hypervolume of the refined grid front.
    pub refined_hypervolume: f64,
    /// Hypervolume of the joined reference front.
    pub hypervolume: f64,
    /// The relative hypervolume growth of the refinement's last round.
    pub last_growth: f64,
    /// Why the refinement stopped.
    pub stopped: Stop,
}

/// One point of a reference front.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceRow {
    /// The variant.
    pub variant: String,
    /// Its grouping (`None` for a benchmark).
    pub grouping: Option<Grouping>,
    /// The road set (`none` for a benchmark).
    pub road: String,
    /// Where the point came from.
    pub source: ReferenceSource,
    /// The design variables, named by the grouping.
    pub variables: Vec<f64>,
    /// Every car metric, or the benchmark's objectives.
    pub scores: Scores,
    /// Within every limit (true for every point: the front is of feasible designs).
    pub feasible: bool,
    /// What the search cost.
    pub search: ReferenceSearch,
}

crate::record! {
    ReferenceRow => "reference.parquet";
    [variant] = cell(col::VARIANT, "", WHOSE),
    [grouping] = cell(col::GROUPING, "", WHOSE),
    [road] = cell(col::ROAD, "", WHOSE),
    [source] = cell(cols::SOURCE, "", "`grid` (the grid and its refinement) or the algorithm whose run found the point"),
    [variables] = part(Variables, grouping.as_ref().copied(), &[Column::family("design variables by name (`x1`, … for benchmarks)", is_variable, Kind::F64, "N/m, Ns/m", "")]),
    [scores] = part(ScoresPart, grouping.is_some(), &[Column::family("every metric (`J1`, …, `wk_accel`; `f1`, … for benchmarks)", is_score, Kind::F64, "", "the point simulated again with every output")]),
    [feasible] = cell(col::FEASIBLE, "", "true on every row: the front is of feasible designs"),
    [search] = part(Search, (), &[
        Column::named(&[cols::GRID, cols::EVALUATIONS, cols::GRID_EVALUATIONS, cols::ROUNDS], Kind::I64, "", "the search: grid values per variable, designs evaluated in all and on the grid, refinement rounds (the same on every row of a front)"),
        Column::named(&[cols::GRID_HYPERVOLUME, cols::REFINED_HYPERVOLUME, cols::HYPERVOLUME], Kind::F64, "", "of the grid's front, the refined front, and the whole reference front (`hv_fraction`'s denominator), normalised objectives"),
        Column::named(&[cols::LAST_GROWTH], Kind::F64, "", "the relative hypervolume growth of the refinement's last round"),
        Column::named(&[cols::STOPPED], Kind::Str, "", "why the refinement stopped: `converged` (the first round at a halved step grew it by less than 10⁻⁴), `front_cap` (more than 10 000 points), `evaluation_cap` (as many designs as the grid, at least 20 000) or `round_cap`"),
    ]),
}

/// What the key columns of a reference point say.
const WHOSE: &str = "whose front (`none` for a benchmark's grouping and road)";

/// A reference point's source cell: `grid` or an algorithm's name.
impl Cell for ReferenceSource {
    const KIND: Kind = Kind::Str;
    fn put(&self, b: &mut Builder, name: &str) {
        b.s(name, self.name());
    }
    fn column(c: &Columns, name: &str) -> Result<Vec<Self>> {
        c.str(name)?
            .iter()
            .map(|s| {
                if s == cols::GRID_SOURCE {
                    Ok(ReferenceSource::Grid)
                } else {
                    parse_algorithm_in(c, name, s).map(ReferenceSource::Algorithm)
                }
            })
            .collect()
    }
}

/// What the search for a reference front cost and found, on each of its rows.
pub struct Search;

impl Part for Search {
    type Value = ReferenceSearch;
    type Ctx = ();
    type Reader<'c> = ([Vec<u64>; 4], [&'c [f64]; 4], &'c [String]);
    fn put(s: &ReferenceSearch, b: &mut Builder, _: ()) {
        b.i(cols::GRID, s.grid as i64);
        b.i(cols::EVALUATIONS, s.evaluations as i64);
        b.i(cols::GRID_EVALUATIONS, s.grid_evaluations as i64);
        b.i(cols::ROUNDS, s.rounds as i64);
        b.f(cols::GRID_HYPERVOLUME, s.grid_hypervolume);
        b.f(cols::REFINED_HYPERVOLUME, s.refined_hypervolume);
        b.f(cols::HYPERVOLUME, s.hypervolume);
        b.f(cols::LAST_GROWTH, s.last_growth);
        b.s(cols::STOPPED, s.stopped.name());
    }
    fn reader(c: &Columns) -> Result<Self::Reader<'_>> {
        Ok((
            [
                c.count(cols::GRID)?,
                c.count(cols::EVALUATIONS)?,
                c.count(cols::GRID_EVALUATIONS)?,
                c.count(cols::ROUNDS)?,
            ],
            [
                c.f64(cols::GRID_HYPERVOLUME)?,
                c.f64(cols::REFINED_HYPERVOLUME)?,
                c.f64(cols::HYPERVOLUME)?,
                c.f64(cols::LAST_GROWTH)?,
            ],
            c.str(cols::STOPPED)?,
        ))
    }
    fn get<'c>(
        r: &mut Self::Reader<'c>,
        c: &'c Columns,
        i: usize,
        _: (),
    ) -> Result<ReferenceSearch> {
        let (counts, values, stopped) = r;
        let stop = Stop::from_name(&stopped[i]).ok_or_else(|| {
            c.error(format!(
                "column `{}`: unknown value `{}`; expected converged, front_cap, evaluation_cap or round_cap",
                cols::STOPPED,
                stopped[i]
            ))
        })?;
        Ok(ReferenceSearch {
            grid: counts[0][i] as usize,
            evaluations: counts[1][i],
            grid_evaluations: counts[2][i],
            rounds: counts[3][i] as usize,
            grid_hypervolume: values[0][i],
            refined_hypervolume: values[1][i],
            hypervolume: values[2][i],
            last_growth: values[3][i],
            stopped: stop,
        })
    }
}
