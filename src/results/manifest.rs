//! `manifest.json` and `timings.json`: where a results folder came from, and
//! how long each run took (kept out of the Parquet files so that those are
//! identical whatever the thread count).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::algorithms::AlgorithmKind;
use crate::error::{Error, Result};

use super::Record;

/// The manifest's file name.
pub const MANIFEST: &str = "manifest.json";
/// The timings' file name.
pub const TIMINGS: &str = "timings.json";

/// What `results/<name>/manifest.json` records about a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The experiment's name.
    pub name: String,
    /// The spec file it came from.
    pub spec_file: String,
    /// SHA-256 of the resolved spec and the road files it reads.
    pub spec_hash: String,
    /// The resolved variants, as the runner ran them.
    pub resolved: serde_json::Value,
    /// The crate's version.
    pub crate_version: String,
    /// The git commit the binary was built from, when known.
    pub git_commit: Option<String>,
    /// Whether the work tree had uncommitted changes at build time.
    pub git_dirty: Option<bool>,
    /// SHA-256 of the executable that wrote the results: the code's exact identity.
    pub binary_sha256: String,
    /// Threads the run used.
    pub threads: usize,
    /// Cores the machine has.
    pub cores: usize,
    /// The instruction set of the simulation kernel.
    pub kernel_isa: String,
    /// Start time, RFC 3339.
    pub started: String,
    /// End time, RFC 3339.
    pub finished: String,
    /// Wall time of the whole run in s.
    pub wall_time_s: f64,
    /// Number of optimisation runs.
    pub runs: usize,
    /// Total evaluations.
    pub evaluations: u64,
    /// The result files written.
    pub files: Vec<String>,
    /// SHA-256 of each file written (and of `timings.json`), by name: what
    /// `run`, `report` and `check` verify before they trust a folder.
    #[serde(default)]
    pub sha256: BTreeMap<String, String>,
    /// SHA-256 of the manifest itself written with this field empty: a
    /// manifest edited afterwards (a file dropped from the list, a hash
    /// changed) is damaged, not a smaller study ([`Manifest::sealed_json`]).
    #[serde(default)]
    pub sealed: String,
}

/// The largest file of a results folder read: what the tool writes is far
/// smaller, so a larger one is damaged, and is not read whole to find out.
pub const MAX_FILE_BYTES: u64 = 4 << 30;

/// The largest JSON file of a results folder read (the manifest, the
/// timings, a shard's run).
pub const MAX_JSON_BYTES: u64 = 1 << 30;

/// SHA-256 of a regular file's bytes, in hex, read in blocks (a FIFO, a
/// device or a file above [`MAX_FILE_BYTES`] is an error, never read to its end).
pub fn sha256_of(path: &Path) -> Result<String> {
    use sha2::{Digest, Sha256};
    use std::io::Read;
    let f = crate::road::file::open_regular(path, "a results file this tool wrote")?;
    let mut h = Sha256::new();
    let mut block = vec![0u8; 1 << 20];
    let mut reader = f.take(MAX_FILE_BYTES + 1);
    let mut total = 0u64;
    loop {
        let n = reader.read(&mut block).map_err(|e| Error::io(path, e))?;
        if n == 0 {
            break;
        }
        total += n as u64;
        h.update(&block[..n]);
    }
    if total > MAX_FILE_BYTES {
        return Err(Error::input(
            path,
            None,
            format!(
                "larger than {} GiB: not a results file this tool wrote",
                MAX_FILE_BYTES >> 30
            ),
        ));
    }
    Ok(format!("{:x}", h.finalize()))
}

/// A JSON file of a results folder as text: a regular file of at most
/// [`MAX_JSON_BYTES`], `expected` naming what it should be.
pub fn read_json_text(path: &Path, expected: &str) -> Result<String> {
    crate::road::file::read_text(path, MAX_JSON_BYTES, expected)
}

impl Manifest {
    /// True when the run kept every evaluated design (`--history`).
    pub fn history(&self) -> bool {
        self.files.iter().any(|f| f == super::PopulationRow::FILE)
    }

    /// The files of `dir` that are missing or whose SHA-256 is not the one
    /// recorded (every listed file is recorded; a manifest without hashes,
    /// from an older version, has every file damaged).
    pub fn damaged(&self, dir: &Path) -> Vec<String> {
        self.files
            .iter()
            .filter(|f| {
                let p = dir.join(f);
                match (self.sha256.get(*f), sha256_of(&p)) {
                    (Some(want), Ok(got)) => *want != got,
                    _ => true,
                }
            })
            .cloned()
            .collect()
    }

    /// The manifest as written: pretty JSON whose last field, `sealed`, is
    /// the SHA-256 of the same text with that field empty. The seal is of
    /// the text, not of values parsed back (a float parsed from JSON may
    /// differ from the one written in its last bit).
    pub fn sealed_json(&self) -> String {
        use sha2::{Digest, Sha256};
        let mut open = self.clone();
        open.sealed = String::new();
        let text = serde_json::to_string_pretty(&open).expect("serialisable");
        let sum = format!("{:x}", Sha256::digest(text.as_bytes()));
        let at = text.rfind(SEAL).expect("the last field") + SEAL.len();
        format!("{}{sum}{}", &text[..at], &text[at..])
    }

    /// Reads a manifest; one whose seal does not match its content (edited
    /// after it was written, or from a version before seals) is damaged.
    pub fn read(path: &Path) -> Result<Manifest> {
        let text = read_json_text(path, "a manifest this tool wrote")?;
        let m: Manifest = serde_json::from_str(&text).map_err(|e| {
            Error::input(path, None, format!("not a manifest this tool wrote: {e}"))
        })?;
        if !sealed(&text) {
            return Err(Error::input(
                path,
                None,
                "damaged: its content is not what was written (a file list or a hash edited, or an older version's); rerun with --force",
            ));
        }
        Ok(m)
    }
}

/// Where the seal's value starts in a manifest's text.
const SEAL: &str = "\"sealed\": \"";

/// Whether a manifest's text carries the seal of itself with the seal
/// emptied ([`Manifest::sealed_json`]).
fn sealed(text: &str) -> bool {
    use sha2::{Digest, Sha256};
    let Some(start) = text.rfind(SEAL).map(|i| i + SEAL.len()) else {
        return false;
    };
    let Some(len) = text[start..].find('"') else {
        return false;
    };
    let sum = &text[start..start + len];
    let open = format!("{}{}", &text[..start], &text[start + len..]);
    !sum.is_empty() && format!("{:x}", Sha256::digest(open.as_bytes())) == sum
}

/// Wall time of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunTiming {
    /// Variant name.
    pub variant: String,
    /// The algorithm.
    pub algorithm: AlgorithmKind,
    /// Road set name.
    pub road: String,
    /// Seed.
    pub seed: u64,
    /// Wall time in s.
    pub wall_time_s: f64,
}

/// Reads `timings.json`; a folder without one has no timings.
pub fn read_timings(path: &Path) -> Result<Vec<RunTiming>> {
    if path.symlink_metadata().is_err() {
        return Ok(Vec::new());
    }
    let t = read_json_text(path, "the timings this tool writes")?;
    serde_json::from_str(&t)
        .map_err(|e| Error::input(path, None, format!("not the timings this tool writes: {e}")))
}
