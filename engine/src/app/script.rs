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
//! 300 key_down Escape
//! ```

use std::path::{Path, PathBuf};

use glam::Vec2;

use super::input::{InputEvent, Key, MouseButton};

/// A script line could not be read.
#[derive(Debug, thiserror::Error)]
#[error("{file}:{line}: {message}")]
pub struct ScriptError {
    /// The script file.
    pub file: PathBuf,
    /// 1-based line (0: the file itself).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// Input events by fixed step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Script {
    /// (step, event), sorted by step (stable: same-step events keep their file order).
    pub events: Vec<(u64, InputEvent)>,
}

impl Script {
    /// Reads a script file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ScriptError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ScriptError {
            file: path.to_path_buf(),
            line: 0,
            message: format!("cannot read: {e}"),
        })?;
        Self::parse(&text, path)
    }

    /// Parses script text; `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<Self, ScriptError> {
        let mut events = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let err = |message: String| ScriptError {
                file: file.to_path_buf(),
                line: i + 1,
                message,
            };
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let words: Vec<&str> = line.split_whitespace().collect();
            let step: u64 = words[0]
                .parse()
                .map_err(|_| err(format!("`{}` is not a step number", words[0])))?;
            let arg = |k: usize| {
                words.get(k).copied().ok_or_else(|| {
                    err(format!(
                        "`{}` needs more arguments",
                        words.get(1).unwrap_or(&"")
                    ))
                })
            };
            let key = |k: usize| -> Result<Key, ScriptError> {
                let name = arg(k)?;
                Key::parse(name).ok_or_else(|| err(format!("unknown key `{name}`")))
            };
            let button = |k: usize| -> Result<MouseButton, ScriptError> {
                match arg(k)? {
                    "left" => Ok(MouseButton::Left),
                    "right" => Ok(MouseButton::Right),
                    "middle" => Ok(MouseButton::Middle),
                    other => Err(err(format!(
                        "unknown mouse button `{other}` (left, right, middle)"
                    ))),
                }
            };
            let number = |k: usize| -> Result<f32, ScriptError> {
                let s = arg(k)?;
                s.parse::<f32>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| err(format!("`{s}` is not a finite number")))
            };
            let event = match arg(1)? {
                "key_down" => InputEvent::KeyDown(key(2)?),
                "key_up" => InputEvent::KeyUp(key(2)?),
                "mouse_down" => InputEvent::MouseDown(button(2)?),
                "mouse_up" => InputEvent::MouseUp(button(2)?),
                "mouse_move" => InputEvent::MouseMove(Vec2::new(number(2)?, number(3)?)),
                "focus_lost" => InputEvent::FocusLost,
                other => {
                    return Err(err(format!(
                        "unknown action `{other}` (key_down, key_up, mouse_down, mouse_up, mouse_move, focus_lost)"
                    )))
                }
            };
            events.push((step, event));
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
}
