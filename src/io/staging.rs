//! Output that appears whole or not at all: a run writes into a temporary directory beside its
//! output directory, which is moved into place only when everything was written.

use std::path::{Path, PathBuf};

use thiserror::Error;

/// The temporary or the output directory could not be written.
#[derive(Debug, Error)]
pub enum StagingError {
    /// A file or folder could not be written or removed (the system's message; `path` says which).
    #[error("{source}")]
    Output { path: PathBuf, source: std::io::Error },
    /// A directory could not be made, or an entry not moved into it; the message names it.
    #[error("{}: {source}", path.display())]
    Directory { path: PathBuf, source: std::io::Error },
}

fn output(path: &Path) -> impl FnOnce(std::io::Error) -> StagingError + '_ {
    move |source| StagingError::Output { path: path.to_path_buf(), source }
}

fn directory_error(path: &Path) -> impl FnOnce(std::io::Error) -> StagingError + '_ {
    move |source| StagingError::Directory { path: path.to_path_buf(), source }
}

/// A temporary directory beside the output directory, into which a run writes everything
/// before it is moved into place.
pub struct Staging {
    path: PathBuf,
}

impl Staging {
    /// Where the run writes.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A fresh `.NAME.partial-PID` beside `out`.
    pub fn create(out: &Path) -> Result<Staging, StagingError> {
        let parent = out.parent().filter(|p| !p.as_os_str().is_empty()).map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        let name = out.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "run".to_owned());
        let path = parent.join(format!(".{name}.partial-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path).map_err(directory_error(&path))?;
        Ok(Staging { path })
    }

    /// Removes the staging directory and what is in it.
    pub fn discard(self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }

    /// Moves every entry into `out` (replacing folders of an earlier run's cases), then removes
    /// the staging directory.
    pub fn move_into(self, out: &Path) -> Result<(), StagingError> {
        std::fs::create_dir_all(out).map_err(directory_error(out))?;
        for entry in std::fs::read_dir(&self.path).map_err(output(&self.path))?.flatten() {
            let target = out.join(entry.file_name());
            if target.is_dir() {
                std::fs::remove_dir_all(&target).map_err(output(&target))?;
            }
            std::fs::rename(entry.path(), &target).map_err(directory_error(&target))?;
        }
        std::fs::remove_dir_all(&self.path).map_err(output(&self.path))
    }
}

