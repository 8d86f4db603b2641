//! The statistics every analysis shares: means and standard deviations over
//! seeds with the count of those that had a value, the median, the
//! percentile-bootstrap interval, and distinct values in order.

/// Mean and sample standard deviation of the finite values among `n`, with `k`
/// saying how many were finite: a seed without a feasible design is counted in
/// `n` and left out of the mean, and the report says "k of n".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stat {
    /// How many values were given (seeds, runs).
    pub n: usize,
    /// How many of them were finite and entered the mean.
    pub k: usize,
    /// Mean of the finite values (NaN when there are none).
    pub mean: f64,
    /// Sample standard deviation of the finite values (0 for one, NaN for none).
    pub sd: f64,
}

impl Stat {
    /// The statistics of `values`.
    pub fn of(values: &[f64]) -> Stat {
        let f: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        let (mean, sd) = if f.is_empty() {
            (f64::NAN, f64::NAN)
        } else {
            let m = f.iter().sum::<f64>() / f.len() as f64;
            let sd = if f.len() > 1 {
                (f.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (f.len() - 1) as f64).sqrt()
            } else {
                0.0
            };
            (m, sd)
        };
        Stat {
            n: values.len(),
            k: f.len(),
            mean,
            sd,
        }
    }

    /// "k of n seeds".
    pub fn seeds(&self) -> String {
        format!("{} of {} seeds", self.k, self.n)
    }
}

pub use crate::stats::median;

/// Percentile bootstrap 95 % interval of the mean (2 000 resamples, a fixed seed:
/// the same values give the same interval).
pub fn bootstrap_interval(v: &[f64]) -> (f64, f64) {
    bootstrap_means(v).map_or((f64::NAN, f64::NAN), |m| (m[49], m[1949]))
}

/// The same bootstrap's 90 % interval: the one two one-sided tests at 5 %
/// each read (an equivalence test).
pub fn bootstrap_interval_90(v: &[f64]) -> (f64, f64) {
    bootstrap_means(v).map_or((f64::NAN, f64::NAN), |m| (m[99], m[1899]))
}

/// The 2 000 bootstrap means of the finite values, sorted; `None` with fewer
/// than two.
fn bootstrap_means(v: &[f64]) -> Option<Vec<f64>> {
    use rand::{RngExt, SeedableRng};
    let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if f.len() < 2 {
        return None;
    }
    let mut rng = rand_pcg::Pcg64::seed_from_u64(2026);
    let mut means: Vec<f64> = (0..2000)
        .map(|_| {
            (0..f.len())
                .map(|_| f[rng.random_range(0..f.len())])
                .sum::<f64>()
                / f.len() as f64
        })
        .collect();
    means.sort_by(f64::total_cmp);
    Some(means)
}

/// Two-level percentile bootstrap 95 % interval of the mean over groups
/// (seeds) of values (realisations): each resample draws the groups with
/// replacement, then within each drawn group its values with replacement,
/// and takes the mean of everything drawn (2 000 resamples, a fixed seed).
/// Groups without a finite value are left out; fewer than two groups give
/// NaN (no spread over seeds to measure).
pub fn two_level_interval(groups: &[Vec<f64>]) -> (f64, f64) {
    two_level(groups, 49, 1949)
}

/// The same at 90 % (the 5th and 95th percentiles): what two one-sided tests
/// at 5 % each hold against an equivalence margin.
pub fn two_level_interval_90(groups: &[Vec<f64>]) -> (f64, f64) {
    two_level(groups, 99, 1899)
}

/// The two-level bootstrap's means, sorted, at two of its 2 000 ranks.
fn two_level(groups: &[Vec<f64>], lo: usize, hi: usize) -> (f64, f64) {
    use rand::{RngExt, SeedableRng};
    let g: Vec<Vec<f64>> = groups
        .iter()
        .map(|v| {
            v.iter()
                .copied()
                .filter(|x| x.is_finite())
                .collect::<Vec<_>>()
        })
        .filter(|v| !v.is_empty())
        .collect();
    if g.len() < 2 {
        return (f64::NAN, f64::NAN);
    }
    let mut rng = rand_pcg::Pcg64::seed_from_u64(2027);
    let mut means: Vec<f64> = (0..2000)
        .map(|_| {
            let (mut sum, mut n) = (0.0, 0usize);
            for _ in 0..g.len() {
                let v = &g[rng.random_range(0..g.len())];
                for _ in 0..v.len() {
                    sum += v[rng.random_range(0..v.len())];
                }
                n += v.len();
            }
            sum / n as f64
        })
        .collect();
    means.sort_by(f64::total_cmp);
    (means[lo], means[hi])
}

pub use crate::stats::distinct;

/// A design's spring and damper rates in the simplest grouping that writes
/// it: one value per pair of that grouping (one, two or four of each).
pub fn native_rates(s: &crate::model::Suspension) -> (Vec<f64>, Vec<f64>) {
    let g = crate::problems::Grouping::native(s);
    let x = g.variables_of(s).unwrap_or_default();
    let k = g.springs();
    (x[..k].to_vec(), x[k..2 * k].to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_two_level_interval_spans_the_seeds_and_not_one_seeds_noise() {
        // Seeds that agree exactly: no spread at either level.
        assert_eq!(
            two_level_interval(&[vec![2.0; 5], vec![2.0; 5]]),
            (2.0, 2.0)
        );
        // One seed cannot say how seeds spread.
        assert!(two_level_interval(&[vec![1.0, 2.0]]).0.is_nan());
        // Seeds whose picks deliver 0 and 4 with no realisation noise: the
        // interval lies within their range and is far wider than the
        // interval of one seed's realisations alone (which has none).
        let (lo, hi) = two_level_interval(&[vec![0.0; 10], vec![4.0; 10], vec![2.0; 10]]);
        assert!(
            (0.0..=4.0).contains(&lo) && (0.0..=4.0).contains(&hi),
            "{lo} {hi}"
        );
        assert!(hi - lo > 2.0, "{lo} {hi}");
        // Within-seed noise alone, seeds alike: about the pooled interval.
        let noisy: Vec<f64> = (0..20)
            .map(|i| if i % 2 == 0 { 1.0 } else { 3.0 })
            .collect();
        let (lo, hi) = two_level_interval(&[noisy.clone(), noisy.clone(), noisy.clone()]);
        assert!(lo > 1.5 && hi < 2.5 && lo < 2.0 && hi > 2.0, "{lo} {hi}");
    }

    #[test]
    fn infeasible_seeds_count_in_n_not_in_the_mean() {
        let s = Stat::of(&[1.0, f64::NAN, 3.0]);
        assert_eq!((s.n, s.k), (3, 2));
        assert_eq!(s.mean, 2.0);
        assert!((s.sd - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(s.seeds(), "2 of 3 seeds");
        let none = Stat::of(&[f64::NAN]);
        assert!(none.mean.is_nan() && none.k == 0);
        assert_eq!(Stat::of(&[5.0]).sd, 0.0);
    }

    #[test]
    fn the_median_of_finite_values() {
        assert_eq!(median(&[3.0, f64::NAN, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert!(median(&[f64::NAN]).is_nan());
        assert_eq!(distinct([2, 1, 2, 3, 1].into_iter()), vec![2, 1, 3]);
    }

    #[test]
    fn the_bootstrap_interval_brackets_the_mean_and_narrows_with_more_values() {
        let v: Vec<f64> = (0..30).map(|i| (i as f64 * 0.37).sin()).collect();
        let m = Stat::of(&v).mean;
        let (lo, hi) = bootstrap_interval(&v);
        assert!(lo < m && m < hi, "{lo} {m} {hi}");
        // About ±1.96 standard errors for a sample of 30.
        let se = Stat::of(&v).sd / 30f64.sqrt();
        assert!(
            ((hi - lo) / (2.0 * 1.96 * se) - 1.0).abs() < 0.15,
            "{} vs {}",
            hi - lo,
            3.92 * se
        );
        // The same values give the same interval.
        assert_eq!(bootstrap_interval(&v), (lo, hi));
        assert!(bootstrap_interval(&[1.0]).0.is_nan());
    }
}
