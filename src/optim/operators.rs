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
        let (yl, yu) = (lo[i], hi[i]);
        let u = rng.random::<f64>();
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
        let mut v1 = (0.5 * ((y1 + y2) - b1 * (y2 - y1))).clamp(yl, yu);
        let mut v2 = (0.5 * ((y1 + y2) + b2 * (y2 - y1))).clamp(yl, yu);
        if rng.random::<f64>() < 0.5 {
            std::mem::swap(&mut v1, &mut v2);
        }
        c1[i] = v1;
        c2[i] = v2;
    }
    (c1, c2)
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
        let y = x[i];
        let (d1, d2) = ((y - yl) / span, (yu - y) / span);
        let u = rng.random::<f64>();
        let pow = 1.0 / (eta + 1.0);
        let dq = if u < 0.5 {
            let v = 2.0 * u + (1.0 - 2.0 * u) * (1.0 - d1).powf(eta + 1.0);
            v.powf(pow) - 1.0
        } else {
            let v = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * (1.0 - d2).powf(eta + 1.0);
            1.0 - v.powf(pow)
        };
        x[i] = (y + dq * span).clamp(yl, yu);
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

    #[test]
    fn children_stay_in_bounds_and_centre_on_the_parents() {
        let mut rng = Pcg64::seed_from_u64(1);
        let (lo, hi) = (vec![0.0; 3], vec![1.0; 3]);
        let (p1, p2) = (vec![0.2, 0.4, 0.9], vec![0.3, 0.8, 0.1]);
        let mut mean = [0.0; 3];
        let n = 20_000;
        for _ in 0..n {
            let (mut c1, c2) = sbx(&mut rng, &p1, &p2, &lo, &hi, 15.0, 1.0);
            polynomial_mutation(&mut rng, &mut c1, &lo, &hi, 20.0, 1.0 / 3.0);
            for (i, (a, b)) in c1.iter().zip(&c2).enumerate() {
                assert!((0.0..=1.0).contains(a) && (0.0..=1.0).contains(b));
                mean[i] += (a + b) / (2.0 * n as f64);
            }
        }
        // SBX preserves the parents' mean in expectation (away from the bounds).
        for i in 0..3 {
            assert!((mean[i] - (p1[i] + p2[i]) / 2.0).abs() < 0.01, "{mean:?}");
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
