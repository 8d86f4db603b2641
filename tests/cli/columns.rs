//! Every results file a run writes, held against its columns' declaration
//! (`results::declared`), and `docs/results.md`'s column tables printed from
//! the same declarations: the writer, the declaration and the documentation
//! cannot drift apart.

use std::path::Path;

use suspension_lab::results::columns::{markdown, mismatches, Kind};
use suspension_lab::results::key::RUN_KEY;
use suspension_lab::results::{
    self, declared, ComparisonRow, DesignRow, FrontRow, GeneralisationRow, GenerationRow, KneeRow,
    LinearisedRow, PopulationRow, Record, ReferenceRow, ResponseRow, ScenarioRow, SelectedRow,
    SpeedClassRow, Table, ToleranceRow, TraceRecord, VerdictSetRow,
};

use crate::common::{root, run, study, write};

/// The mismatches of every declared file in `dir` (each must be there).
fn held(dir: &Path, files: &[&str]) -> Vec<String> {
    let mut out = Vec::new();
    for (file, columns) in declared() {
        if !files.contains(&file) {
            continue;
        }
        let t = Table::read_parquet(&dir.join(file)).unwrap();
        let found: Vec<(String, Kind)> = t
            .columns
            .iter()
            .map(|(n, v)| (n.clone(), Kind::of(v)))
            .collect();
        out.extend(
            mismatches(&columns, &found)
                .into_iter()
                .map(|m| format!("{file}: {m}")),
        );
    }
    out
}

/// `R`'s file in `from`, read into rows and written again into `to`: its
/// name, and what differs where the bytes are not the same.
fn rewritten<R: Record>(from: &Path, to: &Path) -> (&'static str, Option<String>) {
    let rows: Vec<R> = match results::read(from) {
        Ok(rows) => rows,
        Err(e) => return (R::FILE, Some(format!("{}: {e}", R::FILE))),
    };
    if let Err(e) = results::write(to, &rows) {
        return (R::FILE, Some(format!("{}: {e}", R::FILE)));
    }
    let (a, b) = (
        std::fs::read(from.join(R::FILE)).unwrap(),
        std::fs::read(to.join(R::FILE)).unwrap(),
    );
    let differs =
        (a != b).then(|| format!("{}: read and written again, its bytes differ", R::FILE));
    (R::FILE, differs)
}

/// Every row codec, read and written again, against the files a run wrote:
/// the files checked and what differs.
fn codecs(from: &Path, to: &Path) -> (Vec<&'static str>, Vec<String>) {
    let (files, differs): (Vec<_>, Vec<_>) = [
        rewritten::<FrontRow>(from, to),
        rewritten::<GenerationRow>(from, to),
        rewritten::<ReferenceRow>(from, to),
        rewritten::<SelectedRow>(from, to),
        rewritten::<GeneralisationRow>(from, to),
        rewritten::<VerdictSetRow>(from, to),
        rewritten::<KneeRow>(from, to),
        rewritten::<ToleranceRow>(from, to),
        rewritten::<ScenarioRow>(from, to),
        rewritten::<ResponseRow>(from, to),
        rewritten::<SpeedClassRow>(from, to),
        rewritten::<ComparisonRow>(from, to),
        rewritten::<DesignRow>(from, to),
        rewritten::<LinearisedRow>(from, to),
        rewritten::<TraceRecord>(from, to),
        rewritten::<PopulationRow>(from, to),
    ]
    .into_iter()
    .unzip();
    (files, differs.into_iter().flatten().collect())
}

#[test]
fn every_file_a_run_writes_has_exactly_its_declared_columns_and_reads_back_losslessly() {
    let d = study();
    let o = run(d.path(), &["run", "quick.yaml", "--quiet", "--history"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let dir = d.path().join("results/quick");
    // quick.yaml's cars are linear: a nonlinear car's run writes
    // linearised.parquet, which joins quick's files for the checks.
    write(
        d.path(),
        "nl.yaml",
        "name: nl
simulation: {duration: 10.0, dt: 0.001}
vehicle: {dampers: {rebound_ratio: 2.5, knee: 0.1, high_speed_ratio: 0.5}, bump_stops: {clearance: 0.03, stiffness: 250000}, rebound_stops: {clearance: 0.02, stiffness: 150000}, tyres: {contact: one_sided}}
roads:
  - name: r
    segments:
      - iso8608: {class: C, length: 120, seed: 2}
      - bump: {height: 0.05, length: 1.0}
      - iso8608: {class: C, length: 40, seed: 3}
algorithms:
  - nsga2: {population: 8, generations: 2}
seeds: [1]
",
    );
    let o = run(d.path(), &["run", "nl.yaml", "--quiet"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    std::fs::copy(
        d.path().join("results/nl").join(LinearisedRow::FILE),
        dir.join(LinearisedRow::FILE),
    )
    .unwrap();
    let all: Vec<&str> = declared().iter().map(|(f, _)| *f).collect();
    for f in &all {
        assert!(dir.join(f).exists(), "quick.yaml --history writes no {f}");
    }
    let wrong = held(&dir, &all);
    assert!(wrong.is_empty(), "{wrong:#?}");
    // Every codec is lossless: each file read into its rows and written again
    // is the same bytes.
    let again = d.path().join("again");
    std::fs::create_dir_all(&again).unwrap();
    let (checked, lossy) = codecs(&dir, &again);
    assert!(lossy.is_empty(), "{lossy:#?}");
    // Every declared file's codec is among them: a new file is not forgotten.
    assert_eq!(
        checked, all,
        "the codecs checked are not the declared files"
    );
    // A benchmark's files: objectives f1, f2, … and x1, x2, … instead of the car's.
    write(
        d.path(),
        "bench.yaml",
        "name: bench\nproblem: zdt1\nalgorithms:\n  - nsga2: {population: 12, generations: 3}\n  - nsga3: {population: 12, generations: 3}\nseeds: [1, 2]\n",
    );
    let o = run(d.path(), &["run", "bench.yaml", "--quiet", "--history"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let files = [
        "fronts.parquet",
        "generations.parquet",
        "selected.parquet",
        "comparisons.parquet",
        "population.parquet",
    ];
    let wrong = held(&d.path().join("results/bench"), &files);
    assert!(wrong.is_empty(), "{wrong:#?}");
}

/// With `SUSPENSION_LAB_BLESS_DOCS=1` the test writes the declared tables
/// into `docs/results.md` instead of failing (review the diff, then commit).
#[test]
fn the_documentation_prints_every_declared_table() {
    let path = root().join("docs/results.md");
    let mut docs = std::fs::read_to_string(&path).unwrap();
    let bless = std::env::var_os("SUSPENSION_LAB_BLESS_DOCS").is_some();
    let mut wrong = Vec::new();
    let key = (
        "Columns shared by the per-run tables".to_string(),
        RUN_KEY.to_vec(),
    );
    let files = declared()
        .into_iter()
        .map(|(f, c)| (format!("## `{f}`"), c));
    for (heading, columns) in std::iter::once(key).chain(files) {
        let file = &heading;
        // The shared key's table, then each file's section.
        let at = docs
            .find(&heading)
            .unwrap_or_else(|| panic!("docs/results.md has no section {heading}"));
        let start = at
            + docs[at..]
                .find("| column |")
                .unwrap_or_else(|| panic!("docs/results.md's {heading} has no column table"));
        let len: usize = docs[start..]
            .lines()
            .take_while(|l| l.starts_with('|'))
            .map(|l| l.len() + 1)
            .sum();
        let expected = markdown(&columns);
        if docs[start..start + len] != expected {
            wrong.push(format!("{file}: it should read\n{expected}"));
            docs.replace_range(start..start + len, &expected);
        }
    }
    if bless {
        std::fs::write(&path, docs).unwrap();
    } else {
        assert!(
            wrong.is_empty(),
            "docs/results.md's tables are not the declarations (SUSPENSION_LAB_BLESS_DOCS=1 rewrites them):\n{}",
            wrong.join("\n")
        );
    }
}
