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
pub(super) fn view_from(texture: &wgpu::Texture, lod: u32) -> wgpu::TextureView {
    let cube = texture.depth_or_array_layers() == 6;
    texture.create_view(&wgpu::TextureViewDescriptor {
        base_mip_level: lod.min(texture.mip_level_count() - 1),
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
