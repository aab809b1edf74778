//! Building an object's mesh from its scene-file description.

use glam::{Vec3, Vec4};

use super::error::SceneError;
use super::file::{MeshFile, ObjectFile, Topology};
use super::locate::{Ctx, Step};
use crate::mesh::{
    check_mesh_budget, strip_to_list, MeshBudgetError, MeshData, Vertex, MAX_MESH_VERTICES,
};
use crate::primitives;

/// A mesh-budget error located at the mesh's field `name`, reported as
/// `objects[i].mesh.<name>`.
fn budget_error(ctx: &Ctx, i: usize, name: &str, e: MeshBudgetError) -> SceneError {
    let path = [
        Step::Field("objects"),
        Step::Index(i),
        Step::Field("mesh"),
        Step::Field(name),
    ];
    ctx.error_at(&path, format!("objects[{i}].mesh.{name}"), e.to_string())
}

/// The larger of two size fields (the one to blame for a mesh over budget).
fn larger<'n>((a, x): (&'n str, u32), (b, y): (&'n str, u32)) -> &'n str {
    if x >= y {
        a
    } else {
        b
    }
}

fn v3(a: [f32; 3]) -> Vec3 {
    Vec3::from_array(a)
}

fn v4(a: [f32; 4]) -> Vec4 {
    Vec4::from_array(a)
}

pub(super) fn build_mesh(o: &ObjectFile, i: usize, ctx: &Ctx) -> Result<MeshData, SceneError> {
    // Errors are reported as `objects[i].<name>`, located at the mesh's field `name` (at
    // the `mesh:` key itself for errors about the whole mesh).
    let err = |name: &str, msg: String| field_error(ctx, i, name, msg);
    let mut mesh = match &o.mesh {
        MeshFile::Grid {
            columns,
            rows,
            width,
            height,
        } => {
            if *columns == 0 || *rows == 0 {
                return Err(err(
                    "mesh",
                    "a grid needs columns >= 1 and rows >= 1".into(),
                ));
            }
            primitives::try_grid(*columns, *rows, *width, *height).map_err(|e| {
                let name = larger(("columns", *columns), ("rows", *rows));
                budget_error(ctx, i, name, e)
            })?
        }
        MeshFile::Cube { size } => primitives::cube(*size),
        MeshFile::Sphere {
            radius,
            rings,
            segments,
        } => {
            if *rings < 2 || *segments < 3 {
                return Err(err(
                    "mesh",
                    "a sphere needs rings >= 2 and segments >= 3".into(),
                ));
            }
            primitives::try_uv_sphere(*radius, *rings, *segments).map_err(|e| {
                let name = larger(("rings", *rings), ("segments", *segments));
                budget_error(ctx, i, name, e)
            })?
        }
        MeshFile::Vertices { .. } => vertex_mesh(&o.mesh, i, ctx)?,
        MeshFile::RippleGrid { cells, size } | MeshFile::WaterGrid { cells, size } => {
            if *cells == 0 || *cells > 2048 {
                return Err(err("mesh", "a grid needs 1..=2048 cells per side".into()));
            }
            if matches!(o.mesh, MeshFile::RippleGrid { .. }) {
                primitives::ripple_grid(*cells, *size)
            } else {
                primitives::water_grid(*cells, *size)
            }
        }
        MeshFile::Gltf { path, .. } => {
            let model = crate::gltf_import::load_gltf(ctx.path(path))
                .map_err(|e| err("mesh", e.to_string()))?;
            for buffer in &model.buffer_files {
                ctx.record(buffer);
            }
            let mesh = model.merged();
            let size = (mesh.vertices.len() as u64, mesh.indices.len() as u64);
            check_mesh_budget(Some(size.0), Some(size.1))
                .map_err(|e| budget_error(ctx, i, "path", e))?;
            mesh
        }
    };
    if let Some(c) = o.color1 {
        mesh = mesh.with_color1(v4(c));
    }
    if let Some(c) = o.color2 {
        mesh = mesh.with_color2(v4(c));
    }
    Ok(mesh)
}

/// An error reported as `objects[i].<name>`, located at the mesh's field `name` (at the
/// `mesh:` key itself for `name == "mesh"`: errors about the whole mesh).
fn field_error(ctx: &Ctx, i: usize, name: &str, msg: String) -> SceneError {
    let path = [
        Step::Field("objects"),
        Step::Index(i),
        Step::Field("mesh"),
        Step::Field(name),
    ];
    let path = if name == "mesh" {
        &path[..3]
    } else {
        &path[..]
    };
    ctx.error_at(path, format!("objects[{i}].{name}"), msg)
}

/// A `Vertices` mesh: explicit streams, checked (lengths, finiteness, indices, budget).
fn vertex_mesh(mesh: &MeshFile, i: usize, ctx: &Ctx) -> Result<MeshData, SceneError> {
    let err = |name: &str, msg: String| field_error(ctx, i, name, msg);
    let MeshFile::Vertices {
        positions,
        rhw,
        normals,
        color1,
        color2,
        texcoords,
        texcoord_sets,
        indices,
        topology,
    } = mesh
    else {
        return Err(err("mesh", "not a Vertices mesh".into()));
    };
    let n = positions.len();
    check_mesh_budget(Some(n as u64), Some(0)).map_err(|e| budget_error(ctx, i, "positions", e))?;
    let finite = |vals: &[f32]| vals.iter().all(|x| x.is_finite());
    if !positions.iter().all(|p| finite(p)) {
        return Err(err("positions", "every component must be finite".into()));
    }
    if rhw.is_some() && normals.is_some() {
        return Err(err(
            "normals",
            "a pre-transformed mesh (with `rhw`) has no normals: D3DFVF_XYZRHW excludes \
             D3DFVF_NORMAL"
                .into(),
        ));
    }
    if !rhw.iter().flatten().all(|w| w.is_finite()) {
        return Err(err("rhw", "every rhw must be finite".into()));
    }
    for (name, len) in [
        ("rhw", rhw.as_ref().map(Vec::len)),
        ("normals", normals.as_ref().map(Vec::len)),
        ("color1", color1.as_ref().map(Vec::len)),
        ("color2", color2.as_ref().map(Vec::len)),
        ("texcoords", texcoords.as_ref().map(Vec::len)),
    ] {
        if let Some(len) = len {
            if len != n {
                return Err(err(
                    name,
                    format!("has {len} entries but there are {n} positions"),
                ));
            }
        }
    }
    let all_finite = normals.iter().flatten().all(|v| finite(v))
        && color1
            .iter()
            .chain(color2.iter())
            .flatten()
            .all(|v| finite(v));
    let all_finite = all_finite && texcoords.iter().flatten().all(|v| finite(v));
    if !all_finite {
        return Err(err(
            "mesh",
            "normals, colours and texture coordinates must be finite".into(),
        ));
    }
    let sets = texcoord_set_values(texcoord_sets, n, &|msg| err("texcoord_sets", msg))?;
    let indices = vertex_indices(*topology, indices.as_deref(), n, i, ctx)?;
    let vertices: Vec<Vertex> = (0..n)
        .map(|k| Vertex {
            position: v3(positions[k]),
            normal: normals.as_ref().map_or(Vec3::ZERO, |v| v3(v[k])),
            color1: color1.as_ref().map_or(Vec4::ZERO, |v| v4(v[k])),
            color2: color2.as_ref().map_or(Vec4::ZERO, |v| v4(v[k])),
            texcoord: texcoords
                .as_ref()
                .map_or(glam::Vec2::ZERO, |t| glam::Vec2::from(t[k])),
        })
        .collect();
    let (c1, c2) = (color1.is_some(), color2.is_some());
    if *topology == Topology::PointList {
        if !sets.is_empty() {
            return Err(err(
                "texcoord_sets",
                "a PointList takes texture-coordinate set 0 only".into(),
            ));
        }
        return point_mesh(&vertices, rhw.as_deref(), (c1, c2)).ok_or_else(|| {
            let message = format!(
                "{n} points of 4 vertices each are more than the mesh budget of \
                 {MAX_MESH_VERTICES} vertices (MAX_MESH_VERTICES)"
            );
            err("positions", message)
        });
    }
    let mut mesh = MeshData::new(vertices, indices, c1, c2);
    if let Some(rhw) = rhw {
        let screen = screen_vertices(&mesh.vertices, rhw);
        let (c1, c2) = (mesh.has_color1, mesh.has_color2);
        mesh = MeshData::pretransformed(&screen, std::mem::take(&mut mesh.indices), c1, c2);
    }
    for set in sets {
        mesh = mesh
            .with_texcoord_set(set)
            .map_err(|m| err("texcoord_sets", m.to_string()))?;
    }
    Ok(mesh)
}

/// A `PointList` of `vertices` (with `rhw`: pre-transformed); `None` past the mesh budget.
fn point_mesh(
    vertices: &[Vertex],
    rhw: Option<&[f32]>,
    (c1, c2): (bool, bool),
) -> Option<MeshData> {
    let Some(rhw) = rhw else {
        return MeshData::points(vertices, c1, c2);
    };
    MeshData::pretransformed_points(&screen_vertices(vertices, rhw), c1, c2)
}

/// `vertices` as pre-transformed (XYZRHW) vertices with reciprocal w's `rhw`.
fn screen_vertices(vertices: &[Vertex], rhw: &[f32]) -> Vec<crate::mesh::PretransformedVertex> {
    (vertices.iter().zip(rhw))
        .map(|(v, &w)| crate::mesh::PretransformedVertex {
            position: v.position.extend(w),
            color1: v.color1,
            color2: v.color2,
            texcoord: v.texcoord,
        })
        .collect()
}

/// The extra texture-coordinate sets of a `Vertices` mesh of `n` vertices, checked: at
/// most 7, 1..=4 components, one finite value of that many numbers per vertex.
fn texcoord_set_values(
    sets: &[super::file::TexcoordSetFile],
    n: usize,
    err: &dyn Fn(String) -> SceneError,
) -> Result<Vec<crate::mesh::TexcoordSet>, SceneError> {
    let max = crate::sampler::MAX_TEXCOORD_SETS - 1;
    if sets.len() > max {
        return Err(err(format!(
            "{} sets, but a mesh has at most {max} beyond set 0",
            sets.len()
        )));
    }
    let mut out = Vec::with_capacity(sets.len());
    for (k, set) in sets.iter().enumerate() {
        let c = set.components as usize;
        if !(1..=4).contains(&c) {
            return Err(err(format!(
                "set {}: components must be 1..=4, not {c}",
                k + 1
            )));
        }
        if set.values.len() != n {
            return Err(err(format!(
                "set {}: {} values for {n} vertices",
                k + 1,
                set.values.len()
            )));
        }
        let mut values = Vec::with_capacity(n);
        for (v, value) in set.values.iter().enumerate() {
            if value.len() != c || !value.iter().all(|x| x.is_finite()) {
                return Err(err(format!(
                    "set {}, vertex {v}: needs {c} finite numbers, got {value:?}",
                    k + 1
                )));
            }
            let mut x = [0.0, 0.0, 0.0, 1.0];
            x[..c].copy_from_slice(value);
            values.push(Vec4::from(x));
        }
        out.push(crate::mesh::TexcoordSet {
            components: set.components,
            values,
        });
    }
    Ok(out)
}

/// The triangle-list indices of a `Vertices` mesh of `n` vertices (none for a point list,
/// whose squares `MeshData::points` builds): a file's own indices counted against the mesh
/// budget before they are copied, then checked (multiple of 3, in range).
fn vertex_indices(
    topology: Topology,
    indices: Option<&[u32]>,
    n: usize,
    i: usize,
    ctx: &Ctx,
) -> Result<Vec<u32>, SceneError> {
    let err = |name: &str, msg: String| field_error(ctx, i, name, msg);
    match (topology, indices) {
        (Topology::PointList, Some(_)) => {
            return Err(err(
                "indices",
                "a PointList draws every vertex once, in order; omit indices".into(),
            ))
        }
        // MeshData::points makes 4 vertices and 6 indices a point, after checking them
        // against the budget (`point_mesh`'s error names the positions)
        (Topology::PointList, None) => return Ok(Vec::new()),
        (Topology::TriangleStrip, Some(_)) => {
            return Err(err(
                "indices",
                "a TriangleStrip takes its vertices in order; omit indices".into(),
            ))
        }
        (Topology::TriangleList, Some(ix)) => {
            check_mesh_budget(Some(n as u64), Some(ix.len() as u64))
                .map_err(|e| budget_error(ctx, i, "indices", e))?;
        }
        // without indices at most 3 a vertex: within the index budget (6 a vertex)
        // whenever the vertices are within theirs (`vertex_mesh` checked them)
        (Topology::TriangleStrip | Topology::TriangleList, None) => {}
    }
    // Without indices the positions themselves make the triangles: blame them, not the
    // indices the file does not have.
    match (topology, indices) {
        (Topology::TriangleList, None) if !n.is_multiple_of(3) => {
            return Err(err(
                "positions",
                format!(
                    "without indices every 3 positions make a triangle, but there are {n} \
                     (give indices, or a multiple of 3 positions)"
                ),
            ))
        }
        (Topology::TriangleStrip, None) if n < 3 => {
            return Err(err(
                "positions",
                format!("a TriangleStrip needs at least 3 positions (got {n})"),
            ))
        }
        _ => {}
    }
    let indices = match indices {
        None if topology == Topology::TriangleStrip => strip_to_list(n as u32),
        None => (0..n as u32).collect(),
        Some(ix) => ix.to_vec(),
    };
    if indices.len() % 3 != 0 {
        return Err(err(
            "indices",
            format!(
                "a triangle list needs a multiple of 3 indices (got {})",
                indices.len()
            ),
        ));
    }
    if let Some(bad) = indices.iter().find(|&&ix| ix as usize >= n) {
        return Err(err(
            "indices",
            format!("index {bad} is out of range for {n} vertices"),
        ));
    }
    Ok(indices)
}
