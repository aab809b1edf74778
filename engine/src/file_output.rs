//! Writing files safely: check the destination first, write a temporary file beside it,
//! then rename it into place, so a failed run never leaves a partial file and nothing but a
//! regular file is ever replaced.
//!
//! The rules, for a destination path:
//! - a path ending in `/` (or `.` / `..`) names a folder, not a file: refused;
//! - missing parent folders are created; a parent that exists and is not a folder is
//!   refused, naming it;
//! - an existing folder, FIFO, device or socket is refused (never opened, so nothing blocks);
//! - an existing symbolic link is refused, whatever it points to: the link is never replaced
//!   and nothing is written through it (name the file it points to instead);
//! - an existing regular file may be replaced (callers such as
//!   [`crate::image_io::save_png`] add their own condition, e.g. "only a PNG").
//!
//! Messages do not repeat the destination path (callers name it) but name any other path.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::file_input::describe;

/// What is at a destination that may be written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Destination {
    /// Nothing yet: the file will be created.
    New,
    /// A regular file, which writing replaces.
    RegularFile,
}

/// The folder a destination's file goes into (`.` for a bare file name).
fn parent_of(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Whether `path` is written as a folder: ends in a separator, or is `.` / `..` / empty.
fn names_a_folder(path: &Path) -> bool {
    let s = path.as_os_str().to_string_lossy();
    let last = s.rsplit(std::path::is_separator).next().unwrap_or("");
    matches!(last, "" | "." | "..") || path.file_name().is_none()
}

/// Checks, creating nothing, that `dir` can be a folder: the deepest of `dir` and its
/// ancestors that exists must be a folder (else an error naming it).
pub fn check_folder(dir: &Path) -> Result<(), String> {
    for ancestor in dir.ancestors().filter(|a| !a.as_os_str().is_empty()) {
        match std::fs::metadata(ancestor) {
            Ok(m) if m.is_dir() => return Ok(()),
            Ok(m) => {
                return Err(format!(
                    "{} exists and is not a folder (it is {})",
                    ancestor.display(),
                    describe(m.file_type())
                ))
            }
            // Not there, or below a file (which a later ancestor then names).
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::NotFound | std::io::ErrorKind::NotADirectory
                ) =>
            {
                continue
            }
            Err(e) => return Err(format!("cannot check {}: {e}", ancestor.display())),
        }
    }
    Ok(())
}

/// Creates the folder `dir` (and missing parents) unless it exists; an existing path that
/// is not a folder, here or above, is an error naming it.
pub fn ensure_folder(dir: &Path) -> Result<(), String> {
    check_folder(dir)?;
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))
}

/// Checks that a file may be written at `path` (see the module's rules) without writing or
/// opening anything.
pub fn check_destination(path: &Path) -> Result<Destination, String> {
    if names_a_folder(path) {
        return Err(format!(
            "names a folder, not a file: give a file name, like {}",
            path.join("image.png").display()
        ));
    }
    check_folder(parent_of(path))?;
    let meta = match std::fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Destination::New),
        Err(e) => return Err(format!("cannot check the existing file: {e}")),
    };
    let kind = meta.file_type();
    if kind.is_symlink() {
        return Err(
            "is a symbolic link: refusing to replace it or write through it \
                    (name the file it points to instead)"
                .into(),
        );
    }
    if kind.is_dir() {
        return Err(format!(
            "is an existing folder: give a file name inside it, like {}",
            path.join("image.png").display()
        ));
    }
    if !kind.is_file() {
        return Err(format!(
            "exists and is not a regular file (it is {}): refusing to write to it",
            describe(kind)
        ));
    }
    Ok(Destination::RegularFile)
}

/// A temporary name beside `path`, unique in this process.
fn temporary(dir: &Path, path: &Path) -> PathBuf {
    static COUNT: AtomicU64 = AtomicU64::new(0);
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let n = COUNT.fetch_add(1, Ordering::Relaxed);
    dir.join(format!(".{name}.tmp-{}-{n}", std::process::id()))
}

/// Writes `bytes` to `path` atomically after [`check_destination`] (missing parent folders
/// are created): a temporary file beside it, synced, then renamed over it.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    check_destination(path)?;
    let dir = parent_of(path);
    ensure_folder(dir)?;
    let tmp = temporary(dir, path);
    let result = (|| {
        // create_new: never follows or reuses whatever may already have the name.
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e.to_string());
    }
    Ok(())
}

#[cfg(test)]
#[path = "file_output_tests.rs"]
mod tests;
