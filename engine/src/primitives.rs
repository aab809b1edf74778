//! Built-in meshes: subdivided grid, cube and UV sphere, all with clockwise front faces
//! (D3D9's convention) as seen from outside / from -z for the grid.

use glam::{Vec2, Vec3};

use crate::mesh::{check_mesh_budget, MeshBudgetError, MeshData, Vertex};

/// Vertex and index counts of a `columns x rows` grid (`None` where u64 overflows).
pub fn grid_size(columns: u32, rows: u32) -> (Option<u64>, Option<u64>) {
    let (c, r) = (u64::from(columns), u64::from(rows));
    let vertices = (c + 1).checked_mul(r + 1);
    let indices = c.checked_mul(r).and_then(|n| n.checked_mul(6));
    (vertices, indices)
}

/// Vertex and index counts of a UV sphere (`None` where u64 overflows): `(rings + 1) x
/// (segments + 1)` vertices, two triangles per cell but one in the bands at the poles.
pub fn uv_sphere_size(rings: u32, segments: u32) -> (Option<u64>, Option<u64>) {
    let (r, s) = (u64::from(rings), u64::from(segments));
    let vertices = (r + 1).checked_mul(s + 1);
    let indices = s
        .checked_mul(r.saturating_sub(1))
        .and_then(|n| n.checked_mul(6));
    (vertices, indices)
}

/// [`grid`], or an error when the grid exceeds the mesh budget
/// ([`crate::mesh::MAX_MESH_VERTICES`], checked before anything is allocated).
pub fn try_grid(
    columns: u32,
    rows: u32,
    width: f32,
    height: f32,
) -> Result<MeshData, MeshBudgetError> {
    let (columns, rows) = (columns.max(1), rows.max(1));
    let (vertices, indices) = grid_size(columns, rows);
    check_mesh_budget(vertices, indices)?;
    Ok(build_grid(columns, rows, width, height))
}

/// A `columns x rows`-cell grid in the xy plane, `width x height` units, centred on the
/// origin, facing -z (towards the default camera), normal (0, 0, -1).
/// `columns, rows >= 1` (0 is taken as 1).
///
/// # Panics
///
/// When the grid exceeds the mesh budget (`(columns + 1) * (rows + 1)` vertices at most
/// [`crate::mesh::MAX_MESH_VERTICES`]); [`try_grid`] returns the error instead.
pub fn grid(columns: u32, rows: u32, width: f32, height: f32) -> MeshData {
    try_grid(columns, rows, width, height).unwrap_or_else(|e| panic!("grid: {e}"))
}

/// The grid, once its size is known to fit the budget (so no count overflows u32).
fn build_grid(columns: u32, rows: u32, width: f32, height: f32) -> MeshData {
    let mut vertices = Vec::with_capacity(((columns + 1) * (rows + 1)) as usize);
    for j in 0..=rows {
        for i in 0..=columns {
            let u = i as f32 / columns as f32;
            let v = j as f32 / rows as f32;
            let position = Vec3::new((u - 0.5) * width, (v - 0.5) * height, 0.0);
            vertices.push(Vertex {
                texcoord: Vec2::new(u, 1.0 - v),
                ..Vertex::new(position, Vec3::NEG_Z)
            });
        }
    }
    let stride = columns + 1;
    let mut indices = Vec::with_capacity((columns * rows * 6) as usize);
    for j in 0..rows {
        for i in 0..columns {
            let a = j * stride + i; // bottom left
            let b = a + 1; // bottom right
            let c = a + stride; // top left
            let d = c + 1; // top right
                           // Clockwise seen from -z with y up: a -> c -> d, a -> d -> b.
            indices.extend_from_slice(&[a, c, d, a, d, b]);
        }
    }
    MeshData::new(vertices, indices, false, false)
}

/// A square grid for [`crate::ShaderProgram::RIPPLE`]: `cells x cells` quads over
/// `size x size` world units, the seed's vertex format (Ripple.vsh reads the grid position
/// (x, z) from v0.xy and rebuilds y itself): positions are (x, z, 0). Front faces up once
/// the program maps (x, z) to (x, y, z).
pub fn ripple_grid(cells: u32, size: f32) -> MeshData {
    grid(cells, cells, size, size)
}

/// A flat square grid in the xz plane facing +y (`cells x cells` quads over `size x size`),
/// for [`crate::ShaderProgram::WATER`] to displace.
pub fn water_grid(cells: u32, size: f32) -> MeshData {
    let flat = grid(cells, cells, size, size);
    let vertices = flat
        .vertices
        .iter()
        .map(|v| Vertex {
            texcoord: v.texcoord,
            ..Vertex::new(Vec3::new(v.position.x, 0.0, v.position.y), Vec3::Y)
        })
        .collect();
    MeshData::new(vertices, flat.indices.clone(), false, false)
}

/// An axis-aligned cube of edge `size` centred on the origin, 24 vertices with flat normals.
pub fn cube(size: f32) -> MeshData {
    let h = size * 0.5;
    // (normal, tangent u, tangent v) with u x v = -normal in a left-handed, clockwise sense.
    let faces = [
        (Vec3::NEG_Z, Vec3::X, Vec3::Y),
        (Vec3::Z, Vec3::NEG_X, Vec3::Y),
        (Vec3::X, Vec3::Z, Vec3::Y),
        (Vec3::NEG_X, Vec3::NEG_Z, Vec3::Y),
        (Vec3::Y, Vec3::X, Vec3::Z),
        (Vec3::NEG_Y, Vec3::X, Vec3::NEG_Z),
    ];
    let mut vertices = Vec::with_capacity(24);
    let mut indices = Vec::with_capacity(36);
    for (normal, u, v) in faces {
        let base = vertices.len() as u32;
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
            let position = (normal + u * su + v * sv) * h;
            vertices.push(Vertex {
                texcoord: Vec2::new((su + 1.0) * 0.5, (1.0 - sv) * 0.5),
                ..Vertex::new(position, normal)
            });
        }
        // Seen from outside (looking along -normal), u points right and v up: clockwise is
        // bottom-left -> top-left -> top-right.
        indices.extend_from_slice(&[base, base + 2, base + 3, base, base + 3, base + 1]);
    }
    MeshData::new(vertices, indices, false, false)
}

/// [`uv_sphere`], or an error when the sphere exceeds the mesh budget
/// ([`crate::mesh::MAX_MESH_VERTICES`], checked before anything is allocated).
pub fn try_uv_sphere(radius: f32, rings: u32, segments: u32) -> Result<MeshData, MeshBudgetError> {
    let (rings, segments) = (rings.max(2), segments.max(3));
    let (vertices, indices) = uv_sphere_size(rings, segments);
    check_mesh_budget(vertices, indices)?;
    Ok(build_uv_sphere(radius, rings, segments))
}

/// A UV sphere of `radius` with `rings >= 2` latitude bands and `segments >= 3` longitude
/// slices (smaller values are raised to these); poles on the y axis, unit normals pointing
/// outwards.
///
/// # Panics
///
/// When the sphere exceeds the mesh budget (`(rings + 1) * (segments + 1)` vertices at
/// most [`crate::mesh::MAX_MESH_VERTICES`]); [`try_uv_sphere`] returns the error instead.
pub fn uv_sphere(radius: f32, rings: u32, segments: u32) -> MeshData {
    try_uv_sphere(radius, rings, segments).unwrap_or_else(|e| panic!("uv_sphere: {e}"))
}

/// The sphere, once its size is known to fit the budget (so no count overflows u32).
fn build_uv_sphere(radius: f32, rings: u32, segments: u32) -> MeshData {
    let (vertex_count, index_count) = uv_sphere_size(rings, segments);
    let mut vertices = Vec::with_capacity(vertex_count.unwrap_or(0) as usize);
    for r in 0..=rings {
        let polar = std::f32::consts::PI * r as f32 / rings as f32; // 0 at +y
        for s in 0..=segments {
            let azimuth = std::f32::consts::TAU * s as f32 / segments as f32;
            let n = Vec3::new(
                polar.sin() * azimuth.cos(),
                polar.cos(),
                polar.sin() * azimuth.sin(),
            );
            vertices.push(Vertex {
                texcoord: Vec2::new(s as f32 / segments as f32, r as f32 / rings as f32),
                ..Vertex::new(n * radius, n)
            });
        }
    }
    let stride = segments + 1;
    let mut indices = Vec::with_capacity(index_count.unwrap_or(0) as usize);
    for r in 0..rings {
        for s in 0..segments {
            let a = r * stride + s; // upper ring
            let b = a + 1;
            let c = a + stride; // lower ring
            let d = c + 1;
            // Azimuth grows from +x towards +z; seen from outside that runs right to left,
            // so clockwise is a -> b -> c (upper, upper-next, lower).
            if r != 0 {
                indices.extend_from_slice(&[a, b, c]);
            }
            if r != rings - 1 {
                indices.extend_from_slice(&[b, d, c]);
            }
        }
    }
    MeshData::new(vertices, indices, false, false)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// In D3D9's left-handed space a clockwise front face has cross(b - a, c - a) pointing
    /// along its outward normal (towards the viewer).
    fn assert_clockwise_outward(mesh: &MeshData) {
        for t in mesh.indices.chunks(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| mesh.vertices[i as usize]);
            let face = (b.position - a.position).cross(c.position - a.position);
            let normal = a.normal + b.normal + c.normal;
            assert!(face.dot(normal) > 0.0, "triangle {t:?} winds the wrong way");
        }
    }

    #[test]
    fn builtins_wind_clockwise_seen_from_outside() {
        assert_clockwise_outward(&grid(3, 2, 2.0, 1.0));
        assert_clockwise_outward(&cube(1.0));
        assert_clockwise_outward(&uv_sphere(1.0, 6, 8));
        assert_eq!(grid(3, 2, 2.0, 1.0).vertices.len(), 12);
        assert_eq!(cube(1.0).indices.len(), 36);
    }

    #[test]
    fn sizes_match_what_is_built() {
        for (c, r) in [(1, 1), (3, 2), (7, 5)] {
            let g = grid(c, r, 1.0, 1.0);
            let n = (g.vertices.len() as u64, g.indices.len() as u64);
            assert_eq!(grid_size(c, r), (Some(n.0), Some(n.1)));
        }
        for (r, s) in [(2, 3), (6, 8), (24, 48)] {
            let m = uv_sphere(1.0, r, s);
            let n = (m.vertices.len() as u64, m.indices.len() as u64);
            assert_eq!(uv_sphere_size(r, s), (Some(n.0), Some(n.1)));
        }
    }

    #[test]
    fn oversized_primitives_are_errors_before_allocating() {
        use crate::mesh::{MAX_MESH_INDICES, MAX_MESH_VERTICES};
        // Millions of rings/columns would need hundreds of GB; u32::MAX overflows even u64
        // ((2^32)^2 = 2^64) and would wrap a u32 vertex count in release builds.
        let e = try_uv_sphere(1.0, 3_000_000, 3_000_000).unwrap_err();
        assert_eq!(e.vertices, Some(3_000_001 * 3_000_001));
        assert!(e.to_string().contains("MAX_MESH_VERTICES"), "{e}");
        let e = try_uv_sphere(1.0, u32::MAX, u32::MAX).unwrap_err();
        assert_eq!(e.vertices, None);
        assert!(e.to_string().contains("more than 2^64"), "{e}");
        let e = try_grid(u32::MAX, u32::MAX, 1.0, 1.0).unwrap_err();
        assert_eq!((e.vertices, e.indices), (None, None));
        assert!(try_grid(u32::MAX, 1, 1.0, 1.0).is_err());
        assert!(try_grid(1 << 12, 1 << 12, 1.0, 1.0).is_err()); // (2^12 + 1)^2 > 2^24
                                                                // Within the budget: every built-in at the budget's largest size still counts in
                                                                // u32 (6 indices per vertex at most).
        let (v, i) = grid_size((1 << 12) - 1, (1 << 12) - 1);
        assert!(v.unwrap() <= MAX_MESH_VERTICES && i.unwrap() <= MAX_MESH_INDICES);
        assert!(MAX_MESH_INDICES <= u64::from(u32::MAX));
        assert_eq!(try_grid(3, 2, 2.0, 1.0).unwrap().vertices.len(), 12);
    }

    #[test]
    #[should_panic(expected = "MAX_MESH_VERTICES")]
    fn infallible_constructors_panic_with_the_budget() {
        let _ = uv_sphere(1.0, u32::MAX, 3);
    }
}
