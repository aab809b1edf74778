//! `TargetPool`: transient render targets, allocated once per description, reused across
//! frames, freed when no frame used them for a while.

use crate::render::resources::aged_cache::AgedCache;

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

impl TargetDesc {
    /// A `width x height` target of `format` named `name`.
    pub const fn new(
        name: &'static str,
        width: u32,
        height: u32,
        format: wgpu::TextureFormat,
    ) -> Self {
        Self {
            name,
            width,
            height,
            format,
        }
    }
}

/// Owns transient targets keyed by description; targets of sizes no frame used for
/// [`crate::render::resources::aged_cache::KEEP_FRAMES`] frames are freed.
#[derive(Default)]
pub struct TargetPool {
    targets: AgedCache<TargetDesc, (wgpu::Texture, wgpu::TextureView)>,
}

impl TargetPool {
    /// Starts a frame (frees targets unused for a while).
    pub fn begin_frame(&mut self) {
        self.targets.begin_frame();
    }

    /// The texture for `desc`, created on first use.
    pub fn get(
        &mut self,
        device: &wgpu::Device,
        desc: TargetDesc,
    ) -> (wgpu::Texture, wgpu::TextureView) {
        self.targets.get_or_make(desc, || {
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
    }

    /// How many textures were ever created (stays flat when frames reuse targets).
    pub fn allocations(&self) -> usize {
        self.targets.created()
    }

    /// Targets held now.
    pub fn len(&self) -> usize {
        self.targets.len()
    }

    /// Whether no target is held.
    pub fn is_empty(&self) -> bool {
        self.targets.is_empty()
    }
}
