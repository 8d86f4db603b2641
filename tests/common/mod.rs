//! Helpers the sharding and Slurm tests share.

use std::path::{Path, PathBuf};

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
