// Debug-view entry points (`render::debug`), appended to every program of every kind: they
// read only what every vertex stage outputs, so user WGSL (raw programs) has them too. The
// names `DebugTargets`, `debug_targets`, `fs_debug_data` and `fs_debug_wire` are reserved.

// The debug data pass's two Rgba32Float targets: the camera-space normal (xyz, zero where
// the program has none) and the depth buffer's value, the lights evaluated, coverage.
struct DebugTargets {
    @location(0) normal: vec4<f32>,
    @location(1) data: vec4<f32>,
};

fn debug_targets(position: vec4<f32>, normal: vec3<f32>, lights: u32) -> DebugTargets {
    return DebugTargets(vec4<f32>(normal, 1.0), vec4<f32>(position.z, f32(lights), 0.0, 1.0));
}

// The wireframe: every rasterised line one colour.
@fragment
fn fs_debug_wire(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(1.0, 0.85, 0.2, 1.0);
}
