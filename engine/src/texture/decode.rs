//! BC1/2/3 decoding on the CPU ([`TextureData::decoded`]), for adapters without
//! `TEXTURE_COMPRESSION_BC` (and for BC textures whose level-0 sides are not multiples of
//! 4, which wgpu cannot create as BC textures): every level becomes 8-bit UNORM RGBA
//! through `texpresso`.
//!
//! `texpresso` decodes as the DXT specification reads: 5:6:5 endpoints widened by bit
//! replication (`(r << 3) | (r >> 2)`), the interpolated colours `(2 c0 + c1) / 3`,
//! `(c0 + 2 c1) / 3` (or, in BC1's three-colour mode, `c0 <= c1`, `(c0 + c1) / 2` and
//! transparent black for index 3) rounded down; BC2's 4-bit alpha as `a * 17`; BC3's
//! alpha ramp `((7 - i) a0 + i a1) / 7` (or the 5-step ramp with 0 and 255 when
//! `a0 <= a1`) rounded down. GPUs may differ from this by a unit or so in the
//! interpolated values.
//!
//! A level whose sides are not multiples of 4 is decoded block by block over the padded
//! size and cropped to its own size.

use super::data::{check_size, MipLevel, TexelFormat, TextureData, TextureError};

impl TextureData {
    /// This texture with BC1/2/3 levels decoded to [`TexelFormat::Rgba8Unorm`] (module doc),
    /// every level kept, `source` kept and ` decoded` appended to `source_format`.
    /// Uncompressed textures come back as a copy (same format, levels and names, a new id).
    ///
    /// Errors: the decoded texture would exceed [`super::MAX_TEXTURE_BYTES`] (decoding
    /// multiplies BC1's size by 8 and BC2/3's by 4: a 16384x16384 BC texture with mips does
    /// not fit), or the levels were edited into an inconsistent chain.
    pub fn decoded(&self) -> Result<TextureData, TextureError> {
        let bc = match self.format {
            TexelFormat::Bc1 => texpresso::Format::Bc1,
            TexelFormat::Bc2 => texpresso::Format::Bc2,
            TexelFormat::Bc3 => texpresso::Format::Bc3,
            TexelFormat::Rgba8Unorm | TexelFormat::Rgba8Snorm | TexelFormat::Rgba32Float => {
                return TextureData::from_shaped_levels(
                    self.format,
                    self.shape,
                    self.levels.clone(),
                    self.source.clone(),
                    self.source_format.clone(),
                );
            }
        };
        self.check_decoded_size()?;
        let faces = self.shape.faces() as usize;
        let levels = self
            .levels
            .iter()
            .map(|level| {
                // each face on its own: BC blocks do not run across faces
                let face_bytes = level.data.len() / faces;
                let mut data = Vec::new();
                for face in level.data.chunks(face_bytes.max(1)).take(faces) {
                    let one = MipLevel {
                        width: level.width,
                        height: level.height,
                        data: face.to_vec(),
                    };
                    data.extend(decode_level(bc, &one).data);
                }
                MipLevel {
                    width: level.width,
                    height: level.height,
                    data,
                }
            })
            .collect();
        TextureData::from_shaped_levels(
            TexelFormat::Rgba8Unorm,
            self.shape,
            levels,
            self.source.clone(),
            format!("{} decoded", self.source_format),
        )
    }
}

impl TextureData {
    /// Checks, before anything is allocated, that the levels still form a chain (the fields
    /// are public) and that the decoded chain fits the limits.
    fn check_decoded_size(&self) -> Result<(), TextureError> {
        let Some(first) = self.levels.first() else {
            return Ok(()); // from_levels names the missing levels
        };
        let (format, count) = (TexelFormat::Rgba8Unorm, self.level_count());
        check_size(&self.source, first.width, first.height, format, count)?;
        let faces = u64::from(self.shape.faces());
        let (mut w, mut h, mut bytes) = (first.width, first.height, 0u64);
        for _ in 0..count {
            bytes += format.level_bytes(w, h) * faces;
            (w, h) = ((w / 2).max(1), (h / 2).max(1));
        }
        if bytes > super::MAX_TEXTURE_BYTES {
            let message = format!(
                "decoded, its {bytes} bytes would exceed the texture budget of {} (MAX_TEXTURE_BYTES)",
                super::MAX_TEXTURE_BYTES
            );
            return Err(TextureError::new(&self.source, message));
        }
        let (mut w, mut h) = (first.width, first.height);
        for (i, level) in self.levels.iter().enumerate() {
            if (level.width, level.height) != (w, h) {
                let message = format!(
                    "mip level {i} is {}x{}, expected {w}x{h}",
                    level.width, level.height
                );
                return Err(TextureError::new(&self.source, message));
            }
            (w, h) = ((w / 2).max(1), (h / 2).max(1));
        }
        Ok(())
    }
}

/// One BC level as RGBA8, `width * height * 4` bytes. Blocks missing from a short level
/// decode as zero blocks (no panic).
fn decode_level(bc: texpresso::Format, level: &MipLevel) -> MipLevel {
    let (width, height) = (level.width as usize, level.height as usize);
    let block_bytes = bc.block_size();
    let blocks_wide = width.div_ceil(4);
    let zero_block = [0u8; 16];
    let mut out = vec![0u8; width * height * 4];
    for by in 0..height.div_ceil(4) {
        for bx in 0..blocks_wide {
            let at = (by * blocks_wide + bx) * block_bytes;
            let block = level
                .data
                .get(at..at + block_bytes)
                .unwrap_or(&zero_block[..block_bytes]);
            let texels = bc.decompress_block(block);
            for (k, texel) in texels.iter().enumerate() {
                let (x, y) = (4 * bx + k % 4, 4 * by + k / 4);
                if x < width && y < height {
                    let o = 4 * (y * width + x);
                    out[o..o + 4].copy_from_slice(texel);
                }
            }
        }
    }
    MipLevel {
        width: level.width,
        height: level.height,
        data: out,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A BC1 block: endpoints `c0`, `c1` (5:6:5) and one index byte per row.
    fn bc1(c0: u16, c1: u16, rows: [u8; 4]) -> [u8; 8] {
        let [a, b] = c0.to_le_bytes();
        let [c, d] = c1.to_le_bytes();
        [a, b, c, d, rows[0], rows[1], rows[2], rows[3]]
    }

    fn one_block(format: TexelFormat, block: &[u8]) -> Vec<u8> {
        let levels = vec![MipLevel {
            width: 4,
            height: 4,
            data: block.to_vec(),
        }];
        let t = TextureData::from_levels(format, levels, "t.dds", "DDS").unwrap();
        let d = t.decoded().unwrap();
        assert_eq!(
            (d.format, d.source.as_str(), d.source_format.as_str()),
            (TexelFormat::Rgba8Unorm, "t.dds", "DDS decoded")
        );
        d.levels[0].data.clone()
    }

    /// Texel `k` (row-major in the block) of decoded data.
    fn texel(data: &[u8], k: usize) -> [u8; 4] {
        [
            data[4 * k],
            data[4 * k + 1],
            data[4 * k + 2],
            data[4 * k + 3],
        ]
    }

    #[test]
    fn bc1_four_colour_mode() {
        // Rows use index 0, 1, 2, 3 in turn.
        let d = one_block(
            TexelFormat::Bc1,
            &bc1(0xf800, 0x001f, [0x00, 0x55, 0xaa, 0xff]),
        );
        assert_eq!(texel(&d, 0), [255, 0, 0, 255]);
        assert_eq!(texel(&d, 7), [0, 0, 255, 255]);
        // (2 * 255 + 0) / 3 = 170, (255 + 0) / 3 = 85.
        assert_eq!(texel(&d, 8), [170, 0, 85, 255]);
        assert_eq!(texel(&d, 15), [85, 0, 170, 255]);
    }

    #[test]
    fn bc1_three_colour_mode_has_transparent_black() {
        let d = one_block(
            TexelFormat::Bc1,
            &bc1(0x001f, 0xf800, [0x00, 0x55, 0xaa, 0xff]),
        );
        assert_eq!(texel(&d, 0), [0, 0, 255, 255]);
        assert_eq!(texel(&d, 4), [255, 0, 0, 255]);
        // (255 + 0) / 2 = 127.
        assert_eq!(texel(&d, 8), [127, 0, 127, 255]);
        assert_eq!(texel(&d, 12), [0, 0, 0, 0]);
    }

    #[test]
    fn bc2_explicit_alpha() {
        let mut block = [0u8; 16];
        block[0] = 0x8f; // texel 0 alpha 15 -> 255, texel 1 alpha 8 -> 136
        block[8..].copy_from_slice(&bc1(0x07e0, 0x0000, [0; 4]));
        let d = one_block(TexelFormat::Bc2, &block);
        assert_eq!(
            (texel(&d, 0), texel(&d, 1), texel(&d, 2)),
            ([0, 255, 0, 255], [0, 255, 0, 136], [0, 255, 0, 0])
        );
    }

    #[test]
    fn bc3_alpha_ramps() {
        // Alpha 255 -> 0 in 7 steps: texels 0..8 take indices 0..8, texels 8..16 index 1.
        let indices: u32 = (0..8).fold(0, |acc, i| acc | (i << (3 * i)));
        let mut block = [0u8; 16];
        block[0] = 255;
        block[2..5].copy_from_slice(&indices.to_le_bytes()[..3]);
        block[5..8].copy_from_slice(&0b001_001_001_001_001_001_001_001u32.to_le_bytes()[..3]);
        block[8..].copy_from_slice(&bc1(0xf800, 0xf800, [0; 4]));
        let d = one_block(TexelFormat::Bc3, &block);
        let alphas: Vec<u8> = (0..16).map(|k| texel(&d, k)[3]).collect();
        // ((7 - i) * 255) / 7 rounded down for i = 1..6.
        assert_eq!(alphas[..8], [255, 0, 218, 182, 145, 109, 72, 36]);
        assert!(alphas[8..].iter().all(|&a| a == 0));
        assert_eq!(texel(&d, 0)[..3], [255, 0, 0]);
        // a0 <= a1: the 5-step ramp, then 0 and 255.
        block[0] = 0;
        block[1] = 255;
        let d = one_block(TexelFormat::Bc3, &block);
        let alphas: Vec<u8> = (0..8).map(|k| texel(&d, k)[3]).collect();
        assert_eq!(alphas, [0, 255, 51, 102, 153, 204, 0, 255]);
    }

    #[test]
    fn sides_that_are_not_multiples_of_four_are_cropped() {
        // 6x5: 2x2 blocks, each one solid colour; then 3x2 (1 block) and 1x1 (1 block).
        let colours = [0xf800u16, 0x07e0, 0x001f, 0xffff];
        let level0: Vec<u8> = colours.iter().flat_map(|&c| bc1(c, 0, [0; 4])).collect();
        let levels = vec![
            MipLevel {
                width: 6,
                height: 5,
                data: level0,
            },
            MipLevel {
                width: 3,
                height: 2,
                data: bc1(0x001f, 0, [0; 4]).to_vec(),
            },
            MipLevel {
                width: 1,
                height: 1,
                data: bc1(0xffff, 0, [0; 4]).to_vec(),
            },
        ];
        let t = TextureData::from_levels(TexelFormat::Bc1, levels, "t.dds", "DDS DXT1").unwrap();
        let d = t.decoded().unwrap();
        let sizes: Vec<_> = d
            .levels
            .iter()
            .map(|l| (l.width, l.height, l.data.len()))
            .collect();
        assert_eq!(sizes, [(6, 5, 120), (3, 2, 24), (1, 1, 4)]);
        let at = |x: usize, y: usize| texel(&d.levels[0].data, y * 6 + x);
        assert_eq!(
            (at(3, 3), at(4, 0), at(0, 4), at(5, 4)),
            (
                [255, 0, 0, 255],
                [0, 255, 0, 255],
                [0, 0, 255, 255],
                [255; 4]
            )
        );
        assert_eq!(d.levels[1].data, [0, 0, 255, 255].repeat(6));
    }

    #[test]
    fn uncompressed_textures_are_copied() {
        let t = TextureData::from_rgba8(2, 2, vec![5; 16]).unwrap();
        let d = t.decoded().unwrap();
        assert_eq!(
            (d.format, &d.levels, d.source_format.as_str()),
            (t.format, &t.levels, "rgba8")
        );
        assert_ne!(d.id(), t.id());
    }

    #[test]
    fn edited_levels_do_not_panic() {
        let levels = vec![MipLevel {
            width: 8,
            height: 4,
            data: vec![0; 32],
        }];
        let mut t =
            TextureData::from_levels(TexelFormat::Bc3, levels, "t.dds", "DDS DXT5").unwrap();
        t.levels[0].data.truncate(3);
        let d = t.decoded().unwrap();
        assert_eq!(d.levels[0].data.len(), 8 * 4 * 4);
        // A level edited to a huge size is refused before its texels are allocated.
        t.levels.push(MipLevel {
            width: u32::MAX,
            height: u32::MAX,
            data: Vec::new(),
        });
        let e = t.decoded().unwrap_err();
        assert!(
            e.message
                .contains("mip level 1 is 4294967295x4294967295, expected 4x2"),
            "{e}"
        );
        t.levels.clear();
        assert!(t.decoded().unwrap_err().message.contains("no mip levels"));
    }

    #[test]
    fn too_large_when_decoded() {
        // 1.25 GiB decoded; the (untouched, zeroed) BC1 levels take 160 MiB of address space.
        let levels = vec![
            MipLevel {
                width: 16384,
                height: 16384,
                data: vec![0; 16384 * 16384 / 2],
            },
            MipLevel {
                width: 8192,
                height: 8192,
                data: vec![0; 8192 * 8192 / 2],
            },
        ];
        let t = TextureData::from_levels(TexelFormat::Bc1, levels, "big.dds", "DDS DXT1").unwrap();
        let Err(e) = t.decoded() else {
            panic!("a decoded texture over MAX_TEXTURE_BYTES was accepted");
        };
        assert!(
            e.to_string().starts_with("big.dds: ") && e.message.contains("MAX_TEXTURE_BYTES"),
            "{e}"
        );
    }
}
