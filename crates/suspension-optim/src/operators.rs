//! Variation operators for real-coded GAs: simulated binary crossover and
//! polynomial mutation (Deb's bounded forms), and binary tournaments.

use rand::RngExt;
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

/// Parameters of the variation operators; defaults as pymoo's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Variation {
    /// SBX distribution index η_c.
    pub crossover_eta: f64,
    /// Probability that a pair of parents is crossed.
    pub crossover_prob: f64,
    /// Polynomial-mutation distribution index η_m.
    pub mutation_eta: f64,
    /// Per-variable mutation probability; `None` means 1/n.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mutation_prob: Option<f64>,
}

impl Default for Variation {
    fn default() -> Self {
        Variation {
            crossover_eta: 15.0,
            crossover_prob: 0.9,
            mutation_eta: 20.0,
            mutation_prob: None,
        }
    }
}

/// Simulated binary crossover of two parents within `[lo, hi]`: each variable is
/// crossed with probability 0.5, and the children swap places with probability 0.5.
pub fn sbx(
    rng: &mut Pcg64,
    p1: &[f64],
    p2: &[f64],
    lo: &[f64],
    hi: &[f64],
    eta: f64,
    prob: f64,
) -> (Vec<f64>, Vec<f64>) {
    let mut c1 = p1.to_vec();
    let mut c2 = p2.to_vec();
    if rng.random::<f64>() > prob {
        return (c1, c2);
    }
    for i in 0..p1.len() {
        if rng.random::<f64>() > 0.5 || (p1[i] - p2[i]).abs() <= 1e-14 {
            continue;
        }
        let (y1, y2) = if p1[i] < p2[i] {
            (p1[i], p2[i])
        } else {
            (p2[i], p1[i])
        };
        let u = rng.random::<f64>();
        let (v1, v2) = sbx_pair(y1, y2, lo[i], hi[i], eta, u);
        // The clamp only catches rounding: the pair lies within the bounds.
        let mut v1 = v1.clamp(lo[i], hi[i]);
        let mut v2 = v2.clamp(lo[i], hi[i]);
        if rng.random::<f64>() < 0.5 {
            std::mem::swap(&mut v1, &mut v2);
        }
        c1[i] = v1;
        c2[i] = v2;
    }
    (c1, c2)
}

/// Bounded SBX for one variable, before any clamp: the children of parents
/// `y1 < y2` within `[yl, yu]` for the uniform draw `u`. The spread factor
/// β = |child − mean| / half the parents' distance follows Deb and Agrawal's
/// density (½(η+1)β^η below 1, ½(η+1)β^−(η+2) above) truncated at the β that
/// reaches the bound on each side, so each child stays within its bound.
pub fn sbx_pair(y1: f64, y2: f64, yl: f64, yu: f64, eta: f64, u: f64) -> (f64, f64) {
    let spread = |beta: f64| {
        let alpha = 2.0 - beta.powf(-(eta + 1.0));
        if u <= 1.0 / alpha {
            (u * alpha).powf(1.0 / (eta + 1.0))
        } else {
            (1.0 / (2.0 - u * alpha)).powf(1.0 / (eta + 1.0))
        }
    };
    let b1 = spread(1.0 + 2.0 * (y1 - yl) / (y2 - y1));
    let b2 = spread(1.0 + 2.0 * (yu - y2) / (y2 - y1));
    (
        0.5 * ((y1 + y2) - b1 * (y2 - y1)),
        0.5 * ((y1 + y2) + b2 * (y2 - y1)),
    )
}

/// Bounded polynomial mutation of one value `y` within `[yl, yu]` (span > 0)
/// for the uniform draw `u`, before any clamp: the step δ = (y′ − y)/span has
/// density ∝ (1 − |δ|)^η on each side, truncated at the bound, each side
/// drawn with probability ½ (u below or above ½).
pub fn mutation_step(y: f64, yl: f64, yu: f64, eta: f64, u: f64) -> f64 {
    let span = yu - yl;
    let (d1, d2) = ((y - yl) / span, (yu - y) / span);
    let pow = 1.0 / (eta + 1.0);
    let dq = if u < 0.5 {
        let v = 2.0 * u + (1.0 - 2.0 * u) * (1.0 - d1).powf(eta + 1.0);
        v.powf(pow) - 1.0
    } else {
        let v = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * (1.0 - d2).powf(eta + 1.0);
        1.0 - v.powf(pow)
    };
    y + dq * span
}

/// Polynomial mutation in place within `[lo, hi]`, each variable with probability `prob`.
pub fn polynomial_mutation(
    rng: &mut Pcg64,
    x: &mut [f64],
    lo: &[f64],
    hi: &[f64],
    eta: f64,
    prob: f64,
) {
    for i in 0..x.len() {
        if rng.random::<f64>() >= prob {
            continue;
        }
        let (yl, yu) = (lo[i], hi[i]);
        let span = yu - yl;
        if span <= 0.0 {
            continue;
        }
        let u = rng.random::<f64>();
        // The clamp only catches rounding.
        x[i] = mutation_step(x[i], yl, yu, eta, u).clamp(yl, yu);
    }
}

/// A uniformly random point within the bounds.
pub fn random_point(rng: &mut Pcg64, lo: &[f64], hi: &[f64]) -> Vec<f64> {
    lo.iter()
        .zip(hi)
        .map(|(l, h)| l + rng.random::<f64>() * (h - l))
        .collect()
}

/// Binary tournament: two random contestants, `better(a, b)` says whether a wins.
pub fn tournament(rng: &mut Pcg64, n: usize, better: impl Fn(usize, usize) -> bool) -> usize {
    let a = rng.random_range(0..n);
    let b = rng.random_range(0..n);
    if better(b, a) {
        b
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// Kolmogorov–Smirnov distance of a sample from a distribution function.
    fn ks(mut sample: Vec<f64>, cdf: impl Fn(f64) -> f64) -> f64 {
        sample.sort_by(f64::total_cmp);
        let n = sample.len() as f64;
        sample
            .iter()
            .enumerate()
            .map(|(i, &x)| {
                let f = cdf(x);
                (f - i as f64 / n).abs().max((f - (i + 1) as f64 / n).abs())
            })
            .fold(0.0, f64::max)
    }

    /// Deb and Agrawal's SBX spread distribution P(β ≤ b), untruncated.
    fn spread_cdf(b: f64, eta: f64) -> f64 {
        if b <= 1.0 {
            0.5 * b.powf(eta + 1.0)
        } else {
            1.0 - 0.5 * b.powf(-(eta + 1.0))
        }
    }

    // KS critical distance at the 1 % level for the sample size below.
    const N: usize = 20_000;
    fn critical() -> f64 {
        1.63 / (N as f64).sqrt()
    }

    #[test]
    fn sbx_children_follow_the_truncated_spread_distribution_of_their_eta() {
        let mut rng = Pcg64::seed_from_u64(1);
        // Parents far from the bounds, and parents near the lower one, where
        // the truncation (β at most 1 + 2(y1 − yl)/(y2 − y1) = 1.5) shapes it.
        for (y1, y2) in [(0.4f64, 0.6f64), (0.02, 0.1)] {
            let (yl, yu) = (0.0, 1.0);
            let beta_max = 1.0 + 2.0 * (y1 - yl) / (y2 - y1);
            let eta = 15.0;
            let mut betas = Vec::with_capacity(N);
            for _ in 0..N {
                let u = rng.random::<f64>();
                let (c1, c2) = sbx_pair(y1, y2, yl, yu, eta, u);
                // Within the bounds before any clamp.
                assert!(c1 >= yl && c2 <= yu, "({y1}, {y2}) u {u}: {c1}, {c2}");
                betas.push((y1 + y2 - 2.0 * c1) / (y2 - y1));
            }
            let truncated =
                |e: f64| move |b: f64| spread_cdf(b.min(beta_max), e) / spread_cdf(beta_max, e);
            let d = ks(betas.clone(), truncated(eta));
            assert!(d < critical(), "({y1}, {y2}): KS {d:.4} against η = 15");
            // A wrong η would be seen: the same sample against η 10 and 20.
            for wrong in [10.0, 20.0] {
                let d = ks(betas.clone(), truncated(wrong));
                assert!(
                    d > 3.0 * critical(),
                    "({y1}, {y2}): KS {d:.4} against η = {wrong}"
                );
            }
        }
        // The extreme draws reach the bounds exactly, not past them.
        let (c1, _) = sbx_pair(0.02, 0.1, 0.0, 1.0, 15.0, 1.0 - 1e-16);
        assert!((0.0..1e-12).contains(&c1), "{c1}");
    }

    #[test]
    fn mutation_steps_follow_the_truncated_polynomial_distribution() {
        let mut rng = Pcg64::seed_from_u64(2);
        let eta = 20.0;
        for y in [0.5f64, 0.03, 0.97] {
            let (d1, d2) = (y, 1.0 - y);
            // Density ∝ (1 − |δ|)^η on [−d1, 0] and [0, d2], each side ½.
            let cdf = |e: f64, d: f64| {
                let (c1, c2) = ((1.0 - d1).powf(e + 1.0), (1.0 - d2).powf(e + 1.0));
                if d <= 0.0 {
                    0.5 * ((1.0 + d).powf(e + 1.0) - c1) / (1.0 - c1)
                } else {
                    0.5 + 0.5 * (1.0 - (1.0 - d).powf(e + 1.0)) / (1.0 - c2)
                }
            };
            let mut steps = Vec::with_capacity(N);
            for _ in 0..N {
                let u = rng.random::<f64>();
                let m = mutation_step(y, 0.0, 1.0, eta, u);
                assert!((0.0..=1.0).contains(&m), "y {y} u {u}: {m}");
                steps.push(m - y);
            }
            let d = ks(steps.clone(), |d| cdf(eta, d));
            assert!(d < critical(), "y {y}: KS {d:.4} against η = 20");
            for wrong in [14.0, 28.0] {
                let d = ks(steps.clone(), |d| cdf(wrong, d));
                assert!(d > 3.0 * critical(), "y {y}: KS {d:.4} against η = {wrong}");
            }
        }
    }

    #[test]
    fn mutation_at_a_bound_stays_there_or_moves_inwards() {
        let mut rng = Pcg64::seed_from_u64(2);
        for _ in 0..1000 {
            let mut x = vec![1.0];
            polynomial_mutation(&mut rng, &mut x, &[0.0], &[1.0], 20.0, 1.0);
            assert!(x[0] <= 1.0 && x[0] >= 0.0);
        }
    }
}
