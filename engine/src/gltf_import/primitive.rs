//! Reading one primitive into engine vertices and clockwise triangles, after checking every
//! accessor it reads; NaN or infinite values are errors naming the accessor.

use glam::{Vec2, Vec3, Vec4};
use gltf::mesh::Semantic;

use super::accessor::{check_accessor, Use};
use crate::mesh::{MeshData, Vertex};

/// Reads `primitive` of mesh `mesh` (positions and normals z-mirrored, triangles reversed).
pub(super) fn read_primitive(
    primitive: &gltf::Primitive,
    buffers: &[Vec<u8>],
    mesh: usize,
) -> Result<MeshData, String> {
    let site = format!("mesh {mesh} primitive {}", primitive.index());
    check_accessors(primitive, buffers, &site)?;
    let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| d.as_slice()));
    let name = |semantic: Semantic| {
        let what = format!("{} of {site}", semantic.to_string());
        let index = primitive.get(&semantic).map_or(0, |a| a.index());
        format!("accessor {index} ({what})")
    };
    let positions: Vec<Vec3> = reader
        .read_positions()
        .ok_or_else(|| format!("{site}: no POSITION attribute"))?
        .map(|p| Vec3::new(p[0], p[1], -p[2]))
        .collect();
    let normals: Option<Vec<Vec3>> = reader
        .read_normals()
        .map(|it| it.map(|n| Vec3::new(n[0], n[1], -n[2])).collect());
    let colors: Option<Vec<Vec4>> = reader
        .read_colors(0)
        .map(|it| it.into_rgba_f32().map(Vec4::from_array).collect());
    let texcoords: Option<Vec<Vec2>> = reader
        .read_tex_coords(0)
        .map(|it| it.into_f32().map(Vec2::from_array).collect());
    let count = positions.len();
    check_values(Some(&positions), Vec3::is_finite, count, || {
        name(Semantic::Positions)
    })?;
    check_values(normals.as_deref(), Vec3::is_finite, count, || {
        name(Semantic::Normals)
    })?;
    check_values(colors.as_deref(), Vec4::is_finite, count, || {
        name(Semantic::Colors(0))
    })?;
    let texcoord = || name(Semantic::TexCoords(0));
    check_values(texcoords.as_deref(), Vec2::is_finite, count, texcoord)?;
    let indices = read_triangles(primitive, &reader, count, &site)?;
    let normals = normals.unwrap_or_else(|| computed_normals(&positions, &indices));
    let vertices = (0..count)
        .map(|i| Vertex {
            position: positions[i],
            normal: normals[i],
            color1: colors.as_ref().map_or(Vec4::ZERO, |c| c[i]),
            color2: Vec4::ZERO,
            texcoord: texcoords.as_ref().map_or(Vec2::ZERO, |t| t[i]),
        })
        .collect();
    let data = MeshData::new(vertices, indices, colors.is_some(), false);
    // TEXCOORD_1: texture-coordinate set 1 (two components)
    let Some(second) = reader.read_tex_coords(1) else {
        return Ok(data);
    };
    let second: Vec<Vec2> = second.into_f32().map(Vec2::from_array).collect();
    check_values(Some(&second), Vec2::is_finite, count, || {
        name(Semantic::TexCoords(1))
    })?;
    let set = crate::mesh::TexcoordSet {
        components: 2,
        values: second.iter().map(|t| t.extend(0.0).extend(1.0)).collect(),
    };
    data.with_texcoord_set(set)
        .map_err(|e| format!("{}: {e}", name(Semantic::TexCoords(1))))
}

/// `values` (one attribute's, if the primitive has it) has one element per vertex, all
/// finite; errors name the accessor.
fn check_values<T: Copy>(
    values: Option<&[T]>,
    finite: impl Fn(T) -> bool,
    count: usize,
    accessor: impl Fn() -> String,
) -> Result<(), String> {
    let Some(values) = values else { return Ok(()) };
    if values.len() != count {
        let n = values.len();
        return Err(format!(
            "{}: {n} elements, POSITION has {count}",
            accessor()
        ));
    }
    match values.iter().position(|v| !finite(*v)) {
        None => Ok(()),
        Some(k) => Err(format!("{}: element {k} is NaN or infinite", accessor())),
    }
}

/// Checks the byte ranges of the accessors of every attribute the import has rules for,
/// and of the indices (their types are checked on the JSON: [`super::structure`]).
fn check_accessors(
    primitive: &gltf::Primitive,
    buffers: &[Vec<u8>],
    site: &str,
) -> Result<(), String> {
    for (semantic, accessor) in primitive.attributes() {
        if Use::of(&semantic).is_some() {
            let what = format!("{} of {site}", semantic.to_string());
            check_accessor(&accessor, buffers, &what)?;
        }
    }
    if let Some(accessor) = primitive.indices() {
        check_accessor(&accessor, buffers, &format!("indices of {site}"))?;
    }
    Ok(())
}

/// The primitive's triangles in engine order (clockwise fronts), indices range-checked.
fn read_triangles<'a, 's, F>(
    primitive: &gltf::Primitive,
    reader: &gltf::mesh::Reader<'a, 's, F>,
    count: usize,
    site: &str,
) -> Result<Vec<u32>, String>
where
    F: Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>,
{
    use gltf::mesh::Mode;
    let what = match primitive.indices() {
        Some(a) => format!("accessor {} (indices of {site})", a.index()),
        None => format!("{site} (no indices: its {count} vertices in order)"),
    };
    let raw: Vec<u32> = match reader.read_indices() {
        Some(it) => it.into_u32().collect(),
        None => (0..count as u32).collect(),
    };
    if let Some(bad) = raw.iter().find(|&&i| i as usize >= count) {
        return Err(format!(
            "{what}: index {bad} is out of range ({count} vertices)"
        ));
    }
    let mode = primitive.mode();
    let whole = match mode {
        Mode::Triangles => raw.len().is_multiple_of(3) && !raw.is_empty(),
        Mode::TriangleStrip | Mode::TriangleFan => raw.len() >= 3,
        other => {
            return Err(format!(
                "{site}: primitive mode {other:?} is not supported (triangles only)"
            ))
        }
    };
    if !whole {
        return Err(format!(
            "{what}: {} indices do not make whole triangles in mode {mode:?}",
            raw.len()
        ));
    }
    // Triangles as glTF gives them (counter-clockwise fronts).
    let ccw: Vec<[u32; 3]> = match mode {
        Mode::TriangleStrip => (2..raw.len())
            .map(|i| {
                if i % 2 == 0 {
                    [raw[i - 2], raw[i - 1], raw[i]]
                } else {
                    [raw[i - 1], raw[i - 2], raw[i]]
                }
            })
            .collect(),
        Mode::TriangleFan => (2..raw.len())
            .map(|i| [raw[0], raw[i - 1], raw[i]])
            .collect(),
        _ => raw.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
    };
    // Mirroring z keeps the picture; reversing each triangle makes glTF's fronts clockwise.
    Ok(ccw.iter().flat_map(|t| [t[0], t[2], t[1]]).collect())
}

/// Area-weighted vertex normals of clockwise (engine) triangles.
pub fn computed_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut normals = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| positions[i as usize]);
        // Clockwise seen from the front in a left-handed frame: (b - a) x (c - a) points out.
        let n = (b - a).cross(c - a);
        for &i in t {
            normals[i as usize] += n;
        }
    }
    normals.iter().map(|n| n.normalize_or_zero()).collect()
}
