//! A real one-node Slurm cluster (started by scripts/slurm-cluster.sh, as
//! .ci/run does): the quick study submitted as a 3-task job array with its merge
//! job after it gives the Parquet files of a plain local run. It needs a
//! cluster, so plain `cargo test` reports it as ignored; .ci/run starts the
//! cluster and runs it with `cargo test --test slurm -- --ignored`, where a
//! cluster that is not up fails it.

use std::process::Command;
use std::time::{Duration, Instant};

use assert_cmd::cargo::CommandCargoExt;

mod common;
use common::{parquet, study};

fn cluster_is_up() -> bool {
    Command::new("sinfo")
        .args(["-h", "-o", "%T"])
        .output()
        .is_ok_and(|o| {
            o.status.success()
                && String::from_utf8_lossy(&o.stdout)
                    .lines()
                    .any(|l| ["idle", "mixed", "allocated"].contains(&l.trim()))
        })
}

/// The state of a job, or None once Slurm has forgotten it.
fn state(id: &str) -> Option<String> {
    let o = Command::new("scontrol")
        .args(["show", "job", id, "-o"])
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&o.stdout);
    text.split_whitespace()
        .find_map(|w| w.strip_prefix("JobState="))
        .map(str::to_owned)
}

#[test]
#[ignore = "needs a Slurm cluster: bash scripts/slurm-cluster.sh start, then cargo test --test slurm -- --ignored"]
fn a_job_array_of_three_shards_and_its_merge_equal_a_plain_run() {
    assert!(
        cluster_is_up(),
        "no Slurm cluster is up: start one with bash scripts/slurm-cluster.sh start"
    );
    let plain = study();
    let o = Command::cargo_bin("suspension-lab")
        .unwrap()
        .current_dir(plain.path())
        .env("CI", "1")
        .args(["run", "quick.yaml"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let d = study();
    let o = Command::cargo_bin("suspension-lab")
        .unwrap()
        .current_dir(d.path())
        .env("CI", "1")
        .args([
            "slurm",
            "quick.yaml",
            "--shards",
            "3",
            "--submit",
            "--time",
            "00:10:00",
        ])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // "submitted: array 12, merge 13 (after the array succeeds)"
    let line = out
        .lines()
        .find(|l| l.starts_with("submitted:"))
        .expect("job ids printed");
    let ids: Vec<&str> = line
        .split(|c: char| !c.is_ascii_digit())
        .filter(|s| !s.is_empty())
        .collect();
    assert_eq!(ids.len(), 2, "{line}");
    let merge = ids[1];
    let start = Instant::now();
    loop {
        match state(merge).as_deref() {
            Some("COMPLETED") | None => break,
            Some(s @ ("FAILED" | "CANCELLED" | "TIMEOUT" | "NODE_FAIL" | "OUT_OF_MEMORY")) => {
                let log = std::fs::read_to_string(d.path().join("slurm/quick/merge.log"))
                    .unwrap_or_default();
                panic!("merge job {merge} ended {s}:\n{log}");
            }
            Some(s) if s.contains("DependencyNeverSatisfied") => panic!("the array failed"),
            _ => {}
        }
        assert!(
            start.elapsed() < Duration::from_secs(600),
            "merge job {merge} still {:?} after 10 minutes",
            state(merge)
        );
        std::thread::sleep(Duration::from_millis(250));
    }
    let results = d.path().join("results/quick");
    assert!(
        results.join("manifest.json").exists(),
        "the merge wrote no results"
    );
    let shards = std::fs::read_dir(results.join("shards")).unwrap().count();
    assert_eq!(
        shards,
        common::quick_runs(),
        "every run came back from an array task"
    );
    let (a, b) = (
        parquet(&plain.path().join("results/quick")),
        parquet(&results),
    );
    assert_eq!(a.len(), b.len());
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(
            x == y,
            "{name} differs between the Slurm array and a plain run"
        );
    }
    assert!(d.path().join("reports/quick/report.md").exists());
    for i in 0..3 {
        assert!(d.path().join(format!("slurm/quick/shard-{i}.log")).exists());
    }
}

#[test]
#[ignore = "needs a Slurm cluster: bash scripts/slurm-cluster.sh start, then cargo test --test slurm -- --ignored"]
fn sbatch_reads_the_scripts_options_exactly_as_they_were_given() {
    assert!(
        cluster_is_up(),
        "no Slurm cluster is up: start one with bash scripts/slurm-cluster.sh start"
    );
    let d = study();
    let o = Command::cargo_bin("suspension-lab")
        .unwrap()
        .current_dir(d.path())
        .env("CI", "1")
        .args([
            "slurm",
            "quick.yaml",
            "--shards",
            "2",
            "--partition",
            "debug",
            "--time",
            "00:10:00",
            "--sbatch-option=--comment=suspension-lab_check",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dir = d.path().join("slurm/quick");
    let array = std::fs::read_to_string(dir.join("array.sh")).unwrap();
    // The task's work limit is the job's time limit: refused at its start,
    // not killed at its end.
    assert!(
        array.contains(&format!("--max-hours {}", 10.0 / 60.0)),
        "{array}"
    );
    // What sbatch's own parser makes of the #SBATCH lines: submitted held,
    // read back from the controller, cancelled.
    let sub = Command::new("sbatch")
        .args(["--hold", "--parsable"])
        .arg(dir.join("array.sh"))
        .current_dir(d.path())
        .output()
        .unwrap();
    assert!(
        sub.status.success(),
        "{}",
        String::from_utf8_lossy(&sub.stderr)
    );
    let id = String::from_utf8_lossy(&sub.stdout)
        .trim()
        .split(';')
        .next()
        .unwrap()
        .to_string();
    let shown = Command::new("scontrol")
        .args(["show", "job", &id, "-o"])
        .output()
        .unwrap();
    let _ = Command::new("scancel").arg(&id).status();
    let text = String::from_utf8_lossy(&shown.stdout).to_string();
    let field = |k: &str| {
        text.split_whitespace()
            .find_map(|w| w.strip_prefix(&format!("{k}=")).map(str::to_owned))
            .unwrap_or_default()
    };
    assert_eq!(field("Partition"), "debug", "{text}");
    assert_eq!(field("TimeLimit"), "00:10:00", "{text}");
    assert_eq!(field("Comment"), "suspension-lab_check", "{text}");
    assert!(
        field("StdOut").starts_with(&dir.canonicalize().unwrap().display().to_string()),
        "{text}"
    );
    // The merge script parses as well (tested, not submitted).
    let merge = Command::new("sbatch")
        .arg("--test-only")
        .arg(dir.join("merge.sh"))
        .current_dir(d.path())
        .output()
        .unwrap();
    assert!(
        merge.status.success(),
        "{}",
        String::from_utf8_lossy(&merge.stderr)
    );
}
