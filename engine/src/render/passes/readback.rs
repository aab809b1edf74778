//! Copying a texture back to the CPU.

use crate::error::RenderError;
use crate::render::graph::{BufferHandle, RenderGraph, TextureHandle};
use crate::render::resources::aged_cache::AgedCache;

/// A copy of a texture's texels, rows unpadded.
pub struct Readback {
    /// Tightly packed rows (width x bytes per texel each).
    pub data: Vec<u8>,
}

/// Bytes of one row of `width` texels of `bytes_per_texel` bytes, padded to wgpu's copy
/// alignment (what a readback buffer holds per row).
pub(crate) fn padded_row_bytes(width: u32, bytes_per_texel: u32) -> u64 {
    let align = u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    (u64::from(width) * u64::from(bytes_per_texel)).div_ceil(align) * align
}

/// A buffer a texture is copied into, with the padded row pitch wgpu requires.
#[derive(Clone)]
pub struct ReadbackBuffer {
    buffer: wgpu::Buffer,
    width: u32,
    height: u32,
    bytes_per_texel: u32,
    padded_row: u32,
}

impl ReadbackBuffer {
    /// Allocates a buffer for a `width x height` texture with `bytes_per_texel` texels.
    pub fn new(device: &wgpu::Device, width: u32, height: u32, bytes_per_texel: u32) -> Self {
        let row = padded_row_bytes(width, bytes_per_texel);
        // within u32 for every size `check_size` lets through (16384 x 16 bytes a row);
        // u32::MAX otherwise, which the copy's validation then refuses
        let padded_row = u32::try_from(row).unwrap_or(u32::MAX);
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: row.saturating_mul(u64::from(height)),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Self {
            buffer,
            width,
            height,
            bytes_per_texel,
            padded_row,
        }
    }

    /// Records the copy of `texture` into the buffer.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, texture: &wgpu::Texture) {
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
    }

    /// The buffer (a graph resource the readback pass writes).
    pub fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }

    /// Maps the buffer after the GPU finished and returns the unpadded texels (the buffer
    /// is unmapped again, ready for the next frame).
    pub fn finish(&self, device: &wgpu::Device) -> Result<Readback, RenderError> {
        let slice = self.buffer.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let row = (self.width * self.bytes_per_texel) as usize;
        let mut data = Vec::with_capacity(row * self.height as usize);
        {
            let mapped = self
                .buffer
                .get_mapped_range(..)
                .map_err(|e| RenderError::Readback(e.to_string()))?;
            for y in 0..self.height as usize {
                let start = y * self.padded_row as usize;
                data.extend_from_slice(&mapped[start..start + row]);
            }
        }
        self.buffer.unmap();
        Ok(Readback { data })
    }
}

/// Readback buffers kept across frames, one per (slot, size, texel size); sizes no frame
/// used for a while are freed.
#[derive(Default)]
pub struct ReadbackPool {
    buffers: AgedCache<(&'static str, u32, u32, u32), ReadbackBuffer>,
}

impl ReadbackPool {
    /// Starts a frame (frees buffers unused for a while).
    pub fn begin_frame(&mut self) {
        self.buffers.begin_frame();
    }

    /// The buffer of `slot` for a `width x height` texture of `bytes_per_texel` texels.
    pub fn get(
        &mut self,
        device: &wgpu::Device,
        slot: &'static str,
        width: u32,
        height: u32,
        bytes_per_texel: u32,
    ) -> ReadbackBuffer {
        self.buffers
            .get_or_make((slot, width, height, bytes_per_texel), || {
                ReadbackBuffer::new(device, width, height, bytes_per_texel)
            })
    }
}

/// Declares a pass copying `color` into `rb` (imported as buffer `name`); returns the
/// buffer version it writes (the frame's output).
pub fn readback_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pass: &'static str,
    name: &'static str,
    color: TextureHandle,
    rb: &'a ReadbackBuffer,
) -> BufferHandle {
    let sink = graph.import_buffer(name, rb.buffer());
    let mut p = graph.add_pass(pass);
    p.read(color);
    let sink = p.write_buffer(sink);
    p.record(move |ctx| {
        if let Some(texture) = ctx.texture(color) {
            rb.record(ctx.encoder, texture);
        }
    });
    sink
}
