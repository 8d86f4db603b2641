//! What identifies a run in every results file: its variant, grouping,
//! algorithm, road set and seed, typed, with their column names in one place.

use crate::algorithms::AlgorithmKind;
use crate::error::Result;
use crate::problems::Grouping;

use super::columns::{Column, Kind};
use super::table::{Builder, Columns};

/// Column names shared by several results files.
pub mod col {
    /// The variant's name.
    pub const VARIANT: &str = "variant";
    /// The grouping's name, `none` for benchmarks.
    pub const GROUPING: &str = "grouping";
    /// The algorithm's name.
    pub const ALGORITHM: &str = "algorithm";
    /// The road set's name, `none` for benchmarks.
    pub const ROAD: &str = "road";
    /// The run's seed.
    pub const SEED: &str = "seed";
    /// A named design (`baseline`, a key of `designs:`, …).
    pub const DESIGN: &str = "design";
    /// Within every limit.
    pub const FEASIBLE: &str = "feasible";
    /// Total constraint violation.
    pub const VIOLATION: &str = "violation";
    /// Generation number.
    pub const GENERATION: &str = "generation";
}

/// The run key's columns, first in every per-run file.
pub const RUN_KEY: [Column; 5] = [
    Column::named(
        &[col::VARIANT],
        Kind::Str,
        "",
        "the variant's name (`main` when the spec has none)",
    ),
    Column::named(
        &[col::GROUPING],
        Kind::Str,
        "",
        "`uniform`, `front_rear`, `left_right`, `per_wheel`, with `+anti_roll_bar` and `+rebound_ratio` where those are variables; `none` for benchmarks",
    ),
    Column::named(
        &[col::ALGORITHM],
        Kind::Str,
        "",
        "`nsga2`, `weighted_sum_ga`, `nsga3` or `random_search`",
    ),
    Column::named(
        &[col::ROAD],
        Kind::Str,
        "",
        "the road set's name; `none` for benchmarks",
    ),
    Column::named(&[col::SEED], Kind::I64, "", "the run's seed"),
];

/// The `road` and `grouping` value of a benchmark run, which has neither.
pub const NONE: &str = crate::identity::NO_ROAD;

/// The runs that differ only by seed: one cell of the comparison, such as
/// "variant front_rear, NSGA-II, road paper_road".
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RunGroup {
    /// The variant's name.
    pub variant: String,
    /// The design grouping; `None` for a benchmark problem.
    pub grouping: Option<Grouping>,
    /// The optimiser.
    pub algorithm: AlgorithmKind,
    /// The road set's name (`none` for benchmarks).
    pub road: String,
}

/// One optimisation run: its group and its seed.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RunKey {
    /// The group it belongs to.
    pub group: RunGroup,
    /// Its seed.
    pub seed: u64,
}

impl RunGroup {
    /// True for a run on the car (as opposed to a benchmark problem).
    pub fn is_car(&self) -> bool {
        self.grouping.is_some()
    }

    /// The names of this group's design variables, `n` of them for a benchmark.
    pub fn variable_names(&self, n: usize) -> Vec<String> {
        variable_names(self.grouping, n)
    }
}

impl RunKey {
    /// Writes the key's five columns of the current row.
    pub fn write(&self, b: &mut Builder) {
        let g = &self.group;
        b.s(col::VARIANT, &g.variant);
        b.s(
            col::GROUPING,
            &g.grouping.map(|g| g.name()).unwrap_or_else(|| NONE.into()),
        );
        b.s(col::ALGORITHM, g.algorithm.name());
        b.s(col::ROAD, &g.road);
        b.i(col::SEED, self.seed as i64);
    }
}

/// The key columns of a file, fetched once, read row by row.
pub struct KeyColumns<'a> {
    cols: &'a Columns,
    variant: &'a [String],
    grouping: &'a [String],
    algorithm: &'a [String],
    road: &'a [String],
    seed: Vec<u64>,
}

impl<'a> KeyColumns<'a> {
    /// Fetches the five key columns; an error names the file and the missing column.
    pub fn new(cols: &'a Columns) -> Result<Self> {
        Ok(KeyColumns {
            cols,
            variant: cols.str(col::VARIANT)?,
            grouping: cols.str(col::GROUPING)?,
            algorithm: cols.str(col::ALGORITHM)?,
            road: cols.str(col::ROAD)?,
            seed: cols.count(col::SEED)?,
        })
    }

    /// The key of row `i`; an unknown algorithm or grouping is an error naming it.
    pub fn get(&self, i: usize) -> Result<RunKey> {
        Ok(RunKey {
            group: RunGroup {
                variant: self.variant[i].clone(),
                grouping: parse_grouping(self.cols, &self.grouping[i])?,
                algorithm: parse_algorithm(self.cols, &self.algorithm[i])?,
                road: self.road[i].clone(),
            },
            seed: self.seed[i],
        })
    }
}

/// The grouping a `grouping` cell names (`none`: a benchmark).
pub fn parse_grouping(cols: &Columns, s: &str) -> Result<Option<Grouping>> {
    if s == NONE {
        return Ok(None);
    }
    Grouping::from_name(s).map(Some).ok_or_else(|| {
        cols.error(format!(
            "column `{}`: unknown grouping `{s}`; expected uniform, front_rear, left_right or per_wheel (each with or without +anti_roll_bar, then +rebound_ratio) or none",
            col::GROUPING
        ))
    })
}

/// The algorithm an `algorithm` cell names.
pub fn parse_algorithm(cols: &Columns, s: &str) -> Result<AlgorithmKind> {
    parse_algorithm_in(cols, col::ALGORITHM, s)
}

/// The algorithm a cell of column `name` names.
pub fn parse_algorithm_in(cols: &Columns, name: &str, s: &str) -> Result<AlgorithmKind> {
    AlgorithmKind::from_name(s).ok_or_else(|| {
        cols.error(format!(
            "column `{name}`: unknown algorithm `{s}`; expected one of {}",
            AlgorithmKind::names().join(", ")
        ))
    })
}

/// The names of a grouping's design variables, `x1` … `xn` for a benchmark's
/// (no grouping).
pub fn variable_names(grouping: Option<Grouping>, n: usize) -> Vec<String> {
    match grouping {
        Some(g) => g.variables(),
        None => (1..=n).map(|i| format!("x{i}")).collect(),
    }
}

/// The run key as a part of a row: its five columns first in every per-run
/// file.
pub struct Key;

impl super::codec::Part for Key {
    type Value = RunKey;
    type Ctx = ();
    type Reader<'c> = KeyColumns<'c>;
    fn put(v: &RunKey, b: &mut Builder, _: ()) {
        v.write(b);
    }
    fn reader(c: &Columns) -> Result<KeyColumns<'_>> {
        KeyColumns::new(c)
    }
    fn get<'c>(r: &mut KeyColumns<'c>, _: &'c Columns, i: usize, _: ()) -> Result<RunKey> {
        r.get(i)
    }
}

/// A grouping's cell (`none`: a benchmark's, which has none).
impl super::codec::Cell for Option<Grouping> {
    const KIND: Kind = Kind::Str;
    fn put(&self, b: &mut Builder, name: &str) {
        b.s(name, &self.map(|g| g.name()).unwrap_or_else(|| NONE.into()));
    }
    fn column(c: &Columns, name: &str) -> Result<Vec<Self>> {
        c.str(name)?.iter().map(|s| parse_grouping(c, s)).collect()
    }
}
