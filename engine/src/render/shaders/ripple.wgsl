// Ripple.vsh (the seed's vs_1_1 listing, completed), instruction for instruction.
// Constants as the seed: c0-c3 view-projection (here clip_from_world, times the entity's
// transform, identity in the seed), c4 = (time, 0, 0.5, 1), c7 = (pi, 1/2pi, 2pi, 0.05),
// c10 / c11 the sin / cos Taylor coefficients (in sincos.wgsl). Unlit: the colour is oD0
// (entry points: templates/unlit.wgsl).

struct Ripple {
    clip: vec4<f32>,
    // oD0
    color: vec4<f32>,
    // (height, sin, cos, theta) for the probe
    debug: vec4<f32>,
};

fn ripple(input: VertexInput) -> Ripple {
    let inst = instances[input.instance];
    // mov r0.x, v0.x / mov r0.y, c4.w / mov r0.z, v0.y / mov r0.w, c4.w
    var r0 = vec4<f32>(input.position.x, 1.0, input.position.y, 1.0);
    // mov r4.xz, r0 / mov r4.y, c4.y
    let r4 = vec3<f32>(r0.x, 0.0, r0.z);
    // dp3 r4.x, r4, r4 / rsq / rcp: D3D9's rsq(0) is FLT_MAX (WGSL's inverseSqrt(0) is not
    // defined), so d = 1 / FLT_MAX ~ 0 at the centre.
    let d2 = dot(r4, r4);
    var rs = FLT_MAX;
    if (d2 > 0.0) {
        rs = inverseSqrt(d2);
    }
    let d = 1.0 / rs;
    // mul r4.xyz, r4, c4.x: theta = d * time
    let theta = d * frame.time;
    // wrap into [-pi, pi) (add, mul, frc, mul, add) and the 4-term Taylor dp4s
    let sc = sincos(inst.sincos, theta);
    // mul r0.y, sin, c7.w
    r0.y = sc.x * 0.05;
    // oD0 = (1 - cos) * 0.5
    let color = vec4<f32>((1.0 - sc.y) * 0.5);
    // m4x4 oPos, r0, c0
    let clip = frame.clip_from_world * (inst.world_from_object * r0);
    return Ripple(clip, color, vec4<f32>(r0.y, sc.x, sc.y, theta));
}

// oPos, oD0 and (height, sin, cos, theta) for the probe
fn unlit_vertex(input: VertexInput) -> UnlitVertex {
    let r = ripple(input);
    return UnlitVertex(r.clip, r.color, r.debug);
}
