// The fixed-function program: D3D9 vertex lighting, then the default texture stages
// (diffuse + specular when SPECULARENABLE, saturated; alpha from the diffuse colour).

struct VertexOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) @COLOR_INTERP color0: vec4<f32>,
    @location(1) @COLOR_INTERP color1: vec4<f32>,
};

fn lit(input: VertexInput) -> LitVertex {
    return d3d9_light_vertex(
        view_position(input.position),
        view_normal(input.normal),
        vertex_color1(input),
        vertex_color2(input),
    );
}

@vertex
fn vs_main(input: VertexInput) -> VertexOutput {
    let l = lit(input);
    let clip = draw.clip_from_object * vec4<f32>(input.position, 1.0);
    return VertexOutput(d3d9_pixel_center(clip), l.color0, l.color1);
}

@fragment
fn fs_main(input: VertexOutput) -> @location(0) vec4<f32> {
    var rgb = input.color0.rgb;
    if ((frame.flags & STATE_SPECULAR_ENABLE) != 0u) {
        rgb = rgb + input.color1.rgb;
    }
    return saturate(vec4<f32>(rgb, input.color0.a));
}

struct ProbeOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) @interpolate(flat) color0: vec4<f32>,
    @location(1) @interpolate(flat) color1: vec4<f32>,
};

struct ProbeTargets {
    @location(0) color0: vec4<f32>,
    @location(1) color1: vec4<f32>,
};

@vertex
fn vs_probe(input: VertexInput) -> ProbeOutput {
    let l = lit(input);
    return ProbeOutput(probe_position(input.index), l.color0, l.color1);
}

@fragment
fn fs_probe(input: ProbeOutput) -> ProbeTargets {
    return ProbeTargets(input.color0, input.color1);
}
