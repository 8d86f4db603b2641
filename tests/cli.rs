//! The command line end to end: `evaluate` against the independent reference,
//! every bad input's error, and `run`/`report`/`check` on experiments/quick.yaml.

use std::path::{Path, PathBuf};
use std::process::Command;

use assert_cmd::cargo::CommandCargoExt;
use suspension_lab::optim::pareto::dominates;
use suspension_lab::results::Table;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn bin(dir: &Path) -> Command {
    let mut c = Command::cargo_bin("suspension-lab").unwrap();
    c.current_dir(dir).env("CI", "1");
    c
}

struct Out {
    code: i32,
    stdout: String,
    stderr: String,
}

fn run(dir: &Path, args: &[&str]) -> Out {
    let o = bin(dir).args(args).output().unwrap();
    Out {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into(),
        stderr: String::from_utf8_lossy(&o.stderr).into(),
    }
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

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
    // The same through the readable table, and with a bare spec path the tool runs.
    let out = run(dir.path(), &["evaluate", spec.to_str().unwrap()]);
    assert!(
        out.stdout.contains("paper_optimized") && out.stdout.contains("J1"),
        "{}",
        out.stdout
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

/// experiments/quick.yaml with what it extends and its expectations, in `dir`.
fn quick(dir: &Path) -> PathBuf {
    let spec = dir.join("quick.yaml");
    std::fs::copy(root().join("experiments/quick.yaml"), &spec).unwrap();
    std::fs::copy(
        root().join("experiments/paper.yaml"),
        dir.join("paper.yaml"),
    )
    .unwrap();
    std::fs::copy(
        root().join("experiments/quick.expected.yaml"),
        dir.join("quick.expected.yaml"),
    )
    .unwrap();
    spec
}

fn parquet_files(dir: &Path) -> Vec<(String, Table)> {
    let mut out = Vec::new();
    for f in ["fronts", "generations", "selected", "timeseries", "designs"] {
        out.push((
            f.to_string(),
            Table::read_parquet(&dir.join(format!("{f}.parquet"))).unwrap(),
        ));
    }
    out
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
        let b: Vec<f64> = ["J1", "J2", "J3"]
            .iter()
            .map(|m| designs.f64(m).unwrap()[base])
            .collect();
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

/// The kernels this processor can run, widest first, and the ones it cannot.
fn instruction_sets() -> (Vec<&'static str>, Vec<&'static str>) {
    let mut have = Vec::new();
    let mut lack = Vec::new();
    #[cfg(target_arch = "x86_64")]
    {
        let fma = std::is_x86_feature_detected!("fma");
        for (name, ok) in [
            ("avx512", fma && std::is_x86_feature_detected!("avx512f")),
            ("avx2", fma && std::is_x86_feature_detected!("avx2")),
        ] {
            if ok {
                have.push(name);
            } else {
                lack.push(name);
            }
        }
    }
    have.push("portable");
    (have, lack)
}

#[test]
fn every_instruction_set_gives_the_same_bits() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        root().join("tests/data/iso_c_left_bump.csv"),
        dir.path().join("iso_c_left_bump.csv"),
    )
    .unwrap();
    let spec = write(dir.path(), "ref.yaml", &format!("{REF_SPEC}  odd: {{stiffness_1: 30000, stiffness_2: 31000, stiffness_3: 40000, stiffness_4: 41000, damping_1: 2000, damping_2: 2100, damping_3: 2200, damping_4: 2300}}\n"));
    let (have, lack) = instruction_sets();
    for isa in &lack {
        // Asking for a kernel the processor lacks falls back to a narrower one,
        // so it would only compare a kernel with itself: say so and leave it out.
        eprintln!("skipped {isa}: this processor does not have it");
    }
    if have.len() < 2 {
        eprintln!("skipped: only the portable kernel runs here, nothing to compare it with");
    }
    let outs: Vec<(&str, String)> = have
        .iter()
        .map(|isa| {
            let o = bin(dir.path())
                .env("SUSPENSION_LAB_ISA", isa)
                .args(["evaluate", spec.to_str().unwrap(), "--json"])
                .output()
                .unwrap();
            assert!(o.status.success());
            (*isa, String::from_utf8(o.stdout).unwrap())
        })
        .collect();
    eprintln!(
        "compared: {}",
        outs.iter().map(|o| o.0).collect::<Vec<_>>().join(", ")
    );
    for (isa, out) in &outs[1..] {
        assert_eq!(&outs[0].1, out, "{} and {isa} differ", outs[0].0);
    }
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
            "variants={front_rear: {roads: [paper_road]}}",
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    let md = std::fs::read_to_string(d.join("reports/quick/report.md")).unwrap();
    assert!(md.contains("mean of 0 of 2 seeds"), "{md}");
    assert!(md.contains("(mean ± sd, 0 of 2 seeds)"), "{md}");
    assert!(!md.contains("mean of 2 seeds"), "{md}");
    assert!(md.contains("baseline no"), "{md}");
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
    // paper_road, expectation on d_expected, validated on paper_road): 2 × 3
    // pairs × (hypervolume, J1–J3 in sample, J1–J3 out of sample).
    assert_eq!(c.height(), 42);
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
fn validation_rows_reproduce_an_evaluate_of_the_reseeded_road_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    assert_eq!(run(d, &[s, "--quiet"]).code, 0);
    let g = Table::read_parquet(&d.join("results/quick/generalisation.parquet")).unwrap();
    let (road, design, real) = (
        g.str("road").unwrap(),
        g.str("design").unwrap(),
        g.i64("realisation").unwrap(),
    );
    // quick.yaml validates on realisations 1…3 (and 0, the road as written).
    assert_eq!(*real.iter().max().unwrap(), 3);
    // Realisation r of paper_road re-seeds its ISO segment (seed 1) with 1 + r:
    // `evaluate` of that road must give the same numbers, to the last bit.
    for r in [0i64, 2] {
        let out = run(
            d,
            &[
                "evaluate",
                s,
                "--json",
                "--set",
                &format!("roads.0.segments.0.iso8608.seed={}", 1 + r),
            ],
        );
        assert_eq!(out.code, 0, "{}", out.stderr);
        let mut compared = 0;
        for line in out.stdout.lines() {
            let e: serde_json::Value = serde_json::from_str(line).unwrap();
            if e["road"] != "paper_road" {
                continue;
            }
            let i = (0..g.height())
                .find(|&i| {
                    road[i] == "paper_road" && e["design"] == design[i].as_str() && real[i] == r
                })
                .unwrap_or_else(|| panic!("no row for {} at realisation {r}", e["design"]));
            for k in [
                "J1",
                "J2",
                "J3",
                "max_suspension_travel",
                "max_roll",
                "max_pitch",
                "wk_accel",
            ] {
                // Both sides as serde_json prints them, the shortest text that
                // round-trips, so equal text is equal bits. The line's own text
                // is compared: parsing it back may round in the last digit.
                let text = line
                    .split(&format!("\"{k}\":"))
                    .nth(1)
                    .and_then(|s| s.split([',', '}']).next())
                    .unwrap();
                assert_eq!(
                    text,
                    serde_json::to_string(&g.f64(k).unwrap()[i]).unwrap(),
                    "{k} of {} at realisation {r}",
                    e["design"]
                );
            }
            compared += 1;
        }
        assert_eq!(compared, 2, "baseline and the paper's design");
    }
    // Selected designs carry their algorithm and seed; the others "" and -1.
    let (alg, seed) = (g.str("algorithm").unwrap(), g.i64("seed").unwrap());
    for i in 0..g.height() {
        if design[i] == "baseline" || design[i] == "paper_optimized" {
            assert!(alg[i].is_empty() && seed[i] == -1);
        } else {
            assert!(design[i].contains(&format!("/{}/seed{}", alg[i], seed[i])));
        }
    }
}

#[test]
fn a_stationary_road_set_is_evaluated_from_its_expected_values() {
    use suspension_lab::model::stationary::{expected, StationaryRoad};
    use suspension_lab::model::{Suspension, Vehicle};
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = write(
        d,
        "st.yaml",
        "name: st\nroads:\n  - name: c_expected\n    stationary: {class: C, band: [0.05, 1.0]}\n",
    );
    let out = run(d, &["evaluate", spec.to_str().unwrap(), "--json"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let line = out.stdout.lines().next().unwrap();
    let e = expected(
        &Vehicle::default(),
        &Suspension::baseline(),
        &StationaryRoad {
            gd0: 256e-6,
            band: [0.05, 1.0],
            waviness: 2.0,
            coherence: None,
        },
    );
    // The line's own text against the library's value, printed the same way.
    let field = |k: &str| {
        line.split(&format!("\"{k}\":"))
            .nth(1)
            .and_then(|s| s.split([',', '}']).next())
            .unwrap()
            .to_string()
    };
    assert_eq!(field("J1"), serde_json::to_string(&e.j1).unwrap());
    assert_eq!(field("J3"), serde_json::to_string(&e.j3).unwrap());
    // Peaks are three standard deviations unless the spec says otherwise.
    assert_eq!(
        field("max_roll"),
        serde_json::to_string(&(3.0 * e.sigma_roll)).unwrap()
    );
    assert_eq!(field("road"), "\"c_expected\"");
    // Bad values name the key with its line.
    for (text, needle) in [
        (
            "stationary: {class: Q}",
            "roads[0].stationary.class (line 4",
        ),
        (
            "stationary: {class: C, band: [1, 0.5]}",
            "roads[0].stationary.band",
        ),
        (
            "stationary: {class: C, peak_factor: 0}",
            "stationary.peak_factor",
        ),
        (
            "stationary: {class: C, coherence: {exponential: -1}}",
            "roads[0].stationary.coherence.exponential",
        ),
        (
            "stationary: {class: C, coherence: {isotropic: 1}}",
            "unknown variant `isotropic`, expected `exponential`",
        ),
    ] {
        let s = write(
            d,
            "bad.yaml",
            &format!("name: st\nroads:\n  - name: r\n    {text}\n"),
        );
        let out = run(d, &["evaluate", s.to_str().unwrap(), "--json"]);
        assert_eq!(out.code, 2, "{text}");
        assert!(out.stderr.contains(needle), "{text}: {}", out.stderr);
    }
    // Optimised on: the fronts hold the expected values themselves (the
    // optimiser saw them, noise-free); the designs are validated on a
    // sampled road set `validation.on` names, and there is no time history.
    let opt = "name: st\nsimulation: {duration: 4.0, dt: 0.001}\nroads:\n  - name: r\n    stationary: {class: C}\n  - name: s\n    segments:\n      - iso8608: {class: C, length: 80, seed: 4}\nalgorithms: [{nsga2: {population: 8, generations: 2}}]\nseeds: [1]\nvalidation: {realisations: 2, on: [s]}\nvariants:\n  tuned:\n    roads: [r]\n";
    let s = write(d, "opt.yaml", opt);
    let out = run(d, &["run", s.to_str().unwrap(), "--quiet"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let res = d.join("results/st");
    let f = Table::read_parquet(&res.join("fronts.parquet")).unwrap();
    let cols = [
        "front_stiffness",
        "rear_stiffness",
        "front_damping",
        "rear_damping",
    ];
    let x: Vec<&[f64]> = cols.iter().map(|c| f.f64(c).unwrap()).collect();
    let (j1, j2, j3, roll) = (
        f.f64("J1").unwrap(),
        f.f64("J2").unwrap(),
        f.f64("J3").unwrap(),
        f.f64("max_roll").unwrap(),
    );
    assert!(f.height() > 0);
    let road_c = StationaryRoad {
        gd0: 256e-6,
        band: [0.011, 2.83],
        waviness: 2.0,
        coherence: None,
    };
    for i in 0..f.height() {
        let design = Suspension::front_rear(x[0][i], x[1][i], x[2][i], x[3][i]);
        let e = expected(&Vehicle::default(), &design, &road_c);
        assert_eq!((j1[i], j2[i], j3[i]), (e.j1, e.j2, e.j3));
        assert_eq!(roll[i], 3.0 * e.sigma_roll);
    }
    let g = Table::read_parquet(&res.join("generalisation.parquet")).unwrap();
    let (road, tuned_on, real) = (
        g.str("road").unwrap(),
        g.str("tuned_on").unwrap(),
        g.i64("realisation").unwrap(),
    );
    assert!((0..g.height()).all(|i| road[i] == "s"));
    assert!((0..g.height()).any(|i| tuned_on[i] == "r"));
    assert_eq!(*real.iter().max().unwrap(), 2);
    let t = Table::read_parquet(&res.join("timeseries.parquet")).unwrap();
    assert!(t.str("road").unwrap_or(&[]).iter().all(|r| r != "r"));
    let md = std::fs::read_to_string(d.join("reports/st/report.md")).unwrap();
    assert!(md.contains("| s | r | NSGA-II selected |"), "{md}");
    // `validation.on` names a sampled road set of the spec.
    for (on, needle) in [
        (
            "[nope]",
            "`nope` is not a road set of the spec; expected one of r, s",
        ),
        ("[r]", "`r` is stationary"),
    ] {
        let bad = write(
            d,
            "bad_on.yaml",
            &opt.replace("on: [s]", &format!("on: {on}")),
        );
        let out = run(d, &["run", bad.to_str().unwrap(), "--quiet"]);
        assert_eq!(out.code, 2, "{on}");
        assert!(
            out.stderr.contains(needle) && out.stderr.contains("validation.on"),
            "{on}: {}",
            out.stderr
        );
    }
}

#[test]
fn the_frequency_responses_and_the_speed_class_map_agree_with_the_stationary_model() {
    use suspension_lab::model::stationary::gains;
    use suspension_lab::model::{Suspension, Vehicle};
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    assert_eq!(run(d, &[spec.to_str().unwrap(), "--quiet"]).code, 0);
    let res = d.join("results/quick");
    // The gains are the model's: the published design's at every stored frequency.
    let r = Table::read_parquet(&res.join("frequency_response.parquet")).unwrap();
    let (design, f, accel, tire, roll) = (
        r.str("design").unwrap(),
        r.f64("frequency").unwrap(),
        r.f64("accel_gain").unwrap(),
        r.f64("tire_gain").unwrap(),
        r.f64("roll_gain").unwrap(),
    );
    let v = Vehicle::default();
    let mut n = 0;
    for i in (0..r.height()).filter(|&i| design[i] == "paper_optimized") {
        let g = gains(&v, &Suspension::paper_optimized(), f[i]);
        assert_eq!((accel[i], tire[i], roll[i]), (g.accel, g.tire, g.roll));
        n += 1;
    }
    assert_eq!(n, 241);
    assert!(f
        .iter()
        .all(|x| (0.5 * (1.0 - 1e-12)..=30.0 * (1.0 + 1e-12)).contains(x)));
    for name in ["baseline", "front_rear/nsga2", "expectation/nsga2"] {
        assert!(design.iter().any(|d| d == name), "{name}");
    }
    // The map at the study's own speed and class is the stationary road set
    // the study evaluates: the published design's improvement on d_expected.
    let m = Table::read_parquet(&res.join("speed_class.parquet")).unwrap();
    let (md, speed, class, imp, feasible) = (
        m.str("design").unwrap(),
        m.f64("speed").unwrap(),
        m.str("class").unwrap(),
        m.f64("J1_improvement").unwrap(),
        m.bool("feasible").unwrap(),
    );
    let des = Table::read_parquet(&res.join("designs.parquet")).unwrap();
    let (dv, dr, dd, dj1) = (
        des.str("variant").unwrap(),
        des.str("road").unwrap(),
        des.str("design").unwrap(),
        des.f64("J1").unwrap(),
    );
    let j1_of = |name: &str| {
        (0..des.height())
            .find(|&i| dv[i] == "expectation" && dr[i] == "d_expected" && dd[i] == name)
            .map(|i| dj1[i])
            .unwrap()
    };
    let want = 100.0 * (j1_of("baseline") - j1_of("paper_optimized")) / j1_of("baseline");
    let at = (0..m.height())
        .find(|&i| md[i] == "paper_optimized" && speed[i] == 15.0 && class[i] == "D")
        .unwrap();
    assert!((imp[at] - want).abs() < 1e-9, "{} vs {want}", imp[at]);
    // 13 speeds × 5 classes per design; improvements the same on every class
    // at one speed (linearity), feasibility lost only towards the rough classes.
    assert_eq!(
        (0..m.height())
            .filter(|&i| md[i] == "paper_optimized")
            .count(),
        65
    );
    for i in 0..m.height() {
        for j in (0..m.height()).filter(|&j| md[j] == md[i] && speed[j] == speed[i]) {
            assert!((imp[i] - imp[j]).abs() < 1e-9);
            if class[j] < class[i] && !feasible[j] {
                assert!(
                    !feasible[i],
                    "smoother class {} infeasible but {} not",
                    class[j], class[i]
                );
            }
        }
    }
}
