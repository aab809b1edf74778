//! Copying a texture back to the CPU.

use crate::error::RenderError;

/// A copy of a texture's texels, rows unpadded.
pub struct Readback {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Bytes per texel.
    pub bytes_per_texel: u32,
    /// Tightly packed rows.
    pub data: Vec<u8>,
}

/// A buffer a texture is copied into, with the padded row pitch wgpu requires.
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
        let unpadded = width * bytes_per_texel;
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded_row = unpadded.div_ceil(align) * align;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: (padded_row * height) as u64,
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

    /// Maps the buffer after the GPU finished and returns the unpadded texels.
    pub fn finish(self, device: &wgpu::Device) -> Result<Readback, RenderError> {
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
        Ok(Readback {
            width: self.width,
            height: self.height,
            bytes_per_texel: self.bytes_per_texel,
            data,
        })
    }
}
