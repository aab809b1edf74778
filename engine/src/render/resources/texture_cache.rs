//! `TextureCache`: every texture's GPU copy (uploaded once per texture, freed when its last
//! handle goes), one wgpu sampler per distinct wgpu sampler description, the layout of
//! each stage count (group 1: texture at binding `2s`, sampler at `2s + 1`) and one bind
//! group per texture set.
//!
//! Formats: RGBA8 UNORM and SNORM as they are; RGBA32F as Rgba32Float where the adapter
//! filters it (FLOAT32_FILTERABLE), else as Rgba16Float (11-bit mantissa); BC1/2/3 uploaded
//! compressed where the device has TEXTURE_COMPRESSION_BC and level 0 is a whole number of
//! 4x4 blocks (wgpu's rule), else decoded to RGBA8 on the CPU (`force_cpu_decode` takes
//! that path on any adapter, to test that both agree).
//!
//! Sampler mapping (D3D9 -> wgpu): POINT -> Nearest, LINEAR -> Linear; ANISOTROPIC with
//! MAXANISOTROPY > 1 and MIPFILTER LINEAR -> all three filters Linear with that
//! anisotropy clamp (wgpu's only anisotropic form); ANISOTROPIC otherwise -> Linear.
//! MIPFILTER NONE -> nearest mip with the LOD clamped to [0, 0.25] (level 0 only, and
//! minification still chosen when the LOD is positive: Vulkan's documented emulation);
//! MAXMIPLEVEL -> the minimum LOD clamp. WRAP/MIRROR/CLAMP -> Repeat/MirrorRepeat/
//! ClampToEdge; BORDER with a colour wgpu offers -> ClampToBorder; other BORDER colours
//! and MIRRORONCE sample manually (the stage's sampler then goes unused).

use std::sync::{Arc, Weak};

use rustc_hash::FxHashMap;

use super::texture_upload::{gpu_levels, upload, view_from};
use crate::error::RenderError;
use crate::render::frame::texture_sets::{native_border, ExtractedTextureSet};
use crate::sampler::{SamplerStates, TextureAddress, TextureFilter, MAX_TEXTURE_STAGES};
use crate::texture::{MipLevel, TextureData, TextureShape};

/// Frames an unused texture bind group is kept.
pub const KEEP_BIND_GROUPS: u64 = 120;

/// What the device offers for textures.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TextureCaps {
    /// TEXTURE_COMPRESSION_BC is enabled.
    pub bc: bool,
    /// ADDRESS_MODE_CLAMP_TO_BORDER is enabled.
    pub border: bool,
    /// FLOAT32_FILTERABLE is enabled.
    pub float32_filterable: bool,
    /// `max_texture_dimension_2d`.
    pub max_side: u32,
}

impl TextureCaps {
    /// The optional features the engine asks for where the adapter has them.
    pub const WANTED: wgpu::Features = wgpu::Features::TEXTURE_COMPRESSION_BC
        .union(wgpu::Features::ADDRESS_MODE_CLAMP_TO_BORDER)
        .union(wgpu::Features::FLOAT32_FILTERABLE);

    /// The caps of a device.
    pub fn of(device: &wgpu::Device) -> Self {
        let f = device.features();
        Self {
            bc: f.contains(wgpu::Features::TEXTURE_COMPRESSION_BC),
            border: f.contains(wgpu::Features::ADDRESS_MODE_CLAMP_TO_BORDER),
            float32_filterable: f.contains(wgpu::Features::FLOAT32_FILTERABLE),
            max_side: device.limits().max_texture_dimension_2d,
        }
    }
}

/// The wgpu sampler of a stage, by value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct SamplerKey {
    address: [wgpu::AddressMode; 3],
    mag: wgpu::FilterMode,
    min: wgpu::FilterMode,
    mip: wgpu::MipmapFilterMode,
    /// LOD clamp as f32 bits (min, max).
    lod: [u32; 2],
    anisotropy: u16,
    border: Option<wgpu::SamplerBorderColor>,
}

/// One resident texture.
struct GpuTexture {
    data: Weak<TextureData>,
    texture: wgpu::Texture,
    /// Views by texture LOD (the first level they show): 0 shows every level.
    views: FxHashMap<u32, wgpu::TextureView>,
}

/// What one stage binds: texture id (0: the dummy), texture LOD, sampler.
type StageBinding = (u64, u32, SamplerKey);

/// The cache (see the module docs).
pub struct TextureCache {
    caps: TextureCaps,
    /// Decode BC on the CPU even where the device samples it.
    pub force_cpu_decode: bool,
    textures: FxHashMap<u64, GpuTexture>,
    samplers: FxHashMap<SamplerKey, wgpu::Sampler>,
    /// Bind groups by their stages, with the frame each was last used in.
    bind_groups: FxHashMap<Vec<StageBinding>, (wgpu::BindGroup, u64)>,
    frame: u64,
    /// Group-1 layouts by (stage count, cube-stage bits), made on first use.
    layouts: FxHashMap<(u8, u8), wgpu::BindGroupLayout>,
    dummy: wgpu::TextureView,
    uploads: usize,
    bind_groups_made: usize,
}

impl TextureCache {
    /// An empty cache for `device`, with a 1x1 white dummy texture for unbound stages below
    /// the last bound one.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        let white = MipLevel {
            width: 1,
            height: 1,
            data: vec![255; 4],
        };
        let dummy = upload(
            device,
            queue,
            wgpu::TextureFormat::Rgba8Unorm,
            &[white],
            (1, "unbound stage", false),
        )
        .create_view(&wgpu::TextureViewDescriptor::default());
        Self {
            caps: TextureCaps::of(device),
            force_cpu_decode: false,
            textures: FxHashMap::default(),
            samplers: FxHashMap::default(),
            bind_groups: FxHashMap::default(),
            frame: 0,
            layouts: FxHashMap::default(),
            dummy,
            uploads: 0,
            bind_groups_made: 0,
        }
    }

    /// The device's texture caps.
    pub fn caps(&self) -> TextureCaps {
        self.caps
    }

    /// The group-1 layout of `stages` stages (1..=8) whose stages in `cube` (bit `s`: stage
    /// `s`) bind cube textures, made on first use.
    pub fn layout(
        &mut self,
        device: &wgpu::Device,
        stages: u8,
        cube: u8,
    ) -> &wgpu::BindGroupLayout {
        let n = stages.clamp(1, MAX_TEXTURE_STAGES as u8);
        self.layouts
            .entry((n, cube))
            .or_insert_with(|| stage_layout(device, n as usize, cube))
    }

    /// Textures uploaded so far (a shared texture counts once).
    pub fn uploads(&self) -> usize {
        self.uploads
    }

    /// Textures resident now.
    pub fn resident(&self) -> usize {
        self.textures.len()
    }

    /// Bind groups held now.
    pub fn bind_groups(&self) -> usize {
        self.bind_groups.len()
    }

    /// Bind groups made so far.
    pub fn bind_groups_made(&self) -> usize {
        self.bind_groups_made
    }

    /// Forgets every resident texture and bind group (they upload again on next use).
    pub fn clear(&mut self) {
        self.textures.clear();
        self.bind_groups.clear();
    }

    /// Starts a frame: forgets textures no handle holds any more, the bind groups that
    /// used them, and bind groups no frame used for [`KEEP_BIND_GROUPS`] frames (states
    /// animated from Rust make a new one each frame).
    pub fn prune(&mut self) {
        self.frame += 1;
        self.textures.retain(|_, t| t.data.strong_count() > 0);
        let (live, frame) = (&self.textures, self.frame);
        self.bind_groups.retain(|key, (_, last)| {
            frame - *last <= KEEP_BIND_GROUPS
                && key
                    .iter()
                    .all(|(id, _, _)| *id == 0 || live.contains_key(id))
        });
    }

    /// The bind group of a texture set (uploading its textures on first use).
    pub fn bind_group(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        set: &ExtractedTextureSet,
    ) -> Result<wgpu::BindGroup, RenderError> {
        let count = set.stage_count() as usize;
        let mut cube = 0u8;
        let mut key = Vec::with_capacity(count);
        for s in 0..count as u32 {
            match set.stages.iter().find(|st| st.stage == s) {
                Some(st) => {
                    self.ensure(device, queue, &st.texture, st.lod)?;
                    let levels = st.texture.level_count().saturating_sub(st.lod).max(1);
                    let is_cube = st.texture.shape == TextureShape::Cube;
                    cube |= u8::from(is_cube) << s;
                    let mut sampler = sampler_key(&st.sampler, (levels, st.lod), self.caps.border);
                    if is_cube {
                        // address modes do not apply to cube maps (Wine's test_cube_wrap)
                        sampler.address = [wgpu::AddressMode::ClampToEdge; 3];
                        sampler.border = None;
                    }
                    key.push((st.texture.id(), st.lod, sampler));
                }
                None => {
                    let sampler = sampler_key(&SamplerStates::default(), (1, 0), false);
                    key.push((0, 0, sampler));
                }
            }
        }
        if let Some((group, last)) = self.bind_groups.get_mut(&key) {
            *last = self.frame;
            return Ok(group.clone());
        }
        for (_, _, k) in &key {
            self.samplers
                .entry(*k)
                .or_insert_with(|| make_sampler(device, k));
        }
        let mut entries = Vec::with_capacity(2 * count);
        for (s, (id, lod, k)) in key.iter().enumerate() {
            let view = if *id == 0 {
                &self.dummy
            } else {
                &self.textures[id].views[lod]
            };
            entries.push(wgpu::BindGroupEntry {
                binding: 2 * s as u32,
                resource: wgpu::BindingResource::TextureView(view),
            });
            entries.push(wgpu::BindGroupEntry {
                binding: 2 * s as u32 + 1,
                resource: wgpu::BindingResource::Sampler(&self.samplers[k]),
            });
        }
        let layout = self
            .layouts
            .entry((count as u8, cube))
            .or_insert_with(|| stage_layout(device, count, cube));
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("texture stages"),
            layout,
            entries: &entries,
        });
        self.bind_groups.insert(key, (group.clone(), self.frame));
        self.bind_groups_made += 1;
        Ok(group)
    }

    /// Makes a render target's texture resident (uploaded with its zeros on first use).
    pub fn ensure_target(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        texture: &Arc<TextureData>,
    ) -> Result<(), RenderError> {
        self.ensure(device, queue, texture, 0)
    }

    /// A resident texture and its full view (a render target's: what its view draws into).
    pub fn gpu_texture(&self, id: u64) -> Option<(&wgpu::Texture, &wgpu::TextureView)> {
        let t = self.textures.get(&id)?;
        Some((&t.texture, t.views.get(&0)?))
    }

    /// Makes `texture` resident with a view from level `lod` on.
    fn ensure(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        texture: &Arc<TextureData>,
        lod: u32,
    ) -> Result<(), RenderError> {
        if let Some(gpu) = self.textures.get_mut(&texture.id()) {
            gpu.views
                .entry(lod)
                .or_insert_with(|| view_from(&gpu.texture, lod));
            return Ok(());
        }
        texture.check()?;
        fits_device(texture, self.caps.max_side)?;
        let (format, levels) = gpu_levels(texture, self.caps, self.force_cpu_decode)?;
        let faces = texture.shape.faces();
        let target = texture.is_render_target();
        let gpu_texture = upload(
            device,
            queue,
            format,
            &levels,
            (faces, &texture.source, target),
        );
        let mut views = FxHashMap::default();
        views.insert(lod, view_from(&gpu_texture, lod));
        self.textures.insert(
            texture.id(),
            GpuTexture {
                data: Arc::downgrade(texture),
                texture: gpu_texture,
                views,
            },
        );
        self.uploads += 1;
        Ok(())
    }
}

/// Whether `texture`'s level 0 fits a device of `max_side` texels a side
/// (`max_texture_dimension_2d`); else the error naming its source.
fn fits_device(texture: &TextureData, max_side: u32) -> Result<(), RenderError> {
    let (w, h) = (texture.width(), texture.height());
    if w > max_side || h > max_side {
        return Err(RenderError::TextureTooLarge {
            source_name: texture.source.clone(),
            width: w,
            height: h,
            limit: max_side,
        });
    }
    Ok(())
}

/// The group-1 layout of `n` stages, those in `cube` (bit `s`) with cube textures.
fn stage_layout(device: &wgpu::Device, n: usize, cube: u8) -> wgpu::BindGroupLayout {
    let mut entries = Vec::with_capacity(2 * n);
    for s in 0..n as u32 {
        let view_dimension = if cube & (1 << s) != 0 {
            wgpu::TextureViewDimension::Cube
        } else {
            wgpu::TextureViewDimension::D2
        };
        entries.push(wgpu::BindGroupLayoutEntry {
            binding: 2 * s,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension,
                multisampled: false,
            },
            count: None,
        });
        entries.push(wgpu::BindGroupLayoutEntry {
            binding: 2 * s + 1,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            count: None,
        });
    }
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("texture stages"),
        entries: &entries,
    })
}

/// The wgpu sampler key of D3D9 states on a view of `levels` levels from texture LOD `lod`
/// (see the module docs; MAXMIPLEVEL counts from level 0 of the texture).
fn sampler_key(s: &SamplerStates, (levels, lod): (u32, u32), border_ok: bool) -> SamplerKey {
    let border = [s.address_u, s.address_v, s.address_w]
        .contains(&TextureAddress::Border)
        .then(|| native_border(s.border_color))
        .flatten()
        .filter(|_| border_ok);
    let address = [s.address_u, s.address_v, s.address_w].map(|m| match m {
        TextureAddress::Wrap => wgpu::AddressMode::Repeat,
        TextureAddress::Mirror => wgpu::AddressMode::MirrorRepeat,
        TextureAddress::Border if border.is_some() => wgpu::AddressMode::ClampToBorder,
        // manual stages (their sampler goes unused) and CLAMP
        TextureAddress::Clamp | TextureAddress::Border | TextureAddress::MirrorOnce => {
            wgpu::AddressMode::ClampToEdge
        }
    });
    let aniso = [s.mag_filter, s.min_filter].contains(&TextureFilter::Anisotropic)
        && s.max_anisotropy > 1
        && s.mip_filter == TextureFilter::Linear;
    // POINT (and NONE, which `check` refuses for MAG/MIN) is nearest
    let filter = |f: TextureFilter| match f {
        TextureFilter::Linear | TextureFilter::Anisotropic => wgpu::FilterMode::Linear,
        _ if aniso => wgpu::FilterMode::Linear,
        TextureFilter::Point | TextureFilter::None => wgpu::FilterMode::Nearest,
    };
    let lod_clamp = if s.mip_filter == TextureFilter::None {
        [0.0f32, 0.25]
    } else {
        let first = s.max_mip_level.saturating_sub(lod);
        [first.min(levels.saturating_sub(1)) as f32, 32.0]
    };
    SamplerKey {
        address,
        mag: filter(s.mag_filter),
        min: filter(s.min_filter),
        mip: if s.mip_filter == TextureFilter::Linear {
            wgpu::MipmapFilterMode::Linear
        } else {
            wgpu::MipmapFilterMode::Nearest
        },
        lod: lod_clamp.map(f32::to_bits),
        anisotropy: if aniso {
            s.max_anisotropy.min(crate::sampler::MAX_ANISOTROPY) as u16
        } else {
            1
        },
        border,
    }
}

fn make_sampler(device: &wgpu::Device, k: &SamplerKey) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("d3d9 sampler"),
        address_mode_u: k.address[0],
        address_mode_v: k.address[1],
        address_mode_w: k.address[2],
        mag_filter: k.mag,
        min_filter: k.min,
        mipmap_filter: k.mip,
        lod_min_clamp: f32::from_bits(k.lod[0]),
        lod_max_clamp: f32::from_bits(k.lod[1]),
        compare: None,
        anisotropy_clamp: k.anisotropy,
        border_color: k.border,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A texture of `w` x `h` texels.
    fn sized(w: u32, h: u32) -> TextureData {
        TextureData::from_rgba8(w, h, vec![0; (4 * w * h) as usize]).unwrap()
    }

    #[test]
    fn a_texture_fits_a_device_up_to_its_limit_on_either_side() {
        for (w, h) in [(8, 8), (8, 1), (1, 8), (3, 5)] {
            assert!(fits_device(&sized(w, h), 8).is_ok(), "{w}x{h} on 8");
        }
        for (w, h) in [(9, 1), (1, 9), (9, 9)] {
            match fits_device(&sized(w, h), 8) {
                Err(RenderError::TextureTooLarge {
                    width,
                    height,
                    limit,
                    source_name,
                }) => {
                    assert_eq!((width, height, limit), (w, h, 8));
                    assert_eq!(source_name, "pixels");
                }
                other => panic!("{w}x{h} on 8: {other:?}"),
            }
        }
    }

    /// ANISOTROPIC takes wgpu's anisotropy only with MAXANISOTROPY > 1 and MIPFILTER
    /// LINEAR, and then turns every filter LINEAR (wgpu's rule); otherwise it is LINEAR
    /// and POINT stays nearest. The clamp is MAXANISOTROPY, at most 16.
    #[test]
    fn anisotropy_follows_d3d9_s_conditions_by_hand() {
        use wgpu::FilterMode::{Linear as L, Nearest as N};
        use TextureFilter::{Anisotropic as A, Linear, None as No, Point as P};
        let cases = [
            // (mag, min, mip, MAXANISOTROPY) -> (mag, min, anisotropy)
            ((A, A, Linear, 16), (L, L, 16)),
            ((P, A, Linear, 4), (L, L, 4)),
            ((A, P, Linear, 2), (L, L, 2)),
            ((A, A, Linear, 1), (L, L, 1)),
            ((P, A, Linear, 1), (N, L, 1)),
            ((P, A, P, 8), (N, L, 1)),
            ((P, A, No, 8), (N, L, 1)),
            ((P, P, Linear, 8), (N, N, 1)),
            ((A, A, Linear, 64), (L, L, 16)),
        ];
        for ((mag, min, mip, max_anisotropy), want) in cases {
            let s = SamplerStates {
                mag_filter: mag,
                min_filter: min,
                mip_filter: mip,
                max_anisotropy,
                ..SamplerStates::default()
            };
            let k = sampler_key(&s, (4, 0), true);
            assert_eq!(
                (k.mag, k.min, k.anisotropy),
                want,
                "{mag:?} {min:?} {mip:?} {max_anisotropy}"
            );
        }
    }

    /// BORDER binds ClampToBorder only with a colour wgpu has and the device's feature;
    /// otherwise the stage samples manually and its sampler clamps to the edge.
    #[test]
    fn border_modes_by_hand() {
        use wgpu::AddressMode::{ClampToBorder as B, ClampToEdge as E, Repeat as R};
        use wgpu::SamplerBorderColor as C;
        let black = glam::Vec4::new(0.0, 0.0, 0.0, 1.0);
        let cyan = glam::Vec4::new(0.0, 1.0, 1.0, 1.0);
        let cases = [
            (black, true, [B, R, R], Some(C::OpaqueBlack)),
            (glam::Vec4::ONE, true, [B, R, R], Some(C::OpaqueWhite)),
            (glam::Vec4::ZERO, true, [B, R, R], Some(C::TransparentBlack)),
            (black, false, [E, R, R], None),
            (cyan, true, [E, R, R], None),
        ];
        for (border_color, border_ok, address, border) in cases {
            let s = SamplerStates {
                address_u: TextureAddress::Border,
                border_color,
                ..SamplerStates::default()
            };
            let k = sampler_key(&s, (1, 0), border_ok);
            assert_eq!(
                (k.address, k.border),
                (address, border),
                "{border_color} {border_ok}"
            );
        }
        // no BORDER mode: no border colour, whatever BORDERCOLOR holds
        let k = sampler_key(&SamplerStates::default(), (1, 0), true);
        assert_eq!((k.address, k.border), ([R, R, R], None));
    }

    /// The LOD clamp: MIPFILTER NONE is level 0 ([0, 0.25]); else MAXMIPLEVEL counted from
    /// the view's first level (texture LOD `lod`), capped at its last level, to 32.
    #[test]
    fn lod_clamps_by_hand() {
        let states = |mip_filter, max_mip_level| SamplerStates {
            mip_filter,
            max_mip_level,
            ..SamplerStates::default()
        };
        let cases = [
            (states(TextureFilter::None, 3), (4, 0), [0.0, 0.25]),
            (states(TextureFilter::Point, 0), (4, 0), [0.0, 32.0]),
            (states(TextureFilter::Point, 2), (4, 0), [2.0, 32.0]),
            (states(TextureFilter::Linear, 3), (3, 1), [2.0, 32.0]),
            (states(TextureFilter::Linear, 1), (3, 2), [0.0, 32.0]),
            (states(TextureFilter::Linear, 9), (4, 0), [3.0, 32.0]),
        ];
        for (s, view, want) in cases {
            let k = sampler_key(&s, view, true);
            assert_eq!(k.lod, want.map(f32::to_bits), "{s:?} on {view:?}");
        }
    }
}
