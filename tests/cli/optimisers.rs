//! The optimisers on problems with known fronts: hypervolume targets, the
//! weighted sum's known blind spot, constraint handling, determinism.

use std::sync::atomic::AtomicBool;

use suspension_lab::optim::hypervolume::hypervolume;
use suspension_lab::optim::nsga2::{self, GaParams};
use suspension_lab::optim::nsga3::{self, Nsga3Params};
use suspension_lab::optim::pareto::{dominates, igd};
use suspension_lab::optim::weighted_sum::{self, WeightedSumParams};
use suspension_lab::optim::{Control, Evaluation, Problem, RunResult};
use suspension_lab::problems::benchmark::{Benchmark, BenchmarkKind};

fn control(stop: &AtomicBool) -> Control<'_> {
    Control::new(stop)
}

fn nsga2_run(p: &dyn Problem, pop: usize, gens: usize, seed: u64) -> RunResult {
    let stop = AtomicBool::new(false);
    nsga2::run(p, &GaParams::new(pop, gens), seed, &mut control(&stop)).unwrap()
}

fn front_objectives(r: &RunResult) -> Vec<Vec<f64>> {
    r.front.iter().map(|i| i.eval.objectives.clone()).collect()
}

#[test]
fn nsga2_reaches_the_hypervolume_targets_on_known_fronts() {
    // Population 100, 250 generations, mean over 5 seeds, reference 1.1.
    for (kind, target) in [
        (BenchmarkKind::Zdt1, 0.865),
        (BenchmarkKind::Zdt2, 0.530),
        (BenchmarkKind::Zdt3, 1.320),
        (BenchmarkKind::Dtlz2, 0.70),
    ] {
        let p = Benchmark::standard(kind);
        let reference = vec![1.1; p.n_obj];
        let mut hvs = Vec::new();
        let mut igds = Vec::new();
        for seed in 1..=5 {
            let r = nsga2_run(&p, 100, 250, seed);
            let f = front_objectives(&r);
            hvs.push(hypervolume(&f, &reference));
            igds.push(igd(&f, &p.true_front(500)));
        }
        let mean = hvs.iter().sum::<f64>() / 5.0;
        let mean_igd = igds.iter().sum::<f64>() / 5.0;
        eprintln!("{kind:?}: mean hypervolume {mean:.4} (target {target}), mean IGD {mean_igd:.4}");
        assert!(
            mean >= target,
            "{kind:?}: mean hypervolume {mean:.4} below {target} ({hvs:?})"
        );
        // A 100-point front on the 3-D sphere cannot get closer than about 0.06.
        let igd_bound = if kind == BenchmarkKind::Dtlz2 {
            0.1
        } else {
            0.01
        };
        assert!(mean_igd < igd_bound, "{kind:?}: IGD {mean_igd}");
    }
}

#[test]
fn weighted_sum_finds_convex_minima_and_misses_non_convex_fronts() {
    // ZDT1 is convex: every weight vector's minimum lies on the true front, and
    // the weighted-sum front spreads along it.
    let p = Benchmark::standard(BenchmarkKind::Zdt1);
    let stop = AtomicBool::new(false);
    let mut params = WeightedSumParams::new(90, 300);
    params.own.weights = Some(vec![vec![0.8, 0.2], vec![0.5, 0.5], vec![0.2, 0.8]]);
    let r = weighted_sum::run(&p, &params, 4, &mut control(&stop)).unwrap();
    // The population is the weight vectors' sub-populations in order, each best first.
    let bests = r.population.chunks(30).map(|c| &c[0]);
    for (ind, w) in bests.zip(params.own.weights.as_ref().unwrap()) {
        // On f2 = 1 − √f1 the minimum of w1 f1 + w2 f2 is at f1 = (w2 / 2 w1)², capped at 1.
        let f1_star = ((w[1] / (2.0 * w[0])).powi(2)).min(1.0);
        let f = &ind.eval.objectives;
        assert!(
            (f[0] - f1_star).abs() < 0.02,
            "weights {w:?}: f1 {} vs {f1_star}",
            f[0]
        );
        assert!(
            (f[1] - (1.0 - f[0].sqrt())).abs() < 0.01,
            "off the front: {f:?}"
        );
    }
    // ZDT2 is concave: a weighted sum only ever finds its two ends, whatever the weights.
    let p = Benchmark::standard(BenchmarkKind::Zdt2);
    let r = weighted_sum::run(
        &p,
        &WeightedSumParams::new(100, 250),
        5,
        &mut control(&stop),
    )
    .unwrap();
    for f in r.selectable.iter().map(|i| &i.eval.objectives) {
        assert!(
            f[0] < 0.05 || f[0] > 0.95,
            "an interior point of the concave front: {f:?}"
        );
    }
    let nsga = nsga2_run(&p, 100, 250, 5);
    let interior = front_objectives(&nsga)
        .iter()
        .filter(|f| f[0] > 0.2 && f[0] < 0.8)
        .count();
    assert!(
        interior > 20,
        "NSGA-II should cover the interior, found {interior}"
    );
}

/// BNH (Binh & Korn): two objectives, two constraints, a known front.
struct Bnh;

impl Problem for Bnh {
    fn n_var(&self) -> usize {
        2
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn lower(&self) -> Vec<f64> {
        vec![0.0, 0.0]
    }
    fn upper(&self) -> Vec<f64> {
        vec![5.0, 3.0]
    }
    fn evaluate(&self, xs: &[Vec<f64>]) -> Vec<Evaluation> {
        xs.iter()
            .map(|x| {
                let f1 = 4.0 * x[0] * x[0] + 4.0 * x[1] * x[1];
                let f2 = (x[0] - 5.0).powi(2) + (x[1] - 5.0).powi(2);
                let g1 = (x[0] - 5.0).powi(2) + x[1] * x[1] - 25.0;
                let g2 = 7.7 - ((x[0] - 8.0).powi(2) + (x[1] + 3.0).powi(2));
                Evaluation {
                    objectives: vec![f1, f2],
                    violations: vec![g1.max(0.0), g2.max(0.0)],
                }
            })
            .collect()
    }
    fn reference_point(&self) -> Vec<f64> {
        vec![140.0, 50.0]
    }
}

/// A problem whose constraint can never hold: violation 1 + x².
struct Impossible;

impl Problem for Impossible {
    fn n_var(&self) -> usize {
        1
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn lower(&self) -> Vec<f64> {
        vec![-1.0]
    }
    fn upper(&self) -> Vec<f64> {
        vec![1.0]
    }
    fn evaluate(&self, xs: &[Vec<f64>]) -> Vec<Evaluation> {
        xs.iter()
            .map(|x| Evaluation {
                objectives: vec![x[0], -x[0]],
                violations: vec![1.0 + x[0] * x[0]],
            })
            .collect()
    }
}

#[test]
fn constraints_are_respected_and_impossible_problems_do_not_fail() {
    // BNH's front: x1 = x2 = t on [0, 3] (f1 = 8t², f2 = 2(t − 5)²), then x2 = 3,
    // x1 on [3, 5] (f1 = 4x1² + 36, f2 = (x1 − 5)² + 4). No point may lie below
    // it; the median point lies within 0.1 % of f2's range (50) above it, nine
    // in ten within 1 %, every one within 3 % (a few stragglers of a front of
    // 100 remain after 250 generations: seeds 1–9 reach at most 2.4 %).
    for seed in 1..=9 {
        let r = nsga2_run(&Bnh, 100, 250, seed);
        assert!(r.front.len() > 50);
        let mut gaps: Vec<f64> = r
            .front
            .iter()
            .map(|ind| {
                assert!(ind.eval.feasible(), "{ind:?}");
                let (f1, f2) = (ind.eval.objectives[0], ind.eval.objectives[1]);
                let true_f2 = if f1 <= 72.0 {
                    2.0 * ((f1 / 8.0).sqrt() - 5.0).powi(2)
                } else {
                    (((f1 - 36.0) / 4.0).sqrt() - 5.0).powi(2) + 4.0
                };
                assert!(
                    f2 > true_f2 - 1e-9,
                    "below the BNH front: f = ({f1}, {f2}), front f2 = {true_f2}"
                );
                f2 - true_f2
            })
            .collect();
        gaps.sort_by(f64::total_cmp);
        let (median, p90, worst) = (
            gaps[gaps.len() / 2],
            gaps[gaps.len() * 9 / 10],
            gaps[gaps.len() - 1],
        );
        assert!(
            median < 0.05 && p90 < 0.5 && worst < 1.5,
            "seed {seed}: gaps above the BNH front median {median}, 90 % {p90}, worst {worst}"
        );
    }
    let r = nsga2_run(&Impossible, 20, 30, 1);
    assert!(!r.front.is_empty());
    for ind in &r.front {
        assert!(!ind.eval.feasible());
        assert!(
            ind.x[0].abs() < 0.05,
            "least violating design is x = 0, got {}",
            ind.x[0]
        );
    }
    let stop = AtomicBool::new(false);
    let ws = weighted_sum::run(
        &Impossible,
        &WeightedSumParams::new(20, 30),
        1,
        &mut control(&stop),
    )
    .unwrap();
    assert!(ws.front.iter().all(|i| !i.eval.feasible()));
}

#[test]
fn fronts_are_mutually_non_dominated() {
    let r = nsga2_run(&Benchmark::standard(BenchmarkKind::Zdt3), 60, 60, 2);
    let f = front_objectives(&r);
    for a in &f {
        assert!(!f.iter().any(|b| dominates(b, a)));
    }
}

#[test]
fn a_stop_request_ends_the_run() {
    let stop = AtomicBool::new(true);
    let p = Benchmark::standard(BenchmarkKind::Zdt1);
    assert!(nsga2::run(&p, &GaParams::new(20, 10), 1, &mut control(&stop)).is_err());
}

#[test]
fn same_seed_same_bits_on_one_and_two_threads() {
    let p = Benchmark::standard(BenchmarkKind::Dtlz2);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let a = nsga2_run(&p, 40, 30, 7);
            let stop = AtomicBool::new(false);
            let b = weighted_sum::run(&p, &WeightedSumParams::new(40, 30), 7, &mut control(&stop))
                .unwrap();
            (a.population, a.history, b.population, b.history)
        })
    };
    assert_eq!(run(1), run(2));
    assert_ne!(
        run(1).0,
        nsga2_run(&p, 40, 30, 8).population,
        "a different seed must differ"
    );
}

#[test]
fn nsga3_matches_pymoo_on_dtlz2_plain_and_scaled() {
    // pymoo 0.6.1.5's NSGA-III and NSGA-II on DTLZ2 (3 objectives, 12
    // variables), population 92, 91 Das–Dennis directions (12 partitions), 250
    // generations, 5 seeds, duplicates eliminated, reference point 1.1 × each
    // objective's factor: once as is and once with the objectives scaled by
    // 1, 10 and 100, where NSGA-III's normalisation decides where its niches
    // lie. Figures from tests/data/pymoo_dtlz2.py, kept in pymoo_dtlz2.json.
    let data: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/pymoo_dtlz2.json"),
        )
        .unwrap(),
    )
    .unwrap();
    let mean = |v: &serde_json::Value| {
        let v: Vec<f64> = v
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let stop = AtomicBool::new(false);
    let mut params = Nsga3Params::new(92, 250);
    params.own.partitions = Some(12);
    let mut plain = None;
    for case in data["cases"].as_array().unwrap() {
        let scale: Vec<f64> = case["objective_scale"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let p = Benchmark {
            scale: scale.clone(),
            ..Benchmark::standard(BenchmarkKind::Dtlz2)
        };
        let reference = p.reference_point();
        let volume: f64 = scale.iter().product();
        let (mut h3, mut h2) = (Vec::new(), Vec::new());
        for seed in 1..=5 {
            let r = nsga3::run(&p, &params, seed, &mut control(&stop)).unwrap();
            h3.push(hypervolume(&front_objectives(&r), &reference) / volume);
            h2.push(
                hypervolume(&front_objectives(&nsga2_run(&p, 92, 250, seed)), &reference) / volume,
            );
        }
        let m3 = h3.iter().sum::<f64>() / 5.0;
        let m2 = h2.iter().sum::<f64>() / 5.0;
        let (p3, p2) = (mean(&case["nsga3"]) / volume, mean(&case["nsga2"]) / volume);
        eprintln!(
            "DTLZ2 × {scale:?}, hypervolume / Π factors: NSGA-III {m3:.4} (pymoo {p3:.4}), NSGA-II {m2:.4} (pymoo {p2:.4})"
        );
        assert!(
            (m3 - p3).abs() < 0.003,
            "scale {scale:?}: NSGA-III {m3:.4} against pymoo's {p3:.4}: {h3:?}"
        );
        assert!(
            (m2 - p2).abs() < 0.01,
            "scale {scale:?}: NSGA-II {m2:.4} against pymoo's {p2:.4}: {h2:?}"
        );
        assert!(
            m3 > m2 + 0.02,
            "NSGA-III must beat NSGA-II on DTLZ2: {m3:.4} vs {m2:.4}"
        );
        // Normalised, NSGA-III's niches do not care about the scale.
        match plain {
            None => plain = Some(m3),
            Some(m) => assert!((m3 - m).abs() < 0.003, "scaled {m3:.4}, plain {m:.4}"),
        }
    }
}
