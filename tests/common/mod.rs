//! Helpers the command-line, sharding and Slurm tests share; each test
//! binary uses some of them.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

use assert_cmd::cargo::CommandCargoExt;
use suspension_lab::results::Table;

/// The crate's folder.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh folder with experiments/quick.yaml and the paper.yaml it extends.
pub fn study() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for f in ["quick.yaml", "paper.yaml"] {
        std::fs::copy(root().join("experiments").join(f), dir.path().join(f)).unwrap();
    }
    dir
}

/// The Parquet files of a results folder, by name and bytes, sorted by name.
pub fn parquet(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "parquet"))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

/// The binary, run in `dir` with progress bars off.
pub fn bin(dir: &Path) -> Command {
    let mut c = Command::cargo_bin("suspension-lab").unwrap();
    c.current_dir(dir).env("CI", "1");
    c
}

/// What a command printed and how it ended.
pub struct Out {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs the binary in `dir` with `args`.
pub fn run(dir: &Path, args: &[&str]) -> Out {
    let o = bin(dir).args(args).output().unwrap();
    Out {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into(),
        stderr: String::from_utf8_lossy(&o.stderr).into(),
    }
}

/// Writes `text` as `dir/name`.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// experiments/quick.yaml with what it extends and its expectations, in `dir`.
pub fn quick(dir: &Path) -> PathBuf {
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

/// The main results files of a folder, read as tables.
pub fn parquet_files(dir: &Path) -> Vec<(String, Table)> {
    let mut out = Vec::new();
    for f in ["fronts", "generations", "selected", "timeseries", "designs"] {
        out.push((
            f.to_string(),
            Table::read_parquet(&dir.join(format!("{f}.parquet"))).unwrap(),
        ));
    }
    out
}

/// How many optimisation runs experiments/quick.yaml makes: every variant's
/// algorithms × road sets × seeds, counted from the resolved spec.
pub fn quick_runs() -> usize {
    let exp = suspension_lab::spec::Experiment::load(&root().join("experiments/quick.yaml"), &[])
        .unwrap();
    exp.variants
        .iter()
        .map(|v| {
            let roads = v.car().map(|c| c.roads.len()).unwrap_or(1);
            v.algorithms.len() * roads * v.seeds.len()
        })
        .sum()
}

/// How many different values (bit for bit) an iterator yields.
#[allow(dead_code)]
pub fn distinct_bits(values: impl Iterator<Item = f64>) -> usize {
    let mut bits: Vec<u64> = values.map(f64::to_bits).collect();
    bits.sort_unstable();
    bits.dedup();
    bits.len()
}
