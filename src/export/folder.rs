//! Atomic, safe output folders: everything is written into a temporary folder beside the target
//! and renamed into place at the end, so a failed or killed run leaves either the previous
//! complete output or none — never a half-written file.
//!
//! A run replaces its whole output folder, so it must never replace anything plateshell did not
//! write. Each folder carries a manifest ([`MANIFEST`]) of the files written there; an existing
//! folder is replaced only when it holds nothing but those files (or nothing at all). Anything
//! else — the job file, a surface file, the user's notes, a file added after the last run — is
//! refused before any work. `force` replaces such a folder anyway, but never one that holds a
//! job's own input files or the current folder.
//!
//! Durability: every file and folder is flushed to disk (fsync) before the rename, and the
//! parent after it, so "wrote DIR" survives a power cut; a write error that only the flush
//! reveals fails the run. A lock file beside the target (`.NAME.lock`, holding the process
//! id) keeps two runs from writing one folder at once: the second is refused with one line.
//! A refused or failed run leaves nothing behind, not even the parent folders it created.

use std::collections::BTreeSet;
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The file in every output folder that lists the files plateshell wrote there, one relative
/// path (with `/`) per line after a comment line.
pub const MANIFEST: &str = ".plateshell-manifest";

/// The manifest's first line.
const MANIFEST_HEADER: &str =
    "# files plateshell wrote here; a rerun replaces this folder only while it holds no others";

/// What an output folder may replace.
#[derive(Debug, Clone, Copy, Default)]
pub struct Replace<'a> {
    /// Replace a folder that holds files plateshell did not write.
    pub force: bool,
    /// Files the run reads (the job and its side files): a folder holding one is never replaced.
    pub inputs: &'a [PathBuf],
}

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
    /// The output folder holds a file plateshell did not write there.
    #[error(
        "{path}: holds {file}, which plateshell did not write; a run replaces the whole \
         folder, so choose another -o (or add --force to replace it anyway)"
    )]
    NotOurs {
        /// The output folder.
        path: PathBuf,
        /// The first such file, relative to the folder.
        file: String,
    },
    /// The output folder holds one of the job's input files.
    #[error("{path}: holds the input {input}, which a run would delete; choose another -o")]
    HoldsInput {
        /// The output folder.
        path: PathBuf,
        /// The input file.
        input: PathBuf,
    },
    /// Another live run is writing the same output folder.
    #[error(
        "{path}: another plateshell run (process {pid}) is writing this folder; wait for it to \
         finish or choose another -o (if no run is, delete the lock file {})",
        lock.display()
    )]
    Busy {
        /// The output folder.
        path: PathBuf,
        /// The other run's process id.
        pid: u32,
        /// The lock file.
        lock: PathBuf,
    },
    /// The output folder is the current folder or one of its parents.
    #[error(
        "{path}: is the current folder or holds it, which a run cannot replace; choose a new \
         folder such as out/NAME"
    )]
    HoldsCurrentFolder {
        /// The output folder.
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
    /// `.NAME.lock` beside the target, ours until drop.
    lock: PathBuf,
    /// Folders this run created on the way to the target, deepest last: removed again when
    /// the run does not commit.
    created: Vec<PathBuf>,
    written: Mutex<BTreeSet<String>>,
    committed: bool,
}

impl OutputFolder {
    /// Starts writing the folder `target` (created, or replaced on commit): refused when
    /// `target` holds anything plateshell did not write there.
    pub fn create(target: &Path) -> Result<Self, OutputError> {
        OutputFolder::create_replacing(target, Replace::default())
    }

    /// [`OutputFolder::create`] under the rules of `replace`.
    pub fn create_replacing(target: &Path, replace: Replace) -> Result<Self, OutputError> {
        if target.exists() && !target.is_dir() {
            return Err(OutputError::NotAFolder {
                path: target.to_path_buf(),
            });
        }
        if target.is_dir() {
            may_replace(target, replace)?;
        }
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let created = create_parents(&parent)?;
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".to_string());
        // From here on the folder (and its parents) are cleaned up by drop.
        let mut folder = OutputFolder {
            target: target.to_path_buf(),
            // Set once created: drop removes only what this run made.
            staging: PathBuf::new(),
            lock: parent.join(format!(".{name}.lock")),
            created,
            written: Mutex::new(BTreeSet::new()),
            committed: false,
        };
        folder.take_lock()?;
        remove_dead_staging(&parent, &name);
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            fs::remove_dir_all(&staging).map_err(io_at(&staging))?;
        }
        fs::create_dir(&staging).map_err(io_at(&staging))?;
        folder.staging = staging;
        Ok(folder)
    }

    /// Creates the lock file, or takes over one whose process no longer runs; refused while
    /// a live run holds it. The lock is `self.lock` only once this returns `Ok`.
    fn take_lock(&mut self) -> Result<(), OutputError> {
        let lock = std::mem::take(&mut self.lock);
        for _ in 0..2 {
            match fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&lock)
            {
                Ok(mut file) => {
                    let pid = std::process::id().to_string();
                    file.write_all(pid.as_bytes()).map_err(io_at(&lock))?;
                    self.lock = lock;
                    return Ok(());
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {
                    let holder = fs::read_to_string(&lock)
                        .ok()
                        .and_then(|t| t.trim().parse::<u32>().ok());
                    match holder {
                        Some(pid) if process_runs(pid) => {
                            return Err(OutputError::Busy {
                                path: self.target.clone(),
                                pid,
                                lock,
                            })
                        }
                        // A killed run's lock (or one being written this instant: the retry
                        // then meets it as live or finds it gone).
                        _ => {
                            let _ = fs::remove_file(&lock);
                        }
                    }
                }
                Err(e) => return Err(io_at(&lock)(e)),
            }
        }
        Err(OutputError::Busy {
            path: self.target.clone(),
            pid: 0,
            lock,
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
        let file = w.into_inner().map_err(|e| io_at(&path)(e.into_error()))?;
        // On disk before the folder is renamed into place; an error the kernel only reports
        // now (a full disk, EIO) fails the run instead of leaving an empty file.
        file.sync_all().map_err(io_at(&path))?;
        self.written
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(relative.replace('\\', "/"));
        Ok(())
    }

    /// Writes the manifest and moves the finished folder into place, replacing a previous
    /// output.
    pub fn commit(mut self) -> Result<PathBuf, OutputError> {
        let written = std::mem::take(&mut *self.written.lock().unwrap_or_else(|e| e.into_inner()));
        let manifest = self.staging.join(MANIFEST);
        let text: String = std::iter::once(MANIFEST_HEADER)
            .chain(written.iter().map(String::as_str))
            .map(|line| format!("{line}\n"))
            .collect();
        fs::File::create(&manifest)
            .and_then(|mut f| {
                f.write_all(text.as_bytes())?;
                f.sync_all()
            })
            .map_err(io_at(&manifest))?;
        sync_folders(&self.staging, &written)?;
        let target = self.target.clone();
        // `.NAME.old`: the previous output while the new one moves in. A run killed between
        // the two renames leaves it (and no target); it is stale once a target is in place.
        let old = self.staging.with_extension("old");
        if old.exists() {
            fs::remove_dir_all(&old).map_err(io_at(&old))?;
        }
        if target.exists() {
            fs::rename(&target, &old).map_err(io_at(&target))?;
        }
        fs::rename(&self.staging, &target).map_err(io_at(&target))?;
        self.committed = true;
        if let Some(parent) = target.parent() {
            sync_folder(if parent.as_os_str().is_empty() {
                Path::new(".")
            } else {
                parent
            })?;
        }
        if old.exists() {
            fs::remove_dir_all(&old).map_err(io_at(&old))?;
        }
        Ok(target)
    }
}

/// Creates `dir` and its missing ancestors; returns those it created, outermost first.
fn create_parents(dir: &Path) -> Result<Vec<PathBuf>, OutputError> {
    let missing: Vec<PathBuf> = dir
        .ancestors()
        .take_while(|a| !a.as_os_str().is_empty() && !a.exists())
        .map(Path::to_path_buf)
        .collect();
    fs::create_dir_all(dir).map_err(io_at(dir))?;
    Ok(missing.into_iter().rev().collect())
}

/// Flushes `dir`'s entries (its files' names) to disk.
fn sync_folder(dir: &Path) -> Result<(), OutputError> {
    fs::File::open(dir)
        .and_then(|f| f.sync_all())
        .map_err(io_at(dir))
}

/// Flushes the staging folder and every subfolder the written files are in.
fn sync_folders(staging: &Path, written: &BTreeSet<String>) -> Result<(), OutputError> {
    let mut folders: BTreeSet<PathBuf> = BTreeSet::new();
    for file in written {
        let mut dir = Path::new(file).parent();
        while let Some(d) = dir.filter(|d| !d.as_os_str().is_empty()) {
            folders.insert(staging.join(d));
            dir = d.parent();
        }
    }
    // Deepest first, then the staging folder itself.
    for dir in folders.iter().rev() {
        sync_folder(dir)?;
    }
    sync_folder(staging)
}

/// Whether process `pid` runs; `true` where that cannot be checked (no `/proc`), so a lock
/// is never taken from a run that may be alive.
fn process_runs(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.join("self").is_dir() || proc.join(pid.to_string()).exists()
}

/// Whether the existing folder `target` may be replaced under `replace`.
fn may_replace(target: &Path, replace: Replace) -> Result<(), OutputError> {
    let here = fs::canonicalize(target).map_err(io_at(target))?;
    if std::env::current_dir()
        .and_then(fs::canonicalize)
        .is_ok_and(|cwd| cwd.starts_with(&here))
    {
        return Err(OutputError::HoldsCurrentFolder {
            path: target.to_path_buf(),
        });
    }
    if let Some(input) = replace
        .inputs
        .iter()
        .find(|i| fs::canonicalize(i).is_ok_and(|i| i.starts_with(&here)))
    {
        return Err(OutputError::HoldsInput {
            path: target.to_path_buf(),
            input: input.clone(),
        });
    }
    if replace.force {
        return Ok(());
    }
    let ours = manifest_files(target);
    match files_under(target).into_iter().find(|f| !ours.contains(f)) {
        Some(file) => Err(OutputError::NotOurs {
            path: target.to_path_buf(),
            file,
        }),
        None => Ok(()),
    }
}

/// The files the manifest of `dir` lists, with the manifest itself; none without one.
fn manifest_files(dir: &Path) -> BTreeSet<String> {
    let Ok(text) = fs::read_to_string(dir.join(MANIFEST)) else {
        return BTreeSet::new();
    };
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
        .map(str::to_string)
        .chain(std::iter::once(MANIFEST.to_string()))
        .collect()
}

/// Every file (anything but a folder, links not followed) under `dir`, relative with `/`,
/// sorted; an unreadable folder counts as a file, so it is never replaced unseen.
fn files_under(dir: &Path) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let relative = |p: &Path| {
            p.strip_prefix(dir)
                .map(|r| r.to_string_lossy().replace('\\', "/"))
                .unwrap_or_default()
        };
        let Ok(entries) = fs::read_dir(&d) else {
            out.insert(relative(&d) + "/");
            continue;
        };
        for entry in entries.flatten() {
            let p = entry.path();
            if entry.file_type().is_ok_and(|t| t.is_dir()) {
                stack.push(p);
            } else {
                out.insert(relative(&p));
            }
        }
    }
    out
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
        if !self.committed && !self.staging.as_os_str().is_empty() {
            let _ = fs::remove_dir_all(&self.staging);
        }
        if !self.lock.as_os_str().is_empty() {
            let _ = fs::remove_file(&self.lock);
        }
        if !self.committed {
            // Only while empty: another process may have put something there since.
            for dir in self.created.iter().rev() {
                let _ = fs::remove_dir(dir);
            }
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
        let f = OutputFolder::create(&target).unwrap();
        f.write("a.txt", |w| w.write_all(b"previous")).unwrap();
        f.commit().unwrap();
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
    fn only_what_plateshell_wrote_is_replaced() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("out");
        let f = OutputFolder::create(&target).unwrap();
        f.write("cut/sheet-001.dxf", |w| w.write_all(b"one"))
            .unwrap();
        f.commit().unwrap();
        let manifest = fs::read_to_string(target.join(MANIFEST)).unwrap();
        assert!(manifest.ends_with("\ncut/sheet-001.dxf\n"), "{manifest}");
        // A file the user added is never replaced unasked.
        fs::write(target.join("cut/notes.txt"), b"mine").unwrap();
        match OutputFolder::create(&target) {
            Err(OutputError::NotOurs { file, .. }) => assert_eq!(file, "cut/notes.txt"),
            other => panic!("{other:?}"),
        }
        // --force replaces it, but never a folder holding an input.
        let input = target.join("cut/notes.txt");
        let inputs = [input.clone()];
        let forced = Replace {
            force: true,
            inputs: &inputs,
        };
        assert!(matches!(
            OutputFolder::create_replacing(&target, forced),
            Err(OutputError::HoldsInput { .. })
        ));
        let forced = Replace {
            force: true,
            inputs: &[],
        };
        OutputFolder::create_replacing(&target, forced)
            .unwrap()
            .commit()
            .unwrap();
        assert!(!input.exists());
        // A folder of the user's without a manifest is refused too; an empty one is not.
        let theirs = tmp.path().join("theirs");
        fs::create_dir_all(theirs.join("sub")).unwrap();
        OutputFolder::create(&theirs).unwrap();
        fs::write(theirs.join("sub/job.toml"), b"").unwrap();
        assert!(matches!(
            OutputFolder::create(&theirs),
            Err(OutputError::NotOurs { .. })
        ));
    }

    #[test]
    fn a_run_that_does_not_commit_removes_the_folders_it_created() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("new/deeper/out");
        let f = OutputFolder::create(&target).unwrap();
        f.write("a.txt", |w| w.write_all(b"one")).unwrap();
        drop(f);
        assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 0);
        // Committed, they stay.
        let f = OutputFolder::create(&target).unwrap();
        f.commit().unwrap();
        assert!(target.join(MANIFEST).is_file());
    }

    #[test]
    fn a_second_run_into_a_folder_being_written_is_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("out");
        let first = OutputFolder::create(&target).unwrap();
        match OutputFolder::create(&target) {
            Err(OutputError::Busy { pid, .. }) => assert_eq!(pid, std::process::id()),
            other => panic!("{other:?}"),
        }
        first.commit().unwrap();
        // The lock went with the first run; a killed run's lock is taken over.
        OutputFolder::create(&target).unwrap().commit().unwrap();
        fs::write(tmp.path().join(".out.lock"), "4000000000").unwrap();
        OutputFolder::create(&target).unwrap().commit().unwrap();
        assert!(!tmp.path().join(".out.lock").exists());
    }

    #[test]
    fn a_run_killed_between_its_renames_leaves_no_old_copy_after_the_next() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("out");
        // The killed run had moved the previous output to `.out.old` and no target is left.
        let old = tmp.path().join(".out.old");
        fs::create_dir(&old).unwrap();
        fs::write(old.join("a.txt"), b"previous").unwrap();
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
