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

/// One pair of algorithms compared on one metric, with what it decides.
#[derive(Debug, Clone, PartialEq)]
pub struct Compared {
    /// The row of `comparisons.parquet`.
    pub row: ComparisonRow,
    /// The better and the worse algorithm where Holm's adjusted p is below
    /// [`LEVEL`], by A12's direction for this metric (smaller is better for
    /// `igd_plus`); `None` where the test cannot tell.
    pub winner: Option<(AlgorithmKind, AlgorithmKind)>,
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
        let winner = (row.p_holm < LEVEL).then(|| {
            // A12 > ½: A tends to the larger values, the better unless smaller is.
            if (row.a12 > 0.5) != smaller_is_better(&row.metric) {
                (row.algorithm_a, row.algorithm_b)
            } else {
                (row.algorithm_b, row.algorithm_a)
            }
        });
        Compared {
            winner,
            smallest_p: smallest_p(row.n_a, row.n_b),
            effect: a12_label(row.a12),
            row: row.clone(),
        }
    }

    /// Every comparison of a results folder, in the file's order.
    pub fn all(res: &Results) -> Vec<Compared> {
        res.comparisons.iter().map(Compared::of).collect()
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
    ComparisonRow {
        variant: "v".into(),
        road: "r".into(),
        metric: metric.into(),
        algorithm_a: AlgorithmKind::Nsga2,
        algorithm_b: AlgorithmKind::Nsga3,
        n_a: 5,
        n_b: 5,
        median_a: 0.0,
        median_b: 0.0,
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
}
