// Test-only entry points of a lit program (the vertex probe and the G-buffer passes, checked
// against the f64 reference). The body defines `probe_color1(input, surface, lit)`: what the
// probe's second target holds (the lit specular colour, or a program's own debug values).

@vertex
fn vs_probe(input: VertexInput) -> ProbeOutput {
    let s = object_surface(input);
    let l = light_object_vertex(input, s.position, s.normal);
    return ProbeOutput(probe_position(input), l.color0, probe_color1(input, s, l));
}

// The texture-coordinate probe: texture stage 0's and 1's coordinates as the vertex stage
// computes them (before interpolation and the projective divide), zeros past the layout.
@vertex
fn vs_probe_texcoords(input: VertexInput) -> ProbeOutput {
    let s = object_surface(input);
    let eye = view_position(input.instance, s.position);
    let n = view_normal(input.instance, s.normal);
    return ProbeOutput(probe_position(input), probe_texcoord0(input, eye, n), probe_texcoord1(input, eye, n));
}

#if PER_PIXEL
// G-buffer passes: two Rgba32Float targets each.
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

// Texture probes: stage 0's (fs_gbuffer3) and stage 1's (fs_gbuffer4) interpolated
// texture coordinates and sampled value (zeros where the stage is not bound).
@fragment
fn fs_gbuffer3(input: PixelVertex) -> GBufferTargets {
    return texture_probe0(input);
}

@fragment
fn fs_gbuffer4(input: PixelVertex) -> GBufferTargets {
    return texture_probe1(input);
}

// The texture stages' combined and fogged colour, as fs_main outputs it before the 8-bit
// target, and the fog factor.
@fragment
fn fs_gbuffer5(input: PixelVertex) -> GBufferTargets {
    let l = lit_pixel(input);
    return GBufferTargets(d3d9_apply_fog(@PIXEL_CHAIN, @FOG_FACTOR), vec4<f32>(@FOG_FACTOR, 0.0, 0.0, 0.0));
}
#endif

// The debug data pass (`render::debug`): the interpolated camera-space normal and the
// lights that reach the fragment; per-pixel variants only (the pass lights per pixel), the
// others as an unlit program's.
#if PER_PIXEL
// The lights of the instance's list (after the engine's light culling) that reach the
// fragment: directional lights, and point and spot lights within their range (spot lights
// inside their outer cone, phi).
fn debug_lights_reaching(input: PixelVertex) -> u32 {
    let inst = instances[input.instance];
    var count = 0u;
    for (var k = 0u; k < inst.light_count; k += 1u) {
        let light = lights[light_indices[inst.light_offset + k]];
        if (light.kind == LIGHT_DIRECTIONAL) {
            count += 1u;
            continue;
        }
        let to_light = light.position.xyz - input.view_position;
        let d = length(to_light);
        if (d > light.range) {
            continue;
        }
        if (light.kind == LIGHT_SPOT && d > 0.0 && spot_factor(light, to_light / d) == 0.0) {
            continue;
        }
        count += 1u;
    }
    return count;
}

@fragment
fn fs_debug_data(input: PixelVertex) -> DebugTargets {
    return debug_targets(input.position, input.view_normal.xyz, debug_lights_reaching(input));
}
#else
@fragment
fn fs_debug_data(@builtin(position) position: vec4<f32>) -> DebugTargets {
    return debug_targets(position, vec3<f32>(0.0), 0u);
}
#endif
