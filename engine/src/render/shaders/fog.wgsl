// D3D9 fog (fog.rs picks the source per frame; the variant's FOG_* constants, generated per
// pipeline by fog.rs::fog_constants, fold every other path away). Mirrored in f64 by
// reference/fog.rs, function for function.

// The fog factor of mode `mode` (FogMode::code: 1 EXP, 2 EXP2, 3 LINEAR) at fog
// coordinate `d`, clamped to [0, 1] (reference: fog_factor). LINEAR with FOGSTART ==
// FOGEND (the CPU's scale 1 / (end - start) is then 0): vertex fog is fully fogged,
// table fog a step at the start (fog_special_test).
fn d3d9_fog_factor(mode: u32, d_in: f32, table: bool) -> f32 {
    let d = clamp(d_in, -FLT_MAX, FLT_MAX);
    let start = frame.fog_params.x;
    let end = frame.fog_params.y;
    let density = frame.fog_params.z;
    let scale = frame.fog_params.w;
    var f = 1.0;
    if (mode == 1u) {
        f = exp(-density * d);
    } else if (mode == 2u) {
        let x = min(abs(density * d), 1e18);
        f = exp(-x * x);
    } else if (mode == 3u) {
        if (scale == 0.0) {
            f = select(0.0, select(0.0, 1.0, d < start), table);
        } else {
            f = clamp(end - d, -FLT_MAX, FLT_MAX) * scale;
        }
    }
    return saturate(f);
}

// Vertex fog of a camera-space position: from |z|, or the eye distance with
// RANGEFOGENABLE (reference: vertex_fog).
fn d3d9_vertex_fog(eye: vec3<f32>) -> f32 {
    var d = abs(eye.z);
    if (D3D9_FOG_RANGE) {
        d = length(eye);
    }
    return d3d9_fog_factor(D3D9_FOG_MODE, d, false);
}

// Table fog of a fragment at framebuffer position `p`: from its depth z (affine
// projections) or its clip w = 1 / p.w (reference: table_fog; Vulkan's and GL's fragment
// w is 1 / w, which naga's HLSL backend does not give: this engine runs Vulkan and GL).
fn d3d9_table_fog(p: vec4<f32>) -> f32 {
    var d = p.z;
    if (D3D9_FOG_W) {
        d = 1.0 / p.w;
    }
    return d3d9_fog_factor(D3D9_FOG_MODE, d, true);
}

// rgb = f rgb + (1 - f) FOGCOLOR.rgb, alpha unchanged; nothing without fog.
fn d3d9_apply_fog(c: vec4<f32>, f: f32) -> vec4<f32> {
    if (D3D9_FOG_KIND == 0u) {
        return c;
    }
    return vec4<f32>(mix(frame.fog_color.rgb, c.rgb, f), c.a);
}
