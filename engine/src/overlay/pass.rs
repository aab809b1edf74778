//! The overlay's GPU pass: [`super::layout`]'s triangles drawn over the colour target.

use super::{layout, Font, OverlayText};
use crate::error::RenderError;
use crate::render::resources::grow_buffer::GrowBuffer;
use crate::render::shaders::simple_pipeline::{simple_pipeline, SimplePipeline};

/// The overlay shader.
pub const OVERLAY_WGSL: &str = include_str!("overlay.wgsl");

/// Pipeline and buffers of the overlay pass (kept across frames: a frame writes its
/// vertices and viewport into them, growing the vertex buffer when the text needs more).
pub struct OverlayPass {
    pipeline: wgpu::RenderPipeline,
    vertices: GrowBuffer,
    uniform: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    scratch: Vec<f32>,
}

/// One frame's overlay, uploaded.
pub struct PreparedOverlay {
    vertices: wgpu::Buffer,
    count: u32,
    bind_group: wgpu::BindGroup,
}

impl OverlayPass {
    /// Builds the pipeline for `format`.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Result<Self, RenderError> {
        let attributes = wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x4];
        let (pipeline, layout) = simple_pipeline(
            device,
            SimplePipeline {
                label: "overlay",
                wgsl: OVERLAY_WGSL,
                entries: &[wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                }],
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: 24,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &attributes,
                })],
                target: wgpu::ColorTargetState {
                    format,
                    blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                },
            },
        )?;
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("overlay viewport"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("overlay"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            }],
        });
        let vertices = GrowBuffer::new(
            device,
            "overlay vertices",
            64 * 1024,
            wgpu::BufferUsages::VERTEX,
        );
        Ok(Self {
            pipeline,
            vertices,
            uniform,
            bind_group,
            scratch: Vec::new(),
        })
    }

    /// Lays out and uploads `text` for a `width x height` target (into the kept buffers).
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        font: &Font,
        text: &OverlayText,
        width: u32,
        height: u32,
    ) -> Option<PreparedOverlay> {
        let tris = layout(font, text);
        if tris.is_empty() {
            return None;
        }
        self.scratch.clear();
        self.scratch.extend(
            tris.iter()
                .flat_map(|(p, c)| [p[0], p[1], c[0], c[1], c[2], c[3]]),
        );
        let bytes: &[u8] = bytemuck::cast_slice(&self.scratch);
        self.vertices.reserve(device, bytes.len() as u64);
        queue.write_buffer(&self.vertices.buffer, 0, bytes);
        let size = [width as f32, height as f32, 0.0, 0.0];
        queue.write_buffer(&self.uniform, 0, bytemuck::cast_slice(&size));
        Some(PreparedOverlay {
            vertices: self.vertices.buffer.clone(),
            count: tris.len() as u32,
            bind_group: self.bind_group.clone(),
        })
    }

    /// Draws a prepared overlay into `target` (loading what is there).
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        overlay: &PreparedOverlay,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("overlay"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &overlay.bind_group, &[]);
        pass.set_vertex_buffer(0, overlay.vertices.slice(..));
        pass.draw(0..overlay.count, 0..1);
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn overlay_shader_validates() {
        crate::render::shaders::validate_wgsl(super::OVERLAY_WGSL).unwrap();
    }
}
