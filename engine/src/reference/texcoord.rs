//! D3D9's per-stage texture-coordinate processing in f64, mirroring `texcoord.wgsl` step for
//! step: the set padded for the transform, the generated coordinates (camera-space normal,
//! position, reflection vector, sphere map), the texture transform with its component
//! count, and the per-pixel projective divide; plus the cube face a direction selects.

use glam::{DMat4, DVec2, DVec3, DVec4};

use super::lighting::normalize_or_zero;
use crate::texcoord::{StageCoords, TexCoordGen};
use crate::texture::CubeFace;

/// The largest finite f32, as the shader clamps to it.
const FLT_MAX: f64 = f32::MAX as f64;

/// The render states texture-coordinate generation reads.
#[derive(Clone, Copy, Debug, Default)]
pub struct GenStates {
    /// `LOCALVIEWER`: the reflection vector uses the direction from the eye to the vertex.
    pub local_viewer: bool,
    /// `NORMALIZENORMALS`: the normal is normalised first.
    pub normalize_normals: bool,
}

/// `c` with its components from `k` on set to 0 (WGSL: `first_components`).
pub fn first_components(c: DVec4, k: u32) -> DVec4 {
    let mut a = c.to_array();
    for (i, x) in a.iter_mut().enumerate() {
        if i as u32 >= k {
            *x = 0.0;
        }
    }
    DVec4::from_array(a)
}

/// A `dims`-component coordinate as the texture matrix sees it (WGSL: `padded_texcoord`):
/// its first missing component 1, the others 0 (four components, or none, as they are).
pub fn padded(c: DVec4, dims: u32) -> DVec4 {
    if dims == 0 || dims >= 4 {
        return c;
    }
    let mut a = first_components(c, dims).to_array();
    a[dims as usize] = 1.0;
    DVec4::from_array(a)
}

fn finite3(v: DVec3) -> DVec3 {
    v.clamp(DVec3::splat(-FLT_MAX), DVec3::splat(FLT_MAX))
}

/// The camera-space reflection vector `R = I - 2 (N.I) N` (WGSL: `reflection_vector`):
/// `I` the unit vector from the eye to `eye` (the camera-space vertex) with LOCALVIEWER,
/// else (0, 0, 1).
pub fn reflection_vector(eye: DVec3, normal: DVec3, local_viewer: bool) -> DVec3 {
    let i = if local_viewer {
        normalize_or_zero(eye)
    } else {
        DVec3::Z
    };
    // 2 (N.I) clamped to the f32 range first, as the shader (no inf * 0 there)
    let k = (2.0 * normal.dot(i)).clamp(-FLT_MAX, FLT_MAX);
    finite3(i - k * normal)
}

/// The sphere-map coordinate of reflection vector `r` (WGSL: `sphere_map`): `r / m` as
/// `(r / |r - z|) / 2`, so a huge `r` does not overflow `m`.
pub fn sphere_map(r: DVec3) -> DVec4 {
    let len = (r - DVec3::Z).length().min(FLT_MAX);
    if len == 0.0 {
        return DVec4::new(0.5, 0.5, 0.0, 1.0);
    }
    DVec4::new(r.x / len * 0.5 + 0.5, r.y / len * 0.5 + 0.5, 0.0, 1.0)
}

/// The stage's coordinate before its transform (WGSL: `source_texcoord`): the vertex's set
/// `set` as stored, or the generated one from the camera-space vertex `eye` and normal
/// `normal` as (x, y, z, 1); with its component count (3 when generated, else `dims`).
pub fn source(
    coords: &StageCoords,
    set: DVec4,
    dims: u32,
    eye: DVec3,
    normal: DVec3,
    states: GenStates,
) -> (DVec4, u32) {
    let n = if states.normalize_normals {
        normalize_or_zero(normal)
    } else {
        normal
    };
    let reflection = || reflection_vector(eye, n, states.local_viewer);
    let c = match coords.generate {
        TexCoordGen::PassThru => return (set, dims),
        TexCoordGen::CameraSpaceNormal => n.extend(1.0),
        TexCoordGen::CameraSpacePosition => eye.extend(1.0),
        TexCoordGen::CameraSpaceReflectionVector => reflection().extend(1.0),
        TexCoordGen::SphereMap => sphere_map(reflection()),
    };
    (c, 3)
}

/// D3D9's texture transform (WGSL: `transformed_texcoord`): `count` 0 (DISABLE) or 1
/// applies no matrix and keeps the coordinate's `dims` components (w 0 unless it has
/// four); 2..=4 multiplies the padded coordinate and keeps `count` components; PROJECTED
/// copies the divisor (the last counted component, or the coordinate's last) into w.
pub fn transformed(c: DVec4, dims: u32, matrix: &DMat4, count: u32, projected: bool) -> DVec4 {
    if count < 2 {
        let mut t = first_components(c, dims);
        if projected && (1..=3).contains(&dims) {
            t.w = c[dims as usize - 1];
        }
        return t;
    }
    let m = (*matrix * padded(c, dims)).clamp(DVec4::splat(-FLT_MAX), DVec4::splat(FLT_MAX));
    let mut t = first_components(m, count);
    if projected {
        // the divisor is the last counted component (with four, w already is)
        t.w = t[count as usize - 1];
    }
    t
}

/// The vertex stage's coordinate of a stage: [`source`] then [`transformed`] (WGSL:
/// `stage{s}_coords`) with the f32 matrix the GPU gets, in f64. `set` is the vertex's set
/// as the shader reads it (missing components 0, w 1) with `dims` components (0: the mesh
/// lacks the set, which reads (0, 0, 0, 1)).
pub fn vertex_coords(
    coords: &StageCoords,
    set: DVec4,
    dims: u32,
    eye: DVec3,
    normal: DVec3,
    states: GenStates,
) -> DVec4 {
    let (c, dims) = source(coords, set, dims, eye, normal, states);
    let t = &coords.transform;
    transformed(c, dims, &t.matrix.as_dmat4(), t.count.count(), t.projected)
}

/// The pixel stage's coordinate (WGSL: `projected_texcoord`): with PROJECTED divided by w
/// and clamped to the finite f32 range; a zero w sends a non-zero component to the
/// largest finite value of its sign and leaves a zero one 0.
pub fn projected(c: DVec4, projected: bool) -> DVec4 {
    if !projected {
        return c;
    }
    if c.w == 0.0 {
        let s = |x: f64| if x == 0.0 { 0.0 } else { x.signum() * FLT_MAX };
        return DVec4::new(s(c.x), s(c.y), s(c.z), 1.0);
    }
    finite3(c.truncate() / c.w).extend(1.0)
}

/// The cube face a direction selects and its face coordinates `(s, t)` in [0, 1]
/// (`texture/cube.rs`'s table: the axis of largest magnitude; on a tie, which GPUs settle
/// as they like, z, then y, then x). `None` for a zero or non-finite direction, whose
/// sample no API defines.
pub fn cube_face(d: DVec3) -> Option<(CubeFace, DVec2)> {
    if !d.is_finite() || d == DVec3::ZERO {
        return None;
    }
    let a = d.abs();
    let face = if a.z >= a.x && a.z >= a.y {
        if d.z >= 0.0 {
            CubeFace::PositiveZ
        } else {
            CubeFace::NegativeZ
        }
    } else if a.y >= a.x {
        if d.y >= 0.0 {
            CubeFace::PositiveY
        } else {
            CubeFace::NegativeY
        }
    } else if d.x >= 0.0 {
        CubeFace::PositiveX
    } else {
        CubeFace::NegativeX
    };
    Some((face, face_coords(face, d)))
}

/// The face coordinates `(s, t)` of direction `d` on `face` (`texture/cube.rs`'s table),
/// `face`'s major axis kept even where another axis is larger (for derivatives).
pub fn face_coords(face: CubeFace, d: DVec3) -> DVec2 {
    let (sc, tc, ma) = match face {
        CubeFace::PositiveX => (-d.z, -d.y, d.x),
        CubeFace::NegativeX => (d.z, -d.y, -d.x),
        CubeFace::PositiveY => (d.x, d.z, d.y),
        CubeFace::NegativeY => (d.x, -d.z, -d.y),
        CubeFace::PositiveZ => (d.x, -d.y, d.z),
        CubeFace::NegativeZ => (-d.x, -d.y, -d.z),
    };
    DVec2::new((sc / ma + 1.0) * 0.5, (tc / ma + 1.0) * 0.5)
}

/// Texture stages 0 and 1's vertex coordinates of every vertex of `entity`'s mesh in f64
/// (the texture-coordinate probe's outputs: `Renderer::probe_texcoords`), zeros for a
/// stage without a texture. `None` without a mesh or camera.
pub fn texcoord_entity(scene: &crate::Scene, entity: hecs::Entity) -> Option<Vec<[DVec4; 2]>> {
    let inputs = super::entity_inputs(scene, entity)?;
    let mesh = scene.world.get::<&crate::Mesh>(entity).ok()?;
    let textures = scene.world.get::<&crate::Textures>(entity).ok();
    let states = GenStates {
        local_viewer: scene.states.local_viewer,
        normalize_normals: scene.states.normalize_normals,
    };
    let stages: Vec<Option<(StageCoords, u32)>> = (0..2)
        .map(|s| {
            let t = textures.as_ref()?;
            t.stages[s]
                .as_ref()
                .map(|st| (st.coords, st.texcoord_index))
        })
        .collect();
    Some(
        inputs
            .vertices
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let mut out = [DVec4::ZERO; 2];
                for (o, stage) in out.iter_mut().zip(&stages) {
                    let Some((coords, index)) = stage else {
                        continue;
                    };
                    let (set, dims) = vertex_set(&mesh, i, *index);
                    *o = vertex_coords(coords, set, dims, v.position, v.normal, states);
                }
                out
            })
            .collect(),
    )
}

/// Set `index` of vertex `i` as the shader reads it (panics if `i` is not a vertex of
/// `mesh`) (set 0: (u, v, 0, 1); set k: its
/// components, the rest (0, 0, 1); a missing set (0, 0, 0, 1)) and its component count.
pub fn vertex_set(mesh: &crate::Mesh, i: usize, index: u32) -> (DVec4, u32) {
    if index == 0 {
        let t = mesh.vertices[i].texcoord.as_dvec2();
        return (DVec4::new(t.x, t.y, 0.0, 1.0), 2);
    }
    match mesh.texcoord_sets.get(index as usize - 1) {
        Some(set) => (
            set.read(i).as_dvec4(),
            u32::from(set.components.clamp(1, 4)),
        ),
        None => (DVec4::new(0.0, 0.0, 0.0, 1.0), 0),
    }
}
