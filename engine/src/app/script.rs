//! Scripted input for headless play and tests: one event per line,
//! `STEP ACTION [ARGS]`, where STEP is the fixed-step number the event applies before.
//!
//! ```text
//! # comments and blank lines are ignored
//! 10 key_down Space
//! 12 key_up Space
//! 20 mouse_move 320 180
//! 21 mouse_down left
//! 22 mouse_up left
//! 30 wheel -2
//! 300 key_down Escape
//! ```

use std::path::{Path, PathBuf};

use glam::Vec2;

use super::input::{InputEvent, Key, MouseButton};
use crate::file_input::{read_reader, read_text, text, SCRIPT_LIMIT};

/// A script (or one of its lines) could not be read. Displays as `file:line: message`, or
/// `file: message` for an error about the whole file.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {message}", .file.display(), line_suffix(.line))]
pub struct ScriptError {
    /// The script file.
    pub file: PathBuf,
    /// 1-based line (0: the file itself).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// `:LINE`, or nothing for line 0 (the whole file).
fn line_suffix(line: &usize) -> String {
    if *line > 0 {
        format!(":{line}")
    } else {
        String::new()
    }
}

/// Input events by fixed step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Script {
    /// (step, event), sorted by step (stable: same-step events keep their file order).
    pub events: Vec<(u64, InputEvent)>,
}

impl Script {
    /// Reads a script file, or standard input for the path `-` (both capped at
    /// [`SCRIPT_LIMIT`]; only a regular file is read, so a FIFO or device is an error).
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ScriptError> {
        let path = path.as_ref();
        let stdin = path == Path::new("-");
        let name = if stdin { Path::new("<stdin>") } else { path };
        let read = if stdin {
            read_reader(std::io::stdin().lock(), SCRIPT_LIMIT, "script").and_then(text)
        } else {
            read_text(path, SCRIPT_LIMIT, "script")
        };
        let source = read.map_err(|e| ScriptError {
            file: name.to_path_buf(),
            line: 0,
            message: format!("cannot read: {e}"),
        })?;
        Self::parse(&source, name)
    }

    /// Parses script text; `file` names it in errors. A leading byte-order mark is ignored.
    pub fn parse(text: &str, file: &Path) -> Result<Self, ScriptError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut events = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let words: Vec<&str> = line.split_whitespace().collect();
            let event = parse_line(&words).map_err(|message| ScriptError {
                file: file.to_path_buf(),
                line: i + 1,
                message,
            })?;
            events.push(event);
        }
        events.sort_by_key(|(s, _)| *s);
        Ok(Self { events })
    }

    /// The events of `step`.
    pub fn at(&self, step: u64) -> impl Iterator<Item = InputEvent> + '_ {
        let start = self.events.partition_point(|(s, _)| *s < step);
        self.events[start..]
            .iter()
            .take_while(move |(s, _)| *s == step)
            .map(|(_, e)| *e)
    }
}

/// One script line's words: `STEP ACTION [ARGS]`, nothing after the arguments.
fn parse_line(words: &[&str]) -> Result<(u64, InputEvent), String> {
    let step: u64 = words[0]
        .parse()
        .map_err(|_| format!("`{}` is not a step number", words[0]))?;
    let action = words.get(1).copied().unwrap_or("");
    let arg = |k: usize| {
        words
            .get(k)
            .copied()
            .ok_or_else(|| format!("`{action}` needs more arguments"))
    };
    let key = |k: usize| -> Result<Key, String> {
        let name = arg(k)?;
        Key::parse(name).ok_or_else(|| format!("unknown key `{name}`"))
    };
    let button = |k: usize| -> Result<MouseButton, String> {
        match arg(k)? {
            "left" => Ok(MouseButton::Left),
            "right" => Ok(MouseButton::Right),
            "middle" => Ok(MouseButton::Middle),
            other => Err(format!(
                "unknown mouse button `{other}` (left, right, middle)"
            )),
        }
    };
    let number = |k: usize| -> Result<f32, String> {
        let s = arg(k)?;
        s.parse::<f32>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{s}` is not a finite number"))
    };
    let (event, used) = match arg(1)? {
        "key_down" => (InputEvent::KeyDown(key(2)?), 3),
        "key_up" => (InputEvent::KeyUp(key(2)?), 3),
        "mouse_down" => (InputEvent::MouseDown(button(2)?), 3),
        "mouse_up" => (InputEvent::MouseUp(button(2)?), 3),
        "mouse_move" => (InputEvent::MouseMove(Vec2::new(number(2)?, number(3)?)), 4),
        "focus_lost" => (InputEvent::FocusLost, 2),
        "wheel" => (InputEvent::Wheel(number(2)?), 3),
        other => {
            return Err(format!(
                "unknown action `{other}` (key_down, key_up, mouse_down, mouse_up, mouse_move, focus_lost)"
            ))
        }
    };
    if words.len() > used {
        return Err(format!(
            "unexpected `{}` after `{}` (comments start with `#`)",
            words[used..].join(" "),
            words[1..used].join(" ")
        ));
    }
    Ok((step, event))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_reports_line_numbers() {
        let s = Script::parse(
            "# hi\n5 key_down Space\n\n3 mouse_move 10 20 # move\n5 key_up q\n",
            Path::new("s.txt"),
        )
        .unwrap();
        assert_eq!(s.events.len(), 3);
        assert_eq!(
            s.events[0],
            (3, InputEvent::MouseMove(Vec2::new(10.0, 20.0)))
        );
        assert_eq!(s.at(5).count(), 2);
        let e = Script::parse("1 key_down Space\n2 jump\n", Path::new("s.txt")).unwrap_err();
        assert_eq!(e.line, 2);
        assert!(e.to_string().starts_with("s.txt:2:"), "{e}");
        let e = Script::parse("x key_down A", Path::new("s.txt")).unwrap_err();
        assert!(e.message.contains("step"), "{e}");
        let e = Script::parse("1 mouse_move 1 nan", Path::new("s.txt")).unwrap_err();
        assert!(e.message.contains("finite"), "{e}");
        let e = Script::parse("1 key_down Banana", Path::new("s.txt")).unwrap_err();
        assert!(e.message.contains("Banana"), "{e}");
    }

    #[test]
    fn trailing_words_are_errors_naming_the_line() {
        for (src, junk) in [
            ("1 key_down Space Space", "Space"),
            ("1 mouse_move 1 2 3", "3"),
            ("1 focus_lost now", "now"),
            ("1 mouse_down left right extra", "right extra"),
        ] {
            let text = format!("0 key_down Up\n{src}\n");
            let e = Script::parse(&text, Path::new("s.txt")).unwrap_err();
            assert_eq!(e.line, 2, "{e}");
            assert!(e.to_string().starts_with("s.txt:2: unexpected"), "{e}");
            assert!(e.message.contains(&format!("`{junk}`")), "{e}");
        }
        // A comment after the arguments is fine.
        assert!(Script::parse("1 key_up Space # done", Path::new("s.txt")).is_ok());
    }

    #[test]
    fn a_byte_order_mark_is_ignored_and_files_are_read_bounded() {
        let s = Script::parse("\u{feff}5 key_down Space\n", Path::new("s.txt")).unwrap();
        assert_eq!(s.events, vec![(5, InputEvent::KeyDown(Key::Space))]);
        let dir = std::env::temp_dir().join(format!("engine-script-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("bom.txt");
        std::fs::write(&file, b"\xef\xbb\xbf1 key_up Space\n").unwrap();
        assert_eq!(Script::load(&file).unwrap().events.len(), 1);
        let e = Script::load(&dir).unwrap_err().to_string();
        assert!(e.contains("not a regular file"), "{e}");
        let e = Script::load("/dev/zero").unwrap_err().to_string();
        assert!(
            e.starts_with("/dev/zero: cannot read: not a regular file"),
            "{e}"
        );
    }
}
