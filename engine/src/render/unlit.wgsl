// The unlit program: colour1 if the mesh has it, else the material's diffuse colour.
// Proves ShaderProgram is open: it is an ordinary program body like a user's WGSL.

struct VertexOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) @COLOR_INTERP color: vec4<f32>,
};

fn unlit_color(input: VertexInput) -> vec4<f32> {
    if ((instances[input.instance].flags & HAS_COLOR1) != 0u) {
        return saturate(input.color1);
    }
    return saturate(material_of(input.instance).diffuse);
}

@vertex
fn vs_main(input: VertexInput) -> VertexOutput {
    let clip = clip_position(input.instance, input.position);
    return VertexOutput(d3d9_pixel_center(clip), unlit_color(input));
}

@fragment
fn fs_main(input: VertexOutput) -> @location(0) vec4<f32> {
    return input.color;
}

@vertex
fn vs_probe(input: VertexInput) -> ProbeOutput {
    return ProbeOutput(probe_position(input), unlit_color(input), vec4<f32>(0.0));
}

@fragment
fn fs_probe(input: ProbeOutput) -> ProbeTargets {
    return ProbeTargets(input.color0, input.color1);
}
