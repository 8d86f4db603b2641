//! The command line end to end: `evaluate` against the independent reference,
//! every bad input's error, and `run` on experiments/quick.yaml: documented
//! results, threads, instruction sets and interrupts.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::{bin, parquet_files, quick, root, run, write};
use suspension_lab::optim::pareto::dominates;
use suspension_lab::results::Table;

const REF_SPEC: &str = "name: ref\nroads:\n  - name: iso_c_left_bump\n    file: iso_c_left_bump.csv\ndesigns:\n  paper_optimized: {front_stiffness: 27800, rear_stiffness: 32150, front_damping: 3650, rear_damping: 4050}\n  soft: {front_stiffness: 22000, rear_stiffness: 25000, front_damping: 1200, rear_damping: 1300}\n  stiff: {front_stiffness: 58000, rear_stiffness: 52000, front_damping: 4800, rear_damping: 4500}\n";

#[test]
fn evaluate_json_agrees_with_the_independent_simulation() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        root().join("tests/data/iso_c_left_bump.csv"),
        dir.path().join("iso_c_left_bump.csv"),
    )
    .unwrap();
    let spec = write(dir.path(), "ref.yaml", REF_SPEC);
    let out = run(dir.path(), &["evaluate", spec.to_str().unwrap(), "--json"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let expected: Vec<serde_json::Value> = serde_json::from_str(
        &std::fs::read_to_string(root().join("tests/data/iso_c_left_bump.expected.json")).unwrap(),
    )
    .unwrap();
    let lines: Vec<serde_json::Value> = out
        .stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 4);
    for e in &expected {
        let got = lines
            .iter()
            .find(|l| l["design"] == e["design"])
            .expect("every design printed");
        assert_eq!(got["road"], "iso_c_left_bump");
        assert_eq!(got["feasible"], true);
        for k in [
            "J1",
            "J2",
            "J3",
            "max_suspension_travel",
            "max_roll",
            "max_pitch",
        ] {
            let (g, w) = (got[k].as_f64().unwrap(), e[k].as_f64().unwrap());
            assert!(
                (g / w - 1.0).abs() < 0.0005,
                "{} {k}: {g} vs {w}",
                e["design"]
            );
        }
    }
    // The tyre and travel keys against a second independent simulation (RK4
    // sub-steps, static loads by force balance: tests/data/tyres_reference.py).
    let tyres: Vec<serde_json::Value> = serde_json::from_str(
        &std::fs::read_to_string(root().join("tests/data/iso_c_left_bump.tyres.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(tyres.len(), 4);
    for e in &tyres {
        let got = lines
            .iter()
            .find(|l| l["design"] == e["design"])
            .expect("every design printed");
        let close = |k: &str, g: f64, w: f64| {
            assert!(
                (g - w).abs() <= 0.005 * w.abs(),
                "{} {k}: {g} vs {w}",
                e["design"]
            )
        };
        for k in ["dlc", "lift_off", "max_bump_travel", "max_rebound_travel"] {
            close(k, got[k].as_f64().unwrap(), e[k].as_f64().unwrap());
        }
        for k in [
            "static_tyre_load",
            "static_compression",
            "dlc_per_wheel",
            "lift_off_per_wheel",
        ] {
            for w in 0..4 {
                close(k, got[k][w].as_f64().unwrap(), e[k][w].as_f64().unwrap());
            }
        }
        // The road's bump lifts a wheel of every one of these designs.
        assert!(got["lift_off"].as_f64().unwrap() > 0.0);
        // No `vehicle.seats`, no seat keys.
        assert!(got.get("seat_accel").is_none() && got.get("seats").is_none());
    }
    // Seats, points on the body: each one's RMS acceleration against the
    // same independent simulation; the seat keys are the largest seat's.
    let out = run(
        dir.path(),
        &[
            "evaluate",
            spec.to_str().unwrap(),
            "--json",
            "--set",
            "vehicle.seats=[{name: driver, x: 0.4, y: 0.35}, {name: rear_right, x: -0.6, y: -0.35}]",
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    for (l, e) in out.stdout.lines().zip(&tyres) {
        let got: serde_json::Value = serde_json::from_str(l).unwrap();
        assert_eq!(got["design"], e["design"]);
        let mut largest: f64 = 0.0;
        for seat in ["driver", "rear_right"] {
            let (g, w) = (
                got["seats"][seat]["accel"].as_f64().unwrap(),
                e["seats"][seat]["accel"].as_f64().unwrap(),
            );
            assert!((g / w - 1.0).abs() < 0.005, "{seat}: {g} vs {w}");
            largest = largest.max(g);
            let crest = got["seats"][seat]["crest_factor"].as_f64().unwrap();
            assert!(crest >= 1.0, "{crest}");
        }
        assert_eq!(got["seat_accel"].as_f64().unwrap(), largest);
        // The seats do not change the car: J1 is the same to the bit.
        let plain = lines.iter().find(|p| p["design"] == got["design"]).unwrap();
        assert_eq!(got["J1"], plain["J1"]);
    }
    // The same through the readable table, and with a bare spec path the tool runs.
    let out = run(dir.path(), &["evaluate", spec.to_str().unwrap()]);
    assert!(
        out.stdout.contains("paper_optimized") && out.stdout.contains("J1"),
        "{}",
        out.stdout
    );
}

#[test]
fn the_evaluate_table_shows_improvements_and_marks_estimated_peaks() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    let json = run(d, &["evaluate", s, "--json"]);
    assert_eq!(json.code, 0, "{}", json.stderr);
    let lines: Vec<serde_json::Value> = json
        .stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    // The JSON lines carry no table-only field.
    assert!(lines.iter().all(|l| l.get("peak_sigmas").is_none()));
    let table = run(d, &["evaluate", s]).stdout;
    let of = |road: &str, design: &str| {
        lines
            .iter()
            .find(|l| l["road"] == road && l["design"] == design)
            .unwrap()["J1"]
            .as_f64()
            .unwrap()
    };
    // The published design's J1 change on paper_road, as the table prints it.
    let (b, p) = (
        of("paper_road", "baseline"),
        of("paper_road", "paper_optimized"),
    );
    let expected = format!("({:+.1} %)", 100.0 * (b - p) / b);
    let row = table
        .lines()
        .find(|l| l.starts_with("paper_road") && l.contains("paper_optimized"))
        .unwrap();
    assert!(row.contains(&expected), "{expected} not in {row}");
    // The baseline has nothing to improve on.
    let base = table
        .lines()
        .find(|l| l.starts_with("paper_road") && l.contains("baseline"))
        .unwrap();
    assert!(!base.contains('%'), "{base}");
    // A stationary road set's peaks are marked as 3-σ estimates; a sampled one's are not.
    let st = table.lines().find(|l| l.starts_with("d_expected")).unwrap();
    assert!(st.contains('~'), "{st}");
    assert!(!row.contains('~'), "{row}");
    assert!(
        table.contains("d_expected: stationary, expected values; its peaks are 3-σ estimates"),
        "{table}"
    );
}

#[test]
fn every_bad_input_gets_a_clear_error_and_no_panic() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "good.csv", "x,left,right\n0,0,0\n300,0,0\n");
    write(d, "short.csv", "x,left,right\n0,0,0\n100,0,0\n");
    write(d, "text.csv", "x,left,right\n0,0,0\n1,zero,0\n300,0,0\n");
    write(
        d,
        "backwards.csv",
        "x,left,right\n0,0,0\n5,0,0\n4,0,0\n300,0,0\n",
    );
    let road = |f: &str| format!("name: t\nroads:\n  - name: r\n    file: {f}\n");
    let cases: Vec<(String, &[&str])> = vec![
        ("name: t\nroads: [\n".into(), &["line 3 column 1", "bad.yaml"]),
        (format!("{}vehicel: {{speed: 3}}\n", road("good.csv")), &["unknown field `vehicel`", "line 5"]),
        ("roads: []\n".into(), &["missing field `name`"]),
        (format!("{}vehicle: {{sprung_mass: 0}}\n", road("good.csv")), &["vehicle.sprung_mass", "positive"]),
        (format!("{}vehicle: {{unsprung_mass: -40}}\n", road("good.csv")), &["vehicle.unsprung_mass"]),
        (format!("{}vehicle: {{speed: .nan}}\n", road("good.csv")), &["vehicle.speed"]),
        (format!("{}vehicle: {{tire_stiffness: .inf}}\n", road("good.csv")), &["vehicle.tire_stiffness"]),
        (format!("{}simulation: {{dt: 0}}\n", road("good.csv")), &["simulation.dt"]),
        (format!("{}simulation: {{duration: -1}}\n", road("good.csv")), &["simulation.duration"]),
        (format!("{}simulation: {{duration: 1, dt: 2}}\n", road("good.csv")), &["no longer than the duration"]),
        (format!("{}designs: {{x: {{front_stiffness: 0, rear_stiffness: 1, front_damping: 1, rear_damping: 1}}}}\n", road("good.csv")), &["designs.x.front_stiffness (line 5 column 15)", "expected a finite positive N/m value, got 0"]),
        (format!("{}designs: {{x: {{front_stiffness: 1, rear_stiffness: 1, front_damping: -5, rear_damping: 1}}}}\n", road("good.csv")), &["designs.x.front_damping (line 5 column 54)", "Ns/m value, got -5"]),
        (road("missing.csv"), &["missing.csv", "No such file"]),
        (road("short.csv"), &["short.csv", "100.000 m long", "225.000 m"]),
        (road("text.csv"), &["text.csv", "line 3, column `left`", "`zero`"]),
        (road("backwards.csv"), &["backwards.csv", "line 4", "strictly increasing"]),
    ];
    for (text, needles) in cases {
        let spec = write(d, "bad.yaml", &text);
        let out = run(d, &["evaluate", spec.to_str().unwrap(), "--json"]);
        assert_ne!(out.code, 0, "{text}: should fail");
        assert!(
            !out.stderr.contains("panicked") && !out.stderr.contains("RUST_BACKTRACE"),
            "{text}: {}",
            out.stderr
        );
        assert!(
            out.stdout.is_empty(),
            "{text}: no partial output, got {}",
            out.stdout
        );
        assert_eq!(
            out.stderr.lines().count(),
            1,
            "{text}: one line, got {}",
            out.stderr
        );
        for n in needles {
            assert!(
                out.stderr.contains(n),
                "{text}: expected `{n}` in {}",
                out.stderr
            );
        }
    }
    // A design that makes the simulation blow up is marked infeasible, with NaN
    // (JSON null) metrics and a reason, and the other designs still run.
    let spec = write(d, "blow.yaml", &format!("{}designs:\n  absurd: {{front_stiffness: 1.0e300, rear_stiffness: 1.0e300, front_damping: 1.0e300, rear_damping: 1.0}}\n", road("good.csv")));
    let out = run(d, &["evaluate", spec.to_str().unwrap(), "--json"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let lines: Vec<serde_json::Value> = out
        .stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines[0]["feasible"], true);
    assert_eq!(lines[1]["feasible"], false);
    assert!(lines[1]["J1"].is_null(), "{}", lines[1]);
    assert!(lines[1]["infeasible_because"]
        .as_str()
        .unwrap()
        .contains("non-finite"));
    // `run` needs an algorithm; `evaluate` does not.
    let spec = write(d, "noalg.yaml", &road("good.csv"));
    let out = run(d, &["run", spec.to_str().unwrap()]);
    assert_eq!(out.code, 2);
    assert!(
        out.stderr
            .contains("noalg.yaml: algorithms: expected at least one algorithm"),
        "{}",
        out.stderr
    );
    // A spec file that does not exist.
    let out = run(d, &["run", "nowhere.yaml"]);
    assert_eq!(out.code, 2);
    assert!(out.stderr.contains("nowhere.yaml"), "{}", out.stderr);
}

#[test]
fn quick_runs_end_to_end_with_documented_results() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    let first = run(d, &[s]);
    assert_eq!(first.code, 0, "{}", first.stderr);
    let res = d.join("results/quick");
    for f in [
        "fronts.parquet",
        "generations.parquet",
        "selected.parquet",
        "timeseries.parquet",
        "designs.parquet",
        "manifest.json",
    ] {
        assert!(res.join(f).exists(), "{f} missing");
    }
    let fronts = Table::read_parquet(&res.join("fronts.parquet")).unwrap();
    for col in [
        "variant",
        "grouping",
        "algorithm",
        "road",
        "seed",
        "J1",
        "J2",
        "J3",
        "feasible",
    ] {
        assert!(
            fronts.names().contains(&col),
            "fronts.parquet lacks {col}: {:?}",
            fronts.names()
        );
    }
    assert!(
        fronts.i64("seed").is_some()
            && fronts.bool("feasible").is_some()
            && fronts.str("algorithm").is_some()
    );
    let gens = Table::read_parquet(&res.join("generations.parquet")).unwrap();
    for col in [
        "algorithm",
        "seed",
        "road",
        "generation",
        "evaluations",
        "hypervolume",
    ] {
        assert!(
            gens.names().contains(&col),
            "generations.parquet lacks {col}"
        );
    }
    assert!(gens.i64("evaluations").is_some() && gens.f64("hypervolume").is_some());
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(res.join("manifest.json")).unwrap()).unwrap();
    for k in [
        "spec_hash",
        "crate_version",
        "git_commit",
        "git_dirty",
        "started",
        "finished",
        "resolved",
        "threads",
        "cores",
    ] {
        assert!(manifest.get(k).is_some(), "manifest lacks {k}");
    }

    // Every front point: within bounds, feasible, mutually non-dominated in its run.
    let (v, a, r, seed) = (
        fronts.str("variant").unwrap(),
        fronts.str("algorithm").unwrap(),
        fronts.str("road").unwrap(),
        fronts.i64("seed").unwrap(),
    );
    let feasible = fronts.bool("feasible").unwrap();
    let objs: Vec<[f64; 3]> = (0..fronts.height())
        .map(|i| {
            [
                fronts.f64("J1").unwrap()[i],
                fronts.f64("J2").unwrap()[i],
                fronts.f64("J3").unwrap()[i],
            ]
        })
        .collect();
    for i in 0..fronts.height() {
        assert!(feasible[i], "front point {i} infeasible");
        for name in fronts.names() {
            let Some(x) = fronts.f64(name).map(|c| c[i]) else {
                continue;
            };
            if name.contains("stiffness") && x.is_finite() {
                assert!((20_000.0..=60_000.0).contains(&x), "{name} = {x}");
            }
            if name.contains("damping") && x.is_finite() {
                assert!((1_000.0..=5_000.0).contains(&x), "{name} = {x}");
            }
        }
        for j in 0..fronts.height() {
            if (&v[i], &a[i], &r[i], seed[i]) == (&v[j], &a[j], &r[j], seed[j]) {
                assert!(
                    !dominates(&objs[j], &objs[i]),
                    "point {j} dominates {i} in the same run"
                );
            }
        }
    }
    // The selected design is the balanced rule's choice among its run's front.
    let sel = Table::read_parquet(&res.join("selected.parquet")).unwrap();
    let designs = Table::read_parquet(&res.join("designs.parquet")).unwrap();
    for k in 0..sel.height() {
        let key = (
            &sel.str("variant").unwrap()[k],
            &sel.str("algorithm").unwrap()[k],
            &sel.str("road").unwrap()[k],
            sel.i64("seed").unwrap()[k],
        );
        let base = (0..designs.height())
            .find(|&i| {
                &designs.str("variant").unwrap()[i] == key.0
                    && &designs.str("road").unwrap()[i] == key.2
                    && designs.str("design").unwrap()[i] == "baseline"
            })
            .unwrap();
        let mut b: Vec<f64> = ["J1", "J2", "J3"]
            .iter()
            .map(|m| designs.f64(m).unwrap()[base])
            .collect();
        // A run tuned to K ≥ 2 realisations trains on its seed's own, where
        // designs.parquet's baseline is on the first seed's: its baseline is
        // then the statistic (quick's duty cycle: `mean`) of the baseline's
        // scenario rows on the realisations the run's design has rows on.
        let id = format!("{}/{}/seed{}", key.0, key.1, key.3);
        let sc = Table::read_parquet(&res.join("scenarios.parquet")).unwrap();
        let (sv, sr, sd, sw) = (
            sc.str("variant").unwrap(),
            sc.str("road").unwrap(),
            sc.str("design").unwrap(),
            sc.f64("weight").unwrap(),
        );
        let sreal: Vec<Option<i64>> = match sc.get("realisation") {
            Some(suspension_lab::results::Values::OptI64(v)) => v.clone(),
            Some(suspension_lab::results::Values::I64(v)) => v.iter().map(|&r| Some(r)).collect(),
            _ => panic!("realisation is an integer column"),
        };
        let on: Vec<Option<i64>> = (0..sc.height())
            .filter(|&i| &sv[i] == key.0 && &sr[i] == key.2 && sd[i] == id)
            .map(|i| sreal[i])
            .collect();
        if !on.is_empty() {
            for (m, name) in ["J1", "J2", "J3"].iter().enumerate() {
                let col = sc.f64(name).unwrap();
                b[m] = (0..sc.height())
                    .filter(|&i| {
                        &sv[i] == key.0
                            && &sr[i] == key.2
                            && sd[i] == "baseline"
                            && on.contains(&sreal[i])
                    })
                    .map(|i| sw[i] * col[i])
                    .sum();
            }
        }
        let score = |o: &[f64]| {
            (0..3)
                .map(|m| (b[m] - o[m]) / b[m])
                .fold(f64::INFINITY, f64::min)
        };
        let run_points: Vec<usize> = (0..fronts.height())
            .filter(|&i| (&v[i], &a[i], &r[i], seed[i]) == key)
            .collect();
        let best = run_points
            .iter()
            .map(|&i| score(&objs[i]))
            .fold(f64::NEG_INFINITY, f64::max);
        let chosen = [
            sel.f64("J1").unwrap()[k],
            sel.f64("J2").unwrap()[k],
            sel.f64("J3").unwrap()[k],
        ];
        // NSGA-II and NSGA-III choose from their fronts; the weighted-sum GA
        // from its weight vectors' bests, which its front (the whole
        // population's non-dominated set) can only improve on.
        if key.1 == "weighted_sum_ga" {
            assert!(
                score(&chosen) <= best + 1e-12,
                "{key:?}: selected score {} above the front's best {best}",
                score(&chosen)
            );
        } else {
            assert!(
                (score(&chosen) - best).abs() < 1e-12,
                "{key:?}: selected score {} but best {best}",
                score(&chosen)
            );
        }
    }

    // The same command again returns at once; --force recomputes.
    let again = run(d, &[s]);
    assert!(again.stderr.contains("up to date"), "{}", again.stderr);
    let forced = run(d, &["run", s, "--force"]);
    assert!(forced.stderr.contains("runs in"), "{}", forced.stderr);

    // --set changes what the run says.
    let set = run(
        d,
        &[
            "run",
            s,
            "--set",
            "seeds=[7]",
            "--set",
            "variants.front_rear.algorithms=[{nsga2: {population: 12, generations: 3}}]",
        ],
    );
    assert_eq!(set.code, 0, "{}", set.stderr);
    let g = Table::read_parquet(&res.join("generations.parquet")).unwrap();
    assert!(g.i64("seed").unwrap().iter().all(|&s| s == 7));
    let rows = (0..g.height())
        .filter(|&i| g.str("variant").unwrap()[i] == "front_rear")
        .count();
    assert_eq!(rows, 4, "3 generations + the initial population");

    // report and check on fresh results.
    run(d, &["run", s, "--force"]);
    let rep = run(d, &["report", s]);
    assert_eq!(rep.code, 0, "{}", rep.stderr);
    let chk = run(d, &["check", s]);
    assert_eq!(chk.code, 0, "{}{}", chk.stdout, chk.stderr);
    assert!(chk.stdout.contains("within tolerance"), "{}", chk.stdout);
}

#[test]
fn results_are_identical_on_one_and_two_threads() {
    let dirs: Vec<tempfile::TempDir> = (0..2).map(|_| tempfile::tempdir().unwrap()).collect();
    for (threads, dir) in ["1", "2"].iter().zip(&dirs) {
        let spec = quick(dir.path());
        let o = bin(dir.path())
            .env("RAYON_NUM_THREADS", threads)
            .args([spec.to_str().unwrap(), "--quiet"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let a = parquet_files(&dirs[0].path().join("results/quick"));
    let b = parquet_files(&dirs[1].path().join("results/quick"));
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        // NaN != NaN, so compare through the bits.
        assert_eq!(
            format!("{x:?}"),
            format!("{y:?}"),
            "{name}.parquet differs between 1 and 2 threads"
        );
    }
    let m: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dirs[0].path().join("results/quick/manifest.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(m["threads"], 1);
}

/// `evaluate --json` of a per-wheel design on the reference road with the
/// kernel `isa` forced.
fn evaluate_with(dir: &Path, spec: &Path, isa: &str) -> String {
    let o = bin(dir)
        .env("SUSPENSION_LAB_ISA", isa)
        .args(["evaluate", spec.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

/// The wide kernel `isa` gives the portable kernel's bits. Asking for a kernel
/// the processor lacks falls back to a narrower one and would compare a kernel
/// with itself, so the callers are ignored (reported as such) where the
/// building processor lacks it (build.rs), and fail if the running one does.
fn same_bits_as_portable(isa: &str, available: bool) {
    assert!(
        available,
        "built on a processor with {isa}, running on one without: rebuild here"
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        root().join("tests/data/iso_c_left_bump.csv"),
        dir.path().join("iso_c_left_bump.csv"),
    )
    .unwrap();
    let spec = write(dir.path(), "ref.yaml", &format!("{REF_SPEC}  odd: {{stiffness_1: 30000, stiffness_2: 31000, stiffness_3: 40000, stiffness_4: 41000, damping_1: 2000, damping_2: 2100, damping_3: 2200, damping_4: 2300}}\n"));
    let wide = evaluate_with(dir.path(), &spec, isa);
    let portable = evaluate_with(dir.path(), &spec, "portable");
    assert!(wide.lines().count() >= 3, "{wide}");
    assert_eq!(wide, portable, "{isa} and portable differ");
    // The nonlinear kernel too: a digressive split damper, both stops and
    // one-sided tyres, with the per-wheel design beside the others.
    let nonlinear = write(dir.path(), "nonlinear.yaml", &format!("{REF_SPEC}  odd: {{stiffness_1: 30000, stiffness_2: 31000, stiffness_3: 40000, stiffness_4: 41000, damping_1: 2000, damping_2: 2100, damping_3: 2200, damping_4: 2300}}\nvehicle:\n  dampers: {{rebound_ratio: 2.5, knee: 0.12, high_speed_ratio: 0.5}}\n  bump_stops: {{clearance: 0.03, stiffness: 250000}}\n  rebound_stops: {{clearance: 0.015, stiffness: 150000}}\n  tyres: {{contact: one_sided}}\n"));
    let wide = evaluate_with(dir.path(), &nonlinear, isa);
    let portable = evaluate_with(dir.path(), &nonlinear, "portable");
    assert!(
        wide.lines().count() >= 3 && wide.contains("lift_off"),
        "{wide}"
    );
    assert_eq!(
        wide, portable,
        "{isa} and portable differ on the nonlinear car"
    );
}

#[test]
#[cfg_attr(
    not(cpu_avx2),
    ignore = "this processor lacks AVX2 with FMA: no wide kernel to compare"
)]
fn the_avx2_kernel_gives_the_portable_bits() {
    #[cfg(target_arch = "x86_64")]
    let ok = std::is_x86_feature_detected!("fma") && std::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    let ok = false;
    same_bits_as_portable("avx2", ok);
}

#[test]
#[cfg_attr(
    not(cpu_avx512),
    ignore = "this processor lacks AVX-512F with FMA: no AVX-512 kernel to compare"
)]
fn the_avx512_kernel_gives_the_portable_bits() {
    #[cfg(target_arch = "x86_64")]
    let ok = std::is_x86_feature_detected!("fma") && std::is_x86_feature_detected!("avx512f");
    #[cfg(not(target_arch = "x86_64"))]
    let ok = false;
    same_bits_as_portable("avx512", ok);
}

#[test]
fn an_interrupted_run_leaves_the_previous_results_intact() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    assert_eq!(run(d, &[s]).code, 0);
    let res = d.join("results/quick");
    let before: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(&res)
        .unwrap()
        .map(|e| e.unwrap().path())
        .map(|p| (p.clone(), std::fs::read(&p).unwrap()))
        .collect();
    // A long run, stopped with Ctrl-C (SIGINT) part way.
    let mut child = bin(d)
        .args([
            "run",
            s,
            "--force",
            "--set",
            "algorithms.0.nsga2.generations=100000",
            // Hours of work on purpose: it is stopped long before.
            "--max-hours",
            "1000",
        ])
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "interrupted runs exit 130");
    for (p, bytes) in &before {
        assert_eq!(&std::fs::read(p).unwrap(), bytes, "{} changed", p.display());
    }
    let leftovers: Vec<_> = std::fs::read_dir(d.join("results"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        leftovers,
        vec![std::ffi::OsString::from("quick")],
        "no staging folder left behind"
    );
}
