//! Hostile input: sizes nobody means, wrong types, unreadable or endless
//! files and overrides that cannot apply each end in exit 2 and one clear
//! line naming the key (or the override that wrote it), quickly, never a
//! panic or an abort.

use std::time::{Duration, Instant};

use crate::common::{quick, run, write};

/// Runs `evaluate` or `run` on quick.yaml with one override and checks the
/// error: exit 2, one line, naming `needle`, within a few seconds.
fn refused(dir: &std::path::Path, command: &str, args: &[&str], needle: &str) {
    let t = Instant::now();
    let mut all = vec![command];
    all.extend_from_slice(args);
    let out = run(dir, &all);
    let lines: Vec<&str> = out
        .stderr
        .lines()
        .filter(|l| !l.trim().is_empty())
        .collect();
    assert_eq!(out.code, 2, "{args:?}: {}", out.stderr);
    assert_eq!(
        lines.len(),
        1,
        "{args:?}: one line expected: {}",
        out.stderr
    );
    assert!(lines[0].starts_with("error: "), "{args:?}: {}", lines[0]);
    assert!(
        lines[0].contains(needle),
        "{args:?}: `{needle}` not in {}",
        lines[0]
    );
    assert!(!out.stderr.contains("panicked"), "{}", out.stderr);
    assert!(
        t.elapsed() < Duration::from_secs(20),
        "{args:?} took {:?}",
        t.elapsed()
    );
}

#[test]
fn sizes_nobody_means_are_refused_before_anything_is_allocated() {
    let dir = tempfile::tempdir().unwrap();
    let spec = quick(dir.path());
    let s = spec.to_str().unwrap();
    let cases = [
        (
            "roads.0.segments.0.iso8608.length=1e9",
            "roads[0].segments[0].iso8608.length",
        ),
        ("roads.0.segments.0.iso8608.length=1e308", "at most 1e7 m"),
        ("roads.0.step=1e-9", "roads[0].step"),
        ("roads.0.segments.0.iso8608.terms=1000000000", "terms"),
        ("roads.0.segments.0.iso8608.terms=90000", "evaluations"),
        (
            "algorithms.2.nsga3.partitions=1000000000",
            "algorithms[2].nsga3.partitions",
        ),
        (
            "algorithms.1.weighted_sum_ga.divisions=1000000000",
            "divisions",
        ),
        ("algorithms.0.nsga2.population=1000000000000", "population"),
        (
            "algorithms.0.nsga2.population=18446744073709551615",
            "population",
        ),
        (
            "algorithms.0.nsga2.generations=1000000000000",
            "generations",
        ),
        (
            "validation.realisations=1000000000",
            "validation.realisations",
        ),
        (
            "validation.realisations=18446744073709551615",
            "validation.realisations",
        ),
        (
            "roads.3.stationary.band=[1e-320,2.83]",
            "roads[3].stationary.band",
        ),
        (
            "roads.3.stationary.band=[0.011,1e308]",
            "roads[3].stationary.band",
        ),
        (
            "roads.0.events=[{position: 1e12, height: 0.1, length: 1}]",
            "roads[0].events[0]",
        ),
        ("simulation.dt=0.0000015", "memory"),
        ("n_var=1000000000", "n_var"),
    ];
    for (set, needle) in cases {
        refused(dir.path(), "run", &[s, "--quiet", "--set", set], needle);
    }
}

#[test]
fn every_error_names_its_key_or_its_override() {
    let dir = tempfile::tempdir().unwrap();
    let spec = quick(dir.path());
    let s = spec.to_str().unwrap();
    // Overrides are named as written, with the key they got wrong.
    for (set, needle) in [
        ("seeds=[-1]", "--set seeds=[-1]: seeds[0]"),
        ("seeds=[9223372036854775808]", "seeds"),
        (
            "vehicel.speed=3",
            "--set vehicel.speed=3: unknown field `vehicel`",
        ),
        (
            "vehicle.sped=3",
            "--set vehicle.sped=3: vehicle: unknown field `sped`",
        ),
        // A key with a control character is named as the override, escaped.
        (
            "vehi\u{1b}cle.speed=3",
            "--set vehi\\u{1b}cle.speed=3: unknown field `vehi\\u{1b}cle`",
        ),
        (
            "algorithms.0.nsga2.population=abc",
            "population: invalid type",
        ),
        ("objectives=[]", "objectives"),
        ("extends=other.yaml", "--set extends=other.yaml"),
        (
            "roads.0.step=1e-9",
            "--set roads.0.step=1e-9: roads[0].step",
        ),
    ] {
        refused(dir.path(), "evaluate", &[s, "--set", set], needle);
    }
    // Wrong types in the file: the key and its line.
    let road = "roads:\n  - name: r\n    segments:\n      - flat: {length: 300}\n";
    let long = "x".repeat(101);
    for (text, needle) in [
        (format!("name: 42\n{road}"), "name (line 1 column"),
        (
            "name: a\nroads:\n  - name: 42\n    segments:\n      - flat: {length: 300}\n"
                .to_string(),
            "roads[0].name (line 3",
        ),
        (
            "name: a\nroads:\n  - name: r\n    stationary: {class: 5}\n".to_string(),
            "roads[0].stationary.class (line 4",
        ),
        (
            format!("name: a\npaper: {{design: 42}}\n{road}"),
            "paper.design (line 2",
        ),
        (
            format!("name: a\nreport: {{road: 42}}\n{road}"),
            "report.road (line 2",
        ),
        (format!("name: {long}\n{road}"), "at most 100"),
        (
            format!("name: a\ndesigns:\n  baseline: {{stiffness: 30000, damping: 2000}}\n{road}"),
            "designs.baseline",
        ),
    ] {
        let f = write(dir.path(), "bad.yaml", &text);
        refused(dir.path(), "evaluate", &[f.to_str().unwrap()], needle);
    }
}

#[test]
fn files_that_are_not_specs_or_roads_say_so_and_never_print_their_content() {
    let dir = tempfile::tempdir().unwrap();
    let secret = "s3cr3t-token-that-must-not-be-printed-anywhere-at-all:0:0";
    let shadow = write(dir.path(), "shadow", &format!("{secret}\n"));
    let binary = dir.path().join("binary");
    std::fs::write(&binary, [0u8, 159, 146, 150, 0, 1, 2]).unwrap();
    let road = "roads:\n  - name: r\n    segments:\n      - flat: {length: 300}\n";
    for (text, needle) in [
        (
            format!("extends: {}\nname: x\n", shadow.display()),
            "expected struct Spec",
        ),
        (
            format!("extends: {}\nname: x\n", binary.display()),
            "not a text file",
        ),
        (
            "extends: /dev/zero\nname: x\n".to_string(),
            "a device, not a regular file",
        ),
        (
            format!(
                "name: x\nroads:\n  - name: r\n    file: {}\n",
                shadow.display()
            ),
            "x,left,right",
        ),
        (
            format!(
                "name: x\nroads:\n  - name: r\n    file: {}\n",
                binary.display()
            ),
            "not a text file",
        ),
        (
            format!("name: x\n{road}vehicle: {{{secret}: 1}}\n"),
            "unknown field",
        ),
    ] {
        let f = write(dir.path(), "spec.yaml", &text);
        refused(dir.path(), "evaluate", &[f.to_str().unwrap()], needle);
        let out = run(dir.path(), &["evaluate", f.to_str().unwrap()]);
        // At most the offending token's first 40 characters.
        assert!(!out.stderr.contains(&secret[..41]), "{}", out.stderr);
    }
    refused(
        dir.path(),
        "evaluate",
        &["/dev/zero"],
        "a device, not a regular file",
    );
}

/// Makes a FIFO at `path` with `mkfifo`.
fn fifo(path: &std::path::Path) {
    let ok = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .unwrap()
        .success();
    assert!(ok, "mkfifo {}", path.display());
}

#[test]
fn fifos_and_devices_are_refused_at_once_wherever_a_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    let pipe = d.join("pipe");
    fifo(&pipe);
    let p = pipe.to_str().unwrap();
    // A spec, an `extends:` target and a road file that are FIFOs or devices.
    refused(d, "evaluate", &[p], "a FIFO, not a regular file");
    let ext = write(d, "ext.yaml", &format!("extends: {p}\nname: x\n"));
    refused(
        d,
        "evaluate",
        &[ext.to_str().unwrap()],
        "a FIFO, not a regular file",
    );
    for file in [p, "/dev/urandom", "/dev/zero"] {
        let road = write(
            d,
            "road.yaml",
            &format!("name: x\nroads:\n  - name: r\n    file: {file}\n"),
        );
        refused(
            d,
            "evaluate",
            &[road.to_str().unwrap()],
            "not a regular file",
        );
    }
    // Results files, the manifest and a shard that are FIFOs or links to a device.
    assert_eq!(run(d, &["run", s, "--quiet"]).code, 0);
    let res = d.join("results/quick");
    let fronts = res.join("fronts.parquet");
    std::fs::remove_file(&fronts).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &fronts).unwrap();
    for cmd in ["report", "check"] {
        refused(d, cmd, &[s], "fronts.parquet");
    }
    std::fs::remove_file(&fronts).unwrap();
    fifo(&fronts);
    refused(d, "report", &[s], "fronts.parquet");
    let manifest = res.join("manifest.json");
    std::fs::remove_file(&manifest).unwrap();
    fifo(&manifest);
    refused(d, "report", &[s], "a FIFO, not a regular file");
    // A run over such a folder recomputes it.
    let out = run(d, &["run", s, "--quiet", "--force"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(res.join("manifest.json").is_file());
    // A shard's file that is a FIFO is named by `merge`.
    assert_eq!(run(d, &["run", s, "--shard", "0/1"]).code, 0);
    let shards = d.join("results/quick/shards");
    let one = std::fs::read_dir(&shards)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|x| x == "json"))
        .unwrap();
    std::fs::remove_file(&one).unwrap();
    fifo(&one);
    refused(d, "merge", &[s], "a FIFO, not a regular file");
}

#[test]
fn speeds_and_weights_that_would_overflow_or_vanish_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    for (set, needle) in [
        ("vehicle.speed=5e-324", "vehicle.speed"),
        ("vehicle.speed=1e-4", "from 1e-3 to 1e3 m/s"),
        ("vehicle.sprung_mass=1e30", "vehicle.sprung_mass"),
        (
            "scenarios={speeds: [{speed: 1e-300}]}",
            "scenarios.speeds[0].speed",
        ),
        (
            // The same 225 m at 1 mm/s: 2.25·10⁸ steps.
            "scenarios={speeds: [{speed: 0.001}]}",
            "scenarios.speeds[0].speed: at 0.001 m/s the spec's 225 m",
        ),
        (
            "scenarios={loads: [{name: a, weight: 1e308}, {name: b, weight: 1e308}]}",
            "scenarios.loads[0].weight",
        ),
        (
            "scenarios={speeds: [{speed: 10, weight: 1e-320}]}",
            "scenarios.speeds[0].weight",
        ),
        (
            "scenarios={loads: [{name: a, vehicle: {speed: 5e-324}}]}",
            "scenarios.loads[0].vehicle",
        ),
    ] {
        refused(d, "evaluate", &[s, "--set", set], needle);
    }
}

#[test]
fn an_edited_manifest_is_damaged_and_a_forged_one_is_named_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    assert_eq!(run(d, &["run", s, "--quiet"]).code, 0);
    let manifest = d.join("results/quick/manifest.json");
    let text = std::fs::read_to_string(&manifest).unwrap();
    // Edited by hand: the seal no longer matches, so the manifest is damaged.
    let mut m: suspension_lab::results::Manifest = serde_json::from_str(&text).unwrap();
    m.spec_hash = "é".repeat(40);
    std::fs::write(&manifest, serde_json::to_string(&m).unwrap()).unwrap();
    refused(d, "report", &[s], "manifest.json: damaged");
    // Forged consistently (sealed again): another spec's, named, no panic.
    std::fs::write(&manifest, m.sealed_json()).unwrap();
    refused(d, "report", &[s], "made from another spec");
    // A file dropped from the list, sealed again: every run writes it.
    m.spec_hash = serde_json::from_str::<suspension_lab::results::Manifest>(&text)
        .unwrap()
        .spec_hash;
    let files = m.files.clone();
    m.files.retain(|f| f != "selected.parquet");
    std::fs::write(&manifest, m.sealed_json()).unwrap();
    refused(d, "report", &[s], "does not list `selected.parquet`");
    // The list must be what this spec writes: a car study's time histories
    // dropped, or a file it never writes added (sealed again, with its
    // checksum), is damaged, not a smaller or a larger study.
    m.files = files.clone();
    m.files.retain(|f| f != "timeseries.parquet");
    std::fs::write(&manifest, m.sealed_json()).unwrap();
    refused(
        d,
        "report",
        &[s],
        "does not list `timeseries.parquet`, which this spec writes",
    );
    m.files = files;
    m.files.push("other.parquet".into());
    std::fs::copy(
        d.join("results/quick/fronts.parquet"),
        d.join("results/quick/other.parquet"),
    )
    .unwrap();
    m.sha256
        .insert("other.parquet".into(), m.sha256["fronts.parquet"].clone());
    std::fs::write(&manifest, m.sealed_json()).unwrap();
    refused(
        d,
        "check",
        &[s],
        "lists `other.parquet`, which this spec does not write",
    );
    // Dropped without sealing again: damaged; a run recomputes the folder.
    std::fs::write(&manifest, text.replace("\"generalisation.parquet\",", "")).unwrap();
    refused(d, "check", &[s], "manifest.json: damaged");
    let out = run(d, &["run", s, "--quiet"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(!out.stderr.contains("up to date"), "{}", out.stderr);
}

#[test]
fn damaged_or_foreign_results_are_never_reported_as_good() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    // A report that cannot be written leaves no results that look up to date.
    std::fs::write(d.join("reports"), "a file where the reports folder goes").unwrap();
    let out = run(d, &["run", s, "--quiet"]);
    assert_ne!(out.code, 0, "{}", out.stderr);
    assert!(
        !d.join("results/quick/manifest.json").exists(),
        "results committed without their report"
    );
    std::fs::remove_file(d.join("reports")).unwrap();
    let out = run(d, &["run", s, "--quiet"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(out.stderr.contains("runs in"), "{}", out.stderr);
    assert!(d.join("reports/quick/report.md").exists());
    let res = d.join("results/quick");
    // One flipped bit: report and check refuse, naming the file; run recomputes it.
    let sel = res.join("selected.parquet");
    let mut bytes = std::fs::read(&sel).unwrap();
    let k = bytes.len() / 2;
    bytes[k] ^= 1;
    std::fs::write(&sel, &bytes).unwrap();
    for cmd in ["report", "check"] {
        refused(d, cmd, &[s], "selected.parquet: damaged");
    }
    let truncated = res.join("fronts.parquet");
    let f = std::fs::OpenOptions::new()
        .write(true)
        .open(&truncated)
        .unwrap();
    f.set_len(100).unwrap();
    let out = run(d, &["run", s, "--quiet"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(
        out.stderr.contains("damaged")
            && out.stderr.contains("fronts.parquet")
            && out.stderr.contains("selected.parquet"),
        "{}",
        out.stderr
    );
    let out = run(d, &["check", s]);
    assert_eq!(out.code, 0, "{}{}", out.stdout, out.stderr);
    let out = run(d, &["run", s, "--quiet"]);
    assert!(out.stderr.contains("up to date"), "{}", out.stderr);
    // No expectations yet: say how to write them.
    let expected = d.join("quick.expected.yaml");
    let kept = std::fs::read(&expected).unwrap();
    std::fs::remove_file(&expected).unwrap();
    refused(d, "check", &[s], "no expectations yet");
    std::fs::write(&expected, kept).unwrap();
    // Results of another spec or other overrides are not this spec's.
    refused(
        d,
        "report",
        &[s, "--set", "seeds=[5,6]"],
        "made from another spec",
    );
    refused(
        d,
        "check",
        &[s, "--set", "vehicle.speed=30"],
        "made from another spec",
    );
    // A run killed before it cleaned up leaves a staging folder; the next run removes it.
    let dead = d.join("results/.quick.staging-4194305");
    std::fs::create_dir_all(&dead).unwrap();
    let out = run(d, &["run", s, "--quiet", "--force"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(!dead.exists());
}

#[test]
fn a_byte_order_mark_is_read_and_values_that_cannot_mean_anything_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    // A UTF-8 BOM, as some Windows editors write, is not "another document".
    let text = std::fs::read_to_string(&spec).unwrap();
    let bom = write(d, "bom.yaml", &format!("\u{feff}{text}"));
    let out = run(d, &["evaluate", bom.to_str().unwrap()]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    // A road set validated on twice would count every row twice.
    refused(
        d,
        "evaluate",
        &[
            s,
            "--set",
            "variants.front_rear.validation.on=[paper_road, paper_road]",
        ],
        "named twice",
    );
    // A benchmark's scale that makes its reference point or box infinite.
    let zdt = write(
        d,
        "zdt.yaml",
        "name: z\nproblem: zdt1\nobjective_scale: [1.7e308, 1]\nalgorithms:\n  - nsga2: {population: 8, generations: 1}\nseeds: [1]\n",
    );
    refused(
        d,
        "run",
        &[zdt.to_str().unwrap(), "--quiet"],
        "objective_scale",
    );
    // Many objectives inside the documented limits, where the exact
    // hypervolume every generation would take hours: refused, naming why.
    let many = write(
        d,
        "many.yaml",
        "name: m\nproblem: dtlz2\nn_obj: 20\nalgorithms:\n  - nsga2: {population: 100, generations: 5}\nseeds: [1]\n",
    );
    let t = Instant::now();
    refused(
        d,
        "run",
        &[many.to_str().unwrap(), "--quiet"],
        "exact hypervolume",
    );
    assert!(t.elapsed() < Duration::from_secs(5));
}

#[test]
fn what_dead_runs_left_is_swept_and_a_file_in_the_results_place_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    // A file where the results folder goes: refused before any work, nothing left.
    std::fs::create_dir_all(d.join("results")).unwrap();
    std::fs::write(d.join("results/quick"), "not a folder").unwrap();
    let t = Instant::now();
    refused(d, "run", &[s, "--quiet"], "not a results folder");
    assert!(t.elapsed() < Duration::from_secs(10));
    let left: Vec<_> = std::fs::read_dir(d.join("results"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(left, vec!["quick".to_string()], "{left:?}");
    std::fs::remove_file(d.join("results/quick")).unwrap();
    // A folder inside shards/ is not a finished run: the run still completes.
    std::fs::create_dir_all(d.join("results/quick/shards/not-a-run")).unwrap();
    let out = run(d, &["run", s, "--quiet"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    // Staging and old folders (and files) of dead processes go at the next
    // run, even one that finds the results up to date.
    let dead = [
        d.join("results/.quick.staging-4194305"),
        d.join("results/.quick.old-4194306"),
    ];
    std::fs::create_dir_all(&dead[0]).unwrap();
    std::fs::write(&dead[1], "a file an interrupted commit left").unwrap();
    let out = run(d, &["run", s, "--quiet"]);
    assert!(out.stderr.contains("up to date"), "{}", out.stderr);
    for p in &dead {
        assert!(p.symlink_metadata().is_err(), "{} left", p.display());
    }
}

#[test]
fn alias_bombs_are_refused_naming_their_anchor_before_they_expand() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    let list = vec!["1"; 5000].join(", ");
    let uses = vec!["*wide"; 5000].join(", ");
    let wide = write(
        d,
        "wide.yaml",
        &format!("extends: quick.yaml\nname: b\ndesigns: {{x: &wide [{list}], y: [{uses}]}}\n"),
    );
    refused(d, "evaluate", &[wide.to_str().unwrap()], "anchors `wide`");
    let long = "x".repeat(1 << 20);
    let uses = vec!["*s"; 3000].join(", ");
    let strings = write(
        d,
        "strings.yaml",
        &format!(
            "extends: quick.yaml\nname: b\ndescription: &s {long}\ndesigns: {{y: [{uses}]}}\n"
        ),
    );
    refused(d, "evaluate", &[strings.to_str().unwrap()], "alias bomb");
    let list = vec!["1"; 3000].join(",");
    let uses = vec!["*a"; 3000].join(",");
    let set = format!("description={{x: &a [{list}], y: [{uses}]}}");
    refused(d, "evaluate", &[s, "--set", &set], "alias bomb");
}

#[test]
fn memory_is_held_against_the_address_space_limit_not_only_the_machines() {
    // 10 000 realisations of every scenario's wheel inputs: about 10 GB,
    // within this machine's memory perhaps, never within a 6 GiB `ulimit -v`
    // (what a Slurm job's limit looks like to the process): refused, not aborted.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    quick(d);
    let bin = assert_cmd::cargo::cargo_bin("suspension-lab");
    let o = std::process::Command::new("bash")
        .arg("-c")
        .arg(format!(
            "ulimit -v 6291456; exec timeout -s KILL 60 '{}' evaluate quick.yaml --set 'scenarios={{realisations: 10000}}'",
            bin.display()
        ))
        .current_dir(d)
        .env("CI", "1")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("scenarios.realisations") && err.contains("address-space limit"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
}

#[test]
fn errors_name_the_key_or_option_they_are_about() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    let n0 = write(d, "n0.yaml", "name: m\nproblem: dtlz2\nn_obj: 0\n");
    refused(
        d,
        "run",
        &[n0.to_str().unwrap()],
        "n_obj (line 3 column 1): expected at least 2 objectives, got 0",
    );
    // A road too short for a load's own speed names that load's key.
    refused(
        d,
        "run",
        &[
            s,
            "--quiet",
            "--set",
            "variants.front_rear.scenarios={loads: [{name: a, vehicle: {speed: 0.001}}]}",
        ],
        "scenarios.loads[0].vehicle.speed",
    );
    // A negative number where a count goes is a bad value of that option,
    // not an unknown argument.
    for (args, option) in [
        (vec!["slurm", s, "--shards", "-1"], "--shards"),
        (
            vec!["slurm", s, "--shards", "2", "--cpus-per-task", "-4"],
            "--cpus-per-task",
        ),
        (vec!["evaluate", s, "--realisation", "-3"], "--realisation"),
    ] {
        let out = run(d, &args);
        assert_eq!(out.code, 2, "{args:?}: {}", out.stderr);
        let first = out.stderr.lines().next().unwrap_or_default();
        assert!(
            first.starts_with("error: invalid value '-") && first.contains(option),
            "{args:?}: {}",
            out.stderr
        );
        assert!(out.stderr.lines().count() <= 3, "{}", out.stderr);
    }
}

#[test]
fn work_estimated_above_the_limit_is_refused_naming_the_key_that_drives_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = quick(d);
    let s = spec.to_str().unwrap();
    // 100 000 fresh realisations of every road set: inside the size limits,
    // hours of road generation and simulation on any machine.
    refused(
        d,
        "run",
        &[s, "--quiet", "--set", "validation.realisations=100000"],
        "validation.realisations: this is about",
    );
    // The same study is allowed more time than it needs, and refused with
    // less: the limit is the estimate on this machine, not a size.
    refused(
        d,
        "run",
        &[s, "--quiet", "--max-hours", "0.000001"],
        "pass --max-hours 1 to run it anyway",
    );
    assert!(
        !d.join("results/quick").exists(),
        "a refused run wrote results"
    );
    refused(
        d,
        "evaluate",
        &[s, "--max-hours", "0.0000001"],
        "designs: this is about",
    );
    refused(
        d,
        "merge",
        &[s, "--quiet", "--max-hours", "0.000001"],
        "this is about",
    );
    for bad in ["0", "-1", "nan", "inf", "x"] {
        let out = run(d, &["run", s, "--max-hours", bad]);
        assert_eq!(out.code, 2, "{bad}: {}", out.stderr);
        assert!(
            out.stderr.contains("--max-hours") && out.stderr.contains("positive number of hours"),
            "{bad}: {}",
            out.stderr
        );
    }
    // Within the limit the run says what was estimated beside what it took.
    let out = run(d, &["run", s, "--quiet", "--max-hours", "2"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(out.stderr.contains("(estimated "), "{}", out.stderr);
}
