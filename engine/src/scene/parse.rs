//! Parsing a scene file's RON text into its serde form, with the line, column and field
//! path of the first error.

use std::path::Path;

use super::error::{plain_message, SceneError};
use super::file::SceneFile;

/// Parses `src` (the text of `file`) into a [`SceneFile`]; errors name the file, line,
/// column and field.
pub(super) fn parse(src: &str, file: &Path) -> Result<SceneFile, SceneError> {
    let spanned = |e: ron::error::SpannedError, field: String| SceneError {
        file: file.to_path_buf(),
        line: e.position.line,
        column: e.position.col,
        field,
        message: plain_message(&e.code),
    };
    // `Some(..)` may be omitted around optional values (RON's implicit_some extension).
    let options =
        ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    let mut de = ron::Deserializer::from_str_with_options(src, &options)
        .map_err(|e| spanned(e, String::new()))?;
    let value: SceneFile = match serde_path_to_error::deserialize(&mut de) {
        Ok(v) => v,
        Err(e) => {
            let field = e.path().to_string();
            let field = if matches!(field.as_str(), "." | "?") {
                String::new()
            } else {
                field
            };
            let inner = e.into_inner();
            return Err(spanned(de.span_error(inner), field));
        }
    };
    de.end()
        .map_err(|e| spanned(de.span_error(e), String::new()))?;
    Ok(value)
}
