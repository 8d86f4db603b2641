//! The reference front against independent derivations: its grid stage
//! against a brute-force enumeration of the same grid on the car, its
//! refinement against a grid twice as fine, and the whole path (spec,
//! search, join, `reference.parquet`, `hv_fraction`, `igd_plus`) on
//! benchmarks whose true fronts are known.

use std::path::Path;

use crate::common::{bin, root};
use suspension_lab::optim::hypervolume::hypervolume;
use suspension_lab::optim::pareto::{dominates, igd_plus};
use suspension_lab::optim::reference::{front_hypervolume, grid_front, grid_only};
use suspension_lab::optim::{Individual, Problem};
use suspension_lab::problems::Benchmark;
use suspension_lab::results::reference::ReferenceSource;
use suspension_lab::results::Results;
use suspension_lab::runner::{car_problem, RoadCache};
use suspension_lab::spec::Experiment;

/// The feasible non-dominated set of every point of an `n`-per-variable grid,
/// enumerated with nested loops and filtered by the quadratic definition.
fn brute_force(p: &dyn Problem, n: usize) -> Vec<Individual> {
    let (lo, hi) = (p.lower(), p.upper());
    let mut xs: Vec<Vec<f64>> = vec![vec![]];
    for d in 0..lo.len() {
        let mut next = Vec::new();
        for x in &xs {
            for i in 0..n {
                let mut y = x.clone();
                y.push(lo[d] + (hi[d] - lo[d]) * i as f64 / (n - 1) as f64);
                next.push(y);
            }
        }
        xs = next;
    }
    let evals = p.evaluate(&xs);
    let all: Vec<Individual> = xs
        .into_iter()
        .zip(evals)
        .map(|(x, eval)| Individual { x, eval })
        .filter(|i| i.eval.feasible())
        .collect();
    all.iter()
        .filter(|i| {
            !all.iter()
                .any(|j| dominates(&j.eval.objectives, &i.eval.objectives))
        })
        .cloned()
        .collect()
}

fn objectives(front: &[Individual]) -> Vec<Vec<f64>> {
    let mut v: Vec<Vec<f64>> = front.iter().map(|i| i.eval.objectives.clone()).collect();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v.dedup();
    v
}

#[test]
fn the_car_grid_is_the_brute_force_front_and_refining_it_beats_a_finer_grid() {
    // The paper's car on class D's expected values: exact objectives, 13 µs a design.
    let exp = Experiment::load(&root().join("experiments/paper.yaml"), &[]).unwrap();
    let v = exp
        .variants
        .iter()
        .find(|v| v.name == "expectation")
        .unwrap();
    let road = RoadCache::default().excitations(&exp, v).unwrap().remove(0);
    let p = car_problem(v.as_car().unwrap(), road);
    let grid = grid_only(&p, 5, &|_| {});
    let brute = brute_force(&p, 5);
    assert!(brute.len() > 20, "a front to compare: {}", brute.len());
    assert_eq!(objectives(&grid), objectives(&brute));
    let refined = grid_front(&p, 5, &|_| {});
    let fine = brute_force(&p, 9);
    let (h5, h9) = (front_hypervolume(&p, &grid), front_hypervolume(&p, &fine));
    assert!(h9 > h5);
    // The refinement of the 5-grid holds at least what the 9-grid (its first
    // halved step everywhere) holds.
    assert!(
        refined.hypervolume >= h9,
        "refined {} < 9-grid {h9}",
        refined.hypervolume
    );
    // Every refined point is feasible and no 9-grid point dominates it.
    for r in &refined.points {
        assert!(r.eval.feasible());
        assert!(!fine
            .iter()
            .any(|f| dominates(&f.eval.objectives, &r.eval.objectives)));
    }
}

fn run_benchmark(dir: &Path, problem: &str, n_var: usize, grid: usize) -> Results {
    let spec = format!(
        "name: refbench\nproblem: {problem}\nn_var: {n_var}\nalgorithms:\n  - nsga2: {{population: 40, generations: 30}}\n  - nsga3: {{population: 40, generations: 30}}\nseeds: [1, 2, 3]\nreference: {{grid: {grid}}}\n"
    );
    std::fs::write(dir.join("refbench.yaml"), spec).unwrap();
    let out = bin(dir).arg("refbench.yaml").output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Results::load(&dir.join("results"), "refbench", "run").unwrap()
}

#[test]
fn on_zdt1_the_reference_lies_on_the_true_front_and_bounds_every_run() {
    let dir = tempfile::tempdir().unwrap();
    let res = run_benchmark(dir.path(), "zdt1", 2, 9);
    assert!(!res.reference.is_empty());
    let truth = Benchmark {
        kind: suspension_lab::problems::benchmark::BenchmarkKind::Zdt1,
        n_var: 2,
        n_obj: 2,
        scale: Vec::new(),
    };
    for r in &res.reference {
        let f = r.scores.objectives(&[]);
        let gap = f[1] - (1.0 - f[0].sqrt());
        // Nothing below the true front; the grid's points on it (x2 = 0: a
        // refinement step in x2 alone is dominated by the point it left). A
        // run's point may sit just above it where no grid point dominates it.
        assert!(gap >= -1e-12, "{f:?} below the true front");
        if r.source == ReferenceSource::Grid {
            assert!(
                gap.abs() < 1e-12 && r.variables[1] == 0.0,
                "{f:?} off the front"
            );
        }
        assert!(r.feasible);
    }
    let hv = res.reference[0].search.hypervolume;
    let pts: Vec<Vec<f64>> = res
        .reference
        .iter()
        .map(|r| r.scores.objectives(&[]))
        .collect();
    assert!((hypervolume(&pts, &[1.1, 1.1]) - hv).abs() < 1e-12);
    let exact = truth.true_hypervolume();
    assert!(hv <= exact + 1e-12, "{hv} above the true front's {exact}");
    assert!(
        hv > exact * (1.0 - 1e-3),
        "{hv} far below {exact}: {:?}",
        res.reference[0].search
    );
    assert!(res
        .reference
        .iter()
        .any(|r| r.source == ReferenceSource::Grid));
    // No run beats the reference, at any generation; the final IGD+ is what
    // the run's front gives against the reference points.
    for g in &res.generations {
        assert!(g.hv_fraction <= 1.0 + 1e-12, "{g:?}");
        assert!((g.hv_fraction - g.hypervolume / hv).abs() < 1e-12);
        assert!(g.igd_plus >= 0.0 && g.igd_plus.is_finite());
    }
    for grp in res.groups() {
        let last = res
            .generations_of(&grp)
            .filter(|g| g.key.seed == 1)
            .max_by_key(|g| g.generation)
            .unwrap();
        let front: Vec<Vec<f64>> = res
            .fronts_of(&grp)
            .filter(|f| f.key.seed == 1 && f.feasible)
            .map(|f| f.scores.objectives(&[]))
            .collect();
        let d = igd_plus(&front, &pts);
        assert!(
            (d - last.igd_plus).abs() < 1e-12,
            "{d} vs {}",
            last.igd_plus
        );
    }
    // The final IGD+ is compared between the algorithms like the other
    // metrics; `hv_fraction` is not, its tests being the hypervolume's.
    assert!(res.comparisons.iter().any(|c| c.metric == "igd_plus"));
    assert!(res.comparisons.iter().all(|c| c.metric != "hv_fraction"));
}

#[test]
fn on_dtlz2_the_reference_lies_on_the_sphere() {
    let dir = tempfile::tempdir().unwrap();
    let res = run_benchmark(dir.path(), "dtlz2", 3, 9);
    for r in &res.reference {
        let f = r.scores.objectives(&[]);
        let norm: f64 = f.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!(norm >= 1.0 - 1e-12, "{f:?} inside the unit sphere");
        if r.source == ReferenceSource::Grid {
            assert!((norm - 1.0).abs() < 1e-12, "{f:?} off the unit sphere");
        }
    }
    let hv = res.reference[0].search.hypervolume;
    let exact = Benchmark::standard(suspension_lab::problems::benchmark::BenchmarkKind::Dtlz2)
        .true_hypervolume();
    assert!(hv <= exact + 1e-12 && hv > exact * 0.99, "{hv} vs {exact}");
}

#[test]
fn a_grid_too_large_or_too_small_is_refused_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (text, needle) in [
        ("reference: {grid: 1}", "at least 2 values per variable"),
        ("reference: {grid: 1000}", "1000^4 grid points"),
        ("reference: {grid: 8, step: 2}", "unknown field `step`"),
    ] {
        let spec = format!("name: t\nproblem: zdt1\nn_var: 4\nalgorithms: [nsga2: {{population: 8, generations: 1}}]\n{text}\n");
        std::fs::write(d.join("bad.yaml"), spec).unwrap();
        let out = bin(d).arg("bad.yaml").output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{text}: {err}");
        assert!(
            err.contains("reference") && err.contains(needle),
            "{text}: {err}"
        );
        assert!(!err.contains("panicked"));
    }
}
