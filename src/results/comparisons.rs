//! `comparisons.parquet`: every pair of algorithms that ran with the same seeds,
//! per variant, road set and metric, compared by a two-sided Mann–Whitney U
//! test with Holm's adjustment over the pairs of one variant × road set ×
//! metric, and the Vargha–Delaney effect size A12. The rows only; the tests
//! are computed by [`crate::analysis::comparisons`].

use crate::algorithms::AlgorithmKind;

use super::key::col;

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

crate::record! {
    ComparisonRow => "comparisons.parquet";
    [variant] = cell(col::VARIANT, "", ""),
    [road] = cell(col::ROAD, "", ""),
    [metric] = cell(cols::METRIC, "", ""),
    [algorithm_a] = cell(cols::ALGORITHM_A, "", "the pair, in the spec's order"),
    [algorithm_b] = cell(cols::ALGORITHM_B, "", "the pair, in the spec's order"),
    [n_a] = cell(cols::N_A, "", "values compared"),
    [n_b] = cell(cols::N_B, "", "values compared"),
    [median_a] = cell(cols::MEDIAN_A, "", ""),
    [median_b] = cell(cols::MEDIAN_B, "", ""),
    [u] = cell(cols::U, "", "Mann–Whitney U of a: pairs with a > b, plus half the ties"),
    [p_value] = cell(cols::P_VALUE, "", "two-sided; exact when there are no ties and both samples have fewer than 50 values, otherwise the normal approximation with tie and continuity correction"),
    [exact] = cell(cols::EXACT, "", "which of the two"),
    [p_holm] = cell(cols::P_HOLM, "", "Holm's adjustment over the pairs of the same variant × road set × metric"),
    [a12] = cell(cols::A12, "", "Vargha–Delaney: P(a > b) + ½·P(a = b)"),
}
