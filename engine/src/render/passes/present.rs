//! The present pass: the colour target copied texel for texel onto a window surface of any
//! format (a shader copy, since surfaces are often BGRA).

use std::collections::HashMap;

use crate::error::RenderError;
use crate::render::shaders::simple_pipeline::{
    fragment_texture_entry, simple_pipeline, SimplePipeline,
};

/// The present shader.
pub const PRESENT_WGSL: &str = include_str!("present.wgsl");

/// Present pipelines, one per surface format.
#[derive(Default)]
pub struct PresentPass {
    pipelines: HashMap<wgpu::TextureFormat, (wgpu::RenderPipeline, wgpu::BindGroupLayout)>,
}

impl PresentPass {
    fn pipeline(
        &mut self,
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
    ) -> Result<&(wgpu::RenderPipeline, wgpu::BindGroupLayout), RenderError> {
        if let std::collections::hash_map::Entry::Vacant(slot) = self.pipelines.entry(format) {
            let built = simple_pipeline(
                device,
                SimplePipeline {
                    label: "present",
                    wgsl: PRESENT_WGSL,
                    entries: &[fragment_texture_entry(0)],
                    buffers: &[],
                    target: wgpu::ColorTargetState::from(format),
                },
            )?;
            slot.insert(built);
        }
        self.pipelines
            .get(&format)
            .ok_or(RenderError::Internal("present pipeline missing"))
    }

    /// Records the copy of `source` onto `target` (same size).
    pub fn record(
        &mut self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        source: &wgpu::TextureView,
        target: &wgpu::TextureView,
        format: wgpu::TextureFormat,
    ) -> Result<(), RenderError> {
        let (pipeline, layout) = self.pipeline(device, format)?;
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("present"),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(source),
            }],
        });
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("present"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.draw(0..3, 0..1);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn present_shader_validates() {
        crate::render::shaders::validate_wgsl(super::PRESENT_WGSL).unwrap();
    }
}
