//! A snapshot of report.md from a small, fixed run: any change to the model,
//! the optimisers or the report's text shows up here as a reviewable diff.

use std::path::PathBuf;
use std::process::Command;

use assert_cmd::cargo::CommandCargoExt;

/// The report without the lines that differ between runs by design (they say
/// "this run").
fn stable(md: &str) -> String {
    md.lines()
        .filter(|l| !l.contains("this run"))
        .map(|l| format!("{l}\n"))
        .collect()
}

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
    let stable = stable(&md);
    insta::assert_snapshot!(stable);
}

#[test]
fn another_cars_report_knows_nothing_of_the_paper_and_shows_its_named_design() {
    // experiments/examples/small_car.yaml: another car, its own baseline and a
    // named design `sport`, no `paper:` block; a small budget.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(
        root.join("experiments/examples/small_car.yaml"),
        d.join("car.yaml"),
    )
    .unwrap();
    let out = Command::cargo_bin("suspension-lab")
        .unwrap()
        .current_dir(d)
        .env("CI", "1")
        .args([
            "run",
            "car.yaml",
            "--set",
            "algorithms=[{nsga2: {population: 10, generations: 3}}]",
            "--set",
            "seeds=[1, 2]",
            "--set",
            "validation.realisations=2",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = std::fs::read_to_string(d.join("reports/small_car/report.md")).unwrap();
    assert!(
        !md.to_lowercase().contains("paper")
            && !md.contains("Table 1")
            && !md.contains("published"),
        "paper wording in another car's report:\n{md}"
    );
    // The named design wherever the baseline is: every road set, the
    // designs and peaks tables, out of sample, the modes and the margins.
    let sections = [
        "## Every road set",
        "## Designs — road `class_c`",
        "| design | max_suspension_travel [m]",
        "## Out of sample",
        "Natural frequency and damping ratio",
        "On `class_c`: the ISO 2631-1",
    ];
    for s in sections {
        let at = md.find(s).unwrap_or_else(|| panic!("no `{s}`:\n{md}"));
        let next = md[at + s.len()..]
            .find("\n## ")
            .map_or(md.len(), |n| at + s.len() + n);
        assert!(
            md[at..next].contains("sport"),
            "`sport` missing after `{s}`"
        );
    }
    // One run group: no ablation to compare, only its run time; the limits
    // the conventions state are the spec's.
    assert!(!md.contains("## Ablation") && md.contains("## Run time"));
    // The report opens with the verdict: this car's pick does not hold its
    // J1 gain on fresh roads, so it keeps the baseline and names the closest
    // candidate with its values.
    let verdict = md.find("## Verdict").expect("a verdict");
    assert!(verdict < md.find("## Designs").unwrap());
    assert!(
        md[verdict..].starts_with("## Verdict\n\n**Keep the baseline**"),
        "{md}"
    );
    assert!(
        md[verdict..].contains("The closest candidate: front springs "),
        "{md}"
    );
    assert!(md.contains("max |θx| (0.08 rad)"), "{md}");
    let stable = stable(&md);
    insta::assert_snapshot!(stable);
}
