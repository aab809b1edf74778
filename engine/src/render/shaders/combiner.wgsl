// The texture stages' bump-environment helpers (the combiner itself is generated per chain:
// combiner.rs). Mirrored in f64 by reference/combiner.rs (`bump_offset`, `bump_luminance`).

// BUMPENVMAP's perturbation of the next stage's (u, v) from the bump stage's texel (du in
// red, dv in green: V8U8's U and V) through its BUMPENVMAT: u' = u + m00 du + m10 dv,
// v' = v + m01 du + m11 dv.
fn d3d9_bump_offset(bump_texel: vec4<f32>, bump: StageParams) -> vec2<f32> {
    let m = bump.bump_matrix;
    let d = bump_texel.xy;
    return vec2<f32>(m.x * d.x + m.z * d.y, m.y * d.x + m.w * d.y);
}

// BUMPENVMAPLUMINANCE's scale of the next stage's texel, all four channels (wined3d):
// L = saturate(lum * BUMPENVLSCALE + BUMPENVLOFFSET), the luminance in the bump texel's blue.
fn d3d9_bump_luminance(texel: vec4<f32>, bump_texel: vec4<f32>, bump: StageParams) -> vec4<f32> {
    let l = saturate(bump_texel.z * bump.bump_luminance.x + bump.bump_luminance.y);
    return texel * l;
}
