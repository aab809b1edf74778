// The peer comparison's water for Bevy: the engine's lit-water displacement (peers/scene's
// PeerWave, the same sum as the engine's water.wgsl), then Bevy's standard mesh vertex
// outputs; StandardMaterial's fragment shader lights it. Right-handed local space: the
// Rust side mirrored the wave centres' z.
#import bevy_pbr::{
    mesh_functions,
    forward_io::{Vertex, VertexOutput},
    view_transformations::position_world_to_clip,
}

struct Water {
    // a = (x, z, amplitude, wavenumber), b = (phase, spatial damping, 0, 0)
    a: array<vec4<f32>, 32>,
    b: array<vec4<f32>, 32>,
    count: vec4<u32>,
}

@group(#{MATERIAL_BIND_GROUP}) @binding(100) var<uniform> water: Water;

@vertex
fn vertex(vertex: Vertex) -> VertexOutput {
    var out: VertexOutput;
    let p = vertex.position;
    var h = 0.0;
    var gx = 0.0;
    var gz = 0.0;
    for (var i = 0u; i < water.count.x; i = i + 1u) {
        let a = water.a[i];
        let b = water.b[i];
        let dx = p.x - a.x;
        let dz = p.z - a.y;
        let d = sqrt(dx * dx + dz * dz);
        let envelope = a.z * exp(-b.y * d);
        let s = sin(a.w * d + b.x);
        let c = cos(a.w * d + b.x);
        h = h + envelope * s;
        if (d > 0.0) {
            let slope = envelope * (a.w * c - b.y * s) / d;
            gx = gx + slope * dx;
            gz = gz + slope * dz;
        }
    }
    let local = vec3<f32>(p.x, p.y + h, p.z);
    let normal = normalize(vec3<f32>(-gx, 1.0, -gz));
    let world_from_local = mesh_functions::get_world_from_local(vertex.instance_index);
    out.world_normal = mesh_functions::mesh_normal_local_to_world(normal, vertex.instance_index);
    out.world_position = mesh_functions::mesh_position_local_to_world(world_from_local, vec4<f32>(local, 1.0));
    out.position = position_world_to_clip(out.world_position.xyz);
#ifdef VERTEX_OUTPUT_INSTANCE_INDEX
    out.instance_index = vertex.instance_index;
#endif
    return out;
}
