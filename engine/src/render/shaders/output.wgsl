// The end of the pixel pipeline in the shader (draw_states.rs; the variant's D3D9_ALPHA_* and
// D3D9_*_BIAS constants come from output_code.rs): D3D9's alpha test and depth bias. Blending,
// colour writes and the stencil test are pipeline state. Mirrored in f64 by reference/blend.rs.
// Without ALPHA_TEST there is no discard and without DEPTH_BIAS no depth output, so the
// driver keeps its early depth test.

#if DEPTH_BIAS
struct D3d9Output {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
};
#else
struct D3d9Output {
    @location(0) color: vec4<f32>,
};
#endif

// Whether the 8-bit alpha roundEven(a * 255) passes D3D9_ALPHA_FUNC against ALPHAREF & 0xff
// (CompareFunc order: 0 NEVER, 1 LESS, 2 EQUAL, 3 LESSEQUAL, 4 GREATER, 5 NOTEQUAL,
// 6 GREATEREQUAL, 7 ALWAYS; the pixel's alpha on the left, as D3D9's).
fn d3d9_alpha_passes(a: f32) -> bool {
    let a8 = u32(round(saturate(a) * 255.0));
    let r = D3D9_ALPHA_REF;
    switch (D3D9_ALPHA_FUNC) {
        case 0u: { return false; }
        case 1u: { return a8 < r; }
        case 2u: { return a8 == r; }
        case 3u: { return a8 <= r; }
        case 4u: { return a8 > r; }
        case 5u: { return a8 != r; }
        case 6u: { return a8 >= r; }
        default: { return true; }
    }
}

// D3D9's biased depth: z + DEPTHBIAS + SLOPESCALEDEPTHBIAS * max(|dz/dx|, |dz/dy|) (the
// triangle's depth slope: z is linear on screen), clamped to the depth range.
fn d3d9_biased_depth(z: f32) -> f32 {
    let slope = max(abs(dpdx(z)), abs(dpdy(z)));
    return saturate(z + D3D9_DEPTH_BIAS + D3D9_SLOPE_BIAS * slope);
}

// The fragment's outputs: colour `c` of the fragment at framebuffer position `p`, alpha
// tested (discarded when it fails), with the biased depth.
fn d3d9_output(c: vec4<f32>, p: vec4<f32>) -> D3d9Output {
#if DEPTH_BIAS
    let depth = d3d9_biased_depth(p.z);
#endif
#if ALPHA_TEST
    if (!d3d9_alpha_passes(c.a)) {
        discard;
    }
#endif
#if DEPTH_BIAS
    return D3d9Output(c, depth);
#else
    return D3d9Output(c);
#endif
}
