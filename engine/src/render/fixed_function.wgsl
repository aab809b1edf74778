// The fixed-function program: D3D9 lighting, per vertex (D3D9) or per pixel (PER_PIXEL, the
// engine's extension: the same equations on interpolated inputs), then the default texture
// stages (diffuse + specular when SPECULARENABLE, saturated; alpha from the diffuse colour).

#if PER_PIXEL
@vertex
fn vs_main(input: VertexInput) -> PixelVertex {
    return pixel_vertex(input, input.position, input.normal);
}

@fragment
fn fs_main(input: PixelVertex) -> @location(0) vec4<f32> {
    let l = lit_pixel(input);
    return texture_stages(l.color0, l.color1);
}

// G-buffer passes (checked against the f64 reference per pixel): two Rgba32Float targets each.
struct GBufferTargets {
    @location(0) a: vec4<f32>,
    @location(1) b: vec4<f32>,
};

@fragment
fn fs_gbuffer0(input: PixelVertex) -> GBufferTargets {
    return GBufferTargets(vec4<f32>(input.view_position, f32(instances[input.instance].id)), input.view_normal);
}

@fragment
fn fs_gbuffer1(input: PixelVertex) -> GBufferTargets {
    return GBufferTargets(input.color1, input.color2);
}

@fragment
fn fs_gbuffer2(input: PixelVertex) -> GBufferTargets {
    let l = lit_pixel(input);
    return GBufferTargets(l.color0, l.color1);
}
#else
@vertex
fn vs_main(input: VertexInput) -> LitOutput {
    return lit_output(input, input.position, input.normal);
}

@fragment
fn fs_main(input: LitOutput) -> @location(0) vec4<f32> {
    return texture_stages(input.color0, input.color1);
}
#endif

@vertex
fn vs_probe(input: VertexInput) -> ProbeOutput {
    let l = light_object_vertex(input, input.position, input.normal);
    return ProbeOutput(probe_position(input), l.color0, l.color1);
}

@fragment
fn fs_probe(input: ProbeOutput) -> ProbeTargets {
    return ProbeTargets(input.color0, input.color1);
}
