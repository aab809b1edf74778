//! DDS files (DirectDraw Surface, as D3DX9 and the DirectX texture tools write them): 2D
//! textures in the D3D9 pixel formats below, with the mip levels they store.
//!
//! | file format | stored as | texel `(r, g, b, a)` |
//! | --- | --- | --- |
//! | DXT1 | [`TexelFormat::Bc1`] | blocks as in the file |
//! | DXT2, DXT3 | [`TexelFormat::Bc2`] | blocks as in the file |
//! | DXT4, DXT5 | [`TexelFormat::Bc3`] | blocks as in the file |
//! | A8R8G8B8, X8R8G8B8, A8B8G8R8, X8B8G8R8, R8G8B8 | Rgba8Unorm | `(r, g, b, a)`, a 255 if none |
//! | R5G6B5, X1R5G5B5, A1R5G5B5, A4R4G4B4, X4R4G4B4 | Rgba8Unorm | widened (below), a 255 if none |
//! | L8, A8L8 | Rgba8Unorm | `(l, l, l, 255)`, `(l, l, l, a)` |
//! | A8 | Rgba8Unorm | `(0, 0, 0, a)` |
//! | V8U8 | Rgba8Snorm | `(u, v, 127, 127)`: samples `(u, v, 1, 1)` |
//! | Q8W8V8U8 | Rgba8Snorm | `(u, v, w, q)` |
//! | L6V5U5 | Rgba8Snorm | `(u, v, l, 1)` re-quantised to 8 bits (below) |
//! | A32B32G32R32F, G32R32F, R32F | Rgba32Float | `(r, g, b, a)`, 1 where absent (as D3D9) |
//! | A16B16G16R16F, G16R16F, R16F | Rgba32Float | f16 widened exactly, 1 where absent |
//! | A16B16G16R16 | Rgba32Float | `x / 65535` (nearest f32) |
//!
//! DXT2 and DXT4 hold premultiplied colour; they are loaded as DXT3 and DXT5 (the blocks
//! are the same, the premultiplication is the content's, not undone).
//!
//! A format is recognised by its FourCC (`DXT1`..`DXT5`, or the numeric D3DFORMAT codes
//! D3D9 writes there: 20..=63 for the formats above, 36, 111..=116 for the 16-bit and
//! float ones) or by the `DDPF_RGB`, `DDPF_LUMINANCE`, `DDPF_ALPHA`, `DDPF_BUMPDUDV`
//! (0x80000) and `DDPF_BUMPLUMINANCE` (0x40000) flags with the bit count and the channel
//! masks. The 124-byte header is parsed by `ddsfile`; the 32-byte pixel format is also
//! read from its raw words, because `ddsfile` drops the bump flags and the masks of the
//! luminance and alpha-only formats.
//!
//! Channel depths: an n-bit UNORM channel becomes `round(x * 255 / (2^n - 1))`, the
//! nearest 8-bit value (exact for 8 bits; never a tie). L6V5U5's signed 5-bit `u` and `v`
//! become `round(max(x / 15, -1) * 127)` and its unsigned 6-bit `l` becomes
//! `round(l * 127 / 63)` (half away from zero; never a tie): each samples as the 8-bit SNORM
//! value nearest to what D3D9 samples.
//!
//! Rows are tightly packed (`width * bytes per texel`; BC: rows of 4x4 blocks), whatever
//! the header's pitch says, and the levels follow one another, as DirectXTex reads them.
//!
//! Mip levels: the file's levels are kept (`mip_map_count`; one level when the
//! `DDSD_MIPMAPCOUNT` flag is absent or the count is 0), at most `mip_levels` of them
//! (0 = no cap, 1 = level 0 only, n = at most n). A file with one uncompressed level gets
//! the rest of the asked-for chain box-filtered ([`super::mips`]); a BC file with one level
//! keeps one (BC blocks are not re-encoded).
//!
//! Cube maps (`DDSCAPS2_CUBEMAP` with all six faces) load as cube textures: the file stores
//! face after face (+x, -x, +y, -y, +z, -z), each with its mips.
//!
//! Not loaded (errors naming the file): cube maps missing faces, volume textures, the DX10 header
//! (DXGI formats) and any other pixel format. Sizes are checked against the limits
//! before anything is allocated, and every level's bytes before it is read: no byte
//! sequence makes this module panic.

use ddsfile::{Caps2, Header};

use super::data::{check_size, MipLevel, TexelFormat, TextureData, TextureError};
use super::dds_texels::{floats_to_rgba32f, l6v5u5, map_texels, unorm_to_rgba8};
use super::mips::{capped_levels, full_chain_length, generate_chain};

/// `DDS ` at the start of every file.
const MAGIC: &[u8; 4] = b"DDS ";
/// Magic plus the 124-byte header: where the texels start.
const DATA_START: usize = 128;
/// Where the 32-byte DDS_PIXELFORMAT starts in the file.
const PIXEL_FORMAT_START: usize = 76;

const DDPF_ALPHAPIXELS: u32 = 0x1;
const DDPF_ALPHA: u32 = 0x2;
const DDPF_FOURCC: u32 = 0x4;
const DDPF_RGB: u32 = 0x40;
const DDPF_LUMINANCE: u32 = 0x2_0000;
const DDPF_BUMPLUMINANCE: u32 = 0x4_0000;
const DDPF_BUMPDUDV: u32 = 0x8_0000;
const FLAG_NAMES: [(u32, &str); 7] = [
    (DDPF_ALPHAPIXELS, "ALPHAPIXELS"),
    (DDPF_ALPHA, "ALPHA"),
    (DDPF_FOURCC, "FOURCC"),
    (DDPF_RGB, "RGB"),
    (DDPF_LUMINANCE, "LUMINANCE"),
    (DDPF_BUMPLUMINANCE, "BUMPLUMINANCE"),
    (DDPF_BUMPDUDV, "BUMPDUDV"),
];

const DX10_MESSAGE: &str =
    "unsupported pixel format: FourCC 'DX10' (a DXGI format in a DX10 header; save as D3D9)";

/// The raw DDS_PIXELFORMAT words.
struct PixelFormat {
    flags: u32,
    fourcc: u32,
    bits: u32,
    /// r, g, b, a.
    masks: [u32; 4],
}

/// How a format's texels are converted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Layout {
    /// BC blocks, kept.
    Block(TexelFormat),
    /// Little-endian texels with UNORM channel masks (r, g, b, a; 0 = absent);
    /// `luminance`: the r mask is L, replicated to r, g, b.
    Unorm {
        luminance: bool,
    },
    V8U8,
    Q8W8V8U8,
    L6V5U5,
    /// `channels` f16 (`half`) or f32 values, r first.
    Float {
        channels: usize,
        half: bool,
    },
    /// Four u16 UNORM values, r first.
    Unorm16x4,
}

/// A supported D3D9 format: its name, D3DFORMAT code (the FourCC value that names it),
/// the DDPF flags (any of them), bit count and masks that identify it without a FourCC
/// (`category` 0: by FourCC only), and how its texels convert. L8, A8L8 and A8 are also
/// taken with `DDPF_RGB`, as NVTT 1 and `ddsfile` write them (DirectXTex reads them so).
struct Known {
    name: &'static str,
    d3dfmt: u32,
    category: u32,
    bits: u32,
    masks: [u32; 4],
    layout: Layout,
}

impl Known {
    fn texel_format(&self) -> TexelFormat {
        match self.layout {
            Layout::Block(format) => format,
            Layout::Unorm { .. } => TexelFormat::Rgba8Unorm,
            Layout::V8U8 | Layout::Q8W8V8U8 | Layout::L6V5U5 => TexelFormat::Rgba8Snorm,
            Layout::Float { .. } | Layout::Unorm16x4 => TexelFormat::Rgba32Float,
        }
    }

    /// Bytes a texel takes in the file (0 for BC).
    fn file_texel_bytes(&self) -> usize {
        match self.layout {
            Layout::Block(_) => 0,
            Layout::Unorm { .. } => self.bits as usize / 8,
            Layout::V8U8 | Layout::L6V5U5 => 2,
            Layout::Q8W8V8U8 => 4,
            Layout::Float { channels, half } => channels * if half { 2 } else { 4 },
            Layout::Unorm16x4 => 8,
        }
    }

    /// Bytes a `width x height` level takes in the file.
    fn file_level_bytes(&self, width: u32, height: u32) -> u64 {
        match self.layout {
            Layout::Block(format) => format.level_bytes(width, height),
            _ => u64::from(width) * u64::from(height) * self.file_texel_bytes() as u64,
        }
    }
}

const fn by_masks(
    name: &'static str,
    d3dfmt: u32,
    category: u32,
    bits: u32,
    masks: [u32; 4],
    layout: Layout,
) -> Known {
    Known {
        name,
        d3dfmt,
        category,
        bits,
        masks,
        layout,
    }
}

const fn by_fourcc(name: &'static str, d3dfmt: u32, layout: Layout) -> Known {
    by_masks(name, d3dfmt, 0, 0, [0; 4], layout)
}

const fn text(code: &[u8; 4]) -> u32 {
    u32::from_le_bytes(*code)
}

const RGB: u32 = DDPF_RGB;
/// A8B8G8R8's masks, also Q8W8V8U8's (U, V, W, Q from the lowest byte).
const ABGR: [u32; 4] = [0xff, 0xff00, 0xff_0000, 0xff00_0000];
const UNORM: Layout = Layout::Unorm { luminance: false };
const LUMINANCE: Layout = Layout::Unorm { luminance: true };
const fn float(channels: usize, half: bool) -> Layout {
    Layout::Float { channels, half }
}

#[rustfmt::skip]
static KNOWN: [Known; 28] = [
    by_fourcc("DXT1", text(b"DXT1"), Layout::Block(TexelFormat::Bc1)),
    by_fourcc("DXT2", text(b"DXT2"), Layout::Block(TexelFormat::Bc2)),
    by_fourcc("DXT3", text(b"DXT3"), Layout::Block(TexelFormat::Bc2)),
    by_fourcc("DXT4", text(b"DXT4"), Layout::Block(TexelFormat::Bc3)),
    by_fourcc("DXT5", text(b"DXT5"), Layout::Block(TexelFormat::Bc3)),
    by_masks("R8G8B8", 20, RGB, 24, [0xff_0000, 0xff00, 0xff, 0], UNORM),
    by_masks("A8R8G8B8", 21, RGB, 32, [0xff_0000, 0xff00, 0xff, 0xff00_0000], UNORM),
    by_masks("X8R8G8B8", 22, RGB, 32, [0xff_0000, 0xff00, 0xff, 0], UNORM),
    by_masks("R5G6B5", 23, RGB, 16, [0xf800, 0x07e0, 0x001f, 0], UNORM),
    by_masks("X1R5G5B5", 24, RGB, 16, [0x7c00, 0x03e0, 0x001f, 0], UNORM),
    by_masks("A1R5G5B5", 25, RGB, 16, [0x7c00, 0x03e0, 0x001f, 0x8000], UNORM),
    by_masks("A4R4G4B4", 26, RGB, 16, [0x0f00, 0x00f0, 0x000f, 0xf000], UNORM),
    by_masks("A8", 28, DDPF_ALPHA | RGB, 8, [0, 0, 0, 0xff], UNORM),
    by_masks("X4R4G4B4", 30, RGB, 16, [0x0f00, 0x00f0, 0x000f, 0], UNORM),
    by_masks("A8B8G8R8", 32, RGB, 32, ABGR, UNORM),
    by_masks("X8B8G8R8", 33, RGB, 32, [0xff, 0xff00, 0xff_0000, 0], UNORM),
    by_masks("L8", 50, DDPF_LUMINANCE | RGB, 8, [0xff, 0, 0, 0], LUMINANCE),
    by_masks("A8L8", 51, DDPF_LUMINANCE | RGB, 16, [0xff, 0, 0, 0xff00], LUMINANCE),
    by_masks("V8U8", 60, DDPF_BUMPDUDV, 16, [0xff, 0xff00, 0, 0], Layout::V8U8),
    by_masks("L6V5U5", 61, DDPF_BUMPLUMINANCE, 16, [0x001f, 0x03e0, 0xfc00, 0], Layout::L6V5U5),
    by_masks("Q8W8V8U8", 63, DDPF_BUMPDUDV, 32, ABGR, Layout::Q8W8V8U8),
    by_fourcc("A16B16G16R16", 36, Layout::Unorm16x4),
    by_fourcc("R16F", 111, float(1, true)),
    by_fourcc("G16R16F", 112, float(2, true)),
    by_fourcc("A16B16G16R16F", 113, float(4, true)),
    by_fourcc("R32F", 114, float(1, false)),
    by_fourcc("G32R32F", 115, float(2, false)),
    by_fourcc("A32B32G32R32F", 116, float(4, false)),
];

/// Loads a DDS file's bytes (module doc); `source` names it in errors; `mip_levels`: 0 =
/// every stored level (and a full chain generated for a one-level uncompressed file), 1 =
/// level 0 only, n = at most n.
pub(crate) fn load_dds(
    bytes: &[u8],
    source: &str,
    mip_levels: u32,
) -> Result<TextureData, TextureError> {
    let err = |message: String| TextureError::new(source, message);
    let (header, pixel_format) = read_header(bytes, source)?;
    let known = classify(&pixel_format).map_err(err)?;
    let format = known.texel_format();
    let (width, height) = (header.width, header.height);
    check_size(source, width, height, format, 1)?;
    let full = full_chain_length(width, height);
    let stored = header.mip_map_count.unwrap_or(1).max(1);
    if stored > full {
        return Err(err(format!(
            "the header's mip_map_count is {stored}, \
             but a {width}x{height} chain has only {full} levels"
        )));
    }
    let wanted = capped_levels(width, height, mip_levels);
    let kept = if stored == 1 && !format.is_compressed() {
        wanted
    } else {
        stored.min(wanted)
    };
    check_size(source, width, height, format, kept)?;
    let faces = face_count(&header, source)?;
    if faces == 6 {
        let face_bytes: u64 = (0..kept)
            .map(|i| format.level_bytes((width >> i).max(1), (height >> i).max(1)))
            .sum();
        if 6 * face_bytes > super::MAX_TEXTURE_BYTES {
            return Err(err(format!(
                "a cube of {} bytes exceeds the texture budget of {} (MAX_TEXTURE_BYTES)",
                6 * face_bytes,
                super::MAX_TEXTURE_BYTES
            )));
        }
        if width != height {
            return Err(err(format!(
                "a cube map's faces are square, not {width}x{height}"
            )));
        }
    }
    let name = format!("DDS {}", known.name);
    let mut start = DATA_START as u64;
    let mut textures = Vec::with_capacity(faces);
    for face in 0..faces {
        let spans =
            level_spans(bytes.len(), start, (width, height), stored, known).map_err(|m| {
                err(if faces == 6 {
                    format!("cube face {face}: {m}")
                } else {
                    m
                })
            })?;
        start = spans.last().map_or(start, |s| s.1 as u64);
        let levels = face_levels(bytes, &spans, (width, height), kept, known);
        textures.push(TextureData::from_levels(
            format,
            levels,
            source,
            name.clone(),
        )?);
    }
    match <[TextureData; 6]>::try_from(textures) {
        Ok(six) => TextureData::cube(six, source),
        Err(mut one) => one.pop().ok_or_else(|| err("no image".into())),
    }
}

/// The levels of one image (a 2D texture or one cube face) from its stored spans, `kept`
/// of them (a chain generated from level 0 when the file stores one level).
fn face_levels(
    bytes: &[u8],
    spans: &[(usize, usize)],
    (width, height): (u32, u32),
    kept: u32,
    known: &Known,
) -> Vec<MipLevel> {
    let format = known.texel_format();
    let mut levels = Vec::with_capacity(kept as usize);
    let (mut w, mut h) = (width, height);
    for &(start, end) in spans.iter().take(kept as usize) {
        let texels = bytes.get(start..end).unwrap_or_default();
        levels.push(MipLevel {
            width: w,
            height: h,
            data: convert(known, texels),
        });
        (w, h) = ((w / 2).max(1), (h / 2).max(1));
    }
    if levels.len() == 1 && kept > 1 {
        if let Some(level0) = levels.pop() {
            levels = generate_chain(format, level0, kept);
        }
    }
    levels
}

/// A little-endian u32 at `at` (0 past the end).
fn le_u32(bytes: &[u8], at: usize) -> u32 {
    bytes
        .get(at..at + 4)
        .map_or(0, |b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Checks the magic and parses the header (`ddsfile`) and the raw pixel format words.
fn read_header(bytes: &[u8], source: &str) -> Result<(Header, PixelFormat), TextureError> {
    let err = |message: String| TextureError::new(source, message);
    let prefix = &bytes[..bytes.len().min(4)];
    if !MAGIC.starts_with(prefix) {
        return Err(err("not a DDS file: it does not start with \"DDS \"".into()));
    }
    if bytes.len() < DATA_START {
        return Err(err(format!(
            "truncated header: a DDS header takes {DATA_START} bytes, the file has {}",
            bytes.len()
        )));
    }
    let header =
        Header::read(&bytes[4..DATA_START]).map_err(|e| err(format!("invalid DDS header: {e}")))?;
    let word = |k: usize| le_u32(bytes, PIXEL_FORMAT_START + 4 * k);
    let pixel_format = PixelFormat {
        flags: word(1),
        fourcc: word(2),
        bits: word(3),
        masks: [word(4), word(5), word(6), word(7)],
    };
    Ok((header, pixel_format))
}

/// Images the file stores: 1 for a 2D texture, 6 for a cube map with all six faces;
/// volume textures and cube maps missing faces are refused.
fn face_count(header: &Header, source: &str) -> Result<usize, TextureError> {
    let depth = header.depth.unwrap_or(1);
    if header.caps2.contains(Caps2::VOLUME) || depth > 1 {
        return Err(TextureError::new(
            source,
            format!("not a 2D texture: a volume texture (depth {depth}), which is not supported"),
        ));
    }
    if !header.caps2.contains(Caps2::CUBEMAP) {
        return Ok(1);
    }
    let all = Caps2::CUBEMAP_POSITIVEX
        | Caps2::CUBEMAP_NEGATIVEX
        | Caps2::CUBEMAP_POSITIVEY
        | Caps2::CUBEMAP_NEGATIVEY
        | Caps2::CUBEMAP_POSITIVEZ
        | Caps2::CUBEMAP_NEGATIVEZ;
    if !header.caps2.contains(all) {
        return Err(TextureError::new(
            source,
            format!(
                "a cube map without all six faces (caps2 {:#x}): D3D9 cube textures have six",
                header.caps2.bits()
            ),
        ));
    }
    Ok(6)
}

/// The supported format `pf` describes, or what the unsupported format is.
fn classify(pf: &PixelFormat) -> Result<&'static Known, String> {
    if pf.flags & DDPF_FOURCC != 0 {
        if pf.fourcc == text(b"DX10") {
            return Err(DX10_MESSAGE.into());
        }
        return KNOWN.iter().find(|k| k.d3dfmt == pf.fourcc).ok_or_else(|| {
            format!(
                "unsupported pixel format: FourCC {}",
                fourcc_text(pf.fourcc)
            )
        });
    }
    KNOWN
        .iter()
        .find(|k| pf.flags & k.category != 0 && k.bits == pf.bits && k.masks == pf.masks)
        .ok_or_else(|| describe_unsupported(pf))
}

/// An unsupported mask format: its flags by name, bit count and masks.
fn describe_unsupported(pf: &PixelFormat) -> String {
    let names: Vec<&str> = FLAG_NAMES
        .iter()
        .filter(|(flag, _)| pf.flags & flag != 0)
        .map(|(_, name)| *name)
        .collect();
    let names = if names.is_empty() {
        "none".into()
    } else {
        names.join(" | ")
    };
    let [r, g, b, a] = pf.masks;
    format!(
        "unsupported pixel format: flags {:#x} ({names}), {} bits, \
         masks r {r:#010x} g {g:#010x} b {b:#010x} a {a:#010x}",
        pf.flags, pf.bits
    )
}

/// A FourCC as `'ABCD'` when printable, else as its number.
fn fourcc_text(code: u32) -> String {
    let bytes = code.to_le_bytes();
    if bytes.iter().all(|b| b.is_ascii_graphic() || *b == b' ') {
        format!("'{}'", String::from_utf8_lossy(&bytes))
    } else {
        format!("{code} ({code:#010x})")
    }
}

/// The byte range of each of the `stored` levels, or which one the file cuts short.
fn level_spans(
    len: usize,
    start: u64,
    (width, height): (u32, u32),
    stored: u32,
    known: &Known,
) -> Result<Vec<(usize, usize)>, String> {
    let mut spans = Vec::with_capacity(stored as usize);
    let (mut w, mut h, mut at) = (width, height, start);
    for i in 0..stored {
        let need = known.file_level_bytes(w, h);
        let have = (len as u64).saturating_sub(at);
        if have < need {
            return Err(format!(
                "truncated: mip level {i} ({w}x{h}) needs {need} bytes at offset {at}, \
                 the file has {have} there"
            ));
        }
        spans.push((at as usize, (at + need) as usize));
        at += need;
        (w, h) = ((w / 2).max(1), (h / 2).max(1));
    }
    Ok(spans)
}

/// One level's file bytes in the stored format.
fn convert(known: &Known, texels: &[u8]) -> Vec<u8> {
    match known.layout {
        Layout::Block(_) | Layout::Q8W8V8U8 => texels.to_vec(),
        Layout::Unorm { luminance } => {
            unorm_to_rgba8(texels, known.file_texel_bytes(), known.masks, luminance)
        }
        Layout::V8U8 => map_texels(texels, 2, |t| [t[0], t[1], 127, 127]),
        Layout::L6V5U5 => map_texels(texels, 2, |t| l6v5u5(u16::from_le_bytes([t[0], t[1]]))),
        Layout::Float { channels, half } => floats_to_rgba32f(texels, channels, half),
        Layout::Unorm16x4 => map_texels(texels, 8, |t| {
            let mut out = [0u8; 16];
            for (c, o) in out.chunks_exact_mut(4).enumerate() {
                let x = u16::from_le_bytes([t[2 * c], t[2 * c + 1]]);
                o.copy_from_slice(&(f32::from(x) / 65535.0).to_le_bytes());
            }
            out
        }),
    }
}

#[cfg(test)]
#[path = "dds_tests.rs"]
mod tests;
