//! `TextureData`: a texture's storage format and mip levels, checked at construction.

use std::sync::atomic::{AtomicU64, Ordering};

use glam::DVec4;

/// Largest texture side accepted before anything is allocated (D3D9's common cap and
/// wgpu's `max_texture_dimension_2d` on lavapipe and most GPUs: 16384). The device's own
/// limit is checked again at upload.
pub const MAX_TEXTURE_SIDE: u32 = 16384;
/// Largest texture (all levels) accepted before anything is allocated: 1 GiB.
pub const MAX_TEXTURE_BYTES: u64 = 1 << 30;

/// How texels are stored (and sampled): what the GPU texture's format is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TexelFormat {
    /// 8-bit UNORM RGBA (sampled as byte / 255).
    Rgba8Unorm,
    /// 8-bit SNORM RGBA (sampled as max(byte / 127, -1)): V8U8 as (U, V, 1, 1), Q8W8V8U8
    /// as (U, V, W, Q), L6V5U5 as (U, V, L, 1) re-quantised to 8 bits.
    Rgba8Snorm,
    /// 32-bit float RGBA.
    Rgba32Float,
    /// BC1 (DXT1) 4x4 blocks, 8 bytes each, RGBA (1-bit alpha).
    Bc1,
    /// BC2 (DXT2/3) 4x4 blocks, 16 bytes each, explicit 4-bit alpha.
    Bc2,
    /// BC3 (DXT4/5) 4x4 blocks, 16 bytes each, interpolated alpha.
    Bc3,
}

impl TexelFormat {
    /// Whether the format is BC-compressed (4x4 blocks).
    pub fn is_compressed(self) -> bool {
        matches!(self, TexelFormat::Bc1 | TexelFormat::Bc2 | TexelFormat::Bc3)
    }

    /// Bytes per texel, or per 4x4 block for compressed formats.
    pub fn bytes_per_unit(self) -> u64 {
        match self {
            TexelFormat::Rgba8Unorm | TexelFormat::Rgba8Snorm => 4,
            TexelFormat::Rgba32Float => 16,
            TexelFormat::Bc1 => 8,
            TexelFormat::Bc2 | TexelFormat::Bc3 => 16,
        }
    }

    /// Bytes one `width x height` level takes (blocks round up).
    pub fn level_bytes(self, width: u32, height: u32) -> u64 {
        if self.is_compressed() {
            u64::from(width.div_ceil(4)) * u64::from(height.div_ceil(4)) * self.bytes_per_unit()
        } else {
            u64::from(width) * u64::from(height) * self.bytes_per_unit()
        }
    }

    /// Bytes of one row of texels (or of 4x4 blocks) of a level `width` wide.
    pub fn row_bytes(self, width: u32) -> u64 {
        if self.is_compressed() {
            u64::from(width.div_ceil(4)) * self.bytes_per_unit()
        } else {
            u64::from(width) * self.bytes_per_unit()
        }
    }
}

/// What a texture's levels hold: one 2D image each, or a cube's six faces.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TextureShape {
    /// A 2D texture (`IDirect3DTexture9`): one image a level.
    #[default]
    Flat,
    /// A cube texture (`IDirect3DCubeTexture9`): each level holds six square faces, one
    /// after the other in D3D9's order +x, -x, +y, -y, +z, -z ([`super::CubeFace`]).
    Cube,
}

impl TextureShape {
    /// Images a level holds: 1 or 6.
    pub fn faces(self) -> u32 {
        match self {
            TextureShape::Flat => 1,
            TextureShape::Cube => 6,
        }
    }
}

/// One mip level: its size and its tightly packed texels (rows top to bottom; compressed
/// formats: rows of 4x4 blocks). A cube texture's level holds its six faces one after the
/// other, each `width x height`.
#[derive(Clone, Debug, PartialEq)]
pub struct MipLevel {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// The texels.
    pub data: Vec<u8>,
}

/// A texture that cannot be built or loaded; `source` names the file (or `pixels` for
/// data from Rust).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{source_name}: {message}")]
pub struct TextureError {
    /// The file, or `pixels`.
    pub source_name: String,
    /// What is wrong.
    pub message: String,
}

impl TextureError {
    /// An error about `source_name`.
    pub fn new(source_name: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            source_name: source_name.into(),
            message: message.into(),
        }
    }
}

/// A texture's texels: format and mip chain (level 0 first, each level half the size of
/// the one before, rounded down, at least 1), checked when built; share it through
/// [`super::Texture`]. The fields are public for reading; the renderer checks a texture
/// again ([`TextureData::check`]) before it uploads it, so an edited one is an error, not a
/// panic.
#[derive(Debug)]
pub struct TextureData {
    id: u64,
    /// Storage format.
    pub format: TexelFormat,
    /// 2D or cube.
    pub shape: TextureShape,
    /// A render target ([`crate::RenderTarget`]): a camera draws its one level on the GPU
    /// each frame; its CPU level holds zeros (what it shows before the first frame).
    render_target: bool,
    /// The levels, most detailed first (at least one).
    pub levels: Vec<MipLevel>,
    /// Where it came from: a file path or `pixels` (for errors and labels).
    pub source: String,
    /// The format in the source (`PNG`, `DDS DXT1`, `DDS V8U8`, `rgba8`, ...).
    pub source_format: String,
}

static NEXT_TEXTURE_ID: AtomicU64 = AtomicU64::new(1);

impl TextureData {
    /// Builds a texture from levels, checking that sizes form a mip chain (each level
    /// `max(1, previous / 2)` on each side), that every level holds exactly its bytes and
    /// that the whole fits [`MAX_TEXTURE_SIDE`] and [`MAX_TEXTURE_BYTES`].
    pub fn from_levels(
        format: TexelFormat,
        levels: Vec<MipLevel>,
        source: impl Into<String>,
        source_format: impl Into<String>,
    ) -> Result<Self, TextureError> {
        Self::from_shaped_levels(format, TextureShape::Flat, levels, source, source_format)
    }

    /// As [`TextureData::from_levels`] for `shape`: a cube's levels are square and hold
    /// six faces each.
    pub fn from_shaped_levels(
        format: TexelFormat,
        shape: TextureShape,
        levels: Vec<MipLevel>,
        source: impl Into<String>,
        source_format: impl Into<String>,
    ) -> Result<Self, TextureError> {
        check_chain(format, shape, &levels, &source.into()).map(|source| Self {
            id: NEXT_TEXTURE_ID.fetch_add(1, Ordering::Relaxed),
            format,
            shape,
            render_target: false,
            levels,
            source,
            source_format: source_format.into(),
        })
    }

    /// Checks the texture again as [`TextureData::from_levels`] does (its fields are public
    /// for reading, so code may have edited them since): the renderer calls this before an
    /// upload.
    pub fn check(&self) -> Result<(), TextureError> {
        check_chain(self.format, self.shape, &self.levels, &self.source).map(|_| ())
    }

    /// The texture as a stage with texture LOD `lod` sees it (a copy of levels `lod..`;
    /// for the f64 reference and tests). `lod` is capped at the last level.
    pub fn from_lod(&self, lod: u32) -> TextureData {
        let lod = (lod as usize).min(self.levels.len().saturating_sub(1));
        Self {
            id: NEXT_TEXTURE_ID.fetch_add(1, Ordering::Relaxed),
            format: self.format,
            shape: self.shape,
            render_target: self.render_target,
            levels: self.levels[lod..].to_vec(),
            source: self.source.clone(),
            source_format: self.source_format.clone(),
        }
    }

    /// A `width x height` RGBA8 render target's texture: one level, zeros until a camera
    /// draws it ([`crate::RenderTarget`]). Errors: an empty size, a side over
    /// [`MAX_TEXTURE_SIDE`] or more than [`MAX_TEXTURE_BYTES`] (checked before allocating).
    pub fn render_target(width: u32, height: u32) -> Result<Self, TextureError> {
        let format = TexelFormat::Rgba8Unorm;
        check_size("render target", width, height, format, 1)?;
        let level = MipLevel {
            width,
            height,
            data: vec![0; format.level_bytes(width, height) as usize],
        };
        let mut t = Self::from_levels(format, vec![level], "render target", "render target")?;
        t.render_target = true;
        Ok(t)
    }

    /// Whether this is a render target's texture ([`TextureData::render_target`]).
    pub fn is_render_target(&self) -> bool {
        self.render_target
    }

    /// A process-unique id, used to cache the GPU upload of shared textures.
    pub fn id(&self) -> u64 {
        self.id
    }

    /// Width of level 0 in texels (0 if code emptied `levels`).
    pub fn width(&self) -> u32 {
        self.levels.first().map_or(0, |l| l.width)
    }

    /// Height of level 0 in texels (0 if code emptied `levels`).
    pub fn height(&self) -> u32 {
        self.levels.first().map_or(0, |l| l.height)
    }

    /// Number of mip levels.
    pub fn level_count(&self) -> u32 {
        self.levels.len() as u32
    }

    /// Bytes of all levels.
    pub fn byte_size(&self) -> u64 {
        self.levels.iter().map(|l| l.data.len() as u64).sum()
    }
}

/// Checks that `levels` form a mip chain of `format` within the limits; returns `source`.
fn check_chain(
    format: TexelFormat,
    shape: TextureShape,
    levels: &[MipLevel],
    source: &str,
) -> Result<String, TextureError> {
    let err = |m: String| TextureError::new(source, m);
    let first = levels.first().ok_or_else(|| err("no mip levels".into()))?;
    // The whole chain's bytes (more than 32 levels fail the chain check below anyway).
    let count = levels.len().min(32) as u32;
    check_size(source, first.width, first.height, format, count)?;
    let faces = u64::from(shape.faces());
    if shape == TextureShape::Cube {
        if first.width != first.height {
            return Err(err(format!(
                "cube faces are {}x{}, but a cube's faces are square",
                first.width, first.height
            )));
        }
        let bytes: u64 = levels
            .iter()
            .map(|l| format.level_bytes(l.width, l.height) * faces)
            .sum();
        if bytes > MAX_TEXTURE_BYTES {
            return Err(err(format!(
                "{bytes} bytes exceed the texture budget of {MAX_TEXTURE_BYTES} (MAX_TEXTURE_BYTES)"
            )));
        }
    }
    let (mut w, mut h) = (first.width, first.height);
    for (i, level) in levels.iter().enumerate() {
        if (level.width, level.height) != (w, h) {
            return Err(err(format!(
                "mip level {i} is {}x{}, expected {w}x{h}",
                level.width, level.height
            )));
        }
        let want = format.level_bytes(w, h) * faces;
        if level.data.len() as u64 != want {
            return Err(err(format!(
                "mip level {i} ({w}x{h}) holds {} bytes, expected {want}",
                level.data.len()
            )));
        }
        if (w, h) == (1, 1) && i + 1 < levels.len() {
            return Err(err(format!(
                "{} mip levels, but level {i} is already 1x1",
                levels.len()
            )));
        }
        (w, h) = ((w / 2).max(1), (h / 2).max(1));
    }
    Ok(source.to_string())
}

/// Checks a level-0 size and the bytes of a chain of `levels` levels against the limits
/// (before anything is allocated).
pub(crate) fn check_size(
    source: &str,
    width: u32,
    height: u32,
    format: TexelFormat,
    levels: u32,
) -> Result<(), TextureError> {
    if width == 0 || height == 0 {
        return Err(TextureError::new(
            source,
            format!("size {width}x{height} is empty"),
        ));
    }
    if width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE {
        return Err(TextureError::new(
            source,
            format!(
                "size {width}x{height} exceeds {MAX_TEXTURE_SIDE} texels a side (MAX_TEXTURE_SIDE)"
            ),
        ));
    }
    let (mut w, mut h, mut bytes) = (width, height, 0u64);
    for _ in 0..levels.max(1) {
        bytes += format.level_bytes(w, h);
        (w, h) = ((w / 2).max(1), (h / 2).max(1));
    }
    if bytes > MAX_TEXTURE_BYTES {
        return Err(TextureError::new(
            source,
            format!("{bytes} bytes exceed the texture budget of {MAX_TEXTURE_BYTES} (MAX_TEXTURE_BYTES)"),
        ));
    }
    Ok(())
}

/// The value a texel of an uncompressed level reads as when sampled, in f64 (the f64
/// sampler's view of storage): UNORM byte / 255, SNORM max(byte / 127, -1), floats as
/// stored. Compressed formats: decode first ([`TextureData::decoded`]).
pub fn texel_value(format: TexelFormat, level: &MipLevel, x: u32, y: u32) -> DVec4 {
    texel_value_in(format, level, 0, x, y)
}

/// [`texel_value`] in face `face` (0..6) of a cube texture's level (0 for a 2D level).
/// Panics if `(face, x, y)` is outside the level (the reference's callers clamp first).
pub fn texel_value_in(format: TexelFormat, level: &MipLevel, face: u32, x: u32, y: u32) -> DVec4 {
    let face_texels = level.width as usize * level.height as usize;
    let i = (face as usize * face_texels + y as usize * level.width as usize + x as usize)
        * format.bytes_per_unit() as usize;
    let d = &level.data;
    match format {
        TexelFormat::Rgba8Unorm => DVec4::new(
            d[i] as f64 / 255.0,
            d[i + 1] as f64 / 255.0,
            d[i + 2] as f64 / 255.0,
            d[i + 3] as f64 / 255.0,
        ),
        TexelFormat::Rgba8Snorm => {
            let s = |b: u8| (b as i8 as f64 / 127.0).max(-1.0);
            DVec4::new(s(d[i]), s(d[i + 1]), s(d[i + 2]), s(d[i + 3]))
        }
        TexelFormat::Rgba32Float => {
            let f = |k: usize| f32::from_le_bytes([d[k], d[k + 1], d[k + 2], d[k + 3]]) as f64;
            DVec4::new(f(i), f(i + 4), f(i + 8), f(i + 12))
        }
        TexelFormat::Bc1 | TexelFormat::Bc2 | TexelFormat::Bc3 => DVec4::ZERO,
    }
}
