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
    /// `--max-hours` of every task and the merge; without it, the job's
    /// `--time` where one is given (the limit Slurm itself holds it to).
    pub max_hours: Option<f64>,
}

/// Hours of a Slurm time limit (`minutes`, `minutes:seconds`,
/// `hours:minutes:seconds`, `days-hours`, `days-hours:minutes`,
/// `days-hours:minutes:seconds`), `None` for another form (`infinite`).
pub fn slurm_hours(t: &str) -> Option<f64> {
    let (days, rest) = match t.split_once('-') {
        Some((d, r)) => (Some(d.parse::<f64>().ok()?), r),
        None => (None, t),
    };
    let parts: Vec<f64> = rest
        .split(':')
        .map(|p| p.parse::<f64>().ok().filter(|v| v.is_finite() && *v >= 0.0))
        .collect::<Option<_>>()?;
    let seconds = match (days, parts.as_slice()) {
        (None, [m]) => m * 60.0,
        (None, [m, s]) => m * 60.0 + s,
        (None, [h, m, s]) => h * 3600.0 + m * 60.0 + s,
        (Some(d), [h]) => d * 86400.0 + h * 3600.0,
        (Some(d), [h, m]) => d * 86400.0 + h * 3600.0 + m * 60.0,
        (Some(d), [h, m, s]) => d * 86400.0 + h * 3600.0 + m * 60.0 + s,
        _ => return None,
    };
    (seconds > 0.0).then_some(seconds / 3600.0)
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

/// A value for a job script: refused if it holds a control character (a
/// newline would start a line of its own), else shell-quoted. `what` names
/// the flag, key or path it came from.
fn safe(exp: &Experiment, what: &str, v: &str) -> Result<String> {
    if let Some(c) = v.chars().find(|c| c.is_control()) {
        return Err(Error::input(
            &exp.path,
            Some(what),
            format!(
                "`{}` holds the control character {:?}; a job script takes none",
                crate::error::token(v),
                c
            ),
        ));
    }
    Ok(quote(v))
}

/// A value for an `#SBATCH` line: sbatch reads those lines with its own
/// parser, not a shell, so a value there may hold no quote, backslash or
/// white space (which that parser would strip, split on or read otherwise)
/// and no control character; written as it is.
fn sbatch_value(exp: &Experiment, what: &str, v: &str) -> Result<String> {
    safe(exp, what, v)?;
    if let Some(c) = v
        .chars()
        .find(|c| c.is_whitespace() || matches!(c, '\'' | '"' | '\\'))
    {
        return Err(Error::input(
            &exp.path,
            Some(what),
            format!(
                "`{}` holds {}; sbatch reads #SBATCH lines without a shell, so a value there takes no quotes, backslashes or spaces",
                crate::error::token(v),
                if c.is_whitespace() { "white space".to_string() } else { format!("{c:?}") }
            ),
        ));
    }
    if v.is_empty() {
        return Err(Error::input(
            &exp.path,
            Some(what),
            "expected a value, got an empty one",
        ));
    }
    Ok(v.to_string())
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
    let dir = cwd.join("slurm").join(&exp.name);
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    let s = opts.settings.over(exp.slurm.as_ref());
    let cpus = s.cpus_per_task.unwrap_or(1);
    if cpus == 0 {
        return Err(Error::input(
            &exp.path,
            Some("cpus_per_task"),
            "expected at least 1 CPU a task, got 0",
        ));
    }
    let mut extra = String::new();
    for k in &opts.sets {
        extra.push_str(&format!(" --set {}", safe(exp, "--set", k)?));
    }
    if opts.history {
        extra.push_str(" --history");
    }
    if let Some(h) = opts
        .max_hours
        .or_else(|| s.time.as_deref().and_then(slurm_hours))
    {
        extra.push_str(&format!(" --max-hours {h}"));
    }
    // Every value and path the scripts hold, checked and quoted once.
    let path_of = |what: &str, p: &Path| safe(exp, what, &p.display().to_string());
    let (q_spec, q_cwd, q_bin) = (
        path_of("the spec's path", &spec)?,
        path_of("the working folder", &cwd)?,
        path_of("the binary's path", &binary)?,
    );
    let logs = dir.display().to_string();
    sbatch_value(
        exp,
        "the working folder (the logs' #SBATCH --output)",
        &logs,
    )?;
    let mut sbatch = Vec::new();
    if let Some(p) = &s.partition {
        sbatch.push(format!(
            "--partition={}",
            sbatch_value(exp, "--partition", p)?
        ));
    }
    if let Some(t) = &s.time {
        sbatch.push(format!("--time={}", sbatch_value(exp, "--time", t)?));
    }
    for o in &s.options {
        // `--key=value`: the value quoted, the key as it is when it is a plain flag.
        let quoted = match o.split_once('=') {
            Some((k, v))
                if k.starts_with("--")
                    && k[2..]
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '-') =>
            {
                format!("{k}={}", sbatch_value(exp, "--sbatch-option", v)?)
            }
            _ => sbatch_value(exp, "--sbatch-option", o)?,
        };
        sbatch.push(quoted);
    }
    let header = |job: &str, array: Option<usize>, cpus: usize, log: &str| {
        let mut h = format!(
            "#!/bin/bash\n\
             # Written by suspension-lab slurm {q_spec} --shards {n}.\n\
             #SBATCH --job-name={job}\n",
            n = opts.shards
        );
        if let Some(n) = array {
            h.push_str(&format!("#SBATCH --array=0-{}\n", n - 1));
        }
        h.push_str(&format!("#SBATCH --cpus-per-task={cpus}\n"));
        h.push_str(&format!("#SBATCH --output={logs}/{log}\n"));
        for o in &sbatch {
            h.push_str(&format!("#SBATCH {o}\n"));
        }
        h.push_str(&format!(
            "set -euo pipefail\ncd {q_cwd}\nexport CI=1 RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-1}}\"\n"
        ));
        h
    };
    let name = &exp.name;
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
        bin = q_bin,
        spec = q_spec,
    );
    let merge = format!(
        "{}# After every shard: results/{name}/ exactly as a plain run, then the report.\n\
         exec {bin} merge {spec} --quiet{extra}\n",
        header(&format!("{name}-merge"), None, 1, "merge.log"),
        bin = q_bin,
        spec = q_spec,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slurm_time_limits_read_as_hours_in_every_form_sbatch_takes() {
        assert_eq!(slurm_hours("90"), Some(1.5));
        assert_eq!(slurm_hours("30:00"), Some(0.5));
        assert_eq!(slurm_hours("02:30:00"), Some(2.5));
        assert_eq!(slurm_hours("1-12"), Some(36.0));
        assert_eq!(slurm_hours("1-00:30"), Some(24.5));
        assert_eq!(slurm_hours("0-00:00:36"), Some(0.01));
        assert_eq!(slurm_hours("infinite"), None);
        assert_eq!(slurm_hours("0"), None);
        assert_eq!(slurm_hours("1:2:3:4"), None);
    }
}
