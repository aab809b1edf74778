//! `SceneError`: what went wrong loading a scene file, and where.

use std::fmt;
use std::path::PathBuf;

/// A scene file could not be loaded. Displays as `file:line:column: field: message`.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The file (or `<string>` for in-memory sources).
    pub file: PathBuf,
    /// 1-based line (0 when the error is not tied to a position, e.g. file not found).
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// Field path, e.g. `lights[1].range` (empty when not known).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if self.line > 0 {
            write!(f, ":{}:{}", self.line, self.column)?;
        }
        if !self.field.is_empty() {
            write!(f, ": field `{}`", self.field)?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for SceneError {}

/// A scene that loaded but will probably not look as intended (e.g. a light with range 0).
#[derive(Debug, Clone, PartialEq)]
pub struct SceneWarning {
    /// Field path.
    pub field: String,
    /// Explanation.
    pub message: String,
}

impl fmt::Display for SceneWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "warning: field `{}`: {}", self.field, self.message)
    }
}
