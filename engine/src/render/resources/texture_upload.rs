//! Uploading a texture to the GPU for the texture cache: the wgpu format and levels it
//! uploads as (its own, decoded BC or RGBA16F), the texture (six array layers for a cube,
//! drawable for a render target) and its views.

use std::borrow::Cow;

use super::texture_cache::TextureCaps;
use crate::texture::{MipLevel, TexelFormat, TextureData};

/// The wgpu format and the levels a texture uploads as: its own levels where the device
/// samples its format, converted ones (decoded BC, RGBA16F) otherwise.
pub(super) fn gpu_levels(
    t: &TextureData,
    caps: TextureCaps,
    force_cpu_decode: bool,
) -> Result<(wgpu::TextureFormat, Cow<'_, [MipLevel]>), crate::texture::TextureError> {
    use wgpu::TextureFormat as F;
    let blocks_whole = t.width().is_multiple_of(4) && t.height().is_multiple_of(4);
    let own = Cow::Borrowed(t.levels.as_slice());
    Ok(match t.format {
        TexelFormat::Rgba8Unorm => (F::Rgba8Unorm, own),
        TexelFormat::Rgba8Snorm => (F::Rgba8Snorm, own),
        TexelFormat::Rgba32Float if caps.float32_filterable => (F::Rgba32Float, own),
        TexelFormat::Rgba32Float => (F::Rgba16Float, Cow::Owned(half_levels(t))),
        TexelFormat::Bc1 | TexelFormat::Bc2 | TexelFormat::Bc3
            if caps.bc && !force_cpu_decode && blocks_whole =>
        {
            let f = match t.format {
                TexelFormat::Bc1 => F::Bc1RgbaUnorm,
                TexelFormat::Bc2 => F::Bc2RgbaUnorm,
                _ => F::Bc3RgbaUnorm,
            };
            (f, own)
        }
        TexelFormat::Bc1 | TexelFormat::Bc2 | TexelFormat::Bc3 => {
            (F::Rgba8Unorm, Cow::Owned(t.decoded()?.levels))
        }
    })
}

/// RGBA32F levels as RGBA16F bytes (round to nearest even).
pub(super) fn half_levels(t: &TextureData) -> Vec<MipLevel> {
    t.levels
        .iter()
        .map(|l| MipLevel {
            width: l.width,
            height: l.height,
            data: l
                .data
                .chunks_exact(4)
                .flat_map(|c| {
                    let f = f32::from_le_bytes([c[0], c[1], c[2], c[3]]);
                    half::f16::from_f32(f).to_le_bytes()
                })
                .collect(),
        })
        .collect()
}

/// A view of `texture` from level `lod` to its last (a cube view of a six-layer texture).
/// `lod` is a level of the texture: `Texture::with_lod` caps it at the last one, and the
/// upload keeps every level.
pub(super) fn view_from(texture: &wgpu::Texture, lod: u32) -> wgpu::TextureView {
    debug_assert!(lod < texture.mip_level_count(), "LOD {lod} past the levels");
    let cube = texture.depth_or_array_layers() == 6;
    texture.create_view(&wgpu::TextureViewDescriptor {
        base_mip_level: lod,
        dimension: cube.then_some(wgpu::TextureViewDimension::Cube),
        ..Default::default()
    })
}

/// Creates a texture with `levels` of `faces` images each (1, or 6 for a cube: array
/// layers in D3D9's face order) and uploads them; a render target can also be drawn.
pub(super) fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    format: wgpu::TextureFormat,
    levels: &[MipLevel],
    (faces, label, render_target): (u32, &str, bool),
) -> wgpu::Texture {
    let attachment = if render_target {
        wgpu::TextureUsages::RENDER_ATTACHMENT
    } else {
        wgpu::TextureUsages::empty()
    };
    let (w, h) = (levels[0].width, levels[0].height);
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: faces,
        },
        mip_level_count: levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST | attachment,
        view_formats: &[],
    });
    let (bw, bh) = format.block_dimensions();
    let block_bytes = format.block_copy_size(None).unwrap_or(4);
    for (mip, level) in levels.iter().enumerate() {
        let (cols, rows) = (level.width.div_ceil(bw), level.height.div_ceil(bh));
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: mip as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &level.data,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(cols * block_bytes),
                rows_per_image: Some(rows),
            },
            // the physical size: a whole number of blocks; the faces one after the other
            wgpu::Extent3d {
                width: cols * bw,
                height: rows * bh,
                depth_or_array_layers: faces,
            },
        );
    }
    texture
}

#[cfg(test)]
mod tests {
    use super::*;
    use wgpu::TextureFormat as F;

    /// One level of `format`, `w` x `h`, zero-filled.
    fn texture(format: TexelFormat, w: u32, h: u32, data: Vec<u8>) -> TextureData {
        let data = if data.is_empty() {
            vec![0; format.level_bytes(w, h) as usize]
        } else {
            data
        };
        let level = MipLevel {
            width: w,
            height: h,
            data,
        };
        TextureData::from_levels(format, vec![level], "pixels", "test").unwrap()
    }

    fn caps(bc: bool, float32_filterable: bool) -> TextureCaps {
        TextureCaps {
            bc,
            border: true,
            float32_filterable,
            max_side: 16384,
        }
    }

    /// Each format's upload form by hand: RGBA8 as it is; RGBA32F as it is where the
    /// device filters it, else RGBA16F rounded; BC compressed only with the device's
    /// feature, without the forced decode and with level 0 whole blocks on both sides.
    #[test]
    fn formats_upload_as_the_device_allows() {
        let all = caps(true, true);
        for (format, want) in [
            (TexelFormat::Rgba8Unorm, F::Rgba8Unorm),
            (TexelFormat::Rgba8Snorm, F::Rgba8Snorm),
            (TexelFormat::Rgba32Float, F::Rgba32Float),
            (TexelFormat::Bc1, F::Bc1RgbaUnorm),
            (TexelFormat::Bc2, F::Bc2RgbaUnorm),
            (TexelFormat::Bc3, F::Bc3RgbaUnorm),
        ] {
            let t = texture(format, 8, 8, Vec::new());
            let (f, levels) = gpu_levels(&t, all, false).unwrap();
            assert_eq!(f, want, "{format:?}");
            assert!(
                matches!(levels, Cow::Borrowed(_)),
                "{format:?}: its own levels"
            );
        }
        for (w, h, bc, force, want) in [
            (8, 8, false, false, F::Rgba8Unorm),
            (8, 8, true, true, F::Rgba8Unorm),
            (8, 6, true, false, F::Rgba8Unorm),
            (6, 8, true, false, F::Rgba8Unorm),
            (4, 4, true, false, F::Bc1RgbaUnorm),
        ] {
            let t = texture(TexelFormat::Bc1, w, h, Vec::new());
            let (f, levels) = gpu_levels(&t, caps(bc, true), force).unwrap();
            assert_eq!(f, want, "BC1 {w}x{h} bc {bc} forced {force}");
            if want == F::Rgba8Unorm {
                assert_eq!(levels[0].data.len() as u32, 4 * w * h, "decoded");
            }
        }
    }

    /// RGBA32F without FLOAT32_FILTERABLE: RGBA16F, round to nearest even: 1 + 3 x 2^-11
    /// lies halfway between 0x3c01 and 0x3c02 and goes to the even one (truncation gives
    /// 0x3c01); 1/3 to 0x3555 = 0.333251953125.
    #[test]
    fn float_texels_become_half_floats_without_float32_filtering() {
        let texels: Vec<u8> = [1.0f32, -2.0, 1.0 + 3.0 / 2048.0, 1.0 / 3.0]
            .iter()
            .flat_map(|f| f.to_le_bytes())
            .collect();
        let t = texture(TexelFormat::Rgba32Float, 1, 1, texels);
        let (f, levels) = gpu_levels(&t, caps(true, false), false).unwrap();
        assert_eq!(f, F::Rgba16Float);
        let want: Vec<u8> = [0x3c00u16, 0xc000, 0x3c02, 0x3555]
            .iter()
            .flat_map(|h| h.to_le_bytes())
            .collect();
        assert_eq!(levels[0].data, want);
        assert_eq!((levels[0].width, levels[0].height), (1, 1));
    }
}
