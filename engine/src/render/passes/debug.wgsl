// The debug views' compose pass (`passes::debug`): turns the debug geometry passes' data
// (or the two lit pictures) into the view's colours. One full-screen triangle; every texel
// read with textureLoad at its own pixel (no filtering).

struct Params {
    // camera from clip: recovers camera-space z from the depth buffer's value
    view_from_clip: mat4x4<f32>,
    // camera-space z of the near and far planes
    near: f32,
    far: f32,
    // 1 normals, 2 depth, 3 lights, 4 difference, 5 wireframe
    view: u32,
    // wireframe only: 1 = find edges here (no POLYGON_MODE_LINE), 0 = lines drawn after
    edges: u32,
};

@group(0) @binding(0) var<uniform> params: Params;
// the data pass: camera-space normal (xyz; zero for programs that light nothing), coverage
@group(0) @binding(1) var normals: texture_2d<f32>;
// the data pass: depth buffer value, lights evaluated, 0, coverage (0: background)
@group(0) @binding(2) var data: texture_2d<f32>;
// the lit picture (RGBA8), and the second lit picture of the difference view
@group(0) @binding(3) var color_a: texture_2d<f32>;
@group(0) @binding(4) var color_b: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let x = f32((i << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(i & 2u) * 2.0 - 1.0;
    return vec4<f32>(x, y, 0.0, 1.0);
}

// Camera-space z of the fragment at pixel `p` with depth-buffer value `d`.
fn view_z(p: vec2<f32>, d: f32) -> f32 {
    let size = vec2<f32>(textureDimensions(data));
    let ndc = vec2<f32>(p.x / size.x * 2.0 - 1.0, 1.0 - p.y / size.y * 2.0);
    let v = params.view_from_clip * vec4<f32>(ndc, d, 1.0);
    return v.z / v.w;
}

// Depth as 0 (near) .. 1 (far), logarithmic in camera-space z where the near plane is in
// front of the camera (each doubling of the distance the same step: near and far objects
// both stay visible under a far plane 1e4 nears away), else linear; the background is far.
fn depth01(p: vec2<i32>) -> f32 {
    let t = textureLoad(data, p, 0);
    if (t.w == 0.0) {
        return 1.0;
    }
    let z = view_z(vec2<f32>(p) + vec2<f32>(0.5), t.x);
    let n = params.near;
    let f = params.far;
    if (n > 0.0 && f > n) {
        return clamp(log2(max(z, n) / n) / log2(f / n), 0.0, 1.0);
    }
    return clamp((z - n) / max(f - n, 1e-30), 0.0, 1.0);
}

// The heat map of a light count: black 0, then blue 1, cyan, green, yellow, red 8 (D3D9's
// limit; linear between), red to white over 9..16, white past 16.
fn heat(count: f32) -> vec3<f32> {
    if (count < 0.5) {
        return vec3<f32>(0.0);
    }
    if (count > 8.5) {
        let w = clamp((count - 8.0) / 8.0, 0.0, 1.0);
        return vec3<f32>(1.0, w, w);
    }
    let t = (count - 1.0) / 7.0;
    let r = clamp((t - 0.5) * 4.0, 0.0, 1.0);
    let g = clamp(min(t, 1.0 - t) * 4.0, 0.0, 1.0);
    let b = clamp((0.5 - t) * 4.0, 0.0, 1.0);
    return vec3<f32>(r, g, b);
}

// Camera-space z at pixel `p` (the far plane's for the background).
fn z_at(p: vec2<i32>) -> f32 {
    let t = textureLoad(data, p, 0);
    if (t.w == 0.0) {
        return params.far;
    }
    return view_z(vec2<f32>(p) + vec2<f32>(0.5), t.x);
}

// 1 where pixel `p` lies on an edge for the overlay: coverage changes, camera-space z jumps
// by more than 2 % against its right or lower neighbour, or the normals turn by more than
// about 37 degrees (silhouettes and creases; not the edges inside a smooth surface).
fn edge(p: vec2<i32>) -> f32 {
    let size = vec2<i32>(textureDimensions(data));
    let covered = textureLoad(data, p, 0).w;
    let z0 = z_at(p);
    let n0 = textureLoad(normals, p, 0).xyz;
    var e = 0.0;
    for (var k = 0; k < 2; k += 1) {
        let o = min(p + select(vec2<i32>(0, 1), vec2<i32>(1, 0), k == 0), size - vec2<i32>(1));
        let z1 = z_at(o);
        if (textureLoad(data, o, 0).w != covered || abs(z1 - z0) > 0.02 * max(abs(z0), abs(z1))) {
            e = 1.0;
        }
        let n1 = textureLoad(normals, o, 0).xyz;
        if (dot(n0, n0) > 0.0 && dot(n1, n1) > 0.0 && dot(normalize(n0), normalize(n1)) < 0.8) {
            e = 1.0;
        }
    }
    return e;
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(position.xy);
    switch params.view {
        case 1u: {
            let t = textureLoad(normals, p, 0);
            let covered = textureLoad(data, p, 0).w;
            if (covered == 0.0) {
                return vec4<f32>(0.0, 0.0, 0.0, 1.0);
            }
            if (dot(t.xyz, t.xyz) == 0.0) {
                return vec4<f32>(0.5, 0.5, 0.5, 1.0);
            }
            return vec4<f32>(normalize(t.xyz) * 0.5 + vec3<f32>(0.5), 1.0);
        }
        case 2u: {
            return vec4<f32>(vec3<f32>(depth01(p)), 1.0);
        }
        case 3u: {
            return vec4<f32>(heat(textureLoad(data, p, 0).y), 1.0);
        }
        case 4u: {
            let a = textureLoad(color_a, p, 0).rgb;
            let b = textureLoad(color_b, p, 0).rgb;
            return vec4<f32>(min(abs(a - b) * 8.0, vec3<f32>(1.0)), 1.0);
        }
        default: {
            let dim = textureLoad(color_a, p, 0).rgb * 0.5;
            if (params.edges == 1u && edge(p) > 0.0) {
                return vec4<f32>(1.0, 0.85, 0.2, 1.0);
            }
            return vec4<f32>(dim, 1.0);
        }
    }
}
