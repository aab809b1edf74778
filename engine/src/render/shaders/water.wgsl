// Lit water: a flat grid (object xz plane) displaced along object y by damped travelling
// waves, with analytic normals, then D3D9's fixed-function lighting per vertex or per pixel.
// Mirrored in f64 by reference/water.rs. A lit program: entry points from templates/lit.wgsl.

// height = sum a * exp(-alpha d) * sin(k d + phase); normal = normalize(-dh/dx, 1, -dh/dz).
fn water_surface(instance: u32, p: vec3<f32>) -> ObjectSurface {
    let inst = instances[instance];
    var h = 0.0;
    var gx = 0.0;
    var gz = 0.0;
    for (var i = 0u; i < inst.wave_count; i = i + 1u) {
        let w = waves[inst.wave_offset + i];
        let dx = p.x - w.a.x;
        let dz = p.z - w.a.y;
        let d = sqrt(dx * dx + dz * dz);
        let envelope = w.a.z * exp(-w.b.y * d);
        let sc = sincos(inst.sincos, w.a.w * d + w.b.x);
        h = h + envelope * sc.x;
        // d/dd of envelope * sin; the d = 0 vertex is the cone's tip: no slope from it
        if (d > 0.0) {
            let slope = envelope * (w.a.w * sc.y - w.b.y * sc.x) / d;
            gx = gx + slope * dx;
            gz = gz + slope * dz;
        }
    }
    return ObjectSurface(vec3<f32>(p.x, p.y + h, p.z), normalize(vec3<f32>(-gx, 1.0, -gz)));
}

fn object_surface(input: VertexInput) -> ObjectSurface {
    return water_surface(input.instance, input.position);
}

// Probe: colour1 = (height, object normal).
fn probe_color1(input: VertexInput, s: ObjectSurface, l: LitVertex) -> vec4<f32> {
    return vec4<f32>(s.position.y - input.position.y, s.normal);
}
