//! A snapshot of report.md from a small, fixed run: any change to the model,
//! the optimisers or the report's text shows up here as a reviewable diff.

use std::path::PathBuf;
use std::process::Command;

use assert_cmd::cargo::CommandCargoExt;

#[test]
fn report_md_snapshot() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(root.join("experiments/quick.yaml"), d.join("snap.yaml")).unwrap();
    std::fs::copy(root.join("experiments/paper.yaml"), d.join("paper.yaml")).unwrap();
    let sets = [
        "seeds=[3]",
        "algorithms=[{nsga2: {population: 8, generations: 2}}, {weighted_sum_ga: {population: 8, generations: 2, divisions: 1}}]",
        "variants={front_rear: {roads: [paper_road]}, uniform: {grouping: uniform, roads: [long_wave]}}",
        "name=snap",
    ];
    let mut cmd = Command::cargo_bin("suspension-lab").unwrap();
    cmd.current_dir(d)
        .env("CI", "1")
        .arg("run")
        .arg("snap.yaml");
    for s in sets {
        cmd.args(["--set", s]);
    }
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = std::fs::read_to_string(d.join("reports/snap/report.md")).unwrap();
    // Lines that differ between runs by design say "this run".
    let stable: String = md
        .lines()
        .filter(|l| !l.contains("this run"))
        .map(|l| format!("{l}\n"))
        .collect();
    insta::assert_snapshot!(stable);
}
