//! The optimisers' own work, apart from the evaluations they drive: one
//! generation of NSGA-II, NSGA-III and the weighted-sum GA (sorting, crowding
//! or niching, variation, survival and the per-generation hypervolume) at the
//! paper's population of 150 with 3 objectives, on a problem that costs next
//! to nothing to evaluate.

use std::sync::atomic::AtomicBool;

use divan::Bencher;
use suspension_lab::optim::hypervolume::hypervolume;
use suspension_lab::optim::nsga2::{self, GaParams};
use suspension_lab::optim::nsga3::{self, Nsga3Params};
use suspension_lab::optim::weighted_sum::{self, WeightedSumParams};
use suspension_lab::optim::{Control, Evaluation, Problem};

fn main() {
    divan::main();
}

/// DTLZ2 with 4 variables and 3 objectives, evaluated inline on this thread.
struct Cheap;

impl Problem for Cheap {
    fn n_var(&self) -> usize {
        4
    }
    fn n_obj(&self) -> usize {
        3
    }
    fn lower(&self) -> Vec<f64> {
        vec![0.0; 4]
    }
    fn upper(&self) -> Vec<f64> {
        vec![1.0; 4]
    }
    fn evaluate(&self, xs: &[Vec<f64>]) -> Vec<Evaluation> {
        use std::f64::consts::FRAC_PI_2;
        xs.iter()
            .map(|x| {
                let g: f64 = x[2..].iter().map(|v| (v - 0.5).powi(2)).sum();
                let (a, b) = (x[0] * FRAC_PI_2, x[1] * FRAC_PI_2);
                let f = vec![
                    (1.0 + g) * a.cos() * b.cos(),
                    (1.0 + g) * a.cos() * b.sin(),
                    (1.0 + g) * a.sin(),
                ];
                Evaluation {
                    objectives: f,
                    violations: vec![0.0],
                }
            })
            .collect()
    }
}

const GENERATIONS: usize = 20;

/// 20 generations of NSGA-II at population 150 (divide by 20 for one generation).
#[divan::bench]
fn nsga2_20_generations_population_150(bencher: Bencher) {
    let stop = AtomicBool::new(false);
    let params = GaParams::new(150, GENERATIONS);
    bencher.bench(|| nsga2::run(&Cheap, &params, 1, &mut Control::new(&stop)).unwrap());
}

/// The same for the weighted-sum GA (15 weight vectors of 10).
#[divan::bench]
fn weighted_sum_20_generations_population_150(bencher: Bencher) {
    let stop = AtomicBool::new(false);
    let params = WeightedSumParams::new(150, GENERATIONS);
    bencher.bench(|| weighted_sum::run(&Cheap, &params, 1, &mut Control::new(&stop)).unwrap());
}

/// The same for NSGA-III (136 reference directions).
#[divan::bench]
fn nsga3_20_generations_population_150(bencher: Bencher) {
    let stop = AtomicBool::new(false);
    let params = Nsga3Params::new(150, GENERATIONS);
    bencher.bench(|| nsga3::run(&Cheap, &params, 1, &mut Control::new(&stop)).unwrap());
}

/// Exact 3-D hypervolume of 150 mutually non-dominated points (a sphere octant).
#[divan::bench]
fn hypervolume_150_points_3d() -> f64 {
    let pts: Vec<Vec<f64>> = (0..150)
        .map(|i| {
            let (a, b) = (
                (i as f64 * 0.618_034).fract() * std::f64::consts::FRAC_PI_2,
                (i as f64 * 0.754_878).fract() * std::f64::consts::FRAC_PI_2,
            );
            vec![a.cos() * b.cos(), a.cos() * b.sin(), a.sin()]
        })
        .collect();
    hypervolume(divan::black_box(&pts), &[1.1, 1.1, 1.1])
}
