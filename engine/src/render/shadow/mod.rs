//! Shadow maps as render-graph passes (`crate::shadow` for the semantics): [`plan`] picks
//! the lights and their cameras, [`views`] extracts and prepares each light's casters (their
//! own vertex programs, depth only) and declares one depth pass per kept map, writing a
//! layer of one `Depth32Float` 2D array the main pass reads. A map whose light reaches no
//! visible receiver, or whose frustum holds no caster, is culled with its pass; a frame
//! without any allocates nothing and its receivers draw today's pipelines (`SHADOWS` off).

pub mod plan;
pub(crate) mod views;

use crate::error::RenderError;

/// The shadow maps' depth format (sampled with comparisons).
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Bytes of the largest array the settings allow: [`crate::shadow::MAX_SHADOWED_LIGHTS`]
/// layers (a power of two) of the largest map, 4 bytes a texel (8 x 4096^2 x 4 = 512 MiB).
pub const LARGEST_ARRAY_BYTES: u64 = (crate::shadow::MAX_SHADOWED_LIGHTS as u64)
    .next_power_of_two()
    * (*crate::shadow::MAP_SIZES.end() as u64).pow(2)
    * 4;

// The largest array alone fits the target memory budget (which bounds one frame's
// transient targets; the array persists apart), so [`ShadowMaps::ensure`] checks only the
// device's limits at run time.
const _: () = assert!(LARGEST_ARRAY_BYTES <= crate::render::TARGET_MEMORY_BUDGET);

/// The array of maps of the kept lights.
struct ShadowArray {
    size: u32,
    layers: u32,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    layer_views: Vec<wgpu::TextureView>,
}

/// The shadow maps' GPU side: a 1 x 1 dummy (bound where no map is read), the array of the
/// kept maps (grown on demand, in powers of two of layers), the comparison sampler.
pub(crate) struct ShadowMaps {
    dummy: wgpu::TextureView,
    sampler: wgpu::Sampler,
    array: Option<ShadowArray>,
    /// Bumped whenever the array is replaced (bind groups holding the old one rebuild).
    generation: u64,
}

impl ShadowMaps {
    pub(crate) fn new(device: &wgpu::Device) -> Self {
        let dummy = device
            .create_texture(&array_desc("shadow dummy", 1, 1))
            .create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                ..Default::default()
            });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow compare"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        Self {
            dummy,
            sampler,
            array: None,
            generation: 1,
        }
    }

    /// Makes room for `count` maps of `size` texels per side, checked against the device's
    /// limits before anything is allocated. The callers check the settings first, so
    /// `size` is within [`crate::shadow::MAP_SIZES`] and `count` at most
    /// [`crate::shadow::MAX_SHADOWED_LIGHTS`]: the array then fits the target memory budget
    /// ([`LARGEST_ARRAY_BYTES`]).
    pub(crate) fn ensure(
        &mut self,
        device: &wgpu::Device,
        size: u32,
        count: u32,
    ) -> Result<(), RenderError> {
        debug_assert!(
            crate::shadow::MAP_SIZES.contains(&size)
                && count as usize <= crate::shadow::MAX_SHADOWED_LIGHTS,
            "{count} maps of {size}"
        );
        if self
            .array
            .as_ref()
            .is_some_and(|a| a.size == size && a.layers >= count)
        {
            return Ok(());
        }
        let layers = count.next_power_of_two();
        let limits = device.limits();
        if size > limits.max_texture_dimension_2d || layers > limits.max_texture_array_layers {
            return Err(RenderError::ShadowMaps(format!(
                "{layers} shadow maps of {size} x {size} exceed the device's limits (max {} \
                 texels per side, {} layers)",
                limits.max_texture_dimension_2d, limits.max_texture_array_layers,
            )));
        }
        let texture = device.create_texture(&array_desc("shadow maps", size, layers));
        let view = texture.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let layer_views = (0..layers)
            .map(|l| {
                texture.create_view(&wgpu::TextureViewDescriptor {
                    label: Some("shadow map layer"),
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: l,
                    array_layer_count: Some(1),
                    ..Default::default()
                })
            })
            .collect();
        self.array = Some(ShadowArray {
            size,
            layers,
            texture,
            view,
            layer_views,
        });
        self.generation += 1;
        Ok(())
    }

    /// What group 0 binds: the array (`real`, once allocated) or the dummy, the sampler,
    /// and a key that changes when the bound view does (0: the dummy).
    pub(crate) fn binding(&self, real: bool) -> (&wgpu::TextureView, &wgpu::Sampler, u64) {
        match (&self.array, real) {
            (Some(a), true) => (&a.view, &self.sampler, self.generation),
            _ => (&self.dummy, &self.sampler, 0),
        }
    }

    /// The texture and the view of layer `layer` (the depth pass's attachment).
    pub(crate) fn layer(&self, layer: u32) -> Option<(&wgpu::Texture, &wgpu::TextureView)> {
        let a = self.array.as_ref()?;
        Some((&a.texture, a.layer_views.get(layer as usize)?))
    }
}

fn array_desc(label: &'static str, size: u32, layers: u32) -> wgpu::TextureDescriptor<'static> {
    wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: layers,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: SHADOW_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    }
}

#[cfg(test)]
mod tests {
    use crate::render::frame::texture_sets::Texturing;
    use crate::render::shaders::{validate_variant, Variant};
    use crate::shader_program::ProgramKind;

    /// Every lit built-in program validates with `SHADOWS` in both lighting modes (per-vertex
    /// mode: `VERTEX_SUMS`), untextured and with 1, 4 and 7 texture stages (7: the most
    /// that leave room for the three sums' varyings).
    #[test]
    fn every_lit_program_validates_with_shadows() {
        let library = crate::ProgramLibrary::new();
        let mut count = 0;
        for (_, source) in library.iter().filter(|(_, s)| s.kind == ProgramKind::Lit) {
            for base in Variant::all() {
                for stages in [0u8, 1, 4, 7] {
                    let variant = Variant {
                        shadows: true,
                        texturing: Texturing {
                            stages,
                            bound: ((1u16 << stages) - 1) as u8,
                            ..Texturing::default()
                        },
                        ..base
                    };
                    validate_variant(source, variant)
                        .unwrap_or_else(|e| panic!("{}: {e}", source.name));
                    count += 1;
                }
            }
        }
        assert!(count >= 16, "{count}");
    }
}
