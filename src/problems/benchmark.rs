//! ZDT1–3 (Zitzler, Deb & Thiele 2000) and DTLZ2 (Deb et al. 2002): problems
//! whose true Pareto fronts are known.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::optim::{Evaluation, Problem};

/// Which benchmark problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BenchmarkKind {
    /// Convex front `f2 = 1 − √f1`.
    Zdt1,
    /// Non-convex front `f2 = 1 − f1²`.
    Zdt2,
    /// Disconnected front.
    Zdt3,
    /// The positive octant of the unit sphere.
    Dtlz2,
}

/// A benchmark problem of a given size.
#[derive(Debug, Clone, PartialEq)]
pub struct Benchmark {
    /// The problem.
    pub kind: BenchmarkKind,
    /// Number of variables (ZDT: 30, DTLZ2: 12 by default).
    pub n_var: usize,
    /// Number of objectives (ZDT: 2, DTLZ2: 3 by default).
    pub n_obj: usize,
    /// Factor each objective is multiplied by (`objective_scale`); empty: all 1.
    pub scale: Vec<f64>,
}

impl Benchmark {
    /// The problem at its standard size.
    pub fn standard(kind: BenchmarkKind) -> Self {
        match kind {
            BenchmarkKind::Dtlz2 => Benchmark {
                kind,
                n_var: 12,
                n_obj: 3,
                scale: Vec::new(),
            },
            _ => Benchmark {
                kind,
                n_var: 30,
                n_obj: 2,
                scale: Vec::new(),
            },
        }
    }

    /// The factor of objective `k` (1 without `objective_scale`).
    pub fn factor(&self, k: usize) -> f64 {
        self.scale.get(k).copied().unwrap_or(1.0)
    }

    /// The objectives of one design, each multiplied by its factor.
    pub fn objectives(&self, x: &[f64]) -> Vec<f64> {
        let mut f = self.raw_objectives(x);
        for (k, v) in f.iter_mut().enumerate() {
            *v *= self.factor(k);
        }
        f
    }

    /// The problem's own objectives of one design, unscaled.
    fn raw_objectives(&self, x: &[f64]) -> Vec<f64> {
        use std::f64::consts::PI;
        match self.kind {
            BenchmarkKind::Zdt1 | BenchmarkKind::Zdt2 | BenchmarkKind::Zdt3 => {
                let f1 = x[0];
                let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / (x.len() - 1) as f64;
                let r = f1 / g;
                let h = match self.kind {
                    BenchmarkKind::Zdt1 => 1.0 - r.sqrt(),
                    BenchmarkKind::Zdt2 => 1.0 - r * r,
                    _ => 1.0 - r.sqrt() - r * (10.0 * PI * f1).sin(),
                };
                vec![f1, g * h]
            }
            BenchmarkKind::Dtlz2 => {
                let m = self.n_obj;
                let g: f64 = x[m - 1..].iter().map(|v| (v - 0.5).powi(2)).sum();
                (0..m)
                    .map(|i| {
                        let mut f = 1.0 + g;
                        for v in &x[..m - 1 - i] {
                            f *= (v * PI / 2.0).cos();
                        }
                        if i > 0 {
                            f *= (x[m - 1 - i] * PI / 2.0).sin();
                        }
                        f
                    })
                    .collect()
            }
        }
    }

    /// The true front's hypervolume against the reference point 1.1 times each
    /// objective's factor ([`Problem::reference_point`]): analytic for DTLZ2
    /// (the cube less the unit-sphere orthant), and by integrating the front's
    /// attainment staircase for ZDT; scaling multiplies it by the factors' product.
    pub fn true_hypervolume(&self) -> f64 {
        let product: f64 = (0..self.n_obj).map(|k| self.factor(k)).product();
        product * self.unscaled_true_hypervolume()
    }

    fn unscaled_true_hypervolume(&self) -> f64 {
        match self.kind {
            BenchmarkKind::Dtlz2 => {
                let m = self.n_obj as i32;
                // Volume of the positive orthant of the unit m-ball.
                let ball = std::f64::consts::PI.powf(m as f64 / 2.0) / gamma_half_integer(m + 2);
                1.1f64.powi(m) - ball / 2f64.powi(m)
            }
            _ => {
                // ∫ (1.1 − g(f1)) df1 over [0, 1.1], g the running minimum of the
                // front's f2 (the attainment staircase; ZDT3's front has gaps).
                let n = 200_000;
                let h = |f1: f64| match self.kind {
                    BenchmarkKind::Zdt1 => 1.0 - f1.sqrt(),
                    BenchmarkKind::Zdt2 => 1.0 - f1 * f1,
                    _ => 1.0 - f1.sqrt() - f1 * (10.0 * std::f64::consts::PI * f1).sin(),
                };
                let dx = 1.0 / n as f64;
                let mut g = f64::INFINITY;
                let mut area = 0.0;
                for i in 0..n {
                    g = g.min(h((i as f64 + 0.5) * dx));
                    area += (1.1 - g) * dx;
                }
                area + 0.1 * (1.1 - g)
            }
        }
    }

    /// Points on the true Pareto front, about `n` of them, for IGD (scaled as
    /// the objectives are).
    pub fn true_front(&self, n: usize) -> Vec<Vec<f64>> {
        let mut front = self.unscaled_true_front(n);
        for p in &mut front {
            for (k, v) in p.iter_mut().enumerate() {
                *v *= self.factor(k);
            }
        }
        front
    }

    fn unscaled_true_front(&self, n: usize) -> Vec<Vec<f64>> {
        match self.kind {
            BenchmarkKind::Zdt1 => (0..n)
                .map(|i| i as f64 / (n - 1) as f64)
                .map(|f| vec![f, 1.0 - f.sqrt()])
                .collect(),
            BenchmarkKind::Zdt2 => (0..n)
                .map(|i| i as f64 / (n - 1) as f64)
                .map(|f| vec![f, 1.0 - f * f])
                .collect(),
            BenchmarkKind::Zdt3 => {
                let dense = 20 * n;
                let pts: Vec<Vec<f64>> = (0..dense)
                    .map(|i| i as f64 / (dense - 1) as f64)
                    .map(|f| {
                        vec![
                            f,
                            1.0 - f.sqrt() - f * (10.0 * std::f64::consts::PI * f).sin(),
                        ]
                    })
                    .collect();
                let keep = crate::optim::pareto::non_dominated(&pts);
                let step = (keep.len() / n).max(1);
                keep.iter().step_by(step).map(|&i| pts[i].clone()).collect()
            }
            BenchmarkKind::Dtlz2 => {
                let h = ((n as f64).sqrt() as usize).max(2);
                let mut out = Vec::new();
                for w in crate::optim::weighted_sum::simplex_lattice(self.n_obj, h) {
                    let norm = w.iter().map(|v| v * v).sum::<f64>().sqrt();
                    out.push(w.iter().map(|v| v / norm).collect());
                }
                out
            }
        }
    }
}

/// Γ(k/2) for a positive integer k, exactly enough for ball volumes.
fn gamma_half_integer(k: i32) -> f64 {
    let mut g = if k % 2 == 0 {
        1.0
    } else {
        std::f64::consts::PI.sqrt()
    };
    let mut x = if k % 2 == 0 { 1.0 } else { 0.5 };
    while x < k as f64 / 2.0 - 1e-9 {
        g *= x;
        x += 1.0;
    }
    g
}

impl Problem for Benchmark {
    fn n_var(&self) -> usize {
        self.n_var
    }
    fn n_obj(&self) -> usize {
        self.n_obj
    }
    fn lower(&self) -> Vec<f64> {
        vec![0.0; self.n_var]
    }
    fn upper(&self) -> Vec<f64> {
        vec![1.0; self.n_var]
    }
    fn evaluate(&self, xs: &[Vec<f64>]) -> Vec<Evaluation> {
        xs.par_iter()
            .map(|x| Evaluation {
                objectives: self.objectives(x),
                violations: Vec::new(),
            })
            .collect()
    }
    /// 1.1 in every objective, times its factor: the standard point in the
    /// units the scaled objectives are written in.
    fn reference_point(&self) -> Vec<f64> {
        (0..self.n_obj).map(|k| 1.1 * self.factor(k)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn optimal_designs_lie_on_the_true_fronts() {
        for kind in [
            BenchmarkKind::Zdt1,
            BenchmarkKind::Zdt2,
            BenchmarkKind::Zdt3,
        ] {
            let p = Benchmark::standard(kind);
            let mut x = vec![0.0; 30];
            x[0] = 0.25;
            let f = p.objectives(&x);
            let expect = match kind {
                BenchmarkKind::Zdt1 => 1.0 - 0.5,
                BenchmarkKind::Zdt2 => 1.0 - 0.0625,
                _ => 1.0 - 0.5 - 0.25 * (2.5 * std::f64::consts::PI).sin(),
            };
            assert!((f[1] - expect).abs() < 1e-12, "{kind:?}: {f:?}");
        }
        let p = Benchmark::standard(BenchmarkKind::Dtlz2);
        let mut x = vec![0.5; 12];
        x[0] = 0.3;
        x[1] = 0.8;
        let f = p.objectives(&x);
        assert!((f.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn true_hypervolumes_are_the_published_values() {
        for (kind, hv) in [
            (BenchmarkKind::Zdt1, 0.8767),
            (BenchmarkKind::Zdt2, 0.5433),
            (BenchmarkKind::Zdt3, 1.3318),
            (BenchmarkKind::Dtlz2, 0.8074),
        ] {
            let got = Benchmark::standard(kind).true_hypervolume();
            assert!((got - hv).abs() < 2e-4, "{kind:?}: {got}");
        }
        // DTLZ2 with 2 objectives: the square less a quarter disc.
        let b = Benchmark {
            kind: BenchmarkKind::Dtlz2,
            n_var: 11,
            n_obj: 2,
            scale: Vec::new(),
        };
        assert!((b.true_hypervolume() - (1.21 - std::f64::consts::FRAC_PI_4)).abs() < 1e-12);
    }

    #[test]
    fn true_front_hypervolumes() {
        // The published values with reference point 1.1 in every objective.
        for (kind, hv) in [
            (BenchmarkKind::Zdt1, 0.8767),
            (BenchmarkKind::Zdt2, 0.5433),
            (BenchmarkKind::Zdt3, 1.3318),
        ] {
            let p = Benchmark::standard(kind);
            let got = crate::optim::hypervolume::hypervolume(&p.true_front(2000), &[1.1, 1.1]);
            assert!((got - hv).abs() < 2e-3, "{kind:?}: {got}");
        }
    }
}
