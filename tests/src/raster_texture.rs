//! Texturing in the f64 raster: every stage of an entity's `Textures`, sampled with the f64
//! sampler at the perspective-correct texture coordinates (a bump stage's next stage at the
//! moved coordinates), then the f64 combiner (`reference::combiner`). The screen
//! derivatives are
//! lavapipe's: per 2x2 pixel quad, forward differences at its top-left pixel (coarse), one
//! LOD for the quad.
//!
//! What may go either way on the GPU is reported, not guessed: a pixel within 0.01 texel of
//! a POINT texel edge, or within [`LOD_MARGIN`] levels of a mip or mag/min switch, is
//! excluded (and counted). wgpu's sampler keeps 2^-7.66 sub-texel weights and its own LOD
//! (lavapipe: within 0.09 levels, see tests/texture_sampling.rs), so its LINEAR samples
//! are compared with the range the reference spans over those tolerances, and every
//! textured pixel with the range over its coordinates' f32 interpolation error.

use engine::glam::{DVec2, DVec4};
use engine::reference::sampler::sample;
use engine::stage_ops::ResolvedChain;
use engine::{Mesh, SamplerStates, Scene, StageStates, TextureData, TextureFilter, Textures};

/// Levels around a mip or mag/min switch within which a pixel is excluded: lavapipe's LOD
/// tolerance (0.09) and a margin for f32 derivatives.
pub const LOD_MARGIN: f64 = 0.12;
/// wgpu LINEAR weights' error bound on lavapipe, as a fraction of the texel contrast.
const SUBTEXEL: f64 = 0.0055;
/// The GPU's interpolated texture coordinates, relative error (f32 perspective-correct
/// interpolation; at most 1 in 65536 of the coordinate's magnitude or of 1).
const UV_RELATIVE_ERROR: f64 = 1.0 / 65536.0;
/// lavapipe's LOD tolerance in levels.
const LOD_TOLERANCE: f64 = 0.09;

/// Whether the f64 raster covers every texture stage of `scene`: 2D textures read through
/// their set as stored (generated or transformed coordinates and cube maps are checked per
/// vertex and per sample instead: tests/texcoord_reference.rs, tests/wine_texcoords.rs),
/// and a stage a bump stage moves sampled so that the footprint does not matter (one
/// filter for magnification and minification, MIPFILTER NONE: the GPU's derivatives of
/// the moved coordinates then change nothing).
pub fn raster_covers(scene: &Scene) -> bool {
    scene.world.query::<&Textures>().iter().all(|t| {
        let chain = t.chain();
        t.stages.iter().enumerate().all(|(k, s)| {
            s.as_ref().is_none_or(|s| {
                let footprint_free = s.sampler.mag_filter == s.sampler.min_filter
                    && s.sampler.mip_filter == TextureFilter::None;
                s.coords == engine::StageCoords::default()
                    && s.texture.shape == engine::texture::TextureShape::Flat
                    && (!chain.perturbed(k) || footprint_free)
            })
        })
    })
}

/// Every stage of one entity ready to sample (`None` for a stage without a texture), its
/// operation states and its resolved chain.
pub struct EntityStages {
    /// Stage `s` at index `s`, up to the last bound stage.
    pub stages: Vec<Option<StageRef>>,
    /// The operation states.
    pub ops: StageStates,
    /// The resolved chain.
    pub chain: ResolvedChain,
}

impl EntityStages {
    /// The stages of `e` (`None` without a `Textures` component).
    pub fn of(scene: &Scene, e: hecs::Entity) -> Option<EntityStages> {
        let textures = scene.world.get::<&Textures>(e).ok()?;
        let stages: Vec<Option<StageRef>> = (0..textures.stage_count())
            .map(|s| StageRef::of_stage(&textures, s))
            .collect();
        Some(EntityStages {
            stages,
            ops: textures.ops,
            chain: textures.chain(),
        })
    }
}

/// Stage 0 of one entity, ready to sample.
pub struct StageRef {
    texture: TextureData,
    states: SamplerStates,
    texcoord_index: u32,
    hardware: bool,
}

/// One textured pixel's reference: the exact sample and the range the GPU may land in.
pub struct TexelRef {
    /// The f64 sample.
    pub value: DVec4,
    /// Lowest value per channel the GPU may return.
    pub lo: DVec4,
    /// Highest value per channel.
    pub hi: DVec4,
    /// At a POINT texel edge or a mip switch.
    pub excluded: bool,
}

impl StageRef {
    /// Stage `s` of `textures` (`None`: the stage is empty).
    pub fn of_stage(textures: &Textures, s: usize) -> Option<StageRef> {
        let stage = textures.stages.get(s)?.as_ref()?;
        // the levels the stage sees (its texture LOD on), MAXMIPLEVEL counted from there
        let lod = stage.texture.lod();
        let texture = stage.texture.from_lod(lod).decoded().ok()?;
        let states = SamplerStates {
            max_mip_level: stage.sampler.max_mip_level.saturating_sub(lod),
            ..stage.sampler
        };
        Some(StageRef {
            texture,
            states,
            texcoord_index: stage.texcoord_index,
            // lavapipe (Vulkan) has CLAMP_TO_BORDER
            hardware: !engine::render::bench::needs_manual(&stage.sampler, true),
        })
    }

    /// The texture-coordinate set it reads (TEXCOORDINDEX).
    pub fn texcoord_index(&self) -> u32 {
        self.texcoord_index
    }

    /// The texture coordinates vertex `v` of `mesh` gives this stage (x, y, z, w).
    pub fn texcoord(&self, mesh: &Mesh, v: usize) -> DVec4 {
        match self.texcoord_index {
            0 => mesh.vertices[v].texcoord.as_dvec2().extend(0.0).extend(1.0),
            k => mesh
                .texcoord_sets
                .get(k as usize - 1)
                .map_or(DVec4::new(0.0, 0.0, 0.0, 1.0), |s| s.read(v).as_dvec4()),
        }
    }

    /// The sample at `uv` with screen derivatives `ddx`, `ddy`.
    pub fn sample(&self, uv: DVec2, ddx: DVec2, ddy: DVec2) -> TexelRef {
        let s = sample(&self.texture, &self.states, uv, ddx, ddy);
        let margin = if self.hardware { LOD_MARGIN } else { 0.05 };
        let excluded = s.point_edge < 0.01 || s.mip_edge < margin;
        let (mut lo, mut hi) = (s.value, s.value);
        // the GPU interpolates texture coordinates in f32: a relative error of about 2^-16
        // (measured far down the receding floor) moves a LINEAR sample between texels
        let e = UV_RELATIVE_ERROR * uv.abs().max_element().max(1.0);
        for (dx, dy) in [(-e, 0.0), (e, 0.0), (0.0, -e), (0.0, e)] {
            let v = sample(
                &self.texture,
                &self.states,
                uv + DVec2::new(dx, dy),
                ddx,
                ddy,
            )
            .value;
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if self.hardware && self.states.mip_filter == TextureFilter::Linear {
            let (l, h) = lod_range(&self.texture, &self.states, uv, (ddx, ddy), LOD_TOLERANCE);
            (lo, hi) = (lo.min(l), hi.max(h));
        }
        let linear = [
            self.states.mag_filter,
            self.states.min_filter,
            self.states.mip_filter,
        ]
        .contains(&TextureFilter::Linear);
        if self.hardware && linear {
            lo -= DVec4::splat(SUBTEXEL);
            hi += DVec4::splat(SUBTEXEL);
        }
        TexelRef {
            value: s.value,
            lo,
            hi,
            excluded,
        }
    }
}

/// The per-channel range the f64 sampler spans for a LOD within `tol` levels of the exact
/// one (nine biases across the window): what an implementation whose LOD is that close may
/// return with MIPFILTER LINEAR.
pub fn lod_range(
    texture: &TextureData,
    states: &SamplerStates,
    uv: DVec2,
    (ddx, ddy): (DVec2, DVec2),
    tol: f64,
) -> (DVec4, DVec4) {
    let (mut lo, mut hi) = (DVec4::splat(f64::MAX), DVec4::splat(f64::MIN));
    for k in -4..=4 {
        let shifted = SamplerStates {
            mip_lod_bias: states.mip_lod_bias + (tol * f64::from(k) / 4.0) as f32,
            ..*states
        };
        let v = sample(texture, &shifted, uv, ddx, ddy).value;
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo, hi)
}
