// The entry points of an unlit program (ProgramKind::Unlit), appended to its body. The body
// defines `unlit_vertex(input)`: the clip position, the colour (saturated here) and what
// the vertex probe's second target holds.

struct UnlitVertex {
    clip: vec4<f32>,
    color: vec4<f32>,
    probe: vec4<f32>,
};

struct VertexOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) @COLOR_INTERP color: vec4<f32>,
};

@vertex
fn vs_main(input: VertexInput) -> VertexOutput {
    let v = unlit_vertex(input);
    var out = VertexOutput(d3d9_pixel_center(v.clip), saturate(v.color));
#if POINTS
    // POINTSIZE (scaled at the mesh vertex's eye distance)
    out.position = d3d9_point_clip(out.position, input, d3d9_fixed_point_size(input, input.position));
#endif
    return out;
}

@fragment
fn fs_main(input: VertexOutput) -> D3d9Output {
    return d3d9_output(input.color, input.position);
}
