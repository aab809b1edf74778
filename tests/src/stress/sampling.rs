//! The texture-sampling stage of the stress suite: seeded random textures (sizes 1..=64,
//! non-powers of two, every level count), random D3D9 sampler states (every address mode,
//! filter and mip filter, LOD bias in [-20, 20], MAXMIPLEVEL 0..=12, anisotropy 1..=16)
//! and random texture coordinates (ordinary, negative, huge up to 1e30, near texel edges,
//! with footprints from 1e-6 to 1e6 texels a pixel, and NaN), drawn on one triangle that
//! covers the target so the coordinates are affine on screen with exact f64 derivatives.
//! Every sample is read back through the G-buffer's texture probe and compared with the
//! f64 sampler at the GPU's own interpolated coordinates.
//!
//! Bounds: the manual sampler (BORDER with any colour, MIRRORONCE) 1e-5; wgpu's sampler
//! 1e-6 for POINT, 2^-7.5 for LINEAR weights, and over the reference's range for λ ± 0.09
//! with MIPFILTER LINEAR (lavapipe's measured precision, tests/texture_sampling.rs); LINEAR
//! bounds grow by the f32 texel position's rounding, 8 ulp of |u w| + |v h| texels (the
//! weights move with it; texel contrast is at most 1). Edges: a sample within 1e-3 texel
//! (or that rounding) of a POINT edge or within the LOD tolerance of a switch may go either
//! way; coordinates past f32's resolution accept any value within the texture's
//! range, as does wgpu's anisotropic filter (implementation-defined). Every output must be
//! finite.

use engine::glam::{DVec2, DVec4, Vec2, Vec3, Vec4};
use engine::reference::enclosure::Edge;
use engine::reference::interval::Interval;
use engine::reference::sampler::sample;
use engine::texture::Texture;
use engine::{
    load_scene_str, Mesh, MeshData, Renderer, SamplerStates, TextureAddress, TextureData,
    TextureFilter, Textures, Vertex,
};

use super::{Rng, Stats};

/// Target side in pixels (every pixel is a case).
pub const SIZE: u32 = 16;

impl Rng {
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// One random configuration: texture, states and the triangle's texture coordinates.
pub struct Config {
    /// The texture.
    pub texture: Texture,
    /// Its states.
    pub states: SamplerStates,
    /// Texture coordinates at the triangle's corners (screen (0, 0), (2W, 0), (0, 2H)).
    pub corners: [DVec2; 3],
}

fn random_states(rng: &mut Rng) -> SamplerStates {
    let mode = |rng: &mut Rng| TextureAddress::ALL[rng.below(5) as usize];
    let filters = [
        TextureFilter::Point,
        TextureFilter::Linear,
        TextureFilter::Anisotropic,
    ];
    let mips = [
        TextureFilter::None,
        TextureFilter::Point,
        TextureFilter::Linear,
    ];
    SamplerStates {
        address_u: mode(rng),
        address_v: mode(rng),
        address_w: TextureAddress::Wrap,
        border_color: Vec4::new(rng.unit() as f32, rng.unit() as f32, rng.unit() as f32, 1.0),
        mag_filter: filters[rng.below(3) as usize],
        min_filter: filters[rng.below(3) as usize],
        mip_filter: mips[rng.below(3) as usize],
        mip_lod_bias: if rng.below(3) == 0 {
            rng.range(-20.0, 20.0) as f32
        } else {
            0.0
        },
        max_mip_level: if rng.below(3) == 0 {
            rng.below(13) as u32
        } else {
            0
        },
        max_anisotropy: 1 + rng.below(16) as u32,
    }
}

/// Texture coordinates at the corners: an origin (ordinary, negative, huge, or on a texel
/// edge) and a footprint scale from 1e-6 to 1e6 texels a pixel, any direction.
fn random_corners(rng: &mut Rng, size: DVec2) -> [DVec2; 3] {
    let origin = match rng.below(5) {
        0 => DVec2::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)),
        1 => DVec2::new(rng.range(-1e30, 1e30), rng.range(-1e6, 1e6)),
        2 => (DVec2::new(rng.below(64) as f64, rng.below(64) as f64) - 31.0) / size,
        3 => DVec2::new(rng.range(-1e4, 1e4), rng.range(-1e4, 1e4)),
        _ => DVec2::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5)),
    };
    let scale = 10f64.powf(rng.range(-6.0, 6.0)) / size.max_element();
    let px = f64::from(2 * SIZE);
    let dx = DVec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)) * scale * px;
    let dy = DVec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)) * scale * px;
    [origin, origin + dx, origin + dy]
}

impl Config {
    /// The configuration of `seed`.
    pub fn new(seed: u64) -> Self {
        let mut rng = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
        let (w, h) = (1 + rng.below(64) as u32, 1 + rng.below(64) as u32);
        let data: Vec<u8> = (0..w * h * 4).map(|_| rng.next() as u8).collect();
        let levels = rng.below(8) as u32; // 0 = full chain
        let texture = Texture::new(TextureData::from_rgba8_levels(w, h, data, levels).unwrap());
        let states = random_states(&mut rng);
        let size = DVec2::new(f64::from(w), f64::from(h));
        let mut corners = random_corners(&mut rng, size);
        if seed.is_multiple_of(17) {
            corners[1].x = f64::NAN;
        }
        Self {
            texture,
            states,
            corners,
        }
    }

    /// The one-triangle scene covering the target.
    pub fn scene(&self) -> engine::Scene {
        let mut scene =
            load_scene_str("(states: (lighting: false, cull_mode: None))", "stress.ron")
                .unwrap()
                .scene;
        let v = |x: f32, y: f32, uv: DVec2| Vertex {
            texcoord: Vec2::new(uv.x as f32, uv.y as f32),
            ..Vertex::new(Vec3::new(x, y, 0.5), Vec3::ZERO)
        };
        let c = self.corners;
        let vertices = vec![v(-1.0, 1.0, c[0]), v(3.0, 1.0, c[1]), v(-1.0, -3.0, c[2])];
        scene.world.spawn((
            Mesh::new(MeshData::new(vertices, vec![0, 1, 2], false, false)),
            Textures::single(self.texture.clone(), self.states),
        ));
        scene
    }
}

/// The texture's value range per channel (what any texel read lies in).
fn value_range(t: &TextureData) -> (DVec4, DVec4) {
    let (mut lo, mut hi) = (DVec4::splat(f64::MAX), DVec4::splat(f64::MIN));
    for level in &t.levels {
        for y in 0..level.height {
            for x in 0..level.width {
                let v = engine::texture::texel_value(t.format, level, x, y);
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    (lo, hi)
}

/// Runs configuration `seed` and records every pixel.
pub fn run(r: &mut Renderer, seed: u64, stats: &mut Stats) {
    let config = Config::new(seed);
    let g = r.gbuffer(&config.scene(), SIZE, SIZE).unwrap();
    let c = config.corners;
    // the triangle spans 2 SIZE pixels along x from corner 0 to 1, along y from 0 to 2
    let px = f64::from(2 * SIZE);
    let (ddx, ddy) = ((c[1] - c[0]) / px, (c[2] - c[0]) / px);
    let t = &config.texture;
    let s = &config.states;
    let manual = engine::render::bench::needs_manual(s, true);
    let (tex_lo, tex_hi) = value_range(t);
    let size = DVec2::new(f64::from(t.width()), f64::from(t.height()));
    for i in 0..(SIZE * SIZE) as usize {
        let tc = g.texcoord[0][i];
        let uv = DVec2::new(f64::from(tc.x), f64::from(tc.y));
        let got = g.sample[0][i].as_dvec4();
        let want = sample(t, s, uv, ddx, ddy);
        let resolvable = uv.is_finite()
            && (uv.abs() * size).max_element() < (1u64 << 20) as f64
            && ddx.length().max(ddy.length()) > uv.abs().max_element() * 1e-6
            && ddx.is_finite()
            && ddy.is_finite();
        // f32 texel positions: u * w rounds, and wrapping reduces it, each a few units in the
        // last place of the position (in texels)
        let position_error = 8.0 * ((uv.abs() * size).element_sum() + 1.0) * (-24f64).exp2();
        let mut edges = Vec::new();
        let tol = if manual { 0.02 } else { 0.09 };
        let anisotropic = !manual
            && [s.mag_filter, s.min_filter].contains(&TextureFilter::Anisotropic)
            && s.max_anisotropy > 1
            && s.mip_filter == TextureFilter::Linear;
        if anisotropic {
            edges.push(Edge::Anisotropic);
        } else if !resolvable {
            edges.push(Edge::CoordinatePrecision);
        } else if want.point_edge < position_error.max(1e-3) {
            edges.push(Edge::TexelEdge);
        } else if want.mip_edge < tol {
            edges.push(Edge::MipSwitch);
        }
        let linear = [s.mag_filter, s.min_filter, s.mip_filter]
            .iter()
            .any(|f| *f != TextureFilter::Point && *f != TextureFilter::None);
        let linear_hw = !manual && linear;
        let (mut lo, mut hi) = (want.value, want.value);
        if !edges.is_empty() {
            (lo, hi) = (
                tex_lo.min(s.border_color.as_dvec4()),
                tex_hi.max(s.border_color.as_dvec4()),
            );
        } else if linear_hw {
            let (l, h) = crate::raster_texture::lod_range(t, s, uv, (ddx, ddy), tol);
            (lo, hi) = (lo.min(l), hi.max(h));
            lo -= DVec4::splat(0.0055 + position_error);
            hi += DVec4::splat(0.0055 + position_error);
        } else {
            let e = if manual { 1e-5 } else { 1e-6 };
            // a LINEAR weight moves with the position (texel contrast at most 1)
            let e = if linear { e + position_error } else { e };
            lo -= DVec4::splat(e);
            hi += DVec4::splat(e);
        }
        let values: Vec<(f64, f64, Interval)> = (0..4)
            .map(|k| (got[k], want.value[k], Interval::new(lo[k], hi[k])))
            .collect();
        stats.record(&values, &edges, |k| {
            format!(
                "seed {seed} pixel {i} channel {k}: {}x{} {} levels, {s:?}, uv {uv:?}, ddx {ddx:?}, ddy {ddy:?}",
                t.width(),
                t.height(),
                t.level_count()
            )
        });
    }
}
