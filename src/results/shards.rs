//! `results/<name>/shards/`: one file per finished run of a sharded study,
//! written as the run completes, so that a shard killed and started again
//! recomputes only what it had not finished, and `merge` can rebuild the
//! results folder exactly as a plain run would. Floating-point values are
//! stored as their bit patterns, so nothing is lost in the round trip.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::algorithms::AlgorithmKind;
use crate::error::{Error, Result};
use crate::optim::{Evaluation, GenerationStats, Individual, RunResult};

use super::key::RunKey;

/// The shards folder of a results folder.
pub fn dir(results: &Path) -> PathBuf {
    results.join("shards")
}

/// Which of `n` shards a run belongs to: a hash of its identity (FNV-1a of
/// variant, algorithm, road set and seed), so the assignment is stable and
/// works for any `n`.
pub fn shard_of(key: &RunKey, n: usize) -> usize {
    let g = &key.group;
    let text = format!(
        "{}\u{1f}{}\u{1f}{}\u{1f}{}",
        g.variant,
        g.algorithm.name(),
        g.road,
        key.seed
    );
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    (h % n.max(1) as u64) as usize
}

/// A run's file name within the shards folder.
pub fn file_name(key: &RunKey) -> String {
    let g = &key.group;
    format!(
        "{}.{}.{}.seed{}.json",
        g.variant,
        g.algorithm.name(),
        g.road,
        key.seed
    )
}

/// How a run is named in messages.
pub fn describe(key: &RunKey) -> String {
    let g = &key.group;
    format!(
        "variant {}, {}, road {}, seed {}",
        g.variant,
        g.algorithm.name(),
        g.road,
        key.seed
    )
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn floats(v: &[u64]) -> Vec<f64> {
    v.iter().map(|x| f64::from_bits(*x)).collect()
}

#[derive(Serialize, Deserialize)]
struct StoredIndividual {
    x: Vec<u64>,
    objectives: Vec<u64>,
    violations: Vec<u64>,
}

impl StoredIndividual {
    fn of(i: &Individual) -> Self {
        StoredIndividual {
            x: bits(&i.x),
            objectives: bits(&i.eval.objectives),
            violations: bits(&i.eval.violations),
        }
    }

    fn individual(&self) -> Individual {
        Individual {
            x: floats(&self.x),
            eval: Evaluation {
                objectives: floats(&self.objectives),
                violations: floats(&self.violations),
            },
        }
    }
}

#[derive(Serialize, Deserialize)]
struct StoredStats {
    generation: usize,
    evaluations: u64,
    hypervolume: u64,
    best: Vec<u64>,
    feasible_fraction: u64,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    front: Vec<Vec<u64>>,
}

/// One finished run as its shard file holds it.
#[derive(Serialize, Deserialize)]
struct StoredRun {
    spec_hash: String,
    binary_sha256: String,
    variant: String,
    algorithm: AlgorithmKind,
    road: String,
    seed: u64,
    wall_time_s: f64,
    front: Vec<StoredIndividual>,
    selectable: Vec<StoredIndividual>,
    history: Vec<StoredStats>,
    all: Vec<(usize, StoredIndividual)>,
    /// SHA-256 of this record written with this field empty: a changed bit or
    /// a run relabelled as another is found on reading.
    #[serde(default)]
    sha256: String,
}

/// The field that holds a record's checksum, last in its JSON.
const CHECKSUM: &str = "\"sha256\":\"";

/// SHA-256 of a record's JSON text as written with its checksum empty (the
/// text itself, so that no float's parsing can change it).
fn checksum(text_without: &str) -> String {
    use sha2::{Digest, Sha256};
    format!("{:x}", Sha256::digest(text_without.as_bytes()))
}

/// A record's text with its checksum emptied, and the checksum it held.
fn split_checksum(text: &str) -> Option<(String, &str)> {
    let i = text.rfind(CHECKSUM)? + CHECKSUM.len();
    let j = i + text[i..].find('"')?;
    Some((format!("{}{}", &text[..i], &text[j..]), &text[i..j]))
}

/// What a shard file says a run was made from.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    /// The resolved spec's hash.
    pub spec_hash: String,
    /// The binary's SHA-256.
    pub binary_sha256: String,
}

/// Writes a finished run's file atomically (a temporary file renamed into place).
pub fn write(
    dir: &Path,
    key: &RunKey,
    made_by: &Provenance,
    result: &RunResult,
    wall_time_s: f64,
) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let stored = StoredRun {
        spec_hash: made_by.spec_hash.clone(),
        binary_sha256: made_by.binary_sha256.clone(),
        variant: key.group.variant.clone(),
        algorithm: key.group.algorithm,
        road: key.group.road.clone(),
        seed: key.seed,
        wall_time_s,
        front: result.front.iter().map(StoredIndividual::of).collect(),
        selectable: result.selectable.iter().map(StoredIndividual::of).collect(),
        history: result
            .history
            .iter()
            .map(|g| StoredStats {
                generation: g.generation,
                evaluations: g.evaluations,
                hypervolume: g.hypervolume.to_bits(),
                best: bits(&g.best),
                feasible_fraction: g.feasible_fraction.to_bits(),
                front: g.front.iter().map(|p| bits(p)).collect(),
            })
            .collect(),
        all: result
            .all
            .iter()
            .map(|(g, i)| (*g, StoredIndividual::of(i)))
            .collect(),
        sha256: String::new(),
    };
    let path = dir.join(file_name(key));
    let tmp = dir.join(format!(".{}.tmp-{}", file_name(key), std::process::id()));
    let empty = serde_json::to_string(&stored).expect("serialisable");
    let sum = checksum(&empty);
    let (head, tail) =
        empty.split_at(empty.rfind(CHECKSUM).expect("the last field") + CHECKSUM.len());
    let text = format!("{head}{sum}{tail}");
    std::fs::write(&tmp, text).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, &path).map_err(|e| Error::io(&path, e))?;
    Ok(())
}

/// A run read back from its shard file.
pub struct Finished {
    /// What made it.
    pub made_by: Provenance,
    /// The run's result (its final population is not kept).
    pub result: RunResult,
    /// Its wall time in s.
    pub wall_time_s: f64,
}

/// Reads a run's file; `Ok(None)` when there is none.
pub fn read(dir: &Path, key: &RunKey) -> Result<Option<Finished>> {
    let path = dir.join(file_name(key));
    if path.symlink_metadata().is_err() {
        return Ok(None);
    }
    let text = super::manifest::read_json_text(&path, "a shard result this tool writes")?;
    let s: StoredRun = serde_json::from_str(&text).map_err(|e| {
        Error::input(
            &path,
            None,
            format!("not a shard result this tool writes: {e}"),
        )
    })?;
    let intact = split_checksum(&text)
        .is_some_and(|(without, sum)| sum == s.sha256 && checksum(&without) == sum);
    if !intact {
        return Err(Error::input(
            &path,
            None,
            format!(
                "damaged: its content is not what was written for {}; run its shard again",
                describe(key)
            ),
        ));
    }
    let g = &key.group;
    if s.variant != g.variant
        || s.algorithm != g.algorithm
        || s.road != g.road
        || s.seed != key.seed
    {
        return Err(Error::input(
            &path,
            None,
            format!("holds another run than {}", describe(key)),
        ));
    }
    let individuals = |v: &[StoredIndividual]| v.iter().map(|i| i.individual()).collect::<Vec<_>>();
    Ok(Some(Finished {
        made_by: Provenance {
            spec_hash: s.spec_hash,
            binary_sha256: s.binary_sha256,
        },
        result: RunResult {
            front: individuals(&s.front),
            selectable: individuals(&s.selectable),
            population: Vec::new(),
            history: s
                .history
                .iter()
                .map(|h| GenerationStats {
                    generation: h.generation,
                    evaluations: h.evaluations,
                    hypervolume: f64::from_bits(h.hypervolume),
                    best: floats(&h.best),
                    feasible_fraction: f64::from_bits(h.feasible_fraction),
                    front: h.front.iter().map(|p| floats(p)).collect(),
                })
                .collect(),
            all: s.all.iter().map(|(g, i)| (*g, i.individual())).collect(),
        },
        wall_time_s: s.wall_time_s,
    }))
}
