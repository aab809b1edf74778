//! The viewer's overlay: what is shown (file, clock, camera, view, lighting, reloads), the
//! debug views with their keys, the frame's passes with GPU times, the last error (red,
//! wrapped to the window) and the warnings, and a key line (`F1`: all keys).

use engine::overlay::OverlayText;
use engine::{DebugView, LightingMode};

use super::orbit::CameraMode;
use super::Viewer;

/// Font cell width in font pixels (the engine's 5x7 font sits in 6 x 8 cells).
const CELL: (f32, f32) = (6.0, 8.0);
const WHITE: [f32; 4] = [1.0, 1.0, 1.0, 1.0];
const DIM: [f32; 4] = [0.75, 0.78, 0.85, 1.0];
const RED: [f32; 4] = [1.0, 0.35, 0.3, 1.0];
const YELLOW: [f32; 4] = [1.0, 0.85, 0.4, 1.0];

/// The keys, one line each (`F1` shows them).
const HELP: [&str; 9] = [
    "DRAG TURN   WHEEL ZOOM (FLY: SPEED)   WASD MOVE   Q/E DOWN/UP",
    "C ORBIT/FLY CAMERA   HOME SCENE CAMERA",
    "SPACE PAUSE   LEFT/RIGHT SCRUB TIME",
    "0-5 DEBUG VIEW   V NEXT VIEW",
    "T PASSES AND GPU TIMES",
    "L PER-VERTEX / PER-PIXEL LIGHTING",
    "F3 FRAME TIME   F12 SCREENSHOT",
    "F1 THIS HELP   ESC QUIT",
    "SAVING THE SCENE OR A FILE IT USES RELOADS IT",
];

/// `text` as the overlay font can draw it: it has ASCII 32..=95 (lower case drawn as upper
/// case), so the backquotes that messages put around names become apostrophes.
fn drawable(text: &str) -> String {
    text.replace('`', "'")
}

/// `text` cut into lines of at most `width` characters (at spaces where it can).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(8);
    let mut lines = Vec::new();
    for paragraph in text.lines() {
        let mut line = String::new();
        for word in paragraph.split(' ') {
            let mut word = word;
            while word.len() > width {
                if !line.is_empty() {
                    lines.push(std::mem::take(&mut line));
                }
                let cut = word
                    .char_indices()
                    .nth(width)
                    .map_or(word.len(), |(i, _)| i);
                lines.push(word[..cut].to_string());
                word = &word[cut..];
            }
            if !line.is_empty() && line.len() + 1 + word.len() > width {
                lines.push(std::mem::take(&mut line));
            }
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
        lines.push(line);
    }
    lines
}

/// The status line: file, clock, camera, view, lighting, reloads.
fn status(v: &Viewer) -> String {
    let name = v.path.file_name().map_or_else(
        || v.path.display().to_string(),
        |n| n.to_string_lossy().into(),
    );
    format!(
        "{name}   T {:.2} S{}   CAMERA {}   VIEW {}   {}   RELOADS {}",
        v.time,
        if v.paused { " (PAUSED)" } else { "" },
        match v.camera.mode {
            CameraMode::Orbit => "ORBIT",
            CameraMode::Fly => "FLY",
        },
        v.view,
        match v.shown.scene.states.lighting_mode {
            LightingMode::PerVertex => "PER VERTEX",
            LightingMode::PerPixel => "PER PIXEL",
        },
        v.reloads
    )
}

/// The debug views with their keys, the current one in brackets.
fn views(v: &Viewer) -> String {
    DebugView::TABLE
        .iter()
        .map(|i| match i.view == v.view {
            true => format!("[{} {}]", i.key, i.name),
            false => format!(" {} {} ", i.key, i.name),
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The pass list: one line per pass, with its GPU time when the frame was timed.
fn passes(v: &Viewer) -> Vec<String> {
    let p = &v.passes;
    let mut lines: Vec<String> = p
        .names
        .iter()
        .enumerate()
        .map(|(i, name)| match p.gpu_ms.get(i) {
            Some(ms) => format!("{name:<24} {ms:8.3} MS"),
            None => name.to_string(),
        })
        .collect();
    if !p.timed {
        lines.push("GPU TIMES FROM THE NEXT FRAME".into());
    } else if p.gpu_ms.is_empty() && !p.names.is_empty() {
        lines.push("GPU TIMES UNAVAILABLE: THIS DEVICE HAS NO TIMESTAMP QUERIES".into());
    } else if !p.gpu_ms.is_empty() {
        let total: f64 = p.gpu_ms.iter().sum();
        lines.push(format!("{:<24} {total:8.3} MS", "TOTAL"));
    }
    lines
}

/// Draws the viewer's overlay into `text` for a target of `size` pixels.
pub fn draw(v: &Viewer, text: &mut OverlayText, size: (u32, u32)) {
    let s = (size.1 as f32 / 360.0).floor().max(1.0);
    let row = (CELL.1 + 3.0) * s;
    let columns = ((size.0 as f32 - 16.0 * s) / (CELL.0 * s)).max(8.0) as usize;
    let mut y = 8.0 * s;
    let mut put = |text: &mut OverlayText, line: String, colour: [f32; 4]| {
        text.line(line, (8.0 * s, y), s, colour);
        y += row;
    };
    put(text, status(v), WHITE);
    put(text, views(v), DIM);
    if let Some(error) = &v.error {
        for line in wrap(
            &drawable(&format!("ERROR (LAST GOOD SCENE SHOWN): {error}")),
            columns,
        ) {
            put(text, line, RED);
        }
    }
    for w in v.notes.iter().chain(&v.shown.warnings).take(4) {
        for line in wrap(&drawable(&format!("WARNING: {w}")), columns) {
            put(text, line, YELLOW);
        }
    }
    if v.show_passes {
        for line in passes(v) {
            put(text, line, DIM);
        }
    }
    if v.show_help {
        for line in HELP {
            put(text, line.to_string(), DIM);
        }
    } else {
        text.line(
            "F1 KEYS   C CAMERA   HOME RESET   SPACE PAUSE   0-5/V VIEW   T PASSES   ESC QUIT",
            (8.0 * s, size.1 as f32 - 14.0 * s),
            s,
            DIM,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::wrap;

    #[test]
    fn wrapping_breaks_at_spaces_and_cuts_long_words() {
        assert_eq!(wrap("aaa bbb ccc", 8), vec!["aaa bbb", "ccc"]);
        assert_eq!(
            wrap("/a/very/long/path/name.ron:3:4", 10),
            vec!["/a/very/lo", "ng/path/na", "me.ron:3:4"]
        );
        assert_eq!(wrap("one\ntwo", 80), vec!["one", "two"]);
        for line in wrap(&"word ".repeat(100), 30) {
            assert!(line.len() <= 30, "{line}");
        }
    }
}
