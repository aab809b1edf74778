//! Mip chains: how many levels a size has ([`full_chain_length`]), the 2x2 box filter that
//! makes each level from the one before ([`box_downsample_rgba8`],
//! [`box_downsample_rgba32f`]) and the [`TextureData`] constructors from pixels made in Rust
//! ([`TextureData::from_rgba8`], [`TextureData::from_rgba32f`]).
//!
//! # The filter
//!
//! D3DX's default mip filter (`D3DX_FILTER_BOX`) on the stored values, with no gamma or
//! premultiplication: level `n + 1` of a `w x h` level is `max(1, w / 2) x max(1, h / 2)`
//! (rounded down), and its texel `(i, j)` averages the four source texels at columns
//! `min(2i, w - 1)`, `min(2i + 1, w - 1)` and rows `min(2j, h - 1)`, `min(2j + 1, h - 1)`.
//! An odd side so drops its last row or column; a side of 1 uses its one texel twice.
//!
//! Every channel, alpha included, is averaged on its own:
//! - 8-bit UNORM: `(a + b + c + d + 2) >> 2`, the exact mean rounded half up.
//! - 8-bit SNORM (the bump formats): the raw signed bytes, the mean rounded half away from
//!   zero (`-128` and `-127`, which both sample as -1, are averaged as stored).
//! - 32-bit float: `(a + b + c + d) * 0.25` in f32, added left to right (exact when the sums
//!   are representable; NaN and infinities propagate).

use std::borrow::Cow;

use super::data::{check_size, MipLevel, TexelFormat, TextureData, TextureError, MAX_TEXTURE_SIDE};

/// The source name of textures built from pixels in Rust.
const PIXELS: &str = "pixels";

/// Number of levels in a full chain from `width x height` down to 1x1, each side halving
/// (`max(1, n / 2)`, rounded down): 1024x1024 has 11, 5x3 has 3 (5x3, 2x1, 1x1), 1x1 has 1.
/// A side of 0 counts as 1.
pub fn full_chain_length(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

/// Levels to build for a `width x height` level 0 when `mip_levels` are asked for: 0 = the
/// full chain, otherwise at most `mip_levels`, capped at the full chain.
pub(crate) fn capped_levels(width: u32, height: u32, mip_levels: u32) -> u32 {
    let full = full_chain_length(width, height);
    if mip_levels == 0 {
        full
    } else {
        mip_levels.min(full)
    }
}

/// The next level of an 8-bit UNORM RGBA level (4 bytes a texel) by the 2x2 box filter
/// (module doc): `(a + b + c + d + 2) >> 2` per channel. `src.data` should hold
/// `width * height * 4` bytes; missing bytes read as 0 and a side of 0 as 1. A side over
/// [`MAX_TEXTURE_SIDE`] (which no [`TextureData`] has) gives an empty 0x0 level instead of
/// a huge allocation.
pub fn box_downsample_rgba8(src: &MipLevel) -> MipLevel {
    downsample(src, 4, |t, out| {
        for (c, o) in out.iter_mut().enumerate() {
            let sum: u32 = t.iter().map(|texel| u32::from(texel[c])).sum();
            *o = ((sum + 2) >> 2) as u8;
        }
    })
}

/// The next level of a 32-bit float RGBA level (16 little-endian f32 bytes a texel) by the
/// 2x2 box filter (module doc): `(a + b + c + d) * 0.25` per channel in f32. `src.data`
/// should hold `width * height * 16` bytes; missing bytes and bad sizes are handled as by
/// [`box_downsample_rgba8`].
pub fn box_downsample_rgba32f(src: &MipLevel) -> MipLevel {
    downsample(src, 16, |t, out| {
        for (c, o) in out.chunks_exact_mut(4).enumerate() {
            let f = |texel: &[u8]| {
                let b = &texel[4 * c..4 * c + 4];
                f32::from_le_bytes([b[0], b[1], b[2], b[3]])
            };
            let mean = (f(t[0]) + f(t[1]) + f(t[2]) + f(t[3])) * 0.25;
            o.copy_from_slice(&mean.to_le_bytes());
        }
    })
}

/// The next level of an 8-bit SNORM RGBA level: the mean of the signed bytes, rounded half
/// away from zero.
fn box_downsample_snorm8(src: &MipLevel) -> MipLevel {
    downsample(src, 4, |t, out| {
        for (c, o) in out.iter_mut().enumerate() {
            let sum: i32 = t.iter().map(|texel| i32::from(texel[c] as i8)).sum();
            let mean = if sum >= 0 {
                (sum + 2) / 4
            } else {
                -((-sum + 2) / 4)
            };
            *o = mean as i8 as u8;
        }
    })
}

/// The 2x2 box filter's texel walk: `average` gets the four source texels (top-left,
/// top-right, bottom-left, bottom-right) and writes one destination texel.
fn downsample(
    src: &MipLevel,
    texel_bytes: usize,
    average: impl Fn([&[u8]; 4], &mut [u8]),
) -> MipLevel {
    if src.width > MAX_TEXTURE_SIDE || src.height > MAX_TEXTURE_SIDE {
        return MipLevel {
            width: 0,
            height: 0,
            data: Vec::new(),
        };
    }
    let (sw, sh) = (src.width.max(1) as usize, src.height.max(1) as usize);
    let (dw, dh) = ((src.width / 2).max(1), (src.height / 2).max(1));
    let need = sw * sh * texel_bytes;
    let data: Cow<[u8]> = if src.data.len() >= need {
        Cow::Borrowed(&src.data[..need])
    } else {
        let mut padded = src.data.clone();
        padded.resize(need, 0);
        Cow::Owned(padded)
    };
    let texel = |x: usize, y: usize| {
        let at = (y * sw + x) * texel_bytes;
        &data[at..at + texel_bytes]
    };
    let mut out = vec![0u8; dw as usize * dh as usize * texel_bytes];
    for (j, row) in out.chunks_exact_mut(dw as usize * texel_bytes).enumerate() {
        let (y0, y1) = ((2 * j).min(sh - 1), (2 * j + 1).min(sh - 1));
        for (i, dst) in row.chunks_exact_mut(texel_bytes).enumerate() {
            let (x0, x1) = ((2 * i).min(sw - 1), (2 * i + 1).min(sw - 1));
            average(
                [texel(x0, y0), texel(x1, y0), texel(x0, y1), texel(x1, y1)],
                dst,
            );
        }
    }
    MipLevel {
        width: dw,
        height: dh,
        data: out,
    }
}

/// The chain from `level0`: `level0` then box-filtered levels (module doc) up to
/// [`capped_levels`]`(width, height, mip_levels)` in all (0 = full chain, 1 = `level0`
/// only). Rgba8Unorm, Rgba8Snorm and Rgba32Float are filtered; BC formats cannot be and
/// return `level0` alone. The caller checks the size ([`check_size`]) first.
pub(crate) fn generate_chain(
    format: TexelFormat,
    level0: MipLevel,
    mip_levels: u32,
) -> Vec<MipLevel> {
    let count = capped_levels(level0.width, level0.height, mip_levels) as usize;
    let down: fn(&MipLevel) -> MipLevel = match format {
        TexelFormat::Rgba8Unorm => box_downsample_rgba8,
        TexelFormat::Rgba8Snorm => box_downsample_snorm8,
        TexelFormat::Rgba32Float => box_downsample_rgba32f,
        TexelFormat::Bc1 | TexelFormat::Bc2 | TexelFormat::Bc3 => return vec![level0],
    };
    let mut levels = Vec::with_capacity(count);
    levels.push(level0);
    while levels.len() < count {
        let Some(last) = levels.last() else { break };
        let next = down(last);
        levels.push(next);
    }
    levels
}

/// Checks that `len` elements are `width * height * 4` (one RGBA texel each).
fn check_len(len: usize, width: u32, height: u32, what: &str) -> Result<(), TextureError> {
    let want = u64::from(width) * u64::from(height) * 4;
    if len as u64 != want {
        return Err(TextureError::new(
            PIXELS,
            format!(
                "data holds {len} {what}, expected {want} ({width}x{height} texels x 4 channels)"
            ),
        ));
    }
    Ok(())
}

impl TextureData {
    /// A texture from 8-bit UNORM RGBA texels (`data`: `width * height * 4` bytes, rows top
    /// to bottom, row `v = 0` first), with the full mip chain box-filtered (module doc).
    /// Source `pixels`, source format `rgba8`. Errors: a wrong data length, an empty size,
    /// a side over [`super::MAX_TEXTURE_SIDE`] or a chain over [`super::MAX_TEXTURE_BYTES`].
    pub fn from_rgba8(width: u32, height: u32, data: Vec<u8>) -> Result<Self, TextureError> {
        Self::from_rgba8_levels(width, height, data, 0)
    }

    /// As [`TextureData::from_rgba8`], with `mip_levels` levels: 0 = the full chain, 1 =
    /// level 0 only, n = at most n (capped at the full chain).
    pub fn from_rgba8_levels(
        width: u32,
        height: u32,
        data: Vec<u8>,
        mip_levels: u32,
    ) -> Result<Self, TextureError> {
        let format = TexelFormat::Rgba8Unorm;
        check_size(
            PIXELS,
            width,
            height,
            format,
            capped_levels(width, height, mip_levels),
        )?;
        check_len(data.len(), width, height, "bytes")?;
        let level0 = MipLevel {
            width,
            height,
            data,
        };
        let levels = generate_chain(format, level0, mip_levels);
        Self::from_levels(format, levels, PIXELS, "rgba8")
    }

    /// A texture from 32-bit float RGBA texels (`data`: `width * height * 4` floats, rows
    /// top to bottom; any value, NaN included, is kept), with the full mip chain
    /// box-filtered (module doc). Source `pixels`, source format `rgba32f`. Errors as
    /// [`TextureData::from_rgba8`].
    pub fn from_rgba32f(width: u32, height: u32, data: Vec<f32>) -> Result<Self, TextureError> {
        Self::from_rgba32f_levels(width, height, data, 0)
    }

    /// As [`TextureData::from_rgba32f`], with `mip_levels` levels: 0 = the full chain, 1 =
    /// level 0 only, n = at most n (capped at the full chain).
    pub fn from_rgba32f_levels(
        width: u32,
        height: u32,
        data: Vec<f32>,
        mip_levels: u32,
    ) -> Result<Self, TextureError> {
        let format = TexelFormat::Rgba32Float;
        check_size(
            PIXELS,
            width,
            height,
            format,
            capped_levels(width, height, mip_levels),
        )?;
        check_len(data.len(), width, height, "floats")?;
        let bytes = data.iter().flat_map(|f| f.to_le_bytes()).collect();
        let level0 = MipLevel {
            width,
            height,
            data: bytes,
        };
        let levels = generate_chain(format, level0, mip_levels);
        Self::from_levels(format, levels, PIXELS, "rgba32f")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn level(width: u32, height: u32, data: Vec<u8>) -> MipLevel {
        MipLevel {
            width,
            height,
            data,
        }
    }

    #[test]
    fn chain_lengths() {
        assert_eq!(full_chain_length(1024, 1024), 11);
        assert_eq!(full_chain_length(5, 3), 3);
        assert_eq!(full_chain_length(1, 1), 1);
        assert_eq!(full_chain_length(1, 7), 3);
        assert_eq!(full_chain_length(0, 0), 1);
        assert_eq!(full_chain_length(16384, 1), 15);
        assert_eq!(full_chain_length(u32::MAX, 1), 32);
        assert_eq!(capped_levels(5, 3, 0), 3);
        assert_eq!(capped_levels(5, 3, 2), 2);
        assert_eq!(capped_levels(5, 3, 99), 3);
    }

    #[test]
    fn rgba8_rounds_half_up_per_channel() {
        // Channel sums 3, 2, 1, 6: means 0.75, 0.5, 0.25, 1.5 -> 1, 1, 0, 2.
        let src = level(2, 2, vec![0, 1, 0, 0, 1, 0, 0, 2, 1, 1, 0, 2, 1, 0, 1, 2]);
        assert_eq!(box_downsample_rgba8(&src), level(1, 1, vec![1, 1, 0, 2]));
        let full = level(2, 2, vec![255; 16]);
        assert_eq!(box_downsample_rgba8(&full).data, vec![255; 4]);
    }

    #[test]
    fn odd_sides_drop_the_last_row_and_column() {
        // 5x3: texel value = 10 * x + y in red; column 4 and row 2 are 200 + ... and unused.
        let mut data = Vec::new();
        for y in 0..3u8 {
            for x in 0..5u8 {
                let v = if x == 4 || y == 2 { 250 } else { 10 * x + y };
                data.extend_from_slice(&[v, 0, 0, 255]);
            }
        }
        let out = box_downsample_rgba8(&level(5, 3, data));
        assert_eq!((out.width, out.height), (2, 1));
        // (0 + 10 + 1 + 11 + 2) >> 2 = 6; (20 + 30 + 21 + 31 + 2) >> 2 = 26.
        assert_eq!(out.data, vec![6, 0, 0, 255, 26, 0, 0, 255]);
    }

    #[test]
    fn a_side_of_one_repeats_its_texel() {
        let src = level(1, 4, vec![0, 0, 0, 0, 1, 1, 1, 1, 8, 8, 8, 8, 9, 9, 9, 9]);
        let out = box_downsample_rgba8(&src);
        assert_eq!((out.width, out.height), (1, 2));
        // (0 + 0 + 1 + 1 + 2) >> 2 = 1; (8 + 8 + 9 + 9 + 2) >> 2 = 9.
        assert_eq!(out.data, vec![1, 1, 1, 1, 9, 9, 9, 9]);
    }

    #[test]
    fn rgba32f_is_the_exact_mean() {
        let texels: [[f32; 4]; 4] = [
            [1.0, -2.0, 0.5, f32::NAN],
            [2.0, -2.0, 0.25, 1.0],
            [3.0, 6.0, 0.125, 1.0],
            [4.0, 2.0, 0.125, 1.0],
        ];
        let data = texels
            .iter()
            .flatten()
            .flat_map(|f| f.to_le_bytes())
            .collect();
        let out = box_downsample_rgba32f(&level(2, 2, data));
        let f: Vec<f32> = out
            .data
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        // All sums are exact in f32, so the means are exact.
        assert_eq!(&f[..3], &[2.5, 1.0, 0.25]);
        assert!(f[3].is_nan());
    }

    #[test]
    fn snorm_rounds_half_away_from_zero() {
        let b = |v: i8| v as u8;
        // Channel sums -6 (-1.5 -> -2), 6 (1.5 -> 2), -7 (-1.75 -> -2), -512 (-128).
        let src = level(
            2,
            2,
            vec![
                b(-1),
                b(1),
                b(-1),
                b(-128),
                b(-1),
                b(1),
                b(-2),
                b(-128),
                b(-2),
                b(2),
                b(-2),
                b(-128),
                b(-2),
                b(2),
                b(-2),
                b(-128),
            ],
        );
        assert_eq!(
            box_downsample_snorm8(&src).data,
            vec![b(-2), b(2), b(-2), b(-128)]
        );
    }

    #[test]
    fn short_or_empty_levels_do_not_panic() {
        let out = box_downsample_rgba8(&level(4, 4, vec![4; 8]));
        assert_eq!((out.width, out.height, out.data.len()), (2, 2, 16));
        assert_eq!(&out.data[..4], &[2, 2, 2, 2]);
        let out = box_downsample_rgba32f(&level(0, 0, Vec::new()));
        assert_eq!((out.width, out.height, out.data.len()), (1, 1, 16));
        let out = box_downsample_rgba8(&level(u32::MAX, u32::MAX, Vec::new()));
        assert_eq!((out.width, out.height, out.data.len()), (0, 0, 0));
    }

    #[test]
    fn generated_chains() {
        let chain = generate_chain(TexelFormat::Rgba8Unorm, level(5, 3, vec![7; 60]), 0);
        let sizes: Vec<_> = chain.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, vec![(5, 3), (2, 1), (1, 1)]);
        assert!(chain.iter().all(|l| l.data.iter().all(|&v| v == 7)));
        assert_eq!(
            generate_chain(TexelFormat::Rgba8Snorm, level(4, 4, vec![0; 64]), 2).len(),
            2
        );
        assert_eq!(
            generate_chain(TexelFormat::Bc1, level(4, 4, vec![0; 8]), 0).len(),
            1
        );
    }

    #[test]
    fn from_rgba8_builds_the_chain() {
        let t = TextureData::from_rgba8(5, 3, vec![9; 60]).unwrap();
        assert_eq!((t.width(), t.height(), t.level_count()), (5, 3, 3));
        assert_eq!(
            (t.format, t.source.as_str(), t.source_format.as_str()),
            (TexelFormat::Rgba8Unorm, "pixels", "rgba8")
        );
        assert_eq!(
            TextureData::from_rgba8_levels(5, 3, vec![9; 60], 1)
                .unwrap()
                .level_count(),
            1
        );
        assert_eq!(
            TextureData::from_rgba8_levels(5, 3, vec![9; 60], 2)
                .unwrap()
                .level_count(),
            2
        );
        assert_eq!(
            TextureData::from_rgba8_levels(5, 3, vec![9; 60], 99)
                .unwrap()
                .level_count(),
            3
        );
    }

    #[test]
    fn from_rgba32f_stores_little_endian_floats() {
        let t = TextureData::from_rgba32f(1, 2, vec![1.0, 2.0, 3.0, f32::NAN, 3.0, 2.0, 1.0, 0.0])
            .unwrap();
        assert_eq!((t.level_count(), t.source_format.as_str()), (2, "rgba32f"));
        assert_eq!(&t.levels[0].data[..4], &1.0f32.to_le_bytes());
        assert_eq!(&t.levels[1].data[..4], &2.0f32.to_le_bytes());
        assert_eq!(&t.levels[1].data[4..8], &2.0f32.to_le_bytes());
    }

    #[test]
    fn from_levels_checks_the_whole_chain() {
        // Level 0 is exactly MAX_TEXTURE_BYTES, level 1 goes over. (Zeroed allocations that
        // are never written take address space, not memory.)
        let side = 8192;
        let levels = vec![
            level(side, side, vec![0; (side * side * 16) as usize]),
            level(side / 2, side / 2, vec![0; (side * side * 4) as usize]),
        ];
        // No unwrap_err: a wrongly accepted texture would be printed, all 1.25 GiB of it.
        let Err(e) = TextureData::from_levels(TexelFormat::Rgba32Float, levels, "big", "x") else {
            panic!("a chain over MAX_TEXTURE_BYTES was accepted");
        };
        assert!(e.message.contains("MAX_TEXTURE_BYTES"), "{e}");
    }

    #[test]
    fn bad_pixels_are_errors() {
        let e = TextureData::from_rgba8(2, 2, vec![0; 15]).unwrap_err();
        assert_eq!(e.source_name, "pixels");
        assert!(e.message.contains("15 bytes, expected 16"), "{e}");
        let e = TextureData::from_rgba32f(2, 1, vec![0.0; 4]).unwrap_err();
        assert!(e.message.contains("4 floats, expected 8"), "{e}");
        assert!(TextureData::from_rgba8(0, 4, Vec::new()).is_err());
        // Too large: refused before the (empty) data is even looked at.
        let e = TextureData::from_rgba8(20000, 1, Vec::new()).unwrap_err();
        assert!(e.message.contains("MAX_TEXTURE_SIDE"), "{e}");
        let e = TextureData::from_rgba32f_levels(16384, 8192, Vec::new(), 1).unwrap_err();
        assert!(e.message.contains("MAX_TEXTURE_BYTES"), "{e}");
    }
}
