//! `slurm`: the job-array script that runs each shard of a study as one array
//! task, and the merge script that runs after all of them succeed; with
//! `--submit`, both submitted with `sbatch`, the merge depending on the array.
//! Every path in the scripts is absolute, so they run from any node that
//! shares the file system.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::error::{Error, Result};
use crate::spec::{Experiment, SlurmSpec};

/// How the scripts are written: the shard count, the `sbatch` settings (flags
/// over the spec's `slurm:` block), and the options `run` and `merge` get.
#[derive(Debug, Clone, Default)]
pub struct SlurmOptions {
    /// Number of shards: array tasks 0 … shards − 1.
    pub shards: usize,
    /// Overrides of the spec's `slurm:` block.
    pub settings: SlurmSpec,
    /// `--set` overrides passed to every task.
    pub sets: Vec<String>,
    /// Keep every evaluated design (`--history`).
    pub history: bool,
}

/// The two scripts written.
#[derive(Debug, Clone, PartialEq)]
pub struct Scripts {
    /// The job array, one task per shard.
    pub array: PathBuf,
    /// The merge, to run after the array.
    pub merge: PathBuf,
}

/// Quotes a word for the shell.
fn quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-=:,+@%".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

fn absolute(p: &Path) -> Result<PathBuf> {
    std::fs::canonicalize(p).map_err(|e| Error::io(p, e))
}

/// Writes `slurm/<name>/array.sh` and `merge.sh` in the current folder.
pub fn write_scripts(exp: &Experiment, opts: &SlurmOptions) -> Result<Scripts> {
    if opts.shards == 0 {
        return Err(Error::input(
            &exp.path,
            Some("--shards"),
            "expected a whole number of shards, at least 1",
        ));
    }
    let cwd = std::env::current_dir().map_err(|e| Error::io(".", e))?;
    let binary = std::env::current_exe().map_err(|e| Error::io("suspension-lab", e))?;
    let spec = absolute(&exp.path)?;
    let dir = cwd.join("slurm").join(&exp.spec.name);
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    let s = opts.settings.over(exp.spec.slurm.as_ref());
    let cpus = s.cpus_per_task.unwrap_or(1);
    let mut extra: Vec<String> = opts
        .sets
        .iter()
        .flat_map(|k| ["--set".to_string(), k.clone()])
        .collect();
    if opts.history {
        extra.push("--history".into());
    }
    let extra: String = extra.iter().map(|a| format!(" {}", quote(a))).collect();
    let header = |job: &str, array: Option<usize>, cpus: usize, log: &str| {
        let mut h = format!(
            "#!/bin/bash\n\
             # Written by `suspension-lab slurm {spec} --shards {n}`.\n\
             #SBATCH --job-name={job}\n",
            spec = spec.display(),
            n = opts.shards
        );
        if let Some(n) = array {
            h.push_str(&format!("#SBATCH --array=0-{}\n", n - 1));
        }
        h.push_str(&format!("#SBATCH --cpus-per-task={cpus}\n"));
        h.push_str(&format!("#SBATCH --output={}\n", dir.join(log).display()));
        if let Some(p) = &s.partition {
            h.push_str(&format!("#SBATCH --partition={p}\n"));
        }
        if let Some(t) = &s.time {
            h.push_str(&format!("#SBATCH --time={t}\n"));
        }
        for o in &s.options {
            h.push_str(&format!("#SBATCH {o}\n"));
        }
        h.push_str(&format!(
            "set -euo pipefail\ncd {}\nexport CI=1 RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-1}}\"\n",
            quote(&cwd.display().to_string())
        ));
        h
    };
    let name = &exp.spec.name;
    let array = format!(
        "{}# Task I runs shard I of {n}; a task started again skips the runs it finished.\n\
         exec {bin} run {spec} --shard \"$SLURM_ARRAY_TASK_ID/{n}\" --quiet{extra}\n",
        header(
            &format!("{name}-shards"),
            Some(opts.shards),
            cpus,
            "shard-%a.log"
        ),
        n = opts.shards,
        bin = quote(&binary.display().to_string()),
        spec = quote(&spec.display().to_string()),
    );
    let merge = format!(
        "{}# After every shard: results/{name}/ exactly as a plain run, then the report.\n\
         exec {bin} merge {spec} --quiet{extra}\n",
        header(&format!("{name}-merge"), None, 1, "merge.log"),
        bin = quote(&binary.display().to_string()),
        spec = quote(&spec.display().to_string()),
    );
    let scripts = Scripts {
        array: dir.join("array.sh"),
        merge: dir.join("merge.sh"),
    };
    for (path, text) in [(&scripts.array, array), (&scripts.merge, merge)] {
        std::fs::write(path, text).map_err(|e| Error::io(path, e))?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755));
        }
    }
    Ok(scripts)
}

/// Submits the array, then the merge with `--dependency=afterok` on it; returns
/// both job ids.
pub fn submit(scripts: &Scripts) -> Result<(String, String)> {
    let sbatch = |args: &[&str], script: &Path| -> Result<String> {
        let out = Command::new("sbatch")
            .arg("--parsable")
            .args(args)
            .arg(script)
            .output()
            .map_err(|e| {
                Error::input(
                    script,
                    None,
                    format!("cannot run sbatch ({e}): submit the scripts on a Slurm login node"),
                )
            })?;
        if !out.status.success() {
            return Err(Error::input(
                script,
                None,
                format!(
                    "sbatch refused it: {}",
                    String::from_utf8_lossy(&out.stderr).trim()
                ),
            ));
        }
        let id = String::from_utf8_lossy(&out.stdout)
            .trim()
            .split(';')
            .next()
            .unwrap_or_default()
            .to_string();
        Ok(id)
    };
    let array = sbatch(&[], &scripts.array)?;
    let merge = sbatch(&[&format!("--dependency=afterok:{array}")], &scripts.merge)?;
    Ok((array, merge))
}
