//! `TargetPool`: transient render targets, allocated once per description and reused
//! across frames.

use std::collections::HashMap;

/// What a transient target is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TargetDesc {
    /// Graph resource name (also the label).
    pub name: &'static str,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Texel format.
    pub format: wgpu::TextureFormat,
}

/// Owns transient targets keyed by description.
#[derive(Default)]
pub struct TargetPool {
    targets: HashMap<TargetDesc, (wgpu::Texture, wgpu::TextureView)>,
    allocations: usize,
}

impl TargetPool {
    /// The texture for `desc`, created on first use.
    pub fn get(
        &mut self,
        device: &wgpu::Device,
        desc: TargetDesc,
    ) -> (wgpu::Texture, wgpu::TextureView) {
        let allocations = &mut self.allocations;
        self.targets
            .entry(desc)
            .or_insert_with(|| {
                *allocations += 1;
                let texture = device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(desc.name),
                    size: wgpu::Extent3d {
                        width: desc.width,
                        height: desc.height,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: desc.format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                        | wgpu::TextureUsages::COPY_SRC
                        | wgpu::TextureUsages::TEXTURE_BINDING,
                    view_formats: &[],
                });
                let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
                (texture, view)
            })
            .clone()
    }

    /// How many textures were ever created (stays flat when frames reuse targets).
    pub fn allocations(&self) -> usize {
        self.allocations
    }
}
