//! What the report's opening says of the experiment and of the run that made
//! its results: the title, the command that regenerates it, and the run's
//! provenance from the manifest.

use crate::results::Results;
use crate::spec::Experiment;

/// The report's title and provenance.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// The experiment's name.
    pub name: String,
    /// The spec's description, trimmed (may be empty).
    pub description: String,
    /// The spec file, as the command line named it.
    pub spec: String,
    /// Optimisation runs.
    pub runs: usize,
    /// Evaluations over every run.
    pub evaluations: u64,
    /// The spec hash's first 12 characters.
    pub spec_hash: String,
    /// The crate version that wrote the results.
    pub crate_version: String,
    /// The git commit's first 12 characters, or `unknown`.
    pub commit: String,
    /// Whether the tree was dirty when the binary was built.
    pub dirty: bool,
    /// Threads the run used.
    pub threads: usize,
    /// Cores of the machine it ran on.
    pub cores: usize,
    /// The instruction set the time loop ran with.
    pub kernel_isa: String,
    /// The run's wall time, s.
    pub wall_time_s: f64,
}

/// The first `n` characters of `s` (never a byte inside a character).
fn first(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}

impl Header {
    /// The header of an experiment's results.
    pub fn of(exp: &Experiment, res: &Results) -> Header {
        let m = &res.manifest;
        Header {
            name: exp.name.clone(),
            description: exp.description.trim().to_string(),
            spec: exp.path.display().to_string(),
            runs: m.runs,
            evaluations: m.evaluations,
            spec_hash: first(&m.spec_hash, 12),
            crate_version: m.crate_version.clone(),
            commit: m
                .git_commit
                .as_deref()
                .map_or_else(|| "unknown".to_string(), |c| first(c, 12)),
            dirty: m.git_dirty == Some(true),
            threads: m.threads,
            cores: m.cores,
            kernel_isa: m.kernel_isa.clone(),
            wall_time_s: m.wall_time_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::first;

    #[test]
    fn a_prefix_never_cuts_a_character() {
        assert_eq!(first("28d03b2da41d00ff", 12), "28d03b2da41d");
        assert_eq!(first("ab", 12), "ab");
        // A forged manifest's hash of multibyte characters: cut by characters.
        assert_eq!(first("ééééééééééééé", 12).chars().count(), 12);
    }
}
