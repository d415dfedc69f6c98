//! Output that appears whole or not at all.
//!
//! A run writes into a temporary `.NAME.partial-PID` beside its output (a file for `solve`, a
//! directory for `run` and `duty`), which takes the output's name by rename only when everything
//! was written. Every partial is registered here while it exists, so that an interrupt
//! ([`crate::io::remove_partials_on_interrupt`]) removes it, and a later run into the same place
//! removes the partials of processes that died without cleaning up (SIGKILL, power loss).
//!
//! An output directory is replaced whole: the earlier run's directory is moved aside to
//! `.NAME.old-PID`, the new one renamed into place, the old one removed. No file of an earlier
//! run survives beside the new one, and of two runs finishing at once each lands whole (the last
//! one to land is the one left). A directory is only replaced when it is empty or holds an
//! earlier run (a `summary.json` or `duty.json`, at its top or in a sweep case's folder): any
//! other directory, and anything that is not a directory, is refused before the run starts.

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

use thiserror::Error;

/// The temporary or the output directory could not be written.
#[derive(Debug, Error)]
pub enum StagingError {
    /// A file or folder could not be written, moved or removed: what was being done, and where.
    #[error("{operation} {}: {source}", path.display())]
    Output { operation: &'static str, path: PathBuf, source: std::io::Error },
    /// The temporary directory could not be made; the message names it.
    #[error("creating the directory {}: {source}", path.display())]
    Directory { path: PathBuf, source: std::io::Error },
    /// The output names something that a run must not replace.
    #[error("{}: {reason}: not replaced", path.display())]
    Refused { path: PathBuf, reason: String },
}

fn failed<'a>(operation: &'static str, path: &'a Path) -> impl FnOnce(std::io::Error) -> StagingError + 'a {
    move |source| StagingError::Output { operation, path: path.to_path_buf(), source }
}

/// Every partial output of this process that exists now (files or directories).
static PARTIALS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The registry of partials, locked. Holding it keeps an interrupt from removing partials
/// half way through moving one into place.
pub(crate) fn partials() -> MutexGuard<'static, Vec<PathBuf>> {
    PARTIALS.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Whether an output of this process has been moved into place (an interrupt after it cannot
/// say that nothing was written).
pub(crate) static LANDED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Registers `path` as a partial output, removed on interrupt.
pub(crate) fn register(path: &Path) {
    partials().push(path.to_path_buf());
}

/// `path` is no partial any more (moved into place or removed); `registry` is [`partials`].
pub(crate) fn unregister(registry: &mut Vec<PathBuf>, path: &Path) {
    registry.retain(|p| p != path);
}

/// `path` was moved into place: no partial any more, and an output exists.
pub(crate) fn landed(registry: &mut Vec<PathBuf>, path: &Path) {
    LANDED.store(true, std::sync::atomic::Ordering::SeqCst);
    unregister(registry, path);
}

/// Removes a file or a directory tree, retrying a few times while other threads of the run may
/// still be adding to it.
pub(crate) fn remove_entirely(path: &Path) {
    for _ in 0..5 {
        let removed = match std::fs::symlink_metadata(path) {
            Err(_) => return,
            Ok(m) if m.is_dir() => std::fs::remove_dir_all(path),
            Ok(_) => std::fs::remove_file(path),
        };
        if removed.is_ok() {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// The folder an output is written in (`.` for a bare name) and its name.
pub(crate) fn place_of(out: &Path, fallback: &str) -> (PathBuf, String) {
    let parent = out.parent().filter(|p| !p.as_os_str().is_empty()).map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let name = out.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| fallback.to_owned());
    (parent, name)
}

/// Whether process `pid` is alive; on a system without `/proc`, every process counts as alive
/// (nothing is removed).
fn alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    let proc = Path::new("/proc");
    !proc.join("self").exists() || proc.join(pid.to_string()).exists()
}

/// Removes the partials (`.NAME.partial-PID`, `.NAME.old-PID…`) that processes no longer alive
/// left in `parent`. A PID reused since by a live process keeps its partial until that process
/// ends: the cost is disk space, never a removed output.
pub(crate) fn remove_stale_partials(parent: &Path, name: &str) {
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    for entry in entries.flatten() {
        let file = entry.file_name();
        let Some(file) = file.to_str() else { continue };
        let Some(rest) = file.strip_prefix('.').and_then(|f| f.strip_prefix(name)) else { continue };
        let Some(pid) = rest.strip_prefix(".partial-").or_else(|| rest.strip_prefix(".old-")) else { continue };
        let pid = pid.split('-').next().unwrap_or("");
        if let Ok(pid) = pid.parse::<u32>() {
            if !alive(pid) {
                remove_entirely(&entry.path());
            }
        }
    }
}

/// Whether the directory `path` is empty or holds an earlier run: a `summary.json` or
/// `duty.json` at its top or in one of its folders (a sweep's cases).
fn holds_a_run_or_nothing(path: &Path) -> Result<bool, StagingError> {
    let entries: Vec<_> = std::fs::read_dir(path).map_err(failed("reading the output directory", path))?.flatten().collect();
    let run_at = |dir: &Path| dir.join("summary.json").is_file() || dir.join("duty.json").is_file();
    Ok(entries.is_empty() || run_at(path) || entries.iter().any(|e| e.path().is_dir() && run_at(&e.path())))
}

/// Refuses an output directory that a run must not replace: anything but a directory (a file,
/// a symbolic link, a device) or a directory that holds something other than an earlier run.
pub fn check_output_directory(out: &Path) -> Result<(), StagingError> {
    let refused = |reason: &str| StagingError::Refused { path: out.to_path_buf(), reason: reason.to_owned() };
    match std::fs::symlink_metadata(out) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(failed("inspecting the output directory", out)(e)),
        Ok(m) if m.file_type().is_symlink() => Err(refused("is a symbolic link (give the directory it points to)")),
        Ok(m) if !m.is_dir() => Err(refused("exists and is not a directory")),
        Ok(_) if !holds_a_run_or_nothing(out)? => {
            Err(refused("is a directory that holds neither an earlier run (summary.json, duty.json) nor nothing"))
        }
        Ok(_) => Ok(()),
    }
}

/// Writes the directory `out` whole or not at all: `write` fills a fresh staging directory
/// beside it ([`Staging::create`], which checks `out` first), which replaces `out` only when
/// `write` succeeded and is removed when it failed.
pub fn write_whole<E: From<StagingError>>(out: &Path, write: impl FnOnce(&Path) -> Result<(), E>) -> Result<(), E> {
    let staging = Staging::create(out)?;
    if let Err(e) = write(staging.path()) {
        staging.discard();
        return Err(e);
    }
    Ok(staging.move_into(out)?)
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

    /// A fresh `.NAME.partial-PID` beside `out`, after checking that `out` may be replaced
    /// ([`check_output_directory`]) and removing stale partials of dead processes.
    pub fn create(out: &Path) -> Result<Staging, StagingError> {
        check_output_directory(out)?;
        let (parent, name) = place_of(out, "run");
        remove_stale_partials(&parent, &name);
        let path = parent.join(format!(".{name}.partial-{}", std::process::id()));
        remove_entirely(&path);
        register(&path);
        if let Err(source) = std::fs::create_dir_all(&path) {
            unregister(&mut partials(), &path);
            return Err(StagingError::Directory { path, source });
        }
        Ok(Staging { path })
    }

    /// Removes the staging directory and what is in it.
    pub fn discard(self) {
        let mut registry = partials();
        remove_entirely(&self.path);
        unregister(&mut registry, &self.path);
    }

    /// Replaces `out` by the staging directory whole: the earlier run (if any) moved aside, the
    /// new one renamed into place, the earlier one removed. A run that lands between the two
    /// renames (another process into the same `out`) is moved aside in turn: the last run to
    /// land is the one left, whole.
    pub fn move_into(self, out: &Path) -> Result<(), StagingError> {
        let (parent, name) = place_of(out, "run");
        let mut registry = partials();
        let mut set_aside = Vec::new();
        let result = (|| {
            for attempt in 0..64 {
                let old = parent.join(format!(".{name}.old-{}-{attempt}", std::process::id()));
                match std::fs::rename(out, &old) {
                    Ok(()) => set_aside.push(old),
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                    Err(e) => return Err(failed("moving the earlier run aside from", out)(e)),
                }
                match std::fs::rename(&self.path, out) {
                    Ok(()) => return Ok(()),
                    // Another run landed in `out` meanwhile: move it aside too, and try again.
                    Err(e) if matches!(e.kind(), std::io::ErrorKind::DirectoryNotEmpty | std::io::ErrorKind::AlreadyExists) => continue,
                    Err(e) => return Err(failed("moving the run into", out)(e)),
                }
            }
            Err(StagingError::Refused { path: out.to_path_buf(), reason: "other runs kept landing in it".to_owned() })
        })();
        if result.is_ok() {
            landed(&mut registry, &self.path);
        } else {
            // The earliest run moved aside goes back when nothing took its place.
            if let Some(first) = set_aside.first() {
                if !out.exists() && std::fs::rename(first, out).is_ok() {
                    set_aside.remove(0);
                }
            }
            remove_entirely(&self.path);
        }
        unregister(&mut registry, &self.path);
        // The earlier runs set aside are removed after the lock is let go (a large one takes a
        // while); an interrupt meanwhile removes them too.
        registry.extend(set_aside.iter().cloned());
        drop(registry);
        for old in set_aside {
            remove_entirely(&old);
            unregister(&mut partials(), &old);
        }
        result
    }
}
