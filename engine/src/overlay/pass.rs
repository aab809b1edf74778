//! The overlay's GPU pass: [`super::layout`]'s triangles drawn over the colour target.

use wgpu::util::DeviceExt;

use super::{layout, Font, OverlayText};
use crate::error::RenderError;
use crate::render::simple_pipeline::{simple_pipeline, SimplePipeline};

/// The overlay shader.
pub const OVERLAY_WGSL: &str = include_str!("overlay.wgsl");

/// Pipeline and buffers of the overlay pass.
pub struct OverlayPass {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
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
                entry: wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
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
        Ok(Self { pipeline, layout })
    }

    /// Lays out and uploads `text` for a `width x height` target.
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        font: &Font,
        text: &OverlayText,
        width: u32,
        height: u32,
    ) -> Option<PreparedOverlay> {
        let tris = layout(font, text);
        if tris.is_empty() {
            return None;
        }
        let raw: Vec<f32> = tris
            .iter()
            .flat_map(|(p, c)| [p[0], p[1], c[0], c[1], c[2], c[3]])
            .collect();
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("overlay vertices"),
            contents: bytemuck::cast_slice(&raw),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let size = [width as f32, height as f32, 0.0, 0.0];
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("overlay viewport"),
            contents: bytemuck::cast_slice(&size),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("overlay"),
            layout: &self.layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            }],
        });
        Some(PreparedOverlay {
            vertices,
            count: tris.len() as u32,
            bind_group,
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
