//! Where a value is written in a scene file's RON text, for the errors of checks that run
//! after parsing (those that involve several fields, e.g. `theta > phi`, or a whole mesh).
//!
//! The text is split into RON tokens (comments, strings and raw strings are skipped as
//! wholes) and walked by structure: `lights[1].theta` is the `theta:` key inside the second
//! element of the top-level `lights` list, never a `theta` in a comment, in a string or in
//! another light, and wherever it stands among its struct's fields and lines.

use std::path::PathBuf;

use super::error::SceneError;

/// One step of a path into the RON text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Step<'p> {
    /// The field `name` of the struct (or struct-like enum variant) at the current value.
    Field(&'p str),
    /// Element `index` of the list (or tuple) at the current value.
    Index(usize),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind<'s> {
    /// `(`, `[` or `{`.
    Open,
    /// `)`, `]` or `}`.
    Close,
    Comma,
    Colon,
    /// An identifier, keyword or number (raw identifiers without their `r#`).
    Word(&'s str),
    /// A string, char or any other punctuation.
    Other,
}

#[derive(Clone, Copy, Debug)]
struct Token<'s> {
    kind: Kind<'s>,
    /// Byte offset of the token's start.
    at: usize,
}

fn is_word(b: u8) -> bool {
    b.is_ascii_alphanumeric() || matches!(b, b'_' | b'.' | b'+' | b'-')
}

/// The end of the `//` comment at `i` (its newline, or the end).
fn line_comment_end(b: &[u8], i: usize) -> usize {
    b[i..]
        .iter()
        .position(|&c| c == b'\n')
        .map_or(b.len(), |n| i + n)
}

/// The end of the (nestable) `/* */` comment at `i`.
fn block_comment_end(b: &[u8], mut i: usize) -> usize {
    let mut depth = 0usize;
    while i < b.len() {
        if b[i..].starts_with(b"/*") {
            depth += 1;
            i += 2;
        } else if b[i..].starts_with(b"*/") {
            depth -= 1;
            i += 2;
            if depth == 0 {
                return i;
            }
        } else {
            i += 1;
        }
    }
    b.len()
}

/// The end of the string or char literal opened by the quote `b[i]` (escapes honoured).
fn quoted_end(b: &[u8], i: usize) -> usize {
    let quote = b[i];
    let mut j = i + 1;
    while j < b.len() {
        match b[j] {
            b'\\' => j += 2,
            c if c == quote => return j + 1,
            _ => j += 1,
        }
    }
    b.len()
}

/// The end of a raw string (`r"..."`, `r#"..."#`, `br#"..."#`) starting at `i`, if one does.
fn raw_string_end(b: &[u8], i: usize) -> Option<usize> {
    let mut j = i + usize::from(b[i] == b'b');
    if b.get(j) != Some(&b'r') {
        return None;
    }
    j += 1;
    let hashes = b[j..].iter().take_while(|&&c| c == b'#').count();
    j += hashes;
    if b.get(j) != Some(&b'"') {
        return None;
    }
    let close = format!("\"{}", "#".repeat(hashes)).into_bytes();
    let body = j + 1;
    Some(
        b[body..]
            .windows(close.len())
            .position(|w| w == close.as_slice())
            .map_or(b.len(), |n| body + n + close.len()),
    )
}

fn tokenize(src: &str) -> Vec<Token<'_>> {
    let b = src.as_bytes();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let at = i;
        let kind = match b[i] {
            c if c.is_ascii_whitespace() => {
                i += 1;
                continue;
            }
            b'/' if b.get(i + 1) == Some(&b'/') => {
                i = line_comment_end(b, i);
                continue;
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                i = block_comment_end(b, i);
                continue;
            }
            b'"' | b'\'' => {
                i = quoted_end(b, i);
                Kind::Other
            }
            b'(' | b'[' | b'{' => {
                i += 1;
                Kind::Open
            }
            b')' | b']' | b'}' => {
                i += 1;
                Kind::Close
            }
            b',' => {
                i += 1;
                Kind::Comma
            }
            b':' => {
                i += 1;
                Kind::Colon
            }
            c if is_word(c) => {
                if let Some(end) = raw_string_end(b, i) {
                    i = end;
                    Kind::Other
                } else {
                    let raw_ident =
                        b[i..].starts_with(b"r#") && b.get(i + 2).is_some_and(|&c| is_word(c));
                    let start = if raw_ident { i + 2 } else { i };
                    i = start + b[start..].iter().take_while(|&&c| is_word(c)).count();
                    Kind::Word(&src[start..i])
                }
            }
            _ => {
                i += src[i..].chars().next().map_or(1, char::len_utf8);
                Kind::Other
            }
        };
        tokens.push(Token { kind, at });
    }
    tokens
}

/// A scene file's tokens, with each opening bracket's matching close.
pub(super) struct Locator<'s> {
    src: &'s str,
    tokens: Vec<Token<'s>>,
    /// For an `Open` token, the index of its `Close` (or `tokens.len()` if unclosed).
    close: Vec<usize>,
}

impl<'s> Locator<'s> {
    /// Tokenizes `src`.
    pub(super) fn new(src: &'s str) -> Self {
        let tokens = tokenize(src);
        let mut close = vec![tokens.len(); tokens.len()];
        let mut open = Vec::new();
        for (i, t) in tokens.iter().enumerate() {
            match t.kind {
                Kind::Open => open.push(i),
                Kind::Close => {
                    if let Some(o) = open.pop() {
                        close[o] = i;
                    }
                }
                _ => {}
            }
        }
        Self { src, tokens, close }
    }

    fn kind(&self, i: usize) -> Option<Kind<'s>> {
        self.tokens.get(i).map(|t| t.kind)
    }

    fn is_char(&self, i: usize, c: u8) -> bool {
        self.tokens
            .get(i)
            .is_some_and(|t| self.src.as_bytes()[t.at] == c)
    }

    /// Token range of the top-level value, after any `#![enable(..)]` attributes.
    fn document(&self) -> (usize, usize) {
        let mut i = 0;
        while self.is_char(i, b'#') && self.is_char(i + 1, b'!') && self.is_char(i + 2, b'[') {
            i = self.close[i + 2] + 1;
        }
        (i, self.tokens.len())
    }

    /// The group a value in `start..end` opens: `(..)`, `[..]`, or that of `Name(..)`.
    fn group(&self, start: usize, end: usize) -> Option<usize> {
        (start..end)
            .take_while(|&i| matches!(self.kind(i), Some(Kind::Open | Kind::Word(_))))
            .find(|&i| self.kind(i) == Some(Kind::Open))
    }

    /// Token ranges of the comma-separated items of the group opened at `open`.
    fn items(&self, open: usize) -> Vec<(usize, usize)> {
        let end = self.close[open].min(self.tokens.len());
        let mut items = Vec::new();
        let mut start = open + 1;
        let mut i = start;
        while i < end {
            match self.kind(i) {
                Some(Kind::Open) => i = self.close[i] + 1,
                Some(Kind::Comma) => {
                    items.push((start, i));
                    i += 1;
                    start = i;
                }
                _ => i += 1,
            }
        }
        items.push((start, end));
        items.retain(|(s, e)| s < e);
        items
    }

    /// The key token and value range of field `name` in the group opened at `open`.
    fn field(&self, open: usize, name: &str) -> Option<(usize, usize, usize)> {
        self.items(open).into_iter().find_map(|(s, e)| {
            (self.kind(s) == Some(Kind::Word(name)) && self.kind(s + 1) == Some(Kind::Colon))
                .then_some((s, s + 2, e))
        })
    }

    /// Byte offset of `path`'s last step: a field's key or an element's start. Where a
    /// step is not written (a defaulted field), the offset of the deepest step that is.
    pub(super) fn locate(&self, path: &[Step]) -> usize {
        let (mut start, mut end) = self.document();
        let mut at = self.tokens.get(start).map_or(0, |t| t.at);
        for step in path {
            let Some(open) = self.group(start, end) else {
                break;
            };
            let found = match *step {
                Step::Field(name) => self.field(open, name),
                Step::Index(n) => self.items(open).get(n).map(|&(s, e)| (s, s, e)),
            };
            let Some((token, s, e)) = found else {
                break;
            };
            at = self.tokens[token].at;
            (start, end) = (s, e);
        }
        at
    }
}

/// 1-based line and (byte) column of byte `offset` in `src`.
pub(super) fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let before = &src[..offset.min(src.len())];
    let line = before.matches('\n').count() + 1;
    let column = before
        .rfind('\n')
        .map_or(before.len(), |nl| before.len() - nl - 1)
        + 1;
    (line, column)
}

/// The scene file being loaded, for errors found after parsing.
pub(super) struct Ctx<'a> {
    /// Its text.
    pub(super) src: &'a str,
    /// Its path (names it in errors, resolves relative paths).
    pub(super) file: PathBuf,
    /// Every file the scene refers to, as resolved (what a viewer watches).
    pub(super) files: std::cell::RefCell<Vec<PathBuf>>,
}

impl Ctx<'_> {
    /// The path of `rel`, a file the scene refers to, relative to the scene file's folder;
    /// remembered for [`super::LoadedScene::files`].
    pub(super) fn path(&self, rel: impl AsRef<std::path::Path>) -> PathBuf {
        let base = self.file.parent().unwrap_or(std::path::Path::new(""));
        let path = base.join(rel);
        self.record(&path);
        path
    }

    /// Remembers `path`, already resolved, as a file the scene depends on (a glTF's
    /// external buffers).
    pub(super) fn record(&self, path: &std::path::Path) {
        let mut files = self.files.borrow_mut();
        if !files.iter().any(|f| f == path) {
            files.push(path.to_path_buf());
        }
    }

    /// An error at field `field` of object `i` (`objects[i].field`).
    pub(super) fn object_error(
        &self,
        i: usize,
        field: &'static str,
        message: String,
    ) -> SceneError {
        let path = [Step::Field("objects"), Step::Index(i), Step::Field(field)];
        self.error_at(&path, format!("objects[{i}].{field}"), message)
    }

    /// An error at `path` in the text (see [`Locator::locate`]), reported as `field`.
    pub(super) fn error_at(&self, path: &[Step], field: String, message: String) -> SceneError {
        let (line, column) = line_col(self.src, Locator::new(self.src).locate(path));
        SceneError {
            file: self.file.clone(),
            line,
            column,
            field,
            message,
        }
    }
}
