//! The output folder, written all-or-nothing: files go to a staging folder
//! inside it and are moved into place only when the whole command succeeded,
//! so a failure never leaves half a result behind.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::DriverError;

/// An output folder being written.
pub struct Output {
    dir: PathBuf,
    staging: PathBuf,
    files: Vec<String>,
    committed: bool,
}

impl Output {
    /// Creates `dir` if needed and a fresh staging folder in it. Every
    /// output of a process has its own staging folder, so several outputs
    /// may share a folder (a report written into the results folder) without
    /// one clearing the other's files.
    pub fn create(dir: &Path) -> Result<Self, DriverError> {
        static CREATED: AtomicUsize = AtomicUsize::new(0);
        let err = |e: std::io::Error| DriverError::Output {
            path: dir.into(),
            reason: e.to_string(),
        };
        std::fs::create_dir_all(dir).map_err(err)?;
        let staging = dir.join(format!(
            ".staging-{}-{}",
            std::process::id(),
            CREATED.fetch_add(1, Ordering::Relaxed)
        ));
        if staging.exists() {
            std::fs::remove_dir_all(&staging).map_err(err)?;
        }
        std::fs::create_dir(&staging).map_err(err)?;
        Ok(Self {
            dir: dir.into(),
            staging,
            files: Vec::new(),
            committed: false,
        })
    }

    /// The final folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Where to write the file `name` now (in the staging folder); it is
    /// recorded for [`Output::commit`].
    pub fn path(&mut self, name: &str) -> PathBuf {
        self.files.push(name.to_string());
        self.staging.join(name)
    }

    /// Where a file written earlier in this run is until the commit.
    pub fn staged(&self, name: &str) -> PathBuf {
        self.staging.join(name)
    }

    /// Writes `name` with `contents`.
    pub fn write(&mut self, name: &str, contents: &[u8]) -> Result<(), DriverError> {
        let path = self.path(name);
        std::fs::write(&path, contents).map_err(|e| DriverError::Output {
            path: self.dir.clone(),
            reason: format!("{}: {e}", path.display()),
        })
    }

    /// Moves every staged file into the folder; returns their final paths.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, DriverError> {
        let mut done = Vec::new();
        for name in &self.files {
            let (from, to) = (self.staging.join(name), self.dir.join(name));
            if from.exists() {
                std::fs::rename(&from, &to).map_err(|e| DriverError::Output {
                    path: self.dir.clone(),
                    reason: format!("{}: {e}", to.display()),
                })?;
                done.push(to);
            }
        }
        self.committed = true;
        let _ = std::fs::remove_dir_all(&self.staging);
        Ok(done)
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_lands_unless_committed() {
        let dir = std::env::temp_dir().join(format!("swingknee-output-{}", std::process::id()));
        {
            let mut out = Output::create(&dir).unwrap();
            out.write("a.txt", b"x").unwrap();
        }
        assert!(!dir.join("a.txt").exists());
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            0,
            "staging removed"
        );
        let mut out = Output::create(&dir).unwrap();
        out.write("a.txt", b"x").unwrap();
        out.commit().unwrap();
        assert_eq!(std::fs::read(dir.join("a.txt")).unwrap(), b"x");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
