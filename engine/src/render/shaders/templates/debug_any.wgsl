// The debug data pass of a program that lights nothing (unlit, vertex shaders, raw WGSL):
// no normal, no lights, the depth of the fragment.
@fragment
fn fs_debug_data(@builtin(position) position: vec4<f32>) -> DebugTargets {
    return debug_targets(position, vec3<f32>(0.0), 0u);
}
