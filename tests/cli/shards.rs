//! Sharded studies: any split of the runs, merged, gives the Parquet files of a
//! plain run byte for byte; a shard killed midway and started again redoes only
//! what it had not finished; bad shard arguments and incomplete or foreign
//! shards are one-line errors naming what is wrong.

use std::path::{Path, PathBuf};
use std::process::Command;

use assert_cmd::cargo::CommandCargoExt;

use crate::common::{parquet, quick_runs, study};

fn bin(dir: &Path) -> Command {
    let mut c = Command::cargo_bin("suspension-lab").unwrap();
    c.current_dir(dir).env("CI", "1");
    c
}

/// Runs the tool; exit code and stderr.
fn run(dir: &Path, args: &[&str]) -> (i32, String) {
    let o = bin(dir).args(args).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into(),
    )
}

#[test]
fn any_split_merged_equals_a_plain_run() {
    let plain = study();
    assert_eq!(run(plain.path(), &["run", "quick.yaml", "--quiet"]).0, 0);
    let expected = parquet(&plain.path().join("results/quick"));
    assert!(
        expected.len() >= 6,
        "{:?}",
        expected.iter().map(|e| &e.0).collect::<Vec<_>>()
    );
    for n in [1usize, 3, 7, 20] {
        let d = study();
        let mut runs = 0;
        for i in 0..n {
            let (code, err) = run(
                d.path(),
                &["run", "quick.yaml", "--shard", &format!("{i}/{n}")],
            );
            assert_eq!(code, 0, "{err}");
            // "quick: shard i/n: k runs, …"
            runs += err
                .split("runs,")
                .next()
                .and_then(|s| s.rsplit(' ').nth(1))
                .and_then(|k| k.parse::<usize>().ok())
                .unwrap_or_else(|| panic!("{err}"));
        }
        assert_eq!(runs, quick_runs(), "every run in exactly one of {n} shards");
        let (code, err) = run(d.path(), &["merge", "quick.yaml"]);
        assert_eq!(code, 0, "{err}");
        let got = parquet(&d.path().join("results/quick"));
        assert_eq!(got.len(), expected.len());
        for ((name, a), (_, b)) in expected.iter().zip(&got) {
            assert!(a == b, "{name} differs after {n} shards and a merge");
        }
        // The report is written, and the finished runs stay for another merge.
        assert!(d.path().join("reports/quick/report.md").exists());
        assert_eq!(
            std::fs::read_dir(d.path().join("results/quick/shards"))
                .unwrap()
                .count(),
            quick_runs()
        );
    }
}

#[test]
fn a_killed_shard_started_again_redoes_only_the_unfinished_runs() {
    let d = study();
    let dir = d.path();
    // A budget at which the runs take seconds, so the kill lands midway.
    let sets = [
        "--set",
        "algorithms=[{nsga2: {population: 60, generations: 120}}, {weighted_sum_ga: {population: 60, generations: 120}}, {nsga3: {population: 60, generations: 120}}]",
    ];
    let mut args = vec!["run", "quick.yaml", "--shard", "0/1"];
    args.extend(sets);
    let mut child = bin(dir).args(&args).spawn().unwrap();
    let shards = dir.join("results/quick/shards");
    let start = std::time::Instant::now();
    let count = |p: &Path| {
        std::fs::read_dir(p)
            .map(|r| {
                r.filter(|e| {
                    e.as_ref()
                        .is_ok_and(|e| e.file_name().to_string_lossy().ends_with(".json"))
                })
                .count()
            })
            .unwrap_or(0)
    };
    while count(&shards) < 2 {
        assert!(start.elapsed().as_secs() < 120, "no run finished in 120 s");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before: Vec<(PathBuf, Vec<u8>, std::time::SystemTime)> = std::fs::read_dir(&shards)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| {
            let m = std::fs::metadata(&p).unwrap().modified().unwrap();
            (p.clone(), std::fs::read(&p).unwrap(), m)
        })
        .collect();
    assert!(
        before.len() >= 2 && before.len() < quick_runs(),
        "killed midway: {} of {} finished",
        before.len(),
        quick_runs()
    );
    let (code, err) = run(dir, &args);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains(&format!(
            "{} runs, {} finished before",
            quick_runs(),
            before.len()
        )),
        "{err}"
    );
    for (p, bytes, mtime) in &before {
        assert_eq!(
            &std::fs::read(p).unwrap(),
            bytes,
            "{} rewritten",
            p.display()
        );
        assert_eq!(&std::fs::metadata(p).unwrap().modified().unwrap(), mtime);
    }
    assert_eq!(count(&shards), quick_runs());
    // No temporary file of the killed write is left to confuse a merge.
    let mut merge = vec!["merge", "quick.yaml"];
    merge.extend(sets);
    let (code, err) = run(dir, &merge);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn bad_shards_are_one_line_errors_naming_what_is_wrong() {
    let d = study();
    let dir = d.path();
    for bad in ["3/3", "x", "1/0", "-1/3", "2"] {
        let (code, err) = run(dir, &["run", "quick.yaml", "--shard", bad]);
        assert_eq!(code, 2, "{bad}: {err}");
        assert_eq!(err.lines().count(), 1, "{bad}: {err}");
        assert!(
            err.contains("--shard: expected I/N") && err.contains(&format!("`{bad}`")),
            "{bad}: {err}"
        );
    }
    // A merge before every shard ran names a missing run.
    assert_eq!(run(dir, &["run", "quick.yaml", "--shard", "0/3"]).0, 0);
    let (code, err) = run(dir, &["merge", "quick.yaml"]);
    assert_eq!(code, 2);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("missing: variant") && err.contains("has not finished"),
        "{err}"
    );
    // Shards of another spec (here: another speed) are named, not merged.
    for i in 1..3 {
        assert_eq!(
            run(dir, &["run", "quick.yaml", "--shard", &format!("{i}/3")]).0,
            0
        );
    }
    let (code, err) = run(dir, &["merge", "quick.yaml", "--set", "vehicle.speed=16"]);
    assert_eq!(code, 2);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("was made from another spec"), "{err}");
    // The merge of the right spec still works, and merge never touched results.
    assert_eq!(run(dir, &["merge", "quick.yaml"]).0, 0);
    // A changed bit, or a run relabelled as another, is named, never merged.
    let shards = dir.join("results/quick/shards");
    let files: Vec<PathBuf> = std::fs::read_dir(&shards)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    let (a, b) = (&files[0], &files[1]);
    let (text_a, text_b) = (
        std::fs::read_to_string(a).unwrap(),
        std::fs::read_to_string(b).unwrap(),
    );
    let digit = text_a.find("\"x\":[").unwrap() + 6;
    let mut flipped = text_a.clone().into_bytes();
    flipped[digit] = if flipped[digit] == b'1' { b'2' } else { b'1' };
    std::fs::write(a, &flipped).unwrap();
    let (code, err) = run(dir, &["merge", "quick.yaml"]);
    assert_eq!((code, err.lines().count()), (2, 1), "{err}");
    assert!(
        err.contains(a.file_name().unwrap().to_str().unwrap()) && err.contains("damaged"),
        "{err}"
    );
    // b's content under a's name, its labels changed to a's.
    let label = |t: &str, k: &str| -> String {
        let v: serde_json::Value = serde_json::from_str(t).unwrap();
        v[k].to_string()
    };
    let mut relabelled = text_b.clone();
    for k in ["variant", "algorithm", "road", "seed"] {
        relabelled = relabelled.replacen(
            &format!("\"{k}\":{}", label(&text_b, k)),
            &format!("\"{k}\":{}", label(&text_a, k)),
            1,
        );
    }
    std::fs::write(a, relabelled).unwrap();
    let (code, err) = run(dir, &["merge", "quick.yaml"]);
    assert_eq!((code, err.lines().count()), (2, 1), "{err}");
    assert!(err.contains("damaged"), "{err}");
    std::fs::write(a, &text_a).unwrap();
    assert_eq!(run(dir, &["merge", "quick.yaml"]).0, 0);
}

#[test]
fn the_slurm_scripts_name_every_path_absolutely() {
    let d = study();
    let dir = d.path();
    let o = bin(dir)
        .args([
            "slurm",
            "quick.yaml",
            "--shards",
            "4",
            "--partition",
            "short",
            "--time",
            "00:30:00",
            "--cpus-per-task",
            "2",
            "--sbatch-option=--mem=2G",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let array = std::fs::read_to_string(dir.join("slurm/quick/array.sh")).unwrap();
    let merge = std::fs::read_to_string(dir.join("slurm/quick/merge.sh")).unwrap();
    for line in [
        "#SBATCH --array=0-3",
        "#SBATCH --cpus-per-task=2",
        "#SBATCH --partition=short",
        "#SBATCH --time=00:30:00",
        "#SBATCH --mem=2G",
        "--shard \"$SLURM_ARRAY_TASK_ID/4\"",
    ] {
        assert!(array.contains(line), "array.sh lacks {line}:\n{array}");
    }
    assert!(
        merge.contains(" merge ") && !merge.contains("--array"),
        "{merge}"
    );
    // Every path is absolute: the binary, the spec, the working folder, the logs.
    let spec = std::fs::canonicalize(dir.join("quick.yaml")).unwrap();
    for script in [&array, &merge] {
        assert!(script.contains(&spec.display().to_string()), "{script}");
        let exec = script.lines().find(|l| l.starts_with("exec ")).unwrap();
        let binary = exec.split_whitespace().nth(1).unwrap().trim_matches('\'');
        assert!(
            Path::new(binary).is_absolute() && Path::new(binary).exists(),
            "{exec}"
        );
        let cd = script.lines().find(|l| l.starts_with("cd ")).unwrap();
        assert!(Path::new(cd[3..].trim_matches('\'')).is_absolute(), "{cd}");
        let out = script
            .lines()
            .find(|l| l.starts_with("#SBATCH --output="))
            .unwrap();
        assert!(
            Path::new(&out["#SBATCH --output=".len()..]).is_absolute(),
            "{out}"
        );
    }
    // A spec's slurm: block is used where no flag says otherwise.
    let with_block = format!(
        "{}slurm: {{partition: long, options: [--account=lab]}}\n",
        std::fs::read_to_string(dir.join("quick.yaml")).unwrap()
    );
    std::fs::write(dir.join("quick.yaml"), with_block).unwrap();
    let o = bin(dir)
        .args(["slurm", "quick.yaml", "--shards", "2"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let array = std::fs::read_to_string(dir.join("slurm/quick/array.sh")).unwrap();
    assert!(array.contains("#SBATCH --partition=long") && array.contains("#SBATCH --account=lab"));
    assert!(array.contains("#SBATCH --cpus-per-task=1"), "{array}");
}

#[test]
fn job_scripts_cannot_be_hijacked_by_what_they_quote() {
    let d = study();
    let dir = d.path();
    // A control character in any value or path is refused, naming where it came from.
    for (args, needle) in [
        (vec!["--partition", "a\ntouch pwned; exit 0"], "--partition"),
        (vec!["--time", "1:00\r\n#SBATCH --x"], "--time"),
        (
            vec!["--sbatch-option", "--comment=x\ntouch pwned"],
            "--sbatch-option",
        ),
        (vec!["--set", "description=a\ntouch pwned"], "--set"),
    ] {
        let mut all = vec!["slurm", "quick.yaml", "--shards", "2"];
        all.extend(args);
        let (code, err) = run(dir, &all);
        assert_eq!((code, err.lines().count()), (2, 1), "{err}");
        assert!(
            err.contains(needle) && err.contains("control character"),
            "{err}"
        );
    }
    let odd = dir.join("a\nb");
    std::fs::create_dir_all(&odd).unwrap();
    for f in ["quick.yaml", "paper.yaml"] {
        std::fs::copy(dir.join(f), odd.join(f)).unwrap();
    }
    let (code, err) = run(&odd, &["slurm", "quick.yaml", "--shards", "2"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("path") && err.contains("control character"),
        "{err}"
    );
    // sbatch reads #SBATCH lines with its own parser, not a shell: a value
    // there with a quote, a backslash or white space is refused, naming it.
    for (flag, value) in [
        ("--partition", "a'b $(touch pwned1)"),
        ("--time", "1:00 --x"),
        ("--sbatch-option", "--comment=\"x\""),
        ("--sbatch-option", "--comment=a\\b"),
    ] {
        let (code, err) = run(dir, &["slurm", "quick.yaml", "--shards", "2", flag, value]);
        assert_eq!((code, err.lines().count()), (2, 1), "{err}");
        assert!(err.contains(flag) && err.contains("#SBATCH"), "{err}");
    }
    let with_zero = format!(
        "{}slurm: {{cpus_per_task: 0}}\n",
        std::fs::read_to_string(dir.join("quick.yaml")).unwrap()
    );
    std::fs::write(dir.join("zero.yaml"), with_zero).unwrap();
    let (code, err) = run(dir, &["slurm", "zero.yaml", "--shards", "2"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("cpus_per_task") && err.contains("at least 1"),
        "{err}"
    );
    // `$(…)`, backticks and `$` are plain characters to sbatch; in the
    // commands the script runs they are quoted: it runs its shard and nothing else.
    let (code, err) = run(
        dir,
        &[
            "slurm",
            "quick.yaml",
            "--shards",
            "2",
            "--partition",
            "a$(touch${IFS}pwned1)",
            "--time",
            "`touch${IFS}pwned2`",
            "--sbatch-option",
            "--comment=$(touch${IFS}pwned3)",
            "--set",
            "description=it's `touch pwned4` $(touch pwned5)",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let script = dir.join("slurm/quick/array.sh");
    let o = Command::new("bash")
        .arg(&script)
        .env("SLURM_ARRAY_TASK_ID", "0")
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for k in 1..=5 {
        assert!(!dir.join(format!("pwned{k}")).exists(), "pwned{k}");
    }
    assert!(dir.join("results/quick/shards").is_dir());
}
