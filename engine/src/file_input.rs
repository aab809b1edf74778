//! Reading the files a user names (scenes, WGSL programs, scripts, glTF files and their
//! buffers, fonts, sounds): only regular files, and never more than a documented cap.
//!
//! A FIFO, a device such as `/dev/zero`, a socket or a folder is refused from its metadata
//! before it is opened, so nothing blocks waiting for a writer and nothing reads forever.
//! The read itself is bounded (`take(limit + 1)`), so even a file that grows while it is
//! read is capped. Errors display like [`std::io::Error`] does, without the path: every
//! caller names the file itself (`path: cannot read: <this error>`).
//!
//! Symbolic links are followed (a link to a regular file reads that file). A race that
//! swaps the path for a FIFO between the metadata check and the open is not guarded against
//! (the open would wait for a writer); the opened file is checked again before reading.

use std::fmt;
use std::io::Read;
use std::path::Path;

/// Cap on a scene file (`.ron`): 16 MiB.
pub const SCENE_LIMIT: u64 = 16 << 20;
/// Cap on a WGSL program file a scene names: 1 MiB.
pub const WGSL_LIMIT: u64 = 1 << 20;
/// Cap on a scripted-input file (or standard input for `--script -`): 16 MiB.
pub const SCRIPT_LIMIT: u64 = 16 << 20;
/// Cap on a `.gltf` / `.glb` file and on each external buffer it names: 1 GiB.
pub const GLTF_LIMIT: u64 = 1 << 30;
/// Cap on an image read as an asset (the overlay font, golden images): 64 MiB.
pub const IMAGE_LIMIT: u64 = 64 << 20;
/// Cap on a sound file: 64 MiB.
pub const SOUND_LIMIT: u64 = 64 << 20;

/// The UTF-8 byte-order mark some editors write at the start of a text file.
pub const BOM: &[u8] = b"\xef\xbb\xbf";

/// Why a file could not be read. Displays without the path (the caller names the file).
#[derive(Debug)]
pub enum InputError {
    /// Opening or reading failed (including "not found": see [`InputError::is_not_found`]).
    Io(std::io::Error),
    /// The path exists but is not a regular file; the payload says what it is.
    NotRegular(&'static str),
    /// The file holds more than `limit` bytes.
    TooLarge {
        /// The cap, in bytes.
        limit: u64,
        /// What kind of file, e.g. `scene file`.
        what: String,
    },
    /// A text file is not valid UTF-8.
    NotUtf8 {
        /// 1-based line of the first invalid byte.
        line: usize,
        /// 1-based (byte) column of the first invalid byte.
        column: usize,
    },
}

impl InputError {
    /// Whether the file does not exist.
    pub fn is_not_found(&self) -> bool {
        matches!(self, Self::Io(e) if e.kind() == std::io::ErrorKind::NotFound)
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io(e) => write!(f, "{e}"),
            Self::NotRegular(kind) => write!(f, "not a regular file (it is {kind})"),
            Self::TooLarge { limit, what } => {
                write!(f, "larger than the {} limit for a {what}", human(*limit))
            }
            Self::NotUtf8 { line, column } => write!(
                f,
                "not UTF-8 text (invalid byte at line {line}, column {column})"
            ),
        }
    }
}

impl std::error::Error for InputError {}

/// `16 MiB`, `1 GiB`, `512 KiB` or `100 bytes`.
pub fn human(bytes: u64) -> String {
    for (unit, name) in [(1u64 << 30, "GiB"), (1 << 20, "MiB"), (1 << 10, "KiB")] {
        if bytes >= unit && bytes.is_multiple_of(unit) {
            return format!("{} {name}", bytes / unit);
        }
    }
    format!("{bytes} bytes")
}

/// What a non-regular file type is, in words (`a FIFO`, `a folder`, ...).
pub fn describe(file_type: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return "a FIFO";
        }
        if file_type.is_char_device() {
            return "a character device";
        }
        if file_type.is_block_device() {
            return "a block device";
        }
        if file_type.is_socket() {
            return "a socket";
        }
    }
    if file_type.is_dir() {
        "a folder"
    } else if file_type.is_symlink() {
        "a symbolic link"
    } else if file_type.is_file() {
        "a regular file"
    } else {
        "not a file"
    }
}

/// Reads the regular file at `path`, at most `limit` bytes; `what` names the kind of file
/// in the too-large error (`scene file`).
pub fn read_input(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>, InputError> {
    let meta = std::fs::metadata(path).map_err(InputError::Io)?;
    if !meta.is_file() {
        return Err(InputError::NotRegular(describe(meta.file_type())));
    }
    if meta.len() > limit {
        return Err(too_large(limit, what));
    }
    let file = std::fs::File::open(path).map_err(InputError::Io)?;
    let opened = file.metadata().map_err(InputError::Io)?;
    if !opened.is_file() {
        return Err(InputError::NotRegular(describe(opened.file_type())));
    }
    let capacity = usize::try_from(opened.len().min(limit)).unwrap_or(0);
    read_bounded(file, limit, what, capacity)
}

/// Reads at most `limit` bytes of `reader` (standard input, say); `what` as in
/// [`read_input`].
pub fn read_reader(reader: impl Read, limit: u64, what: &str) -> Result<Vec<u8>, InputError> {
    read_bounded(reader, limit, what, 0)
}

fn too_large(limit: u64, what: &str) -> InputError {
    InputError::TooLarge {
        limit,
        what: what.to_string(),
    }
}

/// Reads up to `limit + 1` bytes: one more than the cap is the too-large error.
fn read_bounded(
    reader: impl Read,
    limit: u64,
    what: &str,
    capacity: usize,
) -> Result<Vec<u8>, InputError> {
    let mut bytes = Vec::with_capacity(capacity);
    reader
        .take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(InputError::Io)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(limit, what));
    }
    Ok(bytes)
}

/// Text from bytes: UTF-8 (else a located error), a leading byte-order mark dropped.
pub fn text(mut bytes: Vec<u8>) -> Result<String, InputError> {
    if bytes.starts_with(BOM) {
        bytes.drain(..BOM.len());
    }
    String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = valid.iter().filter(|&&b| b == b'\n').count() + 1;
        let start = valid.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        InputError::NotUtf8 {
            line,
            column: valid.len() - start + 1,
        }
    })
}

/// [`read_input`] of a UTF-8 text file (a leading byte-order mark is dropped).
pub fn read_text(path: &Path, limit: u64, what: &str) -> Result<String, InputError> {
    text(read_input(path, limit, what)?)
}

/// A `.gltf` / `.glb` file or an external buffer it names, at most [`GLTF_LIMIT`].
pub fn read_gltf(path: impl AsRef<Path>) -> Result<Vec<u8>, InputError> {
    read_input(path.as_ref(), GLTF_LIMIT, "glTF file or buffer")
}

#[cfg(test)]
#[path = "file_input_tests.rs"]
mod tests;
