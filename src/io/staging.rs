//! Output that appears whole or not at all, and never at the cost of a user's files.
//!
//! A run writes into a temporary `.NAME.partial-PID` beside its output (a file for `solve`, a
//! directory for `run`, `operability` and `duty`), which takes the output's name by rename only
//! when everything was written. Every partial is registered here while it exists, so that an
//! interrupt ([`crate::io::remove_partials_on_interrupt`]) removes it, and a later run into the
//! same place removes the partials of processes that died without cleaning up (SIGKILL, power
//! loss).
//!
//! An output directory is replaced whole: the earlier run's directory is moved aside to
//! `.NAME.old-PID`, the new one renamed into place, the old one removed. No file of an earlier
//! run survives beside the new one, and of two runs finishing at once each lands whole (the last
//! one to land is the one left).
//!
//! A directory is replaced only when it is provably this tool's own earlier output: every
//! output directory holds a marker, [`OUTPUT_MARKER`], listing each file and folder the run
//! wrote, and a directory is replaced only when it is empty, or holds that marker, the files it
//! lists and nothing else (no other file, no symbolic link). A directory that holds one of the
//! command's inputs, or lies above one, is never replaced, whatever it holds. Everything else,
//! and anything that is not a directory, is refused before the run starts, with the reason, and
//! nothing is touched.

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
        let (pid, set_aside) = match (rest.strip_prefix(".partial-"), rest.strip_prefix(".old-")) {
            (Some(pid), _) => (pid, false),
            (None, Some(pid)) => (pid, true),
            _ => continue,
        };
        let pid = pid.split('-').next().unwrap_or("");
        if let Ok(pid) = pid.parse::<u32>() {
            // An earlier output set aside is removed only while it still proves to be one.
            let ours = !set_aside || matches!(foreign_content(&entry.path()), Ok(None));
            if !alive(pid) && ours {
                remove_entirely(&entry.path());
            }
        }
    }
}

/// The file every output directory holds at its top: what wrote it, and each file and folder
/// of the run (folders with a trailing `/`), one a line, relative to the directory.
pub const OUTPUT_MARKER: &str = ".gangway-output";

/// The marker's first line, which says that the rest is this tool's list.
const MARKER_SIGNATURE: &str = "gangway output directory, version 1";

/// The most entries an earlier output's check walks (a run writes a few dozen; a sweep a few
/// per case): a directory with more is not this tool's.
const MAX_OUTPUT_ENTRIES: usize = 100_000;

/// The entries of `directory` below it, relative to `top`, in name order, as the marker lists
/// them ([`entry_line`]); symbolic links are not followed but named in `links`. With a `cap`,
/// the walk stops after that many entries.
fn entries_below(top: &Path, directory: &Path, cap: Option<usize>, entries: &mut Vec<String>, links: &mut Vec<String>) -> std::io::Result<()> {
    let mut children: Vec<_> = std::fs::read_dir(directory)?.collect::<Result<_, _>>()?;
    children.sort_by_key(|e| e.file_name());
    for child in children {
        if cap.is_some_and(|cap| entries.len() >= cap) {
            return Ok(());
        }
        let path = child.path();
        let relative = path.strip_prefix(top).unwrap_or(&path).to_string_lossy().into_owned();
        let kind = child.file_type()?;
        if kind.is_symlink() {
            links.push(relative);
        } else if kind.is_dir() {
            entries.push(format!("{relative}/"));
            entries_below(top, &path, cap, entries, links)?;
        } else {
            entries.push(entry_line(&relative, &child.metadata()?));
        }
    }
    Ok(())
}

/// A file as the marker lists it: its path, its size (bytes) and its modification time (ns
/// since the epoch), tab-separated, so that a file changed after the run wrote it (edited,
/// replaced, appended to) no longer matches its line.
fn entry_line(relative: &str, metadata: &std::fs::Metadata) -> String {
    let modified = metadata.modified().ok().and_then(|m| m.duration_since(std::time::UNIX_EPOCH).ok()).map_or(0, |d| d.as_nanos());
    format!("{relative}\t{}\t{modified}", metadata.len())
}

/// Writes [`OUTPUT_MARKER`] into the finished output `directory`, listing what is in it.
fn write_marker(directory: &Path) -> Result<(), StagingError> {
    let (mut entries, mut links) = (Vec::new(), Vec::new());
    entries_below(directory, directory, None, &mut entries, &mut links).map_err(failed("listing the output directory", directory))?;
    let mut text = format!(
        "{MARKER_SIGNATURE}\n# Written by gangway {}: the files and folders of one run, listed so that a later run\n\
         # replaces this directory only while it holds them and nothing else.\n",
        env!("CARGO_PKG_VERSION")
    );
    for entry in entries.iter().chain(&links) {
        text += entry;
        text.push('\n');
    }
    let path = directory.join(OUTPUT_MARKER);
    std::fs::write(&path, text).map_err(failed("writing", &path))
}

/// Why the existing directory `path` must not be replaced; `None` when it may be: it is empty,
/// or it holds [`OUTPUT_MARKER`], the entries it lists and nothing else.
fn foreign_content(path: &Path) -> Result<Option<String>, StagingError> {
    let (mut entries, mut links) = (Vec::new(), Vec::new());
    entries_below(path, path, Some(MAX_OUTPUT_ENTRIES), &mut entries, &mut links).map_err(failed("reading the output directory", path))?;
    if let Some(link) = links.first() {
        return Ok(Some(format!("holds the symbolic link `{}`, which no run of this tool writes", link.escape_debug())));
    }
    if entries.is_empty() {
        return Ok(None);
    }
    if entries.len() >= MAX_OUTPUT_ENTRIES {
        return Ok(Some(format!("holds {MAX_OUTPUT_ENTRIES} or more files, too many to check against an earlier output's list")));
    }
    let marker = path.join(OUTPUT_MARKER);
    let text = match std::fs::symlink_metadata(&marker) {
        Ok(m) if m.is_file() && m.len() <= 64 << 20 => std::fs::read_to_string(&marker).ok(),
        _ => None,
    };
    let Some(text) = text.filter(|t| t.lines().next() == Some(MARKER_SIGNATURE)) else {
        return Ok(Some(format!(
            "is a directory that holds files, and no `{OUTPUT_MARKER}` says they are an earlier output of this tool (outputs of versions before the marker, too, are left to you to remove)"
        )));
    };
    let listed: std::collections::BTreeSet<&str> = text.lines().skip(1).filter(|l| !l.starts_with('#')).collect();
    let marker_line = |e: &str| e.split('\t').next() == Some(OUTPUT_MARKER);
    let foreign = entries.iter().find(|e| !marker_line(e) && !listed.contains(e.as_str()));
    Ok(foreign.map(|entry| {
        let name = entry.split('\t').next().unwrap_or(entry);
        let was_listed = listed.iter().any(|l| l.split('\t').next() == Some(name));
        if was_listed {
            format!("holds `{}`, changed since the earlier output wrote it (its size or time differs)", name.escape_debug())
        } else {
            format!("holds `{}`, which the earlier output it holds did not write", name.escape_debug())
        }
    }))
}

/// Refuses an output directory that a run must not replace: anything but a directory (a file,
/// a symbolic link, a device), a directory that holds anything but this tool's earlier output
/// ([`OUTPUT_MARKER`]), and a directory that holds one of `inputs` (the files the command
/// reads), however it is named (through links, `..`, or hard links, which count as the file).
pub fn check_output_directory(out: &Path, inputs: &[PathBuf]) -> Result<(), StagingError> {
    let refused = |reason: String| StagingError::Refused { path: out.to_path_buf(), reason };
    // `dir/.`, `dir/..`, `.` and `/` name no directory of the output's own (Path's components
    // drop a trailing `.`, so the text is read); `dir/` is `dir`, and checked as such (the
    // metadata of `link/` would be its target's).
    let text = out.as_os_str().as_encoded_bytes();
    let slashes = text.iter().rev().take_while(|b| **b == b'/').count();
    let stripped = &text[..text.len() - slashes];
    let names_none = text.is_empty()
        || text.iter().all(|b| *b == b'/')
        || [&b"."[..], b".."].contains(&stripped)
        || stripped.ends_with(b"/.")
        || stripped.ends_with(b"/..");
    if names_none || matches!(out.components().next_back(), Some(std::path::Component::ParentDir | std::path::Component::RootDir) | None) {
        return Err(refused("names no directory of its own (give a new or earlier output directory by name)".to_owned()));
    }
    // The path without its trailing slashes, byte for byte (a name need not be UTF-8).
    let out = {
        use std::os::unix::ffi::OsStrExt;
        Path::new(std::ffi::OsStr::from_bytes(stripped))
    };
    match std::fs::symlink_metadata(out) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(failed("inspecting the output directory", out)(e)),
        Ok(m) if m.file_type().is_symlink() => return Err(refused("is a symbolic link (give the directory it points to)".to_owned())),
        Ok(m) if !m.is_dir() => return Err(refused("exists and is not a directory".to_owned())),
        Ok(_) => {}
    }
    if let Some(input) = input_inside(out, inputs) {
        return Err(refused(format!("holds `{}`, an input of this command", input.display())));
    }
    match foreign_content(out)? {
        Some(reason) => Err(refused(reason)),
        None => Ok(()),
    }
}

/// The first of `inputs` that lies inside the directory `out`, by their canonical paths (so
/// through links and `..`); hard links to a file count as the file.
fn input_inside<'a>(out: &Path, inputs: &'a [PathBuf]) -> Option<&'a PathBuf> {
    let out = std::fs::canonicalize(out).ok()?;
    let out_identity = identity(&out);
    inputs.iter().find(|input| {
        let Ok(input_path) = std::fs::canonicalize(input) else { return false };
        if input_path.starts_with(&out) {
            return true;
        }
        // Any folder above the input, reached by another name (a bind mount, a hard-linked
        // file inside), that is `out` itself.
        input_path.ancestors().any(|a| out_identity.is_some() && identity(a) == out_identity)
            || hard_link_inside(&out, &input_path)
    })
}

/// The device and inode of `path`, which name it whatever path reaches it.
fn identity(path: &Path) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

/// Whether a hard link of the file `input` lies in `out`'s tree (only asked for a file with
/// more than one link).
fn hard_link_inside(out: &Path, input: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    let Ok(meta) = std::fs::metadata(input) else { return false };
    if !meta.is_file() || meta.nlink() < 2 {
        return false;
    }
    let wanted = (meta.dev(), meta.ino());
    let (mut entries, mut links) = (Vec::new(), Vec::new());
    if entries_below(out, out, Some(MAX_OUTPUT_ENTRIES), &mut entries, &mut links).is_err() {
        return false;
    }
    entries.iter().filter_map(|e| e.split('\t').next()).any(|name| identity(&out.join(name)) == Some(wanted))
}

/// Writes the directory `out` whole or not at all: `write` fills a fresh staging directory
/// beside it ([`Staging::create`], which checks `out` against `inputs` first), which replaces
/// `out` only when `write` succeeded (with [`OUTPUT_MARKER`] added) and is removed when it
/// failed.
pub fn write_whole<E: From<StagingError>>(out: &Path, inputs: &[PathBuf], write: impl FnOnce(&Path) -> Result<(), E>) -> Result<(), E> {
    let staging = Staging::create(out, inputs)?;
    if let Err(e) = write(staging.path()) {
        staging.discard();
        return Err(e);
    }
    if let Err(e) = write_marker(staging.path()) {
        staging.discard();
        return Err(e.into());
    }
    Ok(staging.move_into(out, inputs)?)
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

    /// A fresh `.NAME.partial-PID` (or `-PID-k`, when that name is taken) beside `out`, after checking that `out` may be replaced
    /// ([`check_output_directory`] with the command's `inputs`) and removing stale partials of
    /// dead processes.
    pub fn create(out: &Path, inputs: &[PathBuf]) -> Result<Staging, StagingError> {
        check_output_directory(out, inputs)?;
        let (parent, name) = place_of(out, "run");
        remove_stale_partials(&parent, &name);
        // A name that is free: whatever already bears one (another run of this process, or
        // anything else) is left alone, never removed. The lock keeps an interrupt from seeing
        // the directory before it is registered.
        std::fs::create_dir_all(&parent).map_err(|source| StagingError::Directory { path: parent.clone(), source })?;
        let mut registry = partials();
        for attempt in 0..64u32 {
            let suffix = if attempt == 0 { String::new() } else { format!("-{attempt}") };
            let path = parent.join(format!(".{name}.partial-{}{suffix}", std::process::id()));
            match std::fs::create_dir(&path) {
                Ok(()) => {
                    registry.push(path.clone());
                    return Ok(Staging { path });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(source) => return Err(StagingError::Directory { path, source }),
            }
        }
        let path = parent.join(format!(".{name}.partial-{}", std::process::id()));
        Err(StagingError::Directory { path, source: std::io::Error::new(std::io::ErrorKind::AlreadyExists, "64 staging directories of this process already exist beside the output") })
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
    /// land is the one left, whole. `out` is checked once more just before (another process
    /// may have written into it since the run started).
    pub fn move_into(self, out: &Path, inputs: &[PathBuf]) -> Result<(), StagingError> {
        if let Err(e) = check_output_directory(out, inputs) {
            self.discard();
            return Err(e);
        }
        let (parent, name) = place_of(out, "run");
        let mut registry = partials();
        let mut set_aside = Vec::new();
        let result = (|| {
            for attempt in 0..64 {
                let old = parent.join(format!(".{name}.old-{}-{attempt}", std::process::id()));
                match std::fs::rename(out, &old) {
                    Ok(()) => {
                        // What was moved aside is removed below: it must still be this tool's
                        // own earlier output (a user may have written into `out`, or made it,
                        // since it was checked). If not, it goes back, or stays aside, whole.
                        if let Some(reason) = foreign_content(&old).unwrap_or_else(|e| Some(e.to_string())) {
                            let back = std::fs::rename(&old, out).is_ok();
                            let kept = if back { String::new() } else { format!(" (kept whole as {})", old.display()) };
                            return Err(StagingError::Refused { path: out.to_path_buf(), reason: format!("changed while the run was written: it {reason}{kept}") });
                        }
                        set_aside.push(old)
                    }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(case: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("gangway-staging-{}-{case}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_directory_a_user_makes_while_the_run_is_written_is_never_removed() {
        // The output did not exist when the run started; a user made it and put a file in it
        // before the run landed. The run is refused and the user's directory is left whole.
        let dir = scratch("race");
        let out = dir.join("out");
        let staging = Staging::create(&out, &[]).unwrap();
        std::fs::write(staging.path().join("summary.json"), "{}").unwrap();
        write_marker(staging.path()).unwrap();
        std::fs::create_dir(&out).unwrap();
        std::fs::write(out.join("letter.txt"), "keep").unwrap();
        let refused = staging.move_into(&out, &[]).unwrap_err().to_string();
        assert!(refused.contains("not replaced"), "{refused}");
        assert_eq!(std::fs::read_to_string(out.join("letter.txt")).unwrap(), "keep");
        let names: Vec<String> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
        assert_eq!(names, ["out"], "the staging directory is gone, the user's is there");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_staging_directory_never_takes_over_one_that_already_bears_its_name() {
        // A folder already named `.out.partial-PID` (of this process) is left as it was; the run
        // stages beside it under another name.
        let dir = scratch("taken");
        let taken = dir.join(format!(".out.partial-{}", std::process::id()));
        std::fs::create_dir(&taken).unwrap();
        std::fs::write(taken.join("keep.txt"), "keep").unwrap();
        let staging = Staging::create(&dir.join("out"), &[]).unwrap();
        assert_ne!(staging.path(), taken.as_path());
        staging.discard();
        assert_eq!(std::fs::read_to_string(taken.join("keep.txt")).unwrap(), "keep");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_set_aside_directory_that_is_not_an_earlier_output_is_not_removed_as_stale() {
        // `.out.old-PID-0` of a dead process is removed only while it proves to be an earlier
        // output (a marker and its files); a user's folder of that name stays.
        let dir = scratch("stale");
        let dead = 4_000_000_000u32;
        let theirs = dir.join(format!(".out.old-{dead}-0"));
        std::fs::create_dir(&theirs).unwrap();
        std::fs::write(theirs.join("notes.txt"), "keep").unwrap();
        let ours = dir.join(format!(".out.old-{dead}-1"));
        std::fs::create_dir(&ours).unwrap();
        std::fs::write(ours.join("summary.json"), "{}").unwrap();
        write_marker(&ours).unwrap();
        remove_stale_partials(&dir, "out");
        assert!(theirs.join("notes.txt").exists() && !ours.exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
