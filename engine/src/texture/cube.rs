//! Cube textures (D3D9's `IDirect3DCubeTexture9`): six square faces per level in D3D9's
//! order and orientation, built from six 2D textures or images ([`TextureData::cube`],
//! [`load_cube_faces`]) or from a cube DDS (`dds.rs`), and taken apart again for the f64
//! reference ([`TextureData::face`]).
//!
//! # Orientation
//!
//! D3D9's cube is left-handed and its faces are images as locked: row 0 at the top. For a
//! direction `(x, y, z)` the face is the axis of the largest magnitude (on a tie the GPU
//! picks; the f64 reference takes z, then y, then x), and the face coordinates `(s, t)` in [0, 1], with
//! `ma` that magnitude:
//!
//! | face | s | t |
//! |---|---|---|
//! | +x | (-z / ma + 1) / 2 | (-y / ma + 1) / 2 |
//! | -x | ( z / ma + 1) / 2 | (-y / ma + 1) / 2 |
//! | +y | ( x / ma + 1) / 2 | ( z / ma + 1) / 2 |
//! | -y | ( x / ma + 1) / 2 | (-z / ma + 1) / 2 |
//! | +z | ( x / ma + 1) / 2 | (-y / ma + 1) / 2 |
//! | -z | (-x / ma + 1) / 2 | (-y / ma + 1) / 2 |
//!
//! This is the table Vulkan, GL and D3D share (so a D3D9 cube uploads unchanged: face `i`
//! of the file is array layer `i`). Standing inside the cube looking along +z with y up,
//! the +z face is seen upright with +x on the right.

use std::path::Path;

use super::data::{MipLevel, TextureData, TextureError, TextureShape};
use super::file::{load_texture, TextureLoadOptions};

/// A cube face, in D3D9's order (`D3DCUBEMAP_FACES`, the array layer on the GPU).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CubeFace {
    /// `D3DCUBEMAP_FACE_POSITIVE_X` (0).
    PositiveX,
    /// `D3DCUBEMAP_FACE_NEGATIVE_X` (1).
    NegativeX,
    /// `D3DCUBEMAP_FACE_POSITIVE_Y` (2).
    PositiveY,
    /// `D3DCUBEMAP_FACE_NEGATIVE_Y` (3).
    NegativeY,
    /// `D3DCUBEMAP_FACE_POSITIVE_Z` (4).
    PositiveZ,
    /// `D3DCUBEMAP_FACE_NEGATIVE_Z` (5).
    NegativeZ,
}

impl CubeFace {
    /// The six faces in D3D9's order.
    pub const ALL: [CubeFace; 6] = [
        CubeFace::PositiveX,
        CubeFace::NegativeX,
        CubeFace::PositiveY,
        CubeFace::NegativeY,
        CubeFace::PositiveZ,
        CubeFace::NegativeZ,
    ];

    /// Its index, 0..6 (D3D9's value and the GPU array layer).
    pub fn index(self) -> u32 {
        CubeFace::ALL.iter().position(|f| *f == self).unwrap_or(0) as u32
    }

    /// Its short name: `+x`, `-x`, `+y`, `-y`, `+z`, `-z`.
    pub fn name(self) -> &'static str {
        ["+x", "-x", "+y", "-y", "+z", "-z"][self.index() as usize]
    }
}

impl TextureData {
    /// A cube texture from six 2D textures in D3D9's face order (+x, -x, +y, -y, +z, -z).
    /// They must share a format, a square size and a level count; an error names the face
    /// and both sizes (or formats, or counts), with `source` (the files, or `pixels`).
    pub fn cube(faces: [TextureData; 6], source: impl Into<String>) -> Result<Self, TextureError> {
        let source = source.into();
        let first = &faces[0];
        for (face, t) in CubeFace::ALL.iter().zip(&faces) {
            let what =
                |m: String| TextureError::new(&source, format!("cube face {}: {m}", face.name()));
            if t.shape != TextureShape::Flat {
                return Err(what("is a cube texture itself".into()));
            }
            if t.format != first.format {
                return Err(what(format!(
                    "{:?}, but face +x is {:?}",
                    t.format, first.format
                )));
            }
            if (t.width(), t.height()) != (first.width(), first.height()) {
                return Err(what(format!(
                    "{}x{} ({}), but face +x is {}x{} ({}): a cube's faces have one size",
                    t.width(),
                    t.height(),
                    t.source,
                    first.width(),
                    first.height(),
                    first.source
                )));
            }
            if t.width() != t.height() {
                return Err(what(format!(
                    "{}x{}: a cube's faces are square",
                    t.width(),
                    t.height()
                )));
            }
            if t.level_count() != first.level_count() {
                return Err(what(format!(
                    "{} mip levels, but face +x has {}",
                    t.level_count(),
                    first.level_count()
                )));
            }
        }
        let levels = (0..first.levels.len())
            .map(|i| {
                let l = &first.levels[i];
                MipLevel {
                    width: l.width,
                    height: l.height,
                    data: faces
                        .iter()
                        .flat_map(|f| f.levels[i].data.iter().copied())
                        .collect(),
                }
            })
            .collect();
        let format_name = format!("cube of {}", first.source_format);
        Self::from_shaped_levels(
            first.format,
            TextureShape::Cube,
            levels,
            source,
            format_name,
        )
    }

    /// Face `face` of a cube texture as a 2D texture with the same levels (a 2D texture
    /// returns a copy of itself); for the f64 reference and tests. Errors: the levels were
    /// edited into an inconsistent chain (the fields are public).
    pub fn face(&self, face: CubeFace) -> Result<TextureData, TextureError> {
        let faces = self.shape.faces() as usize;
        let f = (face.index() as usize).min(faces - 1);
        let levels = self
            .levels
            .iter()
            .map(|l| {
                let bytes = l.data.len() / faces;
                MipLevel {
                    width: l.width,
                    height: l.height,
                    data: l
                        .data
                        .get(f * bytes..(f + 1) * bytes)
                        .unwrap_or(&[])
                        .to_vec(),
                }
            })
            .collect();
        Self::from_levels(
            self.format,
            levels,
            self.source.clone(),
            self.source_format.clone(),
        )
    }
}

/// A cube texture from six image files (+x, -x, +y, -y, +z, -z), each loaded as
/// [`load_texture`] loads it (mips generated per face). Errors name the file: one that
/// does not load, or a face whose size differs from +x's.
pub fn load_cube_faces(
    paths: &[&Path; 6],
    options: TextureLoadOptions,
) -> Result<TextureData, TextureError> {
    let mut faces = Vec::with_capacity(6);
    for p in paths {
        faces.push(load_texture(p, options)?);
    }
    let faces: [TextureData; 6] = faces
        .try_into()
        .map_err(|_| TextureError::new(paths[0].display().to_string(), "six faces expected"))?;
    let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    TextureData::cube(faces, names.join(", "))
}
