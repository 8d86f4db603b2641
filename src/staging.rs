//! Atomic replacement of a results or report folder: written beside its place
//! and swapped in whole, so a failed or interrupted run never leaves
//! half-written files in place of good ones.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// A folder being filled next to its final place; [`Staging::commit`] swaps it in
/// whole, and dropping it uncommitted removes it, leaving earlier results alone.
#[derive(Debug)]
pub struct Staging {
    /// The folder being written.
    pub dir: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl Staging {
    /// Creates an empty staging folder beside `target`.
    pub fn new(target: &Path) -> Result<Staging> {
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
        let name = target
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("results");
        remove_dead(parent, name);
        let dir = parent.join(format!(".{name}.staging-{}", std::process::id()));
        if dir.exists() {
            std::fs::remove_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        }
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        Ok(Staging {
            dir,
            target: target.to_path_buf(),
            committed: false,
        })
    }

    /// Replaces the target folder with the staged one: two renames, so a reader
    /// sees either the old folder or the new one.
    pub fn commit(mut self) -> Result<()> {
        let old = self.dir.with_file_name(format!(
            ".{}.old-{}",
            self.target
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or("results"),
            std::process::id()
        ));
        // Every failure says what state the results are left in.
        let had_old = self.target.symlink_metadata().is_ok();
        if had_old {
            std::fs::rename(&self.target, &old).map_err(|e| {
                Error::input(
                    &self.target,
                    None,
                    format!("could not move the old results aside ({e}): they are as they were, and the new ones were not written"),
                )
            })?;
        }
        if let Err(e) = std::fs::rename(&self.dir, &self.target) {
            // Put the old folder back: the results stay as they were.
            let state = if !had_old {
                "there were no results before, and there are none now".to_string()
            } else if std::fs::rename(&old, &self.target).is_ok() {
                "the old results are back in place, as they were".to_string()
            } else {
                format!(
                    "the old results could not be put back either: they are in {}",
                    old.display()
                )
            };
            return Err(Error::input(
                &self.target,
                None,
                format!("could not put the new results in place ({e}); {state}"),
            ));
        }
        self.committed = true;
        remove_any(&old).map_err(|e| {
            Error::input(
                &old,
                None,
                format!(
                    "the new results are in place, but the old ones could not be removed ({e}); remove this by hand"
                ),
            )
        })?;
        Ok(())
    }

    /// Removes what processes no longer running left beside `target` (their
    /// staging and old folders): what every run and report does first,
    /// whether or not it then has work to do.
    pub fn sweep(target: &Path) {
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        if let Some(name) = target.file_name().and_then(|n| n.to_str()) {
            remove_dead(parent, name);
        }
    }
}

/// Removes a folder or a file; nothing there is no error.
fn remove_any(path: &Path) -> std::io::Result<()> {
    match path.symlink_metadata() {
        Ok(m) if m.is_dir() => std::fs::remove_dir_all(path),
        Ok(_) => std::fs::remove_file(path),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(e),
    }
}

/// Removes the staging and old folders of `name` that processes which are no
/// longer running left behind (killed before they could clean up). Where
/// `/proc` cannot tell which processes run, nothing is removed.
fn remove_dead(parent: &Path, name: &str) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    let prefixes = [format!(".{name}.staging-"), format!(".{name}.old-")];
    for e in entries.flatten() {
        let file = e.file_name();
        let Some(f) = file.to_str() else { continue };
        let pid = prefixes
            .iter()
            .find_map(|p| f.strip_prefix(p.as_str()))
            .and_then(|p| p.parse::<u32>().ok());
        if let Some(pid) = pid {
            if pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists() {
                let _ = remove_any(&e.path());
            }
        }
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_uncommitted_staging_leaves_the_old_folder() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("res");
        std::fs::create_dir_all(&target).unwrap();
        std::fs::write(target.join("keep.txt"), "old").unwrap();
        {
            let s = Staging::new(&target).unwrap();
            std::fs::write(s.dir.join("keep.txt"), "new").unwrap();
        }
        assert_eq!(
            std::fs::read_to_string(target.join("keep.txt")).unwrap(),
            "old"
        );
        let s = Staging::new(&target).unwrap();
        std::fs::write(s.dir.join("keep.txt"), "new").unwrap();
        s.commit().unwrap();
        assert_eq!(
            std::fs::read_to_string(target.join("keep.txt")).unwrap(),
            "new"
        );
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no staging or old folder left"
        );
    }

    #[test]
    fn a_failed_commit_says_what_state_the_results_are_in() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("res");
        std::fs::create_dir_all(&target).unwrap();
        std::fs::write(target.join("keep.txt"), "old").unwrap();
        // The staged folder vanished before it could be swapped in.
        let s = Staging::new(&target).unwrap();
        std::fs::remove_dir_all(&s.dir).unwrap();
        let e = s.commit().unwrap_err().to_string();
        assert!(
            e.contains("could not put the new results in place")
                && e.contains("the old results are back in place"),
            "{e}"
        );
        assert_eq!(
            std::fs::read_to_string(target.join("keep.txt")).unwrap(),
            "old"
        );
        // With nothing there before, it says so.
        let fresh = dir.path().join("fresh");
        let s = Staging::new(&fresh).unwrap();
        std::fs::remove_dir_all(&s.dir).unwrap();
        let e = s.commit().unwrap_err().to_string();
        assert!(e.contains("there were no results before"), "{e}");
        assert!(!fresh.exists());
    }

    #[test]
    fn folders_of_dead_processes_are_removed_and_live_ones_kept() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("res");
        // A pid above the kernel's limit never runs; this process's parent does.
        let dead = dir.path().join(".res.staging-4194305");
        let old = dir.path().join(".res.old-4194306");
        let live = dir.path().join(format!(
            ".res.staging-{}",
            std::os::unix::process::parent_id()
        ));
        let other = dir.path().join(".other.staging-4194305");
        for d in [&dead, &old, &live, &other] {
            std::fs::create_dir_all(d).unwrap();
        }
        let s = Staging::new(&target).unwrap();
        assert!(!dead.exists() && !old.exists());
        assert!(live.exists() && other.exists() && s.dir.exists());
    }
}
