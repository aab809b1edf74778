// Shadow maps (the engine's extension; shadow.rs): one depth layer per shadowed light in
// `shadow_maps`, looked up with comparison samples inside the light loops
// (lighting.wgsl's d3d9_light_sums). Checked against the f64 ray cast of
// reference/shadow.rs (tests/tests/shadows.rs).
#if SHADOWS

struct Shadow {
    // the light's clip space from the main camera space
    clip_from_view: mat4x4<f32>,
    layer: u32,
    // 0 hardware 2x2, 1 tent of four, 2 + n: n x n PCF
    kernel: u32,
    // 1: perspective (spot) map: the normal offset grows with the distance to the light
    perspective: u32,
    _pad0: u32,
    // texture coordinates per texel
    texel: f32,
    // the normal offset, camera-space units (per unit distance when perspective)
    normal_offset: f32,
    depth_bias: f32,
    _pad1: f32,
    light_position: vec4<f32>,
};

@group(0) @binding(9) var<storage, read> shadows: array<Shadow>;
@group(0) @binding(10) var shadow_maps: texture_depth_2d_array;
@group(0) @binding(11) var shadow_sampler: sampler_comparison;

// One comparison sample (LESS_EQUAL, linear: the adapter's 2x2 percentage-closer filter).
fn shadow_compare(layer: u32, uv: vec2<f32>, depth: f32) -> f32 {
    return textureSampleCompareLevel(shadow_maps, shadow_sampler, uv, layer, depth);
}

// The shadow factor (1 lit .. 0 shadowed) of shadow `k` at camera-space point `v` with
// normal `n`: the point moves along the unit normal by the normal offset, is projected
// into the map and compared with the depth bias; outside the map's frustum it is lit.
fn shadow_factor(k: u32, v: vec3<f32>, n: vec3<f32>) -> f32 {
    let s = shadows[k];
    var offset = s.normal_offset;
    if (s.perspective != 0u) {
        offset = offset * length_scaled(v - s.light_position.xyz);
    }
    let p = v + normalize_or_zero(n) * offset;
    let c = s.clip_from_view * vec4<f32>(p, 1.0);
    if (!(c.w > 0.0)) {
        return 1.0;
    }
    let ndc = c.xyz / c.w;
    if (!(abs(ndc.x) <= 1.0 && abs(ndc.y) <= 1.0 && ndc.z <= 1.0)) {
        return 1.0;
    }
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    let depth = ndc.z - s.depth_bias;
    if (s.kernel == 0u) {
        return shadow_compare(s.layer, uv, depth);
    }
    if (s.kernel == 1u) {
        let h = 0.5 * s.texel;
        let a = shadow_compare(s.layer, uv + vec2<f32>(-h, -h), depth);
        let b = shadow_compare(s.layer, uv + vec2<f32>(h, -h), depth);
        let c2 = shadow_compare(s.layer, uv + vec2<f32>(-h, h), depth);
        let d = shadow_compare(s.layer, uv + vec2<f32>(h, h), depth);
        return 0.25 * (a + b + c2 + d);
    }
    let size = i32(s.kernel) - 2;
    let r = size / 2;
    var sum = 0.0;
    for (var y = -r; y <= r; y = y + 1) {
        for (var x = -r; x <= r; x = x + 1) {
            sum = sum + shadow_compare(s.layer, uv + vec2<f32>(f32(x), f32(y)) * s.texel, depth);
        }
    }
    return sum / f32(size * size);
}
#endif
