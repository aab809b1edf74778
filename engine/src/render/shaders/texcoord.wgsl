// D3D9's texture-coordinate processing per stage: the coordinate set (TEXCOORDINDEX) or a
// generated coordinate (its TCI_* flags), the texture transform (D3DTS_TEXTUREn with
// TEXTURETRANSFORMFLAGS) in the vertex stage, the projective divide in the pixel stage.
// Mirrored line for line by reference/texcoord.rs (f64); keep both in step. A stage's modes
// are constants of its pipeline (texturing.rs passes them to these functions from
// `stage{s}_coords` / `sample_stage{s}`), so the compiler folds every other path away.

// TexCoordGen::code
const TCI_PASSTHRU: u32 = 0u;
const TCI_CAMERASPACENORMAL: u32 = 1u;
const TCI_CAMERASPACEPOSITION: u32 = 2u;
const TCI_CAMERASPACEREFLECTIONVECTOR: u32 = 3u;
const TCI_SPHEREMAP: u32 = 4u;

// Components of the stage's coordinate: 3 when generated, else those of set `coord_set`
// (3 bits per set in the instance; 0 for a set the mesh lacks).
fn source_dims(input: VertexInput, coord_set: u32, gen: u32) -> u32 {
    if (gen != TCI_PASSTHRU) {
        return 3u;
    }
    return (instances[input.instance].texcoord_dims >> (3u * coord_set)) & 7u;
}

// `c` with its components from `k` on set to 0.
fn first_components(c: vec4<f32>, k: u32) -> vec4<f32> {
    return select(vec4<f32>(0.0), c, vec4<u32>(0u, 1u, 2u, 3u) < vec4<u32>(k));
}

// A `dims`-component coordinate as the texture matrix sees it: its first missing component
// 1, the others 0, so (u, v) enters as (u, v, 1, 0) and a 2D translation is _31, _32
// (four components, or none, as they are).
fn padded_texcoord(c: vec4<f32>, dims: u32) -> vec4<f32> {
    if (dims == 0u || dims >= 4u) {
        return c;
    }
    var p = first_components(c, dims);
    p[dims] = 1.0;
    return p;
}

// The camera-space reflection vector R = I - 2 (N.I) N, with I the unit vector from the
// eye to the vertex (LOCALVIEWER) or (0, 0, 1), N the normal as lighting sees it.
fn reflection_vector(eye: vec3<f32>, normal: vec3<f32>) -> vec3<f32> {
    var i = vec3<f32>(0.0, 0.0, 1.0);
    if ((frame.flags & STATE_LOCAL_VIEWER) != 0u) {
        i = normalize_or_zero(eye);
    }
    // 2 (N.I) clamped first: a huge normal then gives +-inf, clamped below, never inf * 0
    let k = clamp(2.0 * dot(normal, i), -FLT_MAX, FLT_MAX);
    return finite3(i - k * normal);
}

// The sphere-map coordinate of reflection vector `r`: (rx / m + 1/2, ry / m + 1/2) with
// m = 2 |r - (0, 0, 1)| (Wine's form, which test_generated_texcoords confirms; (1/2, 1/2)
// where r = (0, 0, 1) makes m = 0).
fn sphere_map(r: vec3<f32>) -> vec4<f32> {
    // r / m as (r / |r - z|) / 2: m itself would overflow for a huge r
    let len = length_scaled(r - vec3<f32>(0.0, 0.0, 1.0));
    if (len == 0.0) {
        return vec4<f32>(0.5, 0.5, 0.0, 1.0);
    }
    return vec4<f32>(r.x / len * 0.5 + 0.5, r.y / len * 0.5 + 0.5, 0.0, 1.0);
}

// Clamp to the finite f32 range (a huge normal squared would reach inf).
fn finite3(v: vec3<f32>) -> vec3<f32> {
    return clamp(v, vec3<f32>(-FLT_MAX), vec3<f32>(FLT_MAX));
}

// The stage's coordinate before its transform: set `coord_set` as stored, or generated
// from the camera-space vertex `eye` and normal `normal` as (x, y, z, 1).
fn source_texcoord(input: VertexInput, coord_set: u32, gen: u32, eye: vec3<f32>, normal: vec3<f32>) -> vec4<f32> {
    var n = normal;
    if ((frame.flags & STATE_NORMALIZE_NORMALS) != 0u) {
        n = normalize_or_zero(normal);
    }
    switch gen {
        case TCI_CAMERASPACENORMAL: {
            return vec4<f32>(n, 1.0);
        }
        case TCI_CAMERASPACEPOSITION: {
            return vec4<f32>(eye, 1.0);
        }
        case TCI_CAMERASPACEREFLECTIONVECTOR: {
            return vec4<f32>(reflection_vector(eye, n), 1.0);
        }
        case TCI_SPHEREMAP: {
            return sphere_map(reflection_vector(eye, n));
        }
        default: {
            return vertex_texcoord(input, coord_set);
        }
    }
}

// D3D9's texture transform of a `dims`-component coordinate with TEXTURETRANSFORMFLAGS
// COUNT `count` (0 DISABLE, 1..4) and PROJECTED. DISABLE and COUNT1 apply no matrix: the
// coordinate's own components pass, the rest (w included) read 0. COUNT2..4: the padded
// coordinate times the matrix, components from `count` on 0. PROJECTED copies the divisor
// (the last counted component; without a matrix the coordinate's last) into w, which the
// pixel stage divides by (`projected_texcoord`).
fn transformed_texcoord(c: vec4<f32>, dims: u32, m: mat4x4<f32>, count: u32, projected: bool) -> vec4<f32> {
    if (count < 2u) {
        var t = first_components(c, dims);
        if (projected && dims >= 1u && dims <= 3u) {
            t.w = c[dims - 1u];
        }
        return t;
    }
    var t = first_components(finite4(m * padded_texcoord(c, dims)), count);
    if (projected && count < 4u) {
        t.w = t[count - 1u];
    }
    return t;
}

// The pixel stage's coordinate: with PROJECTED divided by w, else as interpolated. A zero
// w sends each non-zero component to the largest finite value of its sign (0 stays 0), so
// no NaN or inf reaches the sampler.
fn projected_texcoord(c: vec4<f32>, projected: bool) -> vec4<f32> {
    if (!projected) {
        return c;
    }
    if (c.w == 0.0) {
        return vec4<f32>(sign(c.xyz) * FLT_MAX, 1.0);
    }
    return vec4<f32>(finite3(c.xyz / c.w), 1.0);
}
