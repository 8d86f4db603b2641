//! The command line's report and drift check: a byte-identical report with
//! real figures, `check` catching a moved figure, damaged results files, the
//! one-objective and no-feasible-seed cases, and the comparisons.

use crate::common::{bin, quick, run};
use suspension_lab::results::Table;

#[test]
fn report_is_byte_identical_and_its_figures_are_real_pictures() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    assert_eq!(run(d, &[s]).code, 0);
    let md = std::fs::read(d.join("reports/quick/report.md")).unwrap();
    assert_eq!(run(d, &["report", s]).code, 0);
    assert_eq!(
        std::fs::read(d.join("reports/quick/report.md")).unwrap(),
        md,
        "same results, same report.md"
    );
    let text = String::from_utf8(md).unwrap();
    for needle in [
        "Table 1",
        "paper: improvement",
        "+19.7 %",
        "Ablation",
        "Reading",
        "ambiguities",
    ] {
        assert!(text.contains(needle), "report.md lacks {needle}");
    }
    let mut figures = 0;
    for e in std::fs::read_dir(d.join("reports/quick")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "png") {
            figures += 1;
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            assert!(
                text.contains(&format!("({name})")),
                "{name} is not embedded in report.md"
            );
            let decoder = png::Decoder::new(std::fs::File::open(&p).unwrap());
            let mut reader = decoder.read_info().unwrap();
            let mut buf = vec![0; reader.output_buffer_size()];
            let info = reader.next_frame(&mut buf).unwrap();
            assert_eq!((info.width, info.height), (1200, 800), "{name}");
            let px = &buf[..info.buffer_size()];
            let non_white = px.chunks(3).filter(|c| c.iter().any(|&v| v < 200)).count();
            assert!(
                non_white > 5_000,
                "{name} is nearly blank ({non_white} dark pixels)"
            );
        }
    }
    assert!(
        figures >= 7,
        "expected figures 3–5, attitude, Pareto, convergence and ablation; found {figures}"
    );
}

#[test]
fn check_fails_when_a_figure_moves() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    assert_eq!(run(d, &[s]).code, 0);
    assert_eq!(run(d, &["check", s]).code, 0);
    let exp = std::fs::read_to_string(d.join("quick.expected.yaml")).unwrap();
    // Move one improvement by 5 percentage points.
    let line = exp
        .lines()
        .find(|l| l.contains("paper_optimized.J1_improvement"))
        .unwrap()
        .to_string();
    let value: f64 = line
        .split("value: ")
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    let moved = line.replace(
        &format!(
            "value: {}",
            line.split("value: ")
                .nth(1)
                .unwrap()
                .split(',')
                .next()
                .unwrap()
                .trim()
        ),
        &format!("value: {}", value + 5.0),
    );
    std::fs::write(d.join("quick.expected.yaml"), exp.replace(&line, &moved)).unwrap();
    let out = run(d, &["check", s]);
    assert_eq!(out.code, 1, "{}", out.stdout);
    let key = line.split(':').next().unwrap();
    assert!(
        out.stdout.contains("DRIFTED") && out.stderr.contains(key),
        "{}\n{}",
        out.stdout,
        out.stderr
    );
}

#[test]
fn a_results_file_without_a_column_is_an_error_naming_file_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    assert_eq!(run(d, &[s, "--quiet"]).code, 0);
    let file = d.join("results/quick/selected.parquet");
    let mut t = Table::read_parquet(&file).unwrap();
    t.columns.retain(|c| c.0 != "J1");
    t.write_parquet(&file).unwrap();
    // Record the new file in the manifest, as a consistent but foreign writer
    // would: past the integrity check, the schema check must name the column.
    let record = |file: &std::path::Path| {
        let m = d.join("results/quick/manifest.json");
        let mut manifest: suspension_lab::results::Manifest =
            serde_json::from_str(&std::fs::read_to_string(&m).unwrap()).unwrap();
        let name = file.file_name().unwrap().to_str().unwrap();
        manifest.sha256.insert(
            name.to_string(),
            suspension_lab::results::manifest::sha256_of(file).unwrap(),
        );
        std::fs::write(&m, manifest.sealed_json()).unwrap();
    };
    record(&file);
    for cmd in ["report", "check"] {
        let out = run(d, &[cmd, s]);
        assert_eq!(out.code, 2, "{cmd}: {}{}", out.stdout, out.stderr);
        assert!(
            out.stderr.contains("selected.parquet")
                && out.stderr.contains("column `J1` is missing"),
            "{cmd}: {}",
            out.stderr
        );
        assert!(!out.stderr.contains("panicked"), "{}", out.stderr);
    }
    // A column of the wrong type, and a manifest that lists a file that is gone.
    let file = d.join("results/quick/generations.parquet");
    let mut t = Table::read_parquet(&file).unwrap();
    for c in &mut t.columns {
        if c.0 == "hypervolume" {
            c.1 = suspension_lab::results::Values::Str(vec!["x".into(); c.1.len()]);
        }
    }
    t.write_parquet(&file).unwrap();
    record(&file);
    let out = run(d, &["check", s]);
    assert!(
        out.code == 2
            && out
                .stderr
                .contains("`hypervolume` has type string, expected f64"),
        "{}",
        out.stderr
    );
    std::fs::remove_file(d.join("results/quick/designs.parquet")).unwrap();
    let out = run(d, &["report", s]);
    assert!(
        out.code == 2 && out.stderr.contains("designs.parquet") && out.stderr.contains("missing"),
        "{}",
        out.stderr
    );
}

#[test]
fn one_objective_with_the_weighted_sum_runs_and_reports() {
    // This used to hang every command: the weight lattice never stopped growing.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let mut child = bin(d)
        .args([
            "run",
            spec.to_str().unwrap(),
            "--set",
            "objectives=[J1]",
            "--set",
            "seeds=[1]",
            "--set",
            "variants={front_rear: {roads: [paper_road]}}",
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > std::time::Duration::from_secs(60) {
            child.kill().unwrap();
            panic!("objectives: [J1] with the weighted-sum GA did not finish in 60 s");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    assert!(status.success());
    let sel = Table::read_parquet(&d.join("results/quick/selected.parquet")).unwrap();
    let algs = sel.str("algorithm").unwrap();
    assert!(algs.iter().any(|a| a == "weighted_sum_ga"));
    assert!(sel
        .f64("J1_improvement")
        .unwrap()
        .iter()
        .all(|v| v.is_finite()));
}

#[test]
fn a_seed_without_a_feasible_design_is_counted_as_k_of_n() {
    // A roll limit no design meets: every run's front is infeasible, so the
    // means have none of the seeds, and the report must say so.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let out = run(
        d,
        &[
            "run",
            spec.to_str().unwrap(),
            "--set",
            "constraints.max_roll=0.001",
            "--set",
            "variants={front_rear: {roads: [paper_road], reference: {grid: 3}}}",
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    // No feasible design on the grid nor in any run: no reference front, and
    // the distances are NaN rather than a division by a zero hypervolume.
    assert!(!d.join("results/quick/reference.parquet").exists());
    let g = Table::read_parquet(&d.join("results/quick/generations.parquet")).unwrap();
    assert!(g.f64("hv_fraction").unwrap().iter().all(|v| v.is_nan()));
    let md = std::fs::read_to_string(d.join("reports/quick/report.md")).unwrap();
    assert!(md.contains("No run found a feasible design"), "{md}");
    assert!(md.contains("NSGA-II selected (0 of 2 seeds)"), "{md}");
    assert!(!md.contains("(2 of 2 seeds)"), "{md}");
    // The baseline breaks the roll limit too: its peaks row says so.
    assert!(
        md.lines()
            .any(|l| l.starts_with("| baseline |") && l.ends_with("| no |")),
        "{md}"
    );
}

#[test]
fn comparisons_hold_every_pair_and_agree_with_the_runs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    assert_eq!(run(d, &[spec.to_str().unwrap(), "--quiet"]).code, 0);
    let res = d.join("results/quick");
    let c = Table::read_parquet(&res.join("comparisons.parquet")).unwrap();
    // Two variants run three algorithms on one road set each (front_rear on
    // paper_road, expectation on d_expected, validated on paper_road), each
    // with a reference front: 2 × 3 pairs × (hypervolume, igd_plus, J1–J3
    // in sample, J1–J3 out of sample); no `hv_fraction`, whose tests would
    // be the hypervolume's (one reference per variant and road).
    assert_eq!(c.height(), 48);
    let (metric, a, b) = (
        c.str("metric").unwrap(),
        c.str("algorithm_a").unwrap(),
        c.str("algorithm_b").unwrap(),
    );
    let (p, ph, a12) = (
        c.f64("p_value").unwrap(),
        c.f64("p_holm").unwrap(),
        c.f64("a12").unwrap(),
    );
    for i in 0..c.height() {
        assert!(ph[i] >= p[i] && ph[i] <= 1.0 && (0.0..=1.0).contains(&a12[i]));
    }
    // The hypervolume rows are the test of the final generation's hypervolumes.
    let g = Table::read_parquet(&res.join("generations.parquet")).unwrap();
    let finals = |variant: &str, alg: &str| -> Vec<f64> {
        let (v, al, gen, hv) = (
            g.str("variant").unwrap(),
            g.str("algorithm").unwrap(),
            g.i64("generation").unwrap(),
            g.f64("hypervolume").unwrap(),
        );
        let last = *gen.iter().max().unwrap();
        (0..g.height())
            .filter(|&i| v[i] == variant && al[i] == alg && gen[i] == last)
            .map(|i| hv[i])
            .collect()
    };
    let variant = c.str("variant").unwrap();
    assert!(metric.iter().all(|m| m != "hv_fraction"));
    for i in (0..c.height()).filter(|&i| metric[i] == "hypervolume") {
        let (fa, fb) = (finals(&variant[i], &a[i]), finals(&variant[i], &b[i]));
        assert_eq!(fa.len(), 2);
        let t = suspension_lab::stats::mann_whitney(&fa, &fb);
        assert_eq!(t.p, p[i], "{} vs {}", a[i], b[i]);
        assert_eq!(suspension_lab::stats::a12(&fa, &fb), a12[i]);
    }
    let algs: std::collections::BTreeSet<&str> = a.iter().chain(b).map(|s| s.as_str()).collect();
    assert_eq!(
        algs.into_iter().collect::<Vec<_>>(),
        vec!["nsga2", "nsga3", "weighted_sum_ga"]
    );
}

#[test]
fn the_reports_tyre_table_is_what_evaluate_measures_on_the_same_design() {
    // The report reads the tyres off the time histories in the results, and
    // evaluate simulates them afresh: the same design on the same road gives
    // the same lift-off, DLC and travel, to the table's digits.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    assert_eq!(run(d, &["run", s, "--quiet"]).code, 0);
    let md = std::fs::read_to_string(d.join("reports/quick/report.md")).unwrap();
    let out = run(d, &["evaluate", s, "--json"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let line: serde_json::Value = out
        .stdout
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
        .find(|l| l["road"] == "paper_road" && l["design"] == "paper_optimized")
        .expect("the published design on paper_road");
    let f = |k: &str| line[k].as_f64().unwrap();
    let row = format!(
        "| paper_optimized | {:.0} / {:.0} | {:.2} | {:.2} % |",
        line["static_tyre_load"][0].as_f64().unwrap(),
        line["static_tyre_load"][2].as_f64().unwrap(),
        f("dlc"),
        100.0 * f("lift_off")
    );
    assert!(md.contains(&row), "`{row}` not in the report's tyre table");
    let travel = format!(
        "| {:.0} | {:.0} |",
        1e3 * f("max_bump_travel"),
        1e3 * f("max_rebound_travel")
    );
    let table_row = md.lines().find(|l| l.starts_with(&row)).unwrap();
    assert!(table_row.ends_with(&travel), "{table_row} vs {travel}");
    // Every design there lifts a wheel at the bump, and the report says the
    // model does not hold there.
    assert!(f("lift_off") > 0.0);
    assert!(md.contains("the model does not hold"), "{md}");
}
