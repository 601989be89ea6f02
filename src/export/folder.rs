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
