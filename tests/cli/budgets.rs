//! Budgets that stop (`termination:`) and the random-search control, end to
//! end: a run that stops is the full run's first generations bit for bit and
//! stops where the rule, re-read from its own results, says; the same on one
//! and two threads and in shards; the random search has fronts, comparisons
//! and a place in the distance section; the report says where runs stopped.

use std::collections::BTreeMap;
use std::path::Path;

use suspension_lab::optim::terminate::{stop_generation, Termination};
use suspension_lab::results::Table;

use crate::common::{bin, parquet, root, run, write};

/// Two variants on the paper's road with the same seeds: `full` at the
/// budget, `stopping` with a termination rule; both beside a random search
/// at NSGA-II's budget, with a coarse reference front.
const SPEC: &str = r#"
extends: paper.yaml
name: budgets
algorithms:
  - nsga2: {population: 16, generations: 40}
  - random_search: {evaluations: 656, batch: 64}
seeds: [1, 2, 3]
validation: null
variants:
  full:
    roads: [paper_road]
    reference: {grid: 3}
  stopping:
    roads: [paper_road]
    algorithms:
      - nsga2: {population: 16, generations: 40, termination: {hv_tol: 0.002, window: 4}}
      - random_search: {evaluations: 656, batch: 64}
"#;

const RULE: Termination = Termination {
    hv_tol: 0.002,
    window: 4,
};

fn folder() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        root().join("experiments/paper.yaml"),
        dir.path().join("paper.yaml"),
    )
    .unwrap();
    write(dir.path(), "budgets.yaml", SPEC);
    dir
}

/// Each run's `(generation, evaluations, hypervolume)` rows by (variant, algorithm, seed).
type Histories = BTreeMap<(String, String, i64), Vec<(i64, i64, f64)>>;

fn histories(results: &Path) -> Histories {
    let t = Table::read_parquet(&results.join("generations.parquet")).unwrap();
    let (v, a, s) = (
        t.str("variant").unwrap(),
        t.str("algorithm").unwrap(),
        t.i64("seed").unwrap(),
    );
    let (g, e, h) = (
        t.i64("generation").unwrap(),
        t.i64("evaluations").unwrap(),
        t.f64("hypervolume").unwrap(),
    );
    let mut out = Histories::new();
    for i in 0..t.height() {
        out.entry((v[i].clone(), a[i].clone(), s[i]))
            .or_default()
            .push((g[i], e[i], h[i]));
    }
    out
}

#[test]
fn a_stopped_run_is_the_full_runs_beginning_and_stops_where_its_rule_says() {
    let dir = folder();
    let out = run(dir.path(), &["run", "budgets.yaml", "--quiet"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let results = dir.path().join("results/budgets");
    let runs = histories(&results);
    let mut early = 0;
    for seed in 1..=3 {
        let full = &runs[&("full".into(), "nsga2".into(), seed)];
        let stopped = &runs[&("stopping".into(), "nsga2".into(), seed)];
        assert_eq!(full.len(), 41, "the budget's 40 generations and the first");
        // The same seed and problem: the stopped run is the full one's beginning.
        assert_eq!(stopped[..], full[..stopped.len()], "seed {seed}");
        // It stopped where the rule, applied to the full run's hypervolumes, says.
        let hv: Vec<f64> = full.iter().map(|r| r.2).collect();
        let at = stop_generation(RULE, &hv).unwrap();
        assert_eq!(stopped.len(), at + 1, "seed {seed}");
        early += usize::from(at < 40);
    }
    assert!(
        early > 0,
        "no seed stopped early: the test would not see a stop"
    );
    // `stopped_at` in selected.parquet is each run's last generation.
    let sel = Table::read_parquet(&results.join("selected.parquet")).unwrap();
    let (v, a, s, at) = (
        sel.str("variant").unwrap(),
        sel.str("algorithm").unwrap(),
        sel.i64("seed").unwrap(),
        sel.i64("stopped_at").unwrap(),
    );
    for i in 0..sel.height() {
        let h = &runs[&(v[i].clone(), a[i].clone(), s[i])];
        assert_eq!(at[i], h.last().unwrap().0, "{} {} {}", v[i], a[i], s[i]);
    }
    // The random search: 656 draws in batches of 64, its last short, a front
    // in fronts.parquet and comparisons against NSGA-II.
    let rs = &runs[&("full".into(), "random_search".into(), 1)];
    let evals: Vec<i64> = rs.iter().map(|r| r.1).collect();
    assert_eq!(evals.len(), 11);
    assert_eq!((evals[0], evals[9], evals[10]), (64, 640, 656), "{evals:?}");
    assert!(
        rs.windows(2).all(|w| w[1].2 >= w[0].2),
        "an archive only gains"
    );
    let fronts = Table::read_parquet(&results.join("fronts.parquet")).unwrap();
    assert!(fronts
        .str("algorithm")
        .unwrap()
        .iter()
        .any(|a| a == "random_search"));
    let cmp = Table::read_parquet(&results.join("comparisons.parquet")).unwrap();
    let pairs: Vec<(String, String)> = cmp
        .str("algorithm_a")
        .unwrap()
        .iter()
        .cloned()
        .zip(cmp.str("algorithm_b").unwrap().iter().cloned())
        .collect();
    assert!(
        pairs
            .iter()
            .any(|p| p == &("nsga2".to_string(), "random_search".to_string())),
        "{pairs:?}"
    );
    // The report says where runs stopped, and measures a setting on the
    // full-budget runs in the distance section, beside the random search.
    let report = std::fs::read_to_string(dir.path().join("reports/budgets/report.md")).unwrap();
    assert!(
        report.contains("| stopped at generation: median (range) | budget used: mean (largest) |"),
        "{report}"
    );
    assert!(report.contains("hv_tol 2e-3, window 4"), "{report}");
    assert!(report.contains("| random search |"), "{report}");
    // NSGA-II measured against the control's median final front.
    assert!(
        report.contains("the random search's median final front"),
        "{report}"
    );
    assert!(
        report.contains("Measured on these runs, `termination:")
            || report.contains("No setting tried"),
        "{report}"
    );
}

#[test]
fn stopping_is_the_same_on_one_and_two_threads_and_in_shards() {
    let plain = folder();
    let o = bin(plain.path())
        .args(["run", "budgets.yaml", "--quiet"])
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let one = parquet(&plain.path().join("results/budgets"));
    let two = folder();
    let o = bin(two.path())
        .args(["run", "budgets.yaml", "--quiet"])
        .env("RAYON_NUM_THREADS", "2")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(one, parquet(&two.path().join("results/budgets")));
    let sharded = folder();
    for i in 0..3 {
        let s = format!("{i}/3");
        let out = run(sharded.path(), &["run", "budgets.yaml", "--shard", &s]);
        assert_eq!(out.code, 0, "{}", out.stderr);
    }
    let out = run(sharded.path(), &["merge", "budgets.yaml"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let merged = parquet(&sharded.path().join("results/budgets"));
    for ((name, a), (_, b)) in one.iter().zip(&merged) {
        assert!(a == b, "{name} differs after 3 shards and a merge");
    }
}

#[test]
fn bad_termination_and_random_search_blocks_are_named() {
    let dir = folder();
    for (block, field, expected) in [
        (
            "nsga2: {population: 16, generations: 40, termination: {hv_tol: -1, window: 4}}",
            "termination.hv_tol",
            "non-negative",
        ),
        (
            "nsga2: {population: 16, generations: 40, termination: {hv_tol: 0.001, window: 41}}",
            "termination.window",
            "1 to the generations (40)",
        ),
        (
            "nsga2: {population: 16, generations: 40, termination: {hv_tol: 0.001}}",
            "window",
            "missing field",
        ),
        (
            "random_search: {evaluations: 0}",
            "evaluations",
            "at least 1",
        ),
        (
            "random_search: {evaluations: 100, termination: {hv_tol: 0.001, window: 4}}",
            "termination",
            "unknown field",
        ),
    ] {
        let spec = format!("extends: paper.yaml\nname: bad\nalgorithms:\n  - {block}\n");
        write(dir.path(), "bad.yaml", &spec);
        let out = run(dir.path(), &["run", "bad.yaml", "--quiet"]);
        assert_eq!(out.code, 2, "{block}: {}", out.stderr);
        assert!(
            out.stderr.contains("bad.yaml")
                && out.stderr.contains(field)
                && out.stderr.contains(expected),
            "{block}: {}",
            out.stderr
        );
        assert!(!out.stderr.contains("panicked"), "{}", out.stderr);
    }
}

#[test]
fn every_committed_study_is_estimated_within_the_default_work_limit() {
    // The studies the README and CI run must start without --max-hours on a
    // machine like this one. The estimate is measured on the machine as it
    // is, so it grows with the load: robust.yaml, the longest, is about
    // 14 min here when idle and was 25 min while CI ran the other tests
    // beside it. What must hold is the default limit itself.
    let root = crate::common::root();
    for spec in [
        "experiments/paper.yaml",
        "experiments/quick.yaml",
        "experiments/algorithms.yaml",
        "experiments/robust.yaml",
        "experiments/termination.yaml",
        "experiments/validate.yaml",
        "experiments/examples/small_car.yaml",
    ] {
        let exp = suspension_lab::spec::Experiment::load(&root.join(spec), &[]).unwrap();
        let e = suspension_lab::runner::estimate(&exp).unwrap();
        let hours = e.seconds() / 3600.0;
        assert!(
            hours < suspension_lab::runner::work::DEFAULT_MAX_HOURS,
            "{spec}: {} estimated",
            e.line()
        );
        assert!(e.seconds() > 0.0, "{spec}: no work estimated");
    }
}
