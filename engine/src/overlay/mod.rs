//! On-screen text: a bitmap font loaded from a PNG (through the `image` crate) and lines of
//! text the renderer draws over the frame (score, frame-time readout, messages).

use std::path::{Path, PathBuf};

mod pass;

use crate::file_input::{read_input, IMAGE_LIMIT};

pub use pass::{OverlayPass, PreparedOverlay};

/// A font or other asset could not be loaded.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct AssetError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong.
    pub message: String,
}

/// A fixed-cell bitmap font: ASCII 32..=95 in a 16-column grid of `cell` pixels; lower case
/// is drawn as upper case, anything else as `?`.
#[derive(Clone, Debug)]
pub struct Font {
    /// Cell size in font pixels (width, height), glyph in its top-left part.
    pub cell: (u32, u32),
    /// Per glyph (64), per row, the lit pixels as bits (bit `cell.0 - 1 - x` is column x).
    glyphs: Vec<Vec<u32>>,
}

impl Font {
    /// Loads a font atlas: 16 x 4 cells, alpha > 127 is lit. Errors name the file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, AssetError> {
        let path = path.as_ref();
        let err = |message: String| AssetError {
            path: path.to_path_buf(),
            message,
        };
        let bytes = read_input(path, IMAGE_LIMIT, "font image")
            .map_err(|e| err(format!("cannot load font image: {e}")))?;
        let img = image::load_from_memory(&bytes)
            .map_err(|e| err(format!("cannot load font image: {e}")))?
            .to_rgba8();
        if img.width() % 16 != 0 || img.height() % 4 != 0 || img.width() == 0 || img.height() == 0 {
            return Err(err(format!(
                "font atlas must be 16 x 4 equal cells, got {}x{} pixels",
                img.width(),
                img.height()
            )));
        }
        let cell = (img.width() / 16, img.height() / 4);
        if cell.0 > 32 {
            return Err(err(format!("cells wider than 32 pixels ({})", cell.0)));
        }
        let glyphs = (0..64)
            .map(|g| {
                let (cx, cy) = ((g % 16) * cell.0, (g / 16) * cell.1);
                (0..cell.1)
                    .map(|y| {
                        (0..cell.0).fold(0u32, |bits, x| {
                            let lit = img.get_pixel(cx + x, cy + y).0[3] > 127;
                            bits | ((lit as u32) << (cell.0 - 1 - x))
                        })
                    })
                    .collect()
            })
            .collect();
        Ok(Self { cell, glyphs })
    }

    fn glyph(&self, c: char) -> &[u32] {
        let c = c.to_ascii_uppercase();
        let code = if (' '..='_').contains(&c) {
            c as u32
        } else {
            '?' as u32
        };
        &self.glyphs[(code - 32) as usize]
    }
}

/// One line of overlay text.
#[derive(Clone, Debug, PartialEq)]
pub struct TextLine {
    /// The text (ASCII).
    pub text: String,
    /// Top-left corner in target pixels.
    pub position: (f32, f32),
    /// Font pixel size in target pixels (>= 1).
    pub scale: f32,
    /// Colour (rgba, 0..1).
    pub colour: [f32; 4],
}

/// Text drawn over a frame, with a translucent backing box per line.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OverlayText {
    /// The lines.
    pub lines: Vec<TextLine>,
}

impl OverlayText {
    /// Adds a line.
    pub fn line(
        &mut self,
        text: impl Into<String>,
        position: (f32, f32),
        scale: f32,
        colour: [f32; 4],
    ) {
        self.lines.push(TextLine {
            text: text.into(),
            position,
            scale: scale.max(1.0),
            colour,
        });
    }
}

/// Coloured triangles in target pixels (x right, y down): what the overlay pass draws.
pub fn layout(font: &Font, text: &OverlayText) -> Vec<([f32; 2], [f32; 4])> {
    let mut out = Vec::new();
    let mut quad = |x0: f32, y0: f32, x1: f32, y1: f32, c: [f32; 4]| {
        for (x, y) in [(x0, y0), (x1, y0), (x1, y1), (x0, y0), (x1, y1), (x0, y1)] {
            out.push(([x, y], c));
        }
    };
    let (cw, ch) = (font.cell.0 as f32, font.cell.1 as f32);
    for line in &text.lines {
        let s = line.scale;
        let (x, y) = line.position;
        let width = line.text.chars().count() as f32 * cw * s;
        quad(
            x - 2.0 * s,
            y - 2.0 * s,
            x + width + s,
            y + ch * s + s,
            [0.0, 0.0, 0.0, 0.55],
        );
        for (i, c) in line.text.chars().enumerate() {
            let gx = x + i as f32 * cw * s;
            for (row, bits) in font.glyph(c).iter().enumerate() {
                for col in 0..font.cell.0 {
                    if bits >> (font.cell.0 - 1 - col) & 1 == 1 {
                        let px = gx + col as f32 * s;
                        let py = y + row as f32 * s;
                        quad(px, py, px + s, py + s, line.colour);
                    }
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn font() -> Font {
        Font::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../assets/fonts/font5x7.png"
        ))
        .unwrap()
    }

    #[test]
    fn font_loads_and_lays_out() {
        let f = font();
        assert_eq!(f.cell, (6, 8));
        // '1' = rows 4, 12, 4, 4, 4, 4, 14 in 5-bit columns, one column of padding
        assert_eq!(&f.glyph('1')[..7], &[8, 24, 8, 8, 8, 8, 28]);
        assert_eq!(f.glyph('a'), f.glyph('A'));
        let mut t = OverlayText::default();
        t.line("I", (10.0, 10.0), 2.0, [1.0; 4]);
        let tris = layout(&f, &t);
        // backing box + 'I' (3 + 1 + 1 + 1 + 1 + 1 + 3 = 11 lit pixels), 6 vertices each
        assert_eq!(tris.len(), 6 * (1 + 11));
    }

    #[test]
    fn missing_or_malformed_fonts_are_clear_errors() {
        let e = Font::load("no/such/font.png").unwrap_err().to_string();
        assert!(
            e.contains("no/such/font.png") && e.contains("cannot load"),
            "{e}"
        );
        let dir = std::env::temp_dir().join(format!("engine-font-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("bad.png");
        image::RgbaImage::new(17, 9).save(&bad).unwrap();
        let e = Font::load(&bad).unwrap_err().to_string();
        assert!(e.contains("16 x 4"), "{e}");
        let garbage = dir.join("garbage.png");
        std::fs::write(&garbage, b"not a png").unwrap();
        assert!(Font::load(&garbage).is_err());
        let e = Font::load(&dir).unwrap_err().to_string();
        assert!(e.contains("not a regular file"), "{e}");
        let e = Font::load("/dev/zero").unwrap_err().to_string();
        assert!(
            e.starts_with("/dev/zero: ") && e.contains("not a regular file"),
            "{e}"
        );
    }
}
