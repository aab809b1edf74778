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

// Set `coord_set` of the vertex as the texture transform sees it: D3D9 pads a coordinate
// with fewer than four components with a 1 after its last one and zeros after that:
// (u, 1, 0, 0), (u, v, 1, 0), (u, v, w, 1); four components as stored.
fn padded_texcoord(input: VertexInput, coord_set: u32) -> vec4<f32> {
    let c = vertex_texcoord(input, coord_set);
    let dims = (instances[input.instance].texcoord_dims >> (3u * coord_set)) & 7u;
    switch dims {
        case 1u: {
            return vec4<f32>(c.x, 1.0, 0.0, 0.0);
        }
        case 2u: {
            return vec4<f32>(c.xy, 1.0, 0.0);
        }
        case 3u: {
            return vec4<f32>(c.xyz, 1.0);
        }
        default: {
            return c;
        }
    }
}

// The camera-space reflection vector R = I - 2 (N.I) N, with I the unit vector from the
// eye to the vertex (LOCALVIEWER) or (0, 0, 1), N the normal as lighting sees it.
fn reflection_vector(eye: vec3<f32>, normal: vec3<f32>) -> vec3<f32> {
    var i = vec3<f32>(0.0, 0.0, 1.0);
    if ((frame.flags & STATE_LOCAL_VIEWER) != 0u) {
        i = normalize_or_zero(eye);
    }
    return finite3(i - 2.0 * dot(normal, i) * normal);
}

// The sphere-map coordinate of reflection vector `r`: (rx / m + 1/2, ry / m + 1/2) with
// m = 2 |r - (0, 0, 1)| (the centre, 1/2, where r points straight at the eye... m = 0).
fn sphere_map(r: vec3<f32>) -> vec4<f32> {
    let m = 2.0 * length_scaled(r - vec3<f32>(0.0, 0.0, 1.0));
    if (m == 0.0) {
        return vec4<f32>(0.5, 0.5, 0.0, 1.0);
    }
    return vec4<f32>(r.x / m + 0.5, r.y / m + 0.5, 0.0, 1.0);
}

// Clamp to the finite f32 range (a huge normal squared would reach inf).
fn finite3(v: vec3<f32>) -> vec3<f32> {
    return clamp(v, vec3<f32>(-FLT_MAX), vec3<f32>(FLT_MAX));
}

// The stage's coordinate before its transform: the set (padded when `pad`: a transform
// follows; else as stored, missing components (0, 0, 1)), or generated from the
// camera-space vertex `eye` and normal `normal` as (x, y, z, 1).
fn source_texcoord(input: VertexInput, coord_set: u32, gen: u32, pad: bool, eye: vec3<f32>, normal: vec3<f32>) -> vec4<f32> {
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
            if (pad) {
                return padded_texcoord(input, coord_set);
            }
            return vertex_texcoord(input, coord_set);
        }
    }
}

// The texture transform with COUNTn components passed on (count 0: DISABLE, the
// coordinate as it is). Components past the count read 0, except that a fourth the
// count leaves out reads 1 (D3D9 then samples a 2D texture at (x, y) and projects by 1).
fn transformed_texcoord(c: vec4<f32>, m: mat4x4<f32>, count: u32) -> vec4<f32> {
    if (count == 0u) {
        return c;
    }
    let t = m * c;
    switch count {
        case 1u: {
            return vec4<f32>(t.x, 0.0, 0.0, 1.0);
        }
        case 2u: {
            return vec4<f32>(t.xy, 0.0, 1.0);
        }
        case 3u: {
            return vec4<f32>(t.xyz, 1.0);
        }
        default: {
            return t;
        }
    }
}

// The pixel stage's coordinate: with PROJECTED divided by the last counted component (the
// fourth when the count is 4 or DISABLE), else as interpolated. A zero divisor gives
// 0 / 0 = 0 and x / 0 the largest finite value of x's sign (no NaN or inf reaches the
// sampler).
fn projected_texcoord(c: vec4<f32>, count: u32, projected: bool) -> vec4<f32> {
    if (!projected) {
        return c;
    }
    var q = c.w;
    switch count {
        case 1u: {
            q = c.x;
        }
        case 2u: {
            q = c.y;
        }
        case 3u: {
            q = c.z;
        }
        default: {}
    }
    if (q == 0.0) {
        return vec4<f32>(sign(c.xyz) * FLT_MAX, 1.0);
    }
    return vec4<f32>(finite3(c.xyz / q), 1.0);
}
