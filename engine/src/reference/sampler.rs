//! The f64 mirror of the shader's manual sampler (`render/shaders/sampling.wgsl`,
//! `sample_manual`): D3D9 sampler states applied to a [`TextureData`], step for step as the
//! WGSL does it (each function names its twin there), plus what tests need to skip pixels
//! whose result an f32 GPU may round either way: the distance to the nearest POINT texel
//! edge and to the nearest mip or mag/min switch.
//!
//! The steps: (1) the LOD from the footprint ([`texture_lod`]); (2) the level(s) and the
//! filter within them ([`choose_levels`]); (3) POINT or bilinear taps in a level
//! (`sample_level`); (4) each tap index through its address mode ([`address_index`]); (5)
//! guards that keep huge, infinite and NaN coordinates finite and in integer range
//! ([`guard_coord`]). The manual path has no anisotropy: ANISOTROPIC filters as LINEAR.

use glam::{DVec2, DVec4};

use crate::sampler::{SamplerStates, TextureAddress, TextureFilter};
use crate::texture::{texel_value, TextureData};

/// λ_base for a zero footprint (WGSL: `LOD_ZERO_FOOTPRINT`), in levels.
pub const LOD_ZERO_FOOTPRINT: f64 = -1000.0;
/// λ_base for a non-finite footprint (WGSL: `LOD_INFINITE_FOOTPRINT`), in levels.
pub const LOD_INFINITE_FOOTPRINT: f64 = 1000.0;

/// One sample of the f64 sampler and where it sits relative to the switches an f32 GPU may
/// take either way.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefSample {
    /// The filtered value, RGBA (texel units of the format: UNORM in [0, 1], ...).
    pub value: DVec4,
    /// λ' in levels: λ after the bias and the clamp to [MAXMIPLEVEL, levels - 1], what
    /// selects the levels (λ itself with MIPFILTER NONE).
    pub lod: f64,
    /// The levels blended (first, second) and the weight of the second, 0..1 (the second is
    /// the first, weight 0, when one level is read).
    pub level: (u32, u32, f64),
    /// Distance in texels (of each level read) from the sample point to the nearest texel
    /// edge where a POINT read changes texel, the smallest over the levels read; 0 for a NaN
    /// or infinite wrapped coordinate; `f64::INFINITY` when the level is filtered LINEAR.
    pub point_edge: f64,
    /// Distance in levels from λ (before the clamp) to the nearest switch: k + 0.5 between
    /// levels k and k + 1 with MIPFILTER POINT, and 0 (magnified / minified) where the MAG
    /// and MIN filters differ and MAXMIPLEVEL is 0; `f64::INFINITY` when nothing can switch.
    pub mip_edge: f64,
}

/// The levels a sample reads and how (WGSL: `LevelChoice`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LevelChoice {
    /// λ' in levels (after the clamp; λ with MIPFILTER NONE).
    pub lod: f64,
    /// The first level read.
    pub level0: u32,
    /// The second level read (`level0` when only one is).
    pub level1: u32,
    /// The second level's weight, 0..1.
    pub weight: f64,
    /// The filter within the levels: `Point` or `Linear`.
    pub within: TextureFilter,
}

/// The filter the manual path applies (WGSL: `manual_filter`): ANISOTROPIC as LINEAR.
pub fn manual_filter(filter: TextureFilter) -> TextureFilter {
    match filter {
        TextureFilter::Anisotropic => TextureFilter::Linear,
        f => f,
    }
}

/// MAXMIPLEVEL as `choose_levels` uses it: the stage block's `max_level` (0 with MIPFILTER
/// NONE) capped at `level_count - 1`.
pub fn stage_max_level(states: &SamplerStates, level_count: u32) -> u32 {
    if states.mip_filter == TextureFilter::None {
        0
    } else {
        states.max_mip_level.min(level_count.saturating_sub(1))
    }
}

/// Step 1 (WGSL: `texture_lod`): λ = log2(ρ) + `bias` in levels, ρ the longer side of the
/// footprint (`ddx`, `ddy`: uv per pixel) in level-0 texels (`size`); ρ = 0 gives
/// [`LOD_ZERO_FOOTPRINT`] and a non-finite ρ [`LOD_INFINITE_FOOTPRINT`]. Finite for a finite
/// bias.
pub fn texture_lod(ddx: DVec2, ddy: DVec2, size: DVec2, bias: f64) -> f64 {
    let rho_x = (ddx * size).length();
    let rho_y = (ddy * size).length();
    if !rho_x.is_finite() || !rho_y.is_finite() {
        return LOD_INFINITE_FOOTPRINT + bias;
    }
    let rho = rho_x.max(rho_y);
    if rho <= 0.0 {
        return LOD_ZERO_FOOTPRINT + bias;
    }
    rho.log2() + bias
}

/// Step 2 (WGSL: `choose_levels`): the level(s) and the filter within them for λ = `lod`
/// (levels) on a texture of `level_count` levels.
pub fn choose_levels(lod: f64, states: &SamplerStates, level_count: u32) -> LevelChoice {
    let mag = manual_filter(states.mag_filter);
    let min_filter = manual_filter(states.min_filter);
    let mip = manual_filter(states.mip_filter);
    let last = (f64::from(level_count) - 1.0).max(0.0); // q
    let first = f64::from(stage_max_level(states, level_count)).min(last); // m
    let mut c = LevelChoice {
        lod,
        level0: 0,
        level1: 0,
        weight: 0.0,
        within: TextureFilter::Point,
    };
    if mip == TextureFilter::Point {
        // Vulkan's nearest level: a switch at k + 0.5 rounds down.
        c.lod = lod.max(first).min(last);
        c.level0 = ((c.lod + 0.5).ceil() - 1.0).max(first).min(last) as u32;
        c.level1 = c.level0;
    } else if mip == TextureFilter::Linear {
        c.lod = lod.max(first).min(last);
        let d0 = c.lod.floor();
        c.level0 = d0 as u32;
        c.level1 = (d0 + 1.0).min(last) as u32;
        c.weight = c.lod - d0;
    }
    // Vulkan's rule on λ clamped to [m, 32] (the hardware path's lod clamps): magnified when
    // max(λ, m) <= 0. The same as λ' <= 0 but for one level (q = 0), where λ > 0 minifies.
    let chosen = if lod.max(first) <= 0.0 {
        mag
    } else {
        min_filter
    };
    c.within = if chosen == TextureFilter::Linear {
        TextureFilter::Linear
    } else {
        TextureFilter::Point
    };
    c
}

/// Whether the mode clamps (CLAMP, BORDER, MIRRORONCE) rather than repeats (WRAP, MIRROR).
fn clamps(mode: TextureAddress) -> bool {
    matches!(
        mode,
        TextureAddress::Clamp | TextureAddress::Border | TextureAddress::MirrorOnce
    )
}

/// Step 5 (WGSL: `guard_coord`): texel coordinate `x` on a side of `n` texels (n >= 1) made
/// safe for floor and an i32 without changing what it reads. NaN -> 0. WRAP and MIRROR:
/// reduced to [0, P), P = n or 2n (inf -> 0; a rounding onto P or below 0 -> 0, the same
/// texel modulo P). CLAMP, BORDER, MIRRORONCE: clamped to [-2n - 2, 2n + 2] (inf to its
/// end); every index beyond +-(n + 1) reads what +-(n + 1) reads (the edge texel or the
/// border, for both LINEAR taps), so the clamp changes no result.
pub fn guard_coord(x: f64, n: f64, mode: TextureAddress) -> f64 {
    if x.is_nan() {
        return 0.0;
    }
    if clamps(mode) {
        let bound = 2.0 * n + 2.0;
        if !x.is_finite() {
            return if x.is_sign_negative() { -bound } else { bound };
        }
        return x.max(-bound).min(bound);
    }
    if !x.is_finite() {
        return 0.0;
    }
    let period = if mode == TextureAddress::Mirror {
        2.0 * n
    } else {
        n
    };
    let r = x - (x / period).floor() * period;
    if r < 0.0 || r >= period {
        0.0
    } else {
        r
    }
}

/// Step 4 (WGSL: `address_index`): texel index `i` on a side of `n` texels (n >= 1) through
/// `mode`; `None` for a BORDER index outside [0, n) (reads the border colour). The WGSL
/// writes `rem_euclid` as `((i % n) + n) % n` and `None` as -1.
pub fn address_index(i: i64, n: i64, mode: TextureAddress) -> Option<u32> {
    let index = match mode {
        TextureAddress::Wrap => i.rem_euclid(n),
        TextureAddress::Mirror => {
            let period = 2 * n;
            let k = i.rem_euclid(period);
            if k < n {
                k
            } else {
                period - 1 - k
            }
        }
        TextureAddress::Clamp => i.max(0).min(n - 1),
        TextureAddress::Border => {
            if (0..n).contains(&i) {
                i
            } else {
                return None;
            }
        }
        // -1 - i >= 0 for i < 0: no lower clamp
        TextureAddress::MirrorOnce => (if i < 0 { -1 - i } else { i }).min(n - 1),
    };
    u32::try_from(index).ok()
}

/// WGSL: `load_texel`: texel (i, j) of `level`, or `border` for an index outside.
fn load_texel(
    texture: &TextureData,
    level: u32,
    i: Option<u32>,
    j: Option<u32>,
    border: DVec4,
) -> DVec4 {
    match (i, j, texture.levels.get(level as usize)) {
        (Some(i), Some(j), Some(l)) => {
            // `address_index` keeps every index below the level's size
            debug_assert!(i < l.width && j < l.height, "({i}, {j}) outside the level");
            texel_value(texture.format, l, i, j)
        }
        _ => border,
    }
}

/// Step 3 (WGSL: `sample_level`): one level, POINT or LINEAR (`within`), addressed per axis.
fn sample_level(
    texture: &TextureData,
    level: u32,
    uv: DVec2,
    within: TextureFilter,
    states: &SamplerStates,
) -> DVec4 {
    let (n, size) = level_size(texture, level);
    let (mode_u, mode_v) = (states.address_u, states.address_v);
    let border = states.border_color.as_dvec4();
    if within == TextureFilter::Linear {
        let x = guard_coord(uv.x * size.x - 0.5, size.x, mode_u);
        let y = guard_coord(uv.y * size.y - 0.5, size.y, mode_v);
        let x0 = x.floor();
        let y0 = y.floor();
        let a = x - x0;
        let b = y - y0;
        let i0 = address_index(x0 as i64, n.0, mode_u);
        let i1 = address_index(x0 as i64 + 1, n.0, mode_u);
        let j0 = address_index(y0 as i64, n.1, mode_v);
        let j1 = address_index(y0 as i64 + 1, n.1, mode_v);
        let t00 = load_texel(texture, level, i0, j0, border);
        let t10 = load_texel(texture, level, i1, j0, border);
        let t01 = load_texel(texture, level, i0, j1, border);
        let t11 = load_texel(texture, level, i1, j1, border);
        return t00 * ((1.0 - a) * (1.0 - b))
            + t10 * (a * (1.0 - b))
            + t01 * ((1.0 - a) * b)
            + t11 * (a * b);
    }
    let x = guard_coord(uv.x * size.x, size.x, mode_u);
    let y = guard_coord(uv.y * size.y, size.y, mode_v);
    let i = address_index(x.floor() as i64, n.0, mode_u);
    let j = address_index(y.floor() as i64, n.1, mode_v);
    load_texel(texture, level, i, j, border)
}

/// A level's size in texels as integers and as f64 (WGSL: `textureDimensions`; 1x1 for a
/// level the texture lacks).
fn level_size(texture: &TextureData, level: u32) -> ((i64, i64), DVec2) {
    let (w, h) = texture
        .levels
        .get(level as usize)
        .map_or((1, 1), |l| (l.width.max(1), l.height.max(1)));
    (
        (i64::from(w), i64::from(h)),
        DVec2::new(f64::from(w), f64::from(h)),
    )
}

/// Distance in texels from POINT coordinate `x` on a side of `n` texels to the nearest edge
/// where the addressed texel can change: any integer of the reduced coordinate for WRAP and
/// MIRROR; the integers in [-n, n] for the clamping modes (beyond them every index reads the
/// same texel or the border).
fn point_edge_1d(x: f64, n: f64, mode: TextureAddress) -> f64 {
    if clamps(mode) {
        if x.is_nan() {
            return 0.0;
        }
        return (x - x.round().max(-n).min(n)).abs();
    }
    let r = guard_coord(x, n, mode);
    let f = r - r.floor();
    f.min(1.0 - f)
}

/// [`RefSample::point_edge`] of a level read with `within`.
fn point_edge(
    texture: &TextureData,
    level: u32,
    uv: DVec2,
    within: TextureFilter,
    states: &SamplerStates,
) -> f64 {
    if within == TextureFilter::Linear {
        return f64::INFINITY;
    }
    let (_, size) = level_size(texture, level);
    let ex = point_edge_1d(uv.x * size.x, size.x, states.address_u);
    let ey = point_edge_1d(uv.y * size.y, size.y, states.address_v);
    ex.min(ey)
}

/// [`RefSample::mip_edge`] for λ = `lod` (before the clamp) on `level_count` levels.
fn mip_edge(lod: f64, states: &SamplerStates, level_count: u32) -> f64 {
    let last = level_count.saturating_sub(1);
    let first = stage_max_level(states, level_count);
    let mip = manual_filter(states.mip_filter);
    let mut edge = f64::INFINITY;
    if mip == TextureFilter::Point {
        for k in first..last {
            edge = edge.min((lod - (f64::from(k) + 0.5)).abs());
        }
    }
    let filters_differ = (manual_filter(states.mag_filter) == TextureFilter::Linear)
        != (manual_filter(states.min_filter) == TextureFilter::Linear);
    // max(λ, m) crosses 0 only when m = 0 (always with mip NONE).
    let crosses = first == 0;
    if filters_differ && crosses {
        edge = edge.min(lod.abs());
    }
    edge
}

/// Samples `texture` with `states` at `uv` (texture coordinates, 0..1 across the texture)
/// with the screen-space derivatives `ddx`, `ddy` (uv per pixel), as the shader's
/// `sample_manual` does (WGSL: `sample_manual`). Compressed textures are decoded first.
pub fn sample(
    texture: &TextureData,
    states: &SamplerStates,
    uv: DVec2,
    ddx: DVec2,
    ddy: DVec2,
) -> RefSample {
    let decoded;
    let texture = if texture.format.is_compressed() {
        // slow per call: decode once with `TextureData::decoded` when sampling many times
        decoded = texture.decoded().unwrap_or_else(|_| blank_like(texture));
        &decoded
    } else {
        texture
    };
    let level_count = texture.level_count();
    let size0 = level_size(texture, 0).1;
    let lod = texture_lod(ddx, ddy, size0, f64::from(states.effective_bias()));
    let c = choose_levels(lod, states, level_count);
    let first = sample_level(texture, c.level0, uv, c.within, states);
    let mut edge = point_edge(texture, c.level0, uv, c.within, states);
    let mut value = first;
    if c.weight > 0.0 && c.level1 != c.level0 {
        let second = sample_level(texture, c.level1, uv, c.within, states);
        value = first * (1.0 - c.weight) + second * c.weight; // WGSL: mix
        edge = edge.min(point_edge(texture, c.level1, uv, c.within, states));
    }
    RefSample {
        value,
        lod: c.lod,
        level: (c.level0, c.level1, c.weight),
        point_edge: edge,
        mip_edge: mip_edge(lod, states, level_count),
    }
}

#[cfg(test)]
#[path = "sampler_tests.rs"]
mod tests;

#[cfg(test)]
#[path = "sampler_wgsl_tests.rs"]
mod wgsl_tests;

/// A 1x1 transparent-black stand-in for a compressed texture that cannot be decoded (only
/// past the texture budget, which loading already refuses).
fn blank_like(texture: &TextureData) -> TextureData {
    let level = crate::texture::MipLevel {
        width: 1,
        height: 1,
        data: vec![0; 4],
    };
    TextureData::from_levels(
        crate::texture::TexelFormat::Rgba8Unorm,
        vec![level],
        texture.source.clone(),
        "undecodable",
    )
    .expect("a 1x1 RGBA8 level is a valid texture")
}
