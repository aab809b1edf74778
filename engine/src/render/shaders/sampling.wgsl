// The manual sampler: D3D9 sampling by textureLoad, for what wgpu's hardware sampler cannot
// express (BORDER with any colour, MIRRORONCE, GL without border support). Mirrored step by
// step in f64 by reference/sampler.rs (`sample`); each function names its twin there.
//
// It reads the texture only with textureLoad (no implicit derivatives),
// so it may be called in non-uniform control flow: the caller passes the screen-space
// derivatives of uv, taken with dpdx/dpdy in uniform control flow. The manual path has no
// anisotropy: ANISOTROPIC filters as LINEAR.

// One texture stage's block (a storage-buffer element, 176 bytes; its Rust twin
// StageParamsRaw is filled from SamplerStates, StageCoords and StageOps). The address and
// filter modes are not in it: the pipeline is specialised to them, and `sample_manual`
// takes them as constants.
struct StageParams {
    border: vec4<f32>,      // BORDERCOLOR, RGBA
    size: vec4<f32>,        // x, y: level-0 width, height (texels); z: level count; w: effective LOD bias (levels)
    texcoord: u32,          // texture-coordinate set (read by the caller)
    max_level: u32,         // MAXMIPLEVEL past the stage's texture LOD (0 with mip NONE); choose_levels caps it at the last level
    pad0: u32,
    pad1: u32,
    transform: mat4x4<f32>, // D3DTS_TEXTUREn (texcoord.wgsl)
    constant: vec4<f32>,    // D3DTSS_CONSTANT
    bump_matrix: vec4<f32>, // BUMPENVMAT00, 01, 10, 11
    bump_luminance: vec4<f32>, // BUMPENVLSCALE, BUMPENVLOFFSET
    chain: vec4<u32>,       // the stage's code (lo, hi), the chain length (run-time combiner)
};

// TextureAddress::code
const ADDRESS_WRAP: u32 = 0u;
const ADDRESS_MIRROR: u32 = 1u;
const ADDRESS_CLAMP: u32 = 2u;
const ADDRESS_BORDER: u32 = 3u;
const ADDRESS_MIRRORONCE: u32 = 4u;
// TextureFilter::code
const FILTER_NONE: u32 = 0u;
const FILTER_POINT: u32 = 1u;
const FILTER_LINEAR: u32 = 2u;
const FILTER_ANISOTROPIC: u32 = 3u;
// λ_base for a zero footprint and for a non-finite one (reference: the same names).
const LOD_ZERO_FOOTPRINT: f32 = -1000.0;
const LOD_INFINITE_FOOTPRINT: f32 = 1000.0;

// Whether x is neither NaN nor infinite, read from its bits: WGSL lets a compiler assume that
// float arithmetic and comparisons never see NaN or inf, so the test must not be one.
// Reference: f64::is_finite.
fn sampler_is_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

// Whether x is NaN, read from its bits. Reference: f64::is_nan.
fn sampler_is_nan(x: f32) -> bool {
    let bits = bitcast<u32>(x);
    return (bits & 0x7f800000u) == 0x7f800000u && (bits & 0x007fffffu) != 0u;
}

// Whether x is negative (its sign bit), for infinities. Reference: f64::is_sign_negative.
fn sampler_is_negative(x: f32) -> bool {
    return (bitcast<u32>(x) >> 31u) != 0u;
}

// The filter the manual path applies for a code: ANISOTROPIC as LINEAR (no anisotropy here).
// Reference: `manual_filter`.
fn manual_filter(code: u32) -> u32 {
    return select(code, FILTER_LINEAR, code == FILTER_ANISOTROPIC);
}

// Step 1, reference `texture_lod`: λ = log2(ρ) + bias, ρ the longer side of the footprint in
// level-0 texels (`size`); ρ = 0 gives LOD_ZERO_FOOTPRINT and a non-finite ρ
// LOD_INFINITE_FOOTPRINT, so no NaN escapes. Levels; finite.
fn texture_lod(ddx: vec2<f32>, ddy: vec2<f32>, size: vec2<f32>, bias: f32) -> f32 {
    let rho_x = length(ddx * size);
    let rho_y = length(ddy * size);
    if (!sampler_is_finite(rho_x) || !sampler_is_finite(rho_y)) {
        return LOD_INFINITE_FOOTPRINT + bias;
    }
    let rho = max(rho_x, rho_y);
    if (rho <= 0.0) {
        return LOD_ZERO_FOOTPRINT + bias;
    }
    return log2(rho) + bias;
}

// The levels a sample reads and how. Reference: `LevelChoice`.
struct LevelChoice {
    lod: f32,       // λ' (after the clamp; λ with mip NONE), what selects the levels
    level0: i32,    // the first level read
    level1: i32,    // the second (level0 when only one is read)
    weight: f32,    // the second level's weight, 0..1
    within: u32,    // FILTER_POINT or FILTER_LINEAR within the levels
};

// Step 2, reference `choose_levels`: the level(s) and the filter within them, from λ
// (`filters`: mag | min << 4u | mip << 8u, FILTER_*; `filter` is a reserved word).
fn choose_levels(lod: f32, p: StageParams, filters: u32) -> LevelChoice {
    let mag = manual_filter(filters & 15u);
    let min_filter = manual_filter((filters >> 4u) & 15u);
    let mip = manual_filter((filters >> 8u) & 15u);
    let last = max(p.size.z - 1.0, 0.0); // q
    let first = select(min(f32(p.max_level), last), 0.0, mip == FILTER_NONE); // m
    var c: LevelChoice;
    c.lod = lod;
    c.level0 = 0;
    c.level1 = 0;
    c.weight = 0.0;
    if (mip == FILTER_POINT) {
        // Vulkan's nearest level: a switch at k + 0.5 rounds down.
        c.lod = clamp(lod, first, last);
        c.level0 = i32(clamp(ceil(c.lod + 0.5) - 1.0, first, last));
        c.level1 = c.level0;
    } else if (mip == FILTER_LINEAR) {
        c.lod = clamp(lod, first, last);
        let d0 = floor(c.lod);
        c.level0 = i32(d0);
        c.level1 = i32(min(d0 + 1.0, last));
        c.weight = c.lod - d0;
    }
    // Vulkan's rule on λ clamped to [m, 32] (the hardware path's lod clamps): magnified when
    // max(λ, m) <= 0. The same as λ' <= 0 but for one level (q = 0), where λ > 0 minifies.
    let chosen = select(min_filter, mag, max(lod, first) <= 0.0);
    c.within = select(FILTER_POINT, FILTER_LINEAR, chosen == FILTER_LINEAR);
    return c;
}

// Step 5, reference `guard_coord`: texel coordinate x on a side of n texels made safe for
// floor and i32 without changing what it reads. NaN -> 0. WRAP and MIRROR: reduced to [0, P),
// P = n or 2n (inf -> 0; a rounding that lands on P or below 0 -> 0, the same texel modulo
// P). CLAMP, BORDER and MIRRORONCE: clamped to [-2n - 2, 2n + 2] (inf to its end); every index
// beyond +-(n + 1) reads what +-(n + 1) reads (the edge texel or the border, for both LINEAR
// taps), so the clamp changes no result.
fn guard_coord(x: f32, n: f32, mode: u32) -> f32 {
    if (sampler_is_nan(x)) {
        return 0.0;
    }
    if (mode == ADDRESS_CLAMP || mode == ADDRESS_BORDER || mode == ADDRESS_MIRRORONCE) {
        let bound = 2.0 * n + 2.0;
        if (!sampler_is_finite(x)) {
            return select(bound, -bound, sampler_is_negative(x));
        }
        return clamp(x, -bound, bound);
    }
    if (!sampler_is_finite(x)) {
        return 0.0;
    }
    let period = select(n, 2.0 * n, mode == ADDRESS_MIRROR);
    let r = x - floor(x / period) * period;
    return select(r, 0.0, r < 0.0 || r >= period);
}

// Step 4, reference `address_index`: texel index i on a side of n texels through an address
// mode; -1 for a BORDER index outside [0, n) (reads the border colour). Unknown codes wrap.
fn address_index(i: i32, n: i32, mode: u32) -> i32 {
    if (mode == ADDRESS_MIRROR) {
        let period = 2 * n;
        let k = ((i % period) + period) % period;
        return select(period - 1 - k, k, k < n);
    }
    if (mode == ADDRESS_CLAMP) {
        return clamp(i, 0, n - 1);
    }
    if (mode == ADDRESS_BORDER) {
        return select(-1, i, i >= 0 && i < n);
    }
    if (mode == ADDRESS_MIRRORONCE) {
        // -1 - i >= 0 for i < 0: no lower clamp
        return min(select(i, -1 - i, i < 0), n - 1);
    }
    return ((i % n) + n) % n;
}

// Reference `load_texel`: texel (i, j) of a level, or the border colour for an index of -1.
fn load_texel(t: texture_2d<f32>, level: i32, i: i32, j: i32, border: vec4<f32>) -> vec4<f32> {
    if (i < 0 || j < 0) {
        return border;
    }
    return textureLoad(t, vec2<i32>(i, j), level);
}

// Step 3, reference `sample_level`: one level, POINT or LINEAR (`within`), addressed per axis
// (`address`: u | v << 4u, ADDRESS_*).
fn sample_level(t: texture_2d<f32>, level: i32, uv: vec2<f32>, within: u32, p: StageParams, address: u32) -> vec4<f32> {
    // The level's size from level 0's by the mip-chain rule, not textureDimensions(t, level):
    // lavapipe answers a size query for the whole 2x2 quad from its first lane, which at a
    // triangle's edge may be a lane that never chose this level.
    let n = max(vec2<i32>(p.size.xy) >> vec2<u32>(u32(level)), vec2<i32>(1));
    let size = vec2<f32>(n);
    let mode_u = address & 15u;
    let mode_v = (address >> 4u) & 15u;
    if (within == FILTER_LINEAR) {
        let x = guard_coord(uv.x * size.x - 0.5, size.x, mode_u);
        let y = guard_coord(uv.y * size.y - 0.5, size.y, mode_v);
        let x0 = floor(x);
        let y0 = floor(y);
        let a = x - x0;
        let b = y - y0;
        let i0 = address_index(i32(x0), n.x, mode_u);
        let i1 = address_index(i32(x0) + 1, n.x, mode_u);
        let j0 = address_index(i32(y0), n.y, mode_v);
        let j1 = address_index(i32(y0) + 1, n.y, mode_v);
        let t00 = load_texel(t, level, i0, j0, p.border);
        let t10 = load_texel(t, level, i1, j0, p.border);
        let t01 = load_texel(t, level, i0, j1, p.border);
        let t11 = load_texel(t, level, i1, j1, p.border);
        return t00 * ((1.0 - a) * (1.0 - b)) + t10 * (a * (1.0 - b)) + t01 * ((1.0 - a) * b)
            + t11 * (a * b);
    }
    let x = guard_coord(uv.x * size.x, size.x, mode_u);
    let y = guard_coord(uv.y * size.y, size.y, mode_v);
    let i = address_index(i32(floor(x)), n.x, mode_u);
    let j = address_index(i32(floor(y)), n.y, mode_v);
    return load_texel(t, level, i, j, p.border);
}

// Reference `sample`: D3D9 sampling of `t` at uv with screen-space derivatives ddx, ddy, in
// the stage's address and filter modes (constants of the caller's pipeline, so the branches
// on them fold away).
fn sample_manual(t: texture_2d<f32>, uv: vec2<f32>, ddx: vec2<f32>, ddy: vec2<f32>, p: StageParams, address: u32, filters: u32) -> vec4<f32> {
    let lod = texture_lod(ddx, ddy, p.size.xy, p.size.w);
    let c = choose_levels(lod, p, filters);
    let first = sample_level(t, c.level0, uv, c.within, p, address);
    if (c.weight <= 0.0 || c.level1 == c.level0) {
        return first;
    }
    let second = sample_level(t, c.level1, uv, c.within, p, address);
    return mix(first, second, c.weight);
}
