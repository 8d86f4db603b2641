//! Rank statistics for comparing algorithms over seeds, as the field's
//! experiment frameworks do (jMetal, the Vargha–Delaney effect size): the
//! two-sided Mann–Whitney U test, Holm's step-down adjustment, and A12.
//! Plain functions, tested on known values.

/// The outcome of a two-sided Mann–Whitney U test of `a` against `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MannWhitney {
    /// U of the first sample: pairs with a > b, plus half the ties.
    pub u: f64,
    /// Two-sided p-value.
    pub p: f64,
    /// True when `p` is the exact permutation probability (no ties, both
    /// samples below 50 values); false for the normal approximation.
    pub exact: bool,
}

/// U of `a` against `b`: the number of pairs with a > b plus half the pairs
/// with a = b.
pub fn u_statistic(a: &[f64], b: &[f64]) -> f64 {
    let mut u = 0.0;
    for x in a {
        for y in b {
            if x > y {
                u += 1.0;
            } else if x == y {
                u += 0.5;
            }
        }
    }
    u
}

/// Vargha–Delaney A12: P(a > b) + ½·P(a = b), the chance that a value from `a`
/// exceeds one from `b`. NaN when a sample is empty.
pub fn a12(a: &[f64], b: &[f64]) -> f64 {
    u_statistic(a, b) / (a.len() * b.len()) as f64
}

/// The conventional reading of A12 (Vargha & Delaney 2000): by |A12 − ½|,
/// below 0.06 negligible, 0.14 small, 0.21 medium, else large.
pub fn a12_label(a: f64) -> &'static str {
    let d = (a - 0.5).abs();
    if !d.is_finite() {
        "–"
    } else if d < 0.06 {
        "negligible"
    } else if d < 0.14 {
        "small"
    } else if d < 0.21 {
        "medium"
    } else {
        "large"
    }
}

/// The probability mass of U for samples of `m` and `n` distinct values under
/// the null hypothesis: `P(U = u)` for u = 0 … m·n, by the recurrence on which
/// sample holds the largest value.
fn exact_distribution(m: usize, n: usize) -> Vec<f64> {
    // p[j] for the current i: the distribution for sizes (i, j).
    let mut prev: Vec<Vec<f64>> = (0..=n).map(|_| vec![1.0]).collect();
    for i in 1..=m {
        let mut cur: Vec<Vec<f64>> = Vec::with_capacity(n + 1);
        cur.push(vec![1.0]);
        for j in 1..=n {
            let mut d = vec![0.0; i * j + 1];
            let (wi, wj) = (i as f64 / (i + j) as f64, j as f64 / (i + j) as f64);
            // The largest value is in the first sample: it beats all j others.
            for (u, p) in prev[j].iter().enumerate() {
                d[u + j] += wi * p;
            }
            // It is in the second sample: it beats none of the first.
            for (u, p) in cur[j - 1].iter().enumerate() {
                d[u] += wj * p;
            }
            cur.push(d);
        }
        prev = cur;
    }
    prev.swap_remove(n)
}

/// The complementary error function, to about 1e-13 relative: the Taylor
/// series of erf below 1.5, the continued fraction (modified Lentz) above,
/// where the normal tail's small p-values keep their relative precision.
fn erfc(x: f64) -> f64 {
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    if x < 1.5 {
        return 1.0 - erf_series(x);
    }
    // erfc(x) = e^(−x²)/√π / (x + (1/2)/(x + 1/(x + (3/2)/(x + …)))).
    let tiny = 1e-300;
    let mut f = x;
    let (mut c, mut d) = (f, 0.0);
    for k in 1..1000 {
        let a = k as f64 / 2.0;
        d = x + a * d;
        d = if d.abs() < tiny { tiny } else { d };
        d = 1.0 / d;
        c = x + a / c;
        c = if c.abs() < tiny { tiny } else { c };
        let delta = c * d;
        f *= delta;
        if (delta - 1.0).abs() < 1e-16 {
            break;
        }
    }
    (-x * x).exp() / std::f64::consts::PI.sqrt() / f
}

/// erf by its Taylor series, for small arguments.
fn erf_series(x: f64) -> f64 {
    let mut term = x;
    let mut sum = x;
    let x2 = x * x;
    for k in 1..60 {
        term *= -x2 / k as f64;
        sum += term / (2 * k + 1) as f64;
        if term.abs() < 1e-17 * sum.abs() {
            break;
        }
    }
    2.0 / std::f64::consts::PI.sqrt() * sum
}

/// The two-sided Mann–Whitney U test: exact when there are no ties and both
/// samples have fewer than 50 values, otherwise the normal approximation with
/// tie and continuity correction (as scipy's `mannwhitneyu`).
pub fn mann_whitney(a: &[f64], b: &[f64]) -> MannWhitney {
    let (m, n) = (a.len(), b.len());
    let u = u_statistic(a, b);
    if m == 0 || n == 0 {
        return MannWhitney {
            u,
            p: f64::NAN,
            exact: false,
        };
    }
    let mut all: Vec<f64> = a.iter().chain(b).copied().collect();
    all.sort_by(f64::total_cmp);
    let mut ties: Vec<usize> = Vec::new();
    let mut i = 0;
    while i < all.len() {
        let mut j = i + 1;
        while j < all.len() && all[j] == all[i] {
            j += 1;
        }
        if j - i > 1 {
            ties.push(j - i);
        }
        i = j;
    }
    let big = u.max((m * n) as f64 - u);
    if ties.is_empty() && m < 50 && n < 50 {
        let dist = exact_distribution(m, n);
        // P(U ≥ max(U1, U2)), doubled: the distribution is symmetric.
        let tail: f64 = dist[big.round() as usize..].iter().sum();
        return MannWhitney {
            u,
            p: (2.0 * tail).min(1.0),
            exact: true,
        };
    }
    let (mf, nf) = (m as f64, n as f64);
    let total = mf + nf;
    let tie_term: f64 = ties.iter().map(|&t| (t * t * t - t) as f64).sum::<f64>();
    let var = mf * nf / 12.0 * ((total + 1.0) - tie_term / (total * (total - 1.0)));
    if var <= 0.0 {
        return MannWhitney {
            u,
            p: 1.0,
            exact: false,
        };
    }
    let z = (big - mf * nf / 2.0 - 0.5) / var.sqrt();
    // Two-sided: 2·P(Z ≥ z) = erfc(z/√2).
    MannWhitney {
        u,
        p: erfc(z / std::f64::consts::SQRT_2).min(1.0),
        exact: false,
    }
}

/// The smallest two-sided p-value the exact test can give for samples of `m`
/// and `n` values: both orderings at the extreme, `2 / C(m + n, m)`.
pub fn smallest_p(m: usize, n: usize) -> f64 {
    let mut c = 1.0;
    for k in 0..m.min(n) {
        c = c * (m + n - k) as f64 / (k + 1) as f64;
    }
    (2.0 / c).min(1.0)
}

/// Holm's step-down adjustment of a family of p-values, in their given order:
/// the k-th smallest is multiplied by (m − k + 1), made non-decreasing, capped at 1.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| p[i].total_cmp(&p[j]));
    let mut out = vec![f64::NAN; m];
    let mut running: f64 = 0.0;
    for (k, &i) in order.iter().enumerate() {
        if p[i].is_nan() {
            continue;
        }
        running = running.max(((m - k) as f64 * p[i]).min(1.0));
        out[i] = running;
    }
    out
}
/// The median of finite values (NaN for none).
pub fn median(v: &[f64]) -> f64 {
    let mut f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if f.is_empty() {
        return f64::NAN;
    }
    f.sort_by(f64::total_cmp);
    let n = f.len();
    if n % 2 == 1 {
        f[n / 2]
    } else {
        0.5 * (f[n / 2 - 1] + f[n / 2])
    }
}

/// Distinct values in order of first appearance.
pub fn distinct<T: PartialEq + Clone>(items: impl Iterator<Item = T>) -> Vec<T> {
    let mut out: Vec<T> = Vec::new();
    for i in items {
        if !out.contains(&i) {
            out.push(i);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    #[test]
    fn exact_p_values_match_the_permutation_counts() {
        // Completely separated samples: only the two extreme orderings are as
        // extreme, 2 / C(6, 3) = 0.1 and 2 / C(10, 5) = 2/252.
        let r = mann_whitney(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]);
        assert!(r.exact && r.u == 0.0 && close(r.p, 0.1, 1e-12), "{r:?}");
        let r = mann_whitney(&[1.0, 2.0, 3.0, 4.0, 5.0], &[6.0, 7.0, 8.0, 9.0, 10.0]);
        assert!(close(r.p, 2.0 / 252.0, 1e-12), "{r:?}");
        assert!(close(smallest_p(5, 5), 2.0 / 252.0, 1e-12));
        assert!(close(
            smallest_p(25, 25),
            2.0 / 1.264_106_064_377_385e14,
            1e-9
        ));
        // Values from scipy.stats.mannwhitneyu(a, b, method='exact'), an
        // independent implementation.
        let r = mann_whitney(&[1.1, 2.3, 0.5, 4.2, 3.3, 5.0], &[2.0, 6.1, 7.2, 3.9, 8.8]);
        assert!(
            r.exact && r.u == 6.0 && close(r.p, 0.125_541_125_541_125_54, 1e-12),
            "{r:?}"
        );
        let a = [
            0.041, 0.465, -0.461, 0.353, 0.926, 0.411, 1.562, -0.885, 0.067, -0.705, -0.784, -0.184,
        ];
        let b = [
            1.021, 1.219, 1.308, 3.034, 1.663, -0.795, 1.004, 0.177, 0.284, 2.106,
        ];
        let r = mann_whitney(&a, &b);
        assert!(
            r.exact && r.u == 25.0 && close(r.p, 0.020_580_039_155_890_55, 1e-10),
            "{r:?}"
        );
        // The test is symmetric in its samples.
        assert!(close(mann_whitney(&b, &a).p, r.p, 1e-12));
    }

    #[test]
    fn ties_and_large_samples_use_the_corrected_normal_approximation() {
        // scipy.stats.mannwhitneyu(a, b, method='asymptotic', use_continuity=True).
        let r = mann_whitney(
            &[3.0, 4.0, 2.0, 6.0, 2.0, 5.0],
            &[9.0, 7.0, 5.0, 10.0, 6.0, 8.0],
        );
        assert!(
            !r.exact && r.u == 2.0 && close(r.p, 0.012_591_911_490_379_705, 1e-9),
            "{r:?}"
        );
        let r = mann_whitney(&[1.0, 2.0, 2.0, 3.0, 3.0, 3.0], &[2.0, 3.0, 4.0, 4.0, 5.0]);
        assert!(
            !r.exact && r.u == 5.5 && close(r.p, 0.088_713_691_996_776_16, 1e-9),
            "{r:?}"
        );
        let a: Vec<f64> = (0..60).map(|x| x as f64).collect();
        let b: Vec<f64> = (0..55).map(|x| x as f64 + 10.5).collect();
        let r = mann_whitney(&a, &b);
        assert!(
            !r.exact && r.u == 1225.0 && close(r.p, 0.017_466_219_103_968_242, 1e-9),
            "{r:?}"
        );
        // Every value equal: nothing to tell apart.
        assert_eq!(mann_whitney(&[0.5; 5], &[0.5; 5]).p, 1.0);
    }

    #[test]
    fn erfc_matches_known_values() {
        for (x, v) in [
            (0.0, 1.0),
            (0.3, 0.671_373_240_540_872_6),
            (0.5, 0.479_500_122_186_953_5),
            (1.0, 0.157_299_207_050_285_13),
            (2.0, 0.004_677_734_981_047_266),
            (4.0, 1.541_725_790_028_002e-8),
            (-1.0, 1.842_700_792_949_715),
        ] {
            assert!(close(erfc(x), v, 1e-12), "erfc({x}) = {} not {v}", erfc(x));
        }
    }

    #[test]
    fn holm_adjusts_step_down_and_keeps_the_order() {
        // Sorted: 0.005·4 = 0.02, 0.01·3 = 0.03, 0.03·2 = 0.06, 0.04·1 = 0.04 → 0.06.
        let adj = holm(&[0.01, 0.04, 0.03, 0.005]);
        let want = [0.03, 0.06, 0.06, 0.02];
        for (a, w) in adj.iter().zip(want) {
            assert!(close(*a, w, 1e-12), "{adj:?}");
        }
        assert_eq!(holm(&[0.5, 0.9]), vec![1.0, 1.0]);
        assert_eq!(holm(&[0.02]), vec![0.02]);
    }

    #[test]
    fn a12_counts_wins_and_half_the_ties() {
        assert_eq!(a12(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0]), 0.5);
        assert_eq!(a12(&[4.0, 5.0], &[1.0, 2.0]), 1.0);
        assert_eq!(a12(&[1.0, 2.0], &[4.0, 5.0]), 0.0);
        // (2,2) tie, (2,1), (3,2), (3,1) wins: 3.5 of 4.
        assert_eq!(a12(&[2.0, 3.0], &[2.0, 1.0]), 0.875);
        assert_eq!(a12_label(0.875), "large");
        assert_eq!(a12_label(0.4), "small");
        assert_eq!(a12_label(0.3), "medium");
        assert_eq!(a12_label(0.52), "negligible");
        assert_eq!(a12_label(0.68), "medium");
    }
}
