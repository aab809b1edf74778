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

/// RON's message for a parse error, in plain words where RON's own is parser jargon (it
/// suggests raw identifiers such as `r#cam-era`, or tuning its recursion limit); the other
/// messages are RON's, unchanged.
pub(super) fn plain_message(code: &ron::Error) -> String {
    match code {
        ron::Error::SuggestRawIdentifier(found) => format!(
            "`{found}` is not a valid name here: a field or variant name is expected, made \
             of letters, digits and `_` (no `-`, `+` or `.`); check the spelling, or for a \
             value, that it stands after a `name:`"
        ),
        ron::Error::ExceededRecursionLimit => {
            "the scene is nested too deeply (more than 128 levels of brackets)".into()
        }
        ron::Error::TrailingCharacters => {
            "unexpected text after the end of the scene (a scene file is one `( ... )`)".into()
        }
        other => other.to_string(),
    }
}
