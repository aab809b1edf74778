// D3D9 fixed-function vertex lighting in camera space.
// Mirrored line for line by reference/lighting.rs (f64); keep both in step.

// Clamp to the finite f32 range so sums never reach inf and inf * 0 never makes NaN.
fn finite4(x: vec4<f32>) -> vec4<f32> {
    return clamp(x, vec4<f32>(-FLT_MAX), vec4<f32>(FLT_MAX));
}

// A zero (or underflowing) vector stays zero instead of becoming NaN.
fn normalize_or_zero(v: vec3<f32>) -> vec3<f32> {
    let len2 = dot(v, v);
    if (len2 > 0.0) {
        return v * inverseSqrt(len2);
    }
    return vec3<f32>(0.0);
}

// Atten = 1 / (att0 + att1 d + att2 d^2); 1 for directional; 0 beyond range;
// 1/0 clamps to FLT_MAX (DXVK).
fn attenuation(light: Light, d: f32) -> f32 {
    if (light.kind == LIGHT_DIRECTIONAL) {
        return 1.0;
    }
    if (d > light.range) {
        return 0.0;
    }
    let denom = light.att0 + light.att1 * d + light.att2 * d * d;
    if (denom < FLT_MIN_POSITIVE) {
        return FLT_MAX;
    }
    return 1.0 / denom;
}

// Spot factor as the seed: rho = norm(-dir) . norm(vertex -> light), compared with the
// cosines of the half angles; the falloff power is clamped to [0, 1] (DXVK).
fn spot_factor(light: Light, l: vec3<f32>) -> f32 {
    if (light.kind != LIGHT_SPOT) {
        return 1.0;
    }
    let rho = dot(-light.direction.xyz, l);
    if (rho > light.cos_half_theta) {
        return 1.0;
    }
    if (rho <= light.cos_half_phi) {
        return 0.0;
    }
    let t = (rho - light.cos_half_phi) / (light.cos_half_theta - light.cos_half_phi);
    return clamp(pow(t, light.falloff), 0.0, 1.0);
}

fn pick_source(source: u32, material: vec4<f32>, c1: vec4<f32>, c2: vec4<f32>) -> vec4<f32> {
    if (source == 1u) {
        return c1;
    }
    if (source == 2u) {
        return c2;
    }
    return material;
}

struct LitVertex {
    color0: vec4<f32>,
    color1: vec4<f32>,
};

// Lights one vertex. `v` camera-space position, `n` camera-space normal (as transformed,
// not renormalised unless NORMALIZENORMALS), `c1`/`c2` the vertex colours (already
// defaulted when absent).
fn d3d9_light_vertex(v: vec3<f32>, n_in: vec3<f32>, c1: vec4<f32>, c2: vec4<f32>) -> LitVertex {
    if ((frame.flags & STATE_LIGHTING) == 0u) {
        return LitVertex(saturate(c1), saturate(c2));
    }
    var n = n_in;
    if ((frame.flags & STATE_NORMALIZE_NORMALS) != 0u) {
        n = normalize_or_zero(n);
    }
    let cd = pick_source(draw.sources & 3u, draw.diffuse, c1, c2);
    let cs = pick_source((draw.sources >> 2u) & 3u, draw.specular, c1, c2);
    let ca = pick_source((draw.sources >> 4u) & 3u, draw.ambient, c1, c2);
    let ce = pick_source((draw.sources >> 6u) & 3u, draw.emissive, c1, c2);
    let specular_enabled = (frame.flags & STATE_SPECULAR_ENABLE) != 0u;
    let local_viewer = (frame.flags & STATE_LOCAL_VIEWER) != 0u;

    var ambient = vec4<f32>(0.0);
    var diffuse = vec4<f32>(0.0);
    var specular = vec4<f32>(0.0);
    for (var i = 0u; i < frame.light_count; i = i + 1u) {
        let light = lights[i];
        var l = vec3<f32>(0.0);
        var d = 0.0;
        if (light.kind == LIGHT_DIRECTIONAL) {
            l = -light.direction.xyz;
        } else {
            let to_light = light.position.xyz - v;
            d = length(to_light);
            l = normalize_or_zero(to_light);
        }
        let scale = attenuation(light, d) * spot_factor(light, l);
        ambient = finite4(ambient + finite4(light.ambient * scale));
        let n_dot_l = clamp(dot(n, l), 0.0, 1.0);
        diffuse = finite4(diffuse + finite4(light.diffuse * (n_dot_l * scale)));
        if (specular_enabled && n_dot_l > 0.0) {
            var h = vec3<f32>(0.0);
            if (local_viewer) {
                h = normalize_or_zero(normalize_or_zero(-v) + l);
            } else {
                h = normalize_or_zero(l + vec3<f32>(0.0, 0.0, -1.0));
            }
            let n_dot_h = clamp(dot(n, h), 0.0, 1.0);
            if (n_dot_h > 0.0) {
                specular = finite4(specular + finite4(light.specular * (pow(n_dot_h, draw.power) * scale)));
            }
        }
    }
    var color0 = finite4(ce + finite4(ca * frame.global_ambient));
    color0 = finite4(color0 + finite4(ca * ambient));
    color0 = finite4(color0 + finite4(cd * diffuse));
    color0.w = cd.w;
    let color1 = finite4(cs * specular);
    return LitVertex(saturate(color0), saturate(color1));
}

// Camera-space position and normal of a vertex (D3D9: position divided by w as Wine does).
fn view_position(position: vec3<f32>) -> vec3<f32> {
    let p = draw.view_from_object * vec4<f32>(position, 1.0);
    if (p.w != 0.0) {
        return p.xyz / p.w;
    }
    return p.xyz;
}

fn view_normal(normal: vec3<f32>) -> vec3<f32> {
    return (draw.normal_from_object * vec4<f32>(normal, 0.0)).xyz;
}

// The vertex colours with D3D9's defaults for absent streams: colour1 white, colour2 black.
fn vertex_color1(input: VertexInput) -> vec4<f32> {
    if ((draw.flags & HAS_COLOR1) != 0u) {
        return input.color1;
    }
    return vec4<f32>(1.0);
}

fn vertex_color2(input: VertexInput) -> vec4<f32> {
    if ((draw.flags & HAS_COLOR2) != 0u) {
        return input.color2;
    }
    return vec4<f32>(0.0);
}
