//! Atomic output folders: everything is written into a temporary folder beside the target and
//! renamed into place at the end, so a failed or killed run leaves either the previous complete
//! output or none — never a half-written file.

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Why an output folder could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file or folder could not be created, written or renamed.
    #[error("{path}: {source}")]
    Io {
        /// The path that failed.
        path: PathBuf,
        /// The I/O error.
        source: io::Error,
    },
    /// The output path exists and is not a folder.
    #[error("{path}: exists and is not a folder; choose another -o")]
    NotAFolder {
        /// The output path.
        path: PathBuf,
    },
}

fn io_at(path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A folder being written: files go into a hidden sibling until [`OutputFolder::commit`].
#[derive(Debug)]
pub struct OutputFolder {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl OutputFolder {
    /// Starts writing the folder `target` (created or replaced on commit).
    pub fn create(target: &Path) -> Result<Self, OutputError> {
        if target.exists() && !target.is_dir() {
            return Err(OutputError::NotAFolder {
                path: target.to_path_buf(),
            });
        }
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&parent).map_err(io_at(&parent))?;
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".to_string());
        remove_dead_staging(&parent, &name);
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            fs::remove_dir_all(&staging).map_err(io_at(&staging))?;
        }
        fs::create_dir(&staging).map_err(io_at(&staging))?;
        Ok(OutputFolder {
            target: target.to_path_buf(),
            staging,
            committed: false,
        })
    }

    /// Writes `relative` (e.g. `cut/sheet-001.dxf`) with `write`, creating subfolders.
    pub fn write<F>(&self, relative: &str, write: F) -> Result<(), OutputError>
    where
        F: FnOnce(&mut dyn Write) -> io::Result<()>,
    {
        let path = self.staging.join(relative);
        if let Some(dir) = path.parent() {
            fs::create_dir_all(dir).map_err(io_at(dir))?;
        }
        let file = fs::File::create(&path).map_err(io_at(&path))?;
        let mut w = BufWriter::new(file);
        write(&mut w).map_err(io_at(&path))?;
        w.flush().map_err(io_at(&path))?;
        Ok(())
    }

    /// Moves the finished folder into place, replacing a previous output.
    pub fn commit(mut self) -> Result<PathBuf, OutputError> {
        let target = self.target.clone();
        if target.exists() {
            let old = self.staging.with_extension("old");
            // A run killed between its two renames left the output before the target in
            // `.old`; the target is complete again, so that copy is stale (and would make the
            // rename below fail on a non-empty folder).
            if old.exists() {
                fs::remove_dir_all(&old).map_err(io_at(&old))?;
            }
            fs::rename(&target, &old).map_err(io_at(&target))?;
            fs::rename(&self.staging, &target).map_err(io_at(&target))?;
            fs::remove_dir_all(&old).map_err(io_at(&old))?;
        } else {
            fs::rename(&self.staging, &target).map_err(io_at(&target))?;
        }
        self.committed = true;
        Ok(target)
    }
}

/// Removes the staging folders (`.NAME.partial-PID`) that killed runs left beside the target:
/// those whose process no longer runs. Staging folders hold only unfinished output, so nothing
/// complete is lost; a live run's folder, and everything where process ids cannot be checked
/// (no `/proc`), is left alone. Best effort: a folder that cannot be removed stays.
fn remove_dead_staging(parent: &Path, name: &str) {
    let proc = Path::new("/proc");
    if !proc.join("self").is_dir() {
        return;
    }
    let prefix = format!(".{name}.partial-");
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let pid = file_name
            .to_str()
            .and_then(|n| n.strip_prefix(&prefix))
            .and_then(|pid| pid.parse::<u32>().ok());
        if pid.is_some_and(|pid| !proc.join(pid.to_string()).exists()) {
            let _ = fs::remove_dir_all(entry.path());
        }
    }
}

impl Drop for OutputFolder {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commit_replaces_and_drop_discards() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("out");
        let f = OutputFolder::create(&target).unwrap();
        f.write("a/b.txt", |w| w.write_all(b"one")).unwrap();
        f.commit().unwrap();
        assert_eq!(fs::read(target.join("a/b.txt")).unwrap(), b"one");

        let f = OutputFolder::create(&target).unwrap();
        f.write("a/b.txt", |w| w.write_all(b"two")).unwrap();
        drop(f); // not committed: the old output stays
        assert_eq!(fs::read(target.join("a/b.txt")).unwrap(), b"one");
        assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 1);
    }

    #[test]
    fn dead_runs_staging_is_removed_and_a_live_runs_kept() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("out");
        // No process has an id above the kernel's pid_max (at most 2²²); pid 1 always runs.
        let dead = tmp.path().join(".out.partial-4000000000");
        let live = tmp.path().join(".out.partial-1");
        let other = tmp.path().join(".other.partial-4000000000");
        for d in [&dead, &live, &other] {
            fs::create_dir(d).unwrap();
            fs::write(d.join("model.json"), b"{").unwrap();
        }
        let f = OutputFolder::create(&target).unwrap();
        f.write("a.txt", |w| w.write_all(b"one")).unwrap();
        f.commit().unwrap();
        assert!(!dead.exists());
        assert!(live.exists() && other.exists());
    }

    #[test]
    fn a_stale_old_copy_does_not_block_the_commit() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("out");
        fs::create_dir(&target).unwrap();
        fs::write(target.join("a.txt"), b"previous").unwrap();
        let old = tmp.path().join(".out.old");
        fs::create_dir(&old).unwrap();
        fs::write(old.join("a.txt"), b"older").unwrap();
        let f = OutputFolder::create(&target).unwrap();
        f.write("a.txt", |w| w.write_all(b"new")).unwrap();
        f.commit().unwrap();
        assert_eq!(fs::read(target.join("a.txt")).unwrap(), b"new");
        assert!(!old.exists());
    }

    #[test]
    fn a_file_in_the_way_is_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("out");
        fs::write(&target, b"x").unwrap();
        assert!(matches!(
            OutputFolder::create(&target),
            Err(OutputError::NotAFolder { .. })
        ));
    }
}
