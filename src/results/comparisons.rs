//! `comparisons.parquet`: every pair of algorithms that ran with the same seeds,
//! per variant, road set and metric, compared by a two-sided Mann–Whitney U
//! test with Holm's adjustment over the pairs of one variant × road set ×
//! metric, and the Vargha–Delaney effect size A12. The rows only; the tests
//! are computed by [`crate::analysis::comparisons`].

use crate::algorithms::AlgorithmKind;
use crate::error::Result;

use super::columns::{Column, Kind};
use super::key::{col, parse_algorithm};
use super::table::{Builder, Columns};
use super::Record;

/// Column names of this file.
pub mod cols {
    /// What is compared: `hypervolume`, `hv_fraction`, `igd_plus`,
    /// `<metric>_improvement`, or `<metric>_improvement_out_of_sample`.
    pub const METRIC: &str = "metric";
    /// The first algorithm.
    pub const ALGORITHM_A: &str = "algorithm_a";
    /// The second algorithm.
    pub const ALGORITHM_B: &str = "algorithm_b";
    /// Values of the first (seeds with a value).
    pub const N_A: &str = "n_a";
    /// Values of the second.
    pub const N_B: &str = "n_b";
    /// Median of the first.
    pub const MEDIAN_A: &str = "median_a";
    /// Median of the second.
    pub const MEDIAN_B: &str = "median_b";
    /// U of the first sample.
    pub const U: &str = "u";
    /// Two-sided p-value.
    pub const P_VALUE: &str = "p_value";
    /// Whether the p-value is exact (no ties, both samples below 50).
    pub const EXACT: &str = "exact";
    /// Holm-adjusted p-value.
    pub const P_HOLM: &str = "p_holm";
    /// Vargha–Delaney A12 of a against b.
    pub const A12: &str = "a12";
}

/// The name of the final-hypervolume metric.
pub const HYPERVOLUME: &str = "hypervolume";
/// The final hypervolume over the reference front's.
pub const HV_FRACTION: &str = "hv_fraction";
/// The final IGD+ to the reference front.
pub const IGD_PLUS: &str = "igd_plus";

/// True for the metrics where the smaller value is the better (IGD+); every
/// other metric compared is better larger (hypervolumes, improvements).
pub fn smaller_is_better(metric: &str) -> bool {
    metric == IGD_PLUS
}

/// One pair of algorithms compared on one metric of one variant and road set.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonRow {
    /// The variant.
    pub variant: String,
    /// The road set (`none` for benchmarks).
    pub road: String,
    /// `hypervolume` (final, per run) or `<metric>_improvement` (the selected design's).
    pub metric: String,
    /// The first algorithm (earlier in the spec).
    pub algorithm_a: AlgorithmKind,
    /// The second algorithm.
    pub algorithm_b: AlgorithmKind,
    /// Values of the first: its seeds with a value (a selected design, for improvements).
    pub n_a: usize,
    /// Values of the second.
    pub n_b: usize,
    /// Median of the first's values.
    pub median_a: f64,
    /// Median of the second's values.
    pub median_b: f64,
    /// Mann–Whitney U of the first sample.
    pub u: f64,
    /// Two-sided p-value.
    pub p_value: f64,
    /// Whether `p_value` is exact.
    pub exact: bool,
    /// Holm's adjustment over the pairs of this variant, road set and metric.
    pub p_holm: f64,
    /// P(a > b) + ½·P(a = b): above ½ the first tends to the larger values.
    pub a12: f64,
}

impl Record for ComparisonRow {
    const FILE: &'static str = "comparisons.parquet";
    const COLUMNS: &'static [Column] = &[
        Column::named(&[col::VARIANT, col::ROAD, cols::METRIC], Kind::Str, "", ""),
        Column::named(&[cols::ALGORITHM_A, cols::ALGORITHM_B], Kind::Str, "", "the pair, in the spec's order"),
        Column::named(&[cols::N_A, cols::N_B], Kind::I64, "", "values compared"),
        Column::named(&[cols::MEDIAN_A, cols::MEDIAN_B], Kind::F64, "", ""),
        Column::named(&[cols::U], Kind::F64, "", "Mann–Whitney U of a: pairs with a > b, plus half the ties"),
        Column::named(&[cols::P_VALUE], Kind::F64, "", "two-sided; exact when there are no ties and both samples have fewer than 50 values, otherwise the normal approximation with tie and continuity correction"),
        Column::named(&[cols::EXACT], Kind::Bool, "", "which of the two"),
        Column::named(&[cols::P_HOLM], Kind::F64, "", "Holm's adjustment over the pairs of the same variant × road set × metric"),
        Column::named(&[cols::A12], Kind::F64, "", "Vargha–Delaney: P(a > b) + ½·P(a = b)"),
    ];

    fn write(&self, b: &mut Builder) {
        b.s(col::VARIANT, &self.variant);
        b.s(col::ROAD, &self.road);
        b.s(cols::METRIC, &self.metric);
        b.s(cols::ALGORITHM_A, self.algorithm_a.name());
        b.s(cols::ALGORITHM_B, self.algorithm_b.name());
        b.i(cols::N_A, self.n_a as i64);
        b.i(cols::N_B, self.n_b as i64);
        b.f(cols::MEDIAN_A, self.median_a);
        b.f(cols::MEDIAN_B, self.median_b);
        b.f(cols::U, self.u);
        b.f(cols::P_VALUE, self.p_value);
        b.b(cols::EXACT, self.exact);
        b.f(cols::P_HOLM, self.p_holm);
        b.f(cols::A12, self.a12);
        b.end();
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let (variant, road, metric) = (
            c.str(col::VARIANT)?,
            c.str(col::ROAD)?,
            c.str(cols::METRIC)?,
        );
        let (aa, ab) = (c.str(cols::ALGORITHM_A)?, c.str(cols::ALGORITHM_B)?);
        let (na, nb) = (c.count(cols::N_A)?, c.count(cols::N_B)?);
        let (ma, mb, u, p, ph, e) = (
            c.f64(cols::MEDIAN_A)?,
            c.f64(cols::MEDIAN_B)?,
            c.f64(cols::U)?,
            c.f64(cols::P_VALUE)?,
            c.f64(cols::P_HOLM)?,
            c.f64(cols::A12)?,
        );
        let exact = c.bool(cols::EXACT)?;
        (0..c.height())
            .map(|i| {
                Ok(ComparisonRow {
                    variant: variant[i].clone(),
                    road: road[i].clone(),
                    metric: metric[i].clone(),
                    algorithm_a: parse_algorithm(c, &aa[i])?,
                    algorithm_b: parse_algorithm(c, &ab[i])?,
                    n_a: na[i] as usize,
                    n_b: nb[i] as usize,
                    median_a: ma[i],
                    median_b: mb[i],
                    u: u[i],
                    p_value: p[i],
                    exact: exact[i],
                    p_holm: ph[i],
                    a12: e[i],
                })
            })
            .collect()
    }
}
