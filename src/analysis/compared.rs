//! What each algorithm comparison of `comparisons.parquet` decides, as the
//! report states it: the better algorithm where the rank test decides, the
//! smallest p-value its sample sizes allow, and the effect size's label. The
//! report words these; it decides none of them.

use std::ops::Deref;

use crate::algorithms::AlgorithmKind;
use crate::results::comparisons::smaller_is_better;
use crate::results::{ComparisonRow, Results};
use crate::stats::{a12_label, smallest_p};

/// The level Holm's adjusted p-value must be below for "better".
pub const LEVEL: f64 = 0.05;

/// The practical margin on an improvement, percentage points: the
/// verdict's default margin, below which no gain is worth a build.
pub const IMPROVEMENT_MARGIN: f64 = 0.5;

/// The practical margin on a hypervolume or its fraction of the
/// reference's, relative to the larger median.
pub const HYPERVOLUME_MARGIN: f64 = 0.01;

/// The practical margin on IGD+, relative to the larger median.
pub const IGD_MARGIN: f64 = 0.10;

/// The smallest difference of the medians a comparison on `metric` calls a
/// difference: [`IMPROVEMENT_MARGIN`] points for an improvement,
/// [`HYPERVOLUME_MARGIN`] or [`IGD_MARGIN`] of the larger median otherwise.
pub fn practical_margin(metric: &str, median_a: f64, median_b: f64) -> f64 {
    let larger = median_a.abs().max(median_b.abs());
    if metric.contains("improvement") {
        IMPROVEMENT_MARGIN
    } else if smaller_is_better(metric) {
        IGD_MARGIN * larger
    } else {
        HYPERVOLUME_MARGIN * larger
    }
}

/// One pair of algorithms compared on one metric, with what it decides.
#[derive(Debug, Clone, PartialEq)]
pub struct Compared {
    /// The row of `comparisons.parquet`.
    pub row: ComparisonRow,
    /// The better and the worse algorithm where Holm's adjusted p is below
    /// [`LEVEL`] and the medians differ by at least the
    /// [`practical_margin`], by A12's direction for this metric (smaller is
    /// better for `igd_plus`); `None` where the test cannot tell or the
    /// difference is too small to matter.
    pub winner: Option<(AlgorithmKind, AlgorithmKind)>,
    /// True where the rank test decides (Holm's p below [`LEVEL`]) but the
    /// medians differ by less than the practical margin: consistent, and
    /// too small to call better.
    pub below_margin: bool,
    /// The smallest two-sided p-value the exact test can give with these
    /// sample sizes.
    pub smallest_p: f64,
    /// Vargha–Delaney's label of A12's size.
    pub effect: &'static str,
}

impl Compared {
    /// True for a comparison of the final hypervolumes (the fronts).
    pub fn is_hypervolume(&self) -> bool {
        self.row.metric == crate::results::comparisons::HYPERVOLUME
    }

    /// What one row decides.
    pub fn of(row: &ComparisonRow) -> Compared {
        let decided = row.p_holm < LEVEL;
        let large = (row.median_a - row.median_b).abs()
            >= practical_margin(&row.metric, row.median_a, row.median_b);
        let winner = (decided && large).then(|| {
            // A12 > ½: A tends to the larger values, the better unless smaller is.
            if (row.a12 > 0.5) != smaller_is_better(&row.metric) {
                (row.algorithm_a, row.algorithm_b)
            } else {
                (row.algorithm_b, row.algorithm_a)
            }
        });
        Compared {
            winner,
            below_margin: decided && !large,
            smallest_p: smallest_p(row.n_a, row.n_b),
            effect: a12_label(row.a12),
            row: row.clone(),
        }
    }

    /// Every comparison of a results folder, in the file's order, but for
    /// the `hv_fraction` rows of results written before they were dropped:
    /// the hypervolume over one reference per cell, their tests are the
    /// hypervolume's again.
    pub fn all(res: &Results) -> Vec<Compared> {
        res.comparisons
            .iter()
            .filter(|c| c.metric != crate::results::comparisons::HV_FRACTION)
            .map(Compared::of)
            .collect()
    }
}

/// A comparison reads as its row (variant, metric, medians, …).
impl Deref for Compared {
    type Target = ComparisonRow;

    fn deref(&self) -> &ComparisonRow {
        &self.row
    }
}

/// The fewest seeds any comparison had, with the smallest p-value the exact
/// test can give with that many on each side; `None` without comparisons.
pub fn fewest_seeds(compared: &[Compared]) -> Option<(usize, f64)> {
    let n = compared.iter().map(|c| c.n_a.min(c.n_b)).min()?;
    Some((n, smallest_p(n, n)))
}

/// A comparison of NSGA-II (a) against NSGA-III (b) over five seeds each on
/// `metric`, for tests of what it decides and how it is worded.
#[cfg(test)]
pub(crate) fn sample(metric: &str, a12: f64, p_holm: f64) -> ComparisonRow {
    sample_with(metric, a12, p_holm, (0.5, 0.4))
}

/// The same with the two medians given.
#[cfg(test)]
pub(crate) fn sample_with(
    metric: &str,
    a12: f64,
    p_holm: f64,
    medians: (f64, f64),
) -> ComparisonRow {
    ComparisonRow {
        variant: "v".into(),
        road: "r".into(),
        metric: metric.into(),
        algorithm_a: AlgorithmKind::Nsga2,
        algorithm_b: AlgorithmKind::Nsga3,
        n_a: 5,
        n_b: 5,
        median_a: medians.0,
        median_b: medians.1,
        u: 0.0,
        p_value: p_holm,
        exact: true,
        p_holm,
        a12,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_winner_follows_each_metrics_direction_and_the_level() {
        use AlgorithmKind::{Nsga2, Nsga3};
        let w = |m, a12, p| Compared::of(&sample(m, a12, p)).winner;
        assert_eq!(w("hypervolume", 1.0, 0.01), Some((Nsga2, Nsga3)));
        assert_eq!(w("hv_fraction", 0.0, 0.01), Some((Nsga3, Nsga2)));
        assert_eq!(w("igd_plus", 1.0, 0.01), Some((Nsga3, Nsga2)));
        assert_eq!(w("igd_plus", 0.0, 0.01), Some((Nsga2, Nsga3)));
        assert_eq!(w("hypervolume", 1.0, LEVEL), None);
        // Five seeds a side: the exact test's smallest two-sided p is 2/252.
        let c = Compared::of(&sample("hypervolume", 1.0, 0.01));
        assert!((c.smallest_p - 2.0 / 252.0).abs() < 1e-12);
        assert_eq!(c.effect, "large");
        assert_eq!(fewest_seeds(&[c]).map(|x| x.0), Some(5));
        assert_eq!(fewest_seeds(&[]), None);
    }

    #[test]
    fn a_decided_difference_below_the_practical_margin_is_not_better() {
        let c = |m, medians| Compared::of(&sample_with(m, 1.0, 0.01, medians));
        // Improvements in points: 0.3 apart is below 0.5, 0.6 is not.
        let small = c("J1_improvement", (2.3, 2.0));
        assert!(small.winner.is_none() && small.below_margin);
        let large = c("J1_improvement", (2.6, 2.0));
        assert!(large.winner.is_some() && !large.below_margin);
        // Hypervolumes relative to the larger median: 0.5 % apart is below 1 %.
        assert!(c("hypervolume", (1.005, 1.0)).below_margin);
        assert!(c("hypervolume", (1.02, 1.0)).winner.is_some());
        // IGD+: 5 % apart is below 10 %, 20 % is not.
        assert!(c("igd_plus", (0.0105, 0.0100)).below_margin);
        assert!(c("igd_plus", (0.0100, 0.0125)).winner.is_some());
        // Undecided is never below the margin, however far apart.
        let undecided = Compared::of(&sample_with("hypervolume", 0.7, 0.2, (2.0, 1.0)));
        assert!(undecided.winner.is_none() && !undecided.below_margin);
    }
}
