//! `Mesh`: a shared vertex stream (D3D9 vertex buffer + index buffer) for entities to draw.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use glam::{Vec2, Vec3, Vec4};

/// One vertex of the engine's single vertex layout. Absent streams are stored as zeros and
/// flagged on the [`MeshData`], so the shaders know to fall back (D3D9's FVF semantics).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vertex {
    /// Object-space position.
    pub position: Vec3,
    /// Object-space normal (not necessarily unit length; D3D9 uses it as given).
    pub normal: Vec3,
    /// `D3DFVF_DIFFUSE` colour1 (unbounded floats).
    pub color1: Vec4,
    /// `D3DFVF_SPECULAR` colour2 (unbounded floats).
    pub color2: Vec4,
    /// Texture coordinate set 0.
    pub texcoord: Vec2,
}

impl Vertex {
    /// A vertex with position and normal, no colours.
    pub fn new(position: Vec3, normal: Vec3) -> Self {
        Self {
            position,
            normal,
            ..Self::default()
        }
    }
}

/// One `D3DFVF_XYZRHW` vertex (see [`MeshData::pretransformed`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PretransformedVertex {
    /// Screen x, y (pixels of the render target, pixel centres at integers), depth z
    /// (0..1; outside it clamps) and rhw (1 / w: the weight of perspective-correct
    /// interpolation; 0 reads as 1).
    pub position: Vec4,
    /// `D3DFVF_DIFFUSE` colour1.
    pub color1: Vec4,
    /// `D3DFVF_SPECULAR` colour2 (its alpha is the vertex fog factor).
    pub color2: Vec4,
    /// Texture coordinate set 0.
    pub texcoord: Vec2,
}

/// The mesh budget: most vertices one mesh may have (2^24 = 16,777,216, 1 GiB of the
/// engine's 64-byte vertices on the CPU and as much in the GPU's shared vertex buffer).
/// Up to 2^24 every vertex number is exact in f32, so the built-in grids and spheres (whose
/// texture coordinates are `i as f32 / n as f32`) never merge neighbouring vertices. Checked
/// (with checked arithmetic) before anything is allocated: see [`check_mesh_budget`].
pub const MAX_MESH_VERTICES: u64 = 1 << 24;

/// The mesh budget: most indices one mesh may have (6 x 2^24 = 100,663,296, 384 MiB of u32):
/// six per vertex, so every built-in grid or sphere within [`MAX_MESH_VERTICES`] fits.
pub const MAX_MESH_INDICES: u64 = 6 << 24;

/// A mesh would exceed the mesh budget ([`MAX_MESH_VERTICES`], [`MAX_MESH_INDICES`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MeshBudgetError {
    /// Vertices the mesh needs (`None`: more than `u64::MAX`).
    pub vertices: Option<u64>,
    /// Indices the mesh needs (`None`: more than `u64::MAX`).
    pub indices: Option<u64>,
}

impl std::fmt::Display for MeshBudgetError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let count = |n: Option<u64>| n.map_or("more than 2^64".to_string(), |n| n.to_string());
        if self.vertices.is_none_or(|v| v > MAX_MESH_VERTICES) {
            write!(
                f,
                "needs {} vertices, more than the mesh budget of {MAX_MESH_VERTICES} \
                 (MAX_MESH_VERTICES)",
                count(self.vertices)
            )
        } else {
            write!(
                f,
                "needs {} indices, more than the mesh budget of {MAX_MESH_INDICES} \
                 (MAX_MESH_INDICES)",
                count(self.indices)
            )
        }
    }
}

impl std::error::Error for MeshBudgetError {}

/// Checks vertex and index counts (`None`: the count overflowed u64) against the mesh
/// budget.
pub fn check_mesh_budget(
    vertices: Option<u64>,
    indices: Option<u64>,
) -> Result<(), MeshBudgetError> {
    let fits = |n: Option<u64>, max| n.is_some_and(|n| n <= max);
    if fits(vertices, MAX_MESH_VERTICES) && fits(indices, MAX_MESH_INDICES) {
        Ok(())
    } else {
        Err(MeshBudgetError { vertices, indices })
    }
}

/// Vertex and index data of a mesh, immutable once built; share it through [`Mesh`].
#[derive(Debug)]
pub struct MeshData {
    id: u64,
    /// The vertices.
    pub vertices: Vec<Vertex>,
    /// Triangle list indices, three per triangle, clockwise front faces.
    pub indices: Vec<u32>,
    /// Whether the stream carries colour1 (diffuse). When false, `color1` is ignored.
    pub has_color1: bool,
    /// Whether the stream carries colour2 (specular). When false, `color2` is ignored.
    pub has_color2: bool,
    /// Texture-coordinate sets 1..=7 (index 0 here is set 1); set 0 is [`Vertex::texcoord`].
    pub texcoord_sets: Vec<TexcoordSet>,
    /// `D3DFVF_XYZRHW`: the vertices are pre-transformed (built by
    /// [`MeshData::pretransformed`]): each `position` is the screen position (x, y in
    /// pixels of the render target, D3D9 pixel centres at integers; z the depth, 0..1) and
    /// `normal.x` its reciprocal w (rhw). No transform, no lighting, no frustum culling;
    /// only lit programs (the fixed-function one) draw them.
    pub pretransformed: bool,
    /// `D3DPT_POINTLIST` (built by [`MeshData::points`]): every point is four copies of
    /// its vertex (corners in [`crate::points::corner`] order) and two triangles, which
    /// the vertex stage spreads into its square (`crate::points`). Never culled.
    pub points: bool,
    bounds: std::sync::OnceLock<(Vec3, f32)>,
}

static NEXT_MESH_ID: AtomicU64 = AtomicU64::new(1);

impl MeshData {
    /// Builds mesh data from vertices and triangle-list indices.
    pub fn new(
        vertices: Vec<Vertex>,
        indices: Vec<u32>,
        has_color1: bool,
        has_color2: bool,
    ) -> Self {
        Self {
            id: NEXT_MESH_ID.fetch_add(1, Ordering::Relaxed),
            vertices,
            indices,
            has_color1,
            has_color2,
            texcoord_sets: Vec::new(),
            pretransformed: false,
            points: false,
            bounds: std::sync::OnceLock::new(),
        }
    }

    /// Builds a point list (`D3DPT_POINTLIST`): each of `points` drawn as a square of the
    /// point size (see [`crate::points`]). `None` past [`MAX_MESH_VERTICES`] / 4 points.
    pub fn points(points: &[Vertex], has_color1: bool, has_color2: bool) -> Option<Self> {
        if points.len() as u64 > MAX_MESH_VERTICES / 4 {
            return None;
        }
        let vertices = points.iter().flat_map(|v| [*v; 4]).collect();
        let indices = (0..points.len() as u32)
            .flat_map(|p| {
                let b = 4 * p;
                // top-left, top-right, bottom-left; bottom-left, top-right, bottom-right:
                // clockwise on screen (y up)
                [b, b + 1, b + 2, b + 2, b + 1, b + 3]
            })
            .collect();
        Some(Self {
            points: true,
            ..Self::new(vertices, indices, has_color1, has_color2)
        })
    }

    /// Builds a pre-transformed point list: [`MeshData::pretransformed`] vertices drawn as
    /// points ([`MeshData::points`]).
    pub fn pretransformed_points(
        points: &[PretransformedVertex],
        has_color1: bool,
        has_color2: bool,
    ) -> Option<Self> {
        let screen = Self::pretransformed(points, Vec::new(), has_color1, has_color2);
        Some(Self {
            pretransformed: true,
            ..Self::points(&screen.vertices, has_color1, has_color2)?
        })
    }

    /// Builds a pre-transformed (`D3DFVF_XYZRHW`) mesh: screen-space vertices that skip the
    /// transform and lighting, as D3D9 draws them. Their colours pass through saturated;
    /// vertex fog reads the specular alpha and table fog the vertex z (Wine's `fog_test`,
    /// `test_table_fog_zw`). An `rhw` of 0 (or below f32's smallest normal) reads as 1.
    pub fn pretransformed(
        vertices: &[PretransformedVertex],
        indices: Vec<u32>,
        has_color1: bool,
        has_color2: bool,
    ) -> Self {
        let vertices = vertices
            .iter()
            .map(|v| Vertex {
                position: v.position.truncate(),
                normal: Vec3::new(v.position.w, 0.0, 0.0),
                color1: v.color1,
                color2: v.color2,
                texcoord: v.texcoord,
            })
            .collect();
        Self {
            pretransformed: true,
            ..Self::new(vertices, indices, has_color1, has_color2)
        }
    }

    /// Adds the next texture-coordinate set (set 1 first; at most 7 beyond set 0).
    pub fn with_texcoord_set(mut self, set: TexcoordSet) -> Result<Self, TexcoordSetError> {
        let index = self.texcoord_sets.len() + 1;
        if index >= crate::sampler::MAX_TEXCOORD_SETS {
            return Err(TexcoordSetError::TooMany);
        }
        if !(1..=4).contains(&set.components) {
            return Err(TexcoordSetError::Components(set.components));
        }
        if set.values.len() != self.vertices.len() {
            return Err(TexcoordSetError::Length {
                set: index,
                values: set.values.len(),
                vertices: self.vertices.len(),
            });
        }
        self.texcoord_sets.push(set);
        Ok(self)
    }

    /// A process-unique id, used to cache the GPU upload of shared meshes.
    pub fn id(&self) -> u64 {
        self.id
    }

    /// Sets colour1 on every vertex and marks the stream present.
    pub fn with_color1(mut self, color: Vec4) -> Self {
        self.vertices.iter_mut().for_each(|v| v.color1 = color);
        self.has_color1 = true;
        self
    }

    /// Sets colour2 on every vertex and marks the stream present.
    pub fn with_color2(mut self, color: Vec4) -> Self {
        self.vertices.iter_mut().for_each(|v| v.color2 = color);
        self.has_color2 = true;
        self
    }

    /// Object-space bounding sphere (centre, radius) of the vertices, computed once.
    pub fn bounding_sphere(&self) -> (Vec3, f32) {
        *self.bounds.get_or_init(|| self.compute_bounds())
    }

    fn compute_bounds(&self) -> (Vec3, f32) {
        if self.vertices.is_empty() {
            return (Vec3::ZERO, 0.0);
        }
        let (min, max) = self.vertices.iter().fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(lo, hi), v| (lo.min(v.position), hi.max(v.position)),
        );
        let centre = (min + max) * 0.5;
        let radius = self
            .vertices
            .iter()
            .map(|v| v.position.distance(centre))
            .fold(0.0, f32::max);
        (centre, radius)
    }
}

/// One extra texture-coordinate set of a mesh (sets 1..=7; set 0 lives in the vertex
/// stream as [`Vertex::texcoord`]): 1 to 4 components per vertex, the missing ones read as
/// D3D9 defaults them (0 for y and z, 1 for w).
#[derive(Clone, Debug, PartialEq)]
pub struct TexcoordSet {
    /// Components per vertex, 1..=4.
    pub components: u8,
    /// One value per vertex (components past `components` are ignored and read as the
    /// defaults).
    pub values: Vec<Vec4>,
}

/// A texture-coordinate set [`MeshData::with_texcoord_set`] refuses.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TexcoordSetError {
    /// The mesh has all 8 sets already.
    #[error("a mesh has at most 8 texture-coordinate sets")]
    TooMany,
    /// Components outside 1..=4.
    #[error("a texture-coordinate set has 1 to 4 components, not {0}")]
    Components(u8),
    /// Not one value per vertex.
    #[error("texture-coordinate set {set} has {values} values for {vertices} vertices")]
    Length {
        /// The set, 1..=7.
        set: usize,
        /// Values given.
        values: usize,
        /// Vertices of the mesh.
        vertices: usize,
    },
}

impl TexcoordSet {
    /// The value the shader reads for vertex `i`: the first `components` of the stored
    /// value, the rest defaulted to (0, 0, 0, 1); (0, 0, 0, 1) for a vertex past the set's
    /// values (possible only if code shortened `values` after the mesh was built).
    pub fn read(&self, i: usize) -> Vec4 {
        let d = Vec4::new(0.0, 0.0, 0.0, 1.0);
        let Some(&v) = self.values.get(i) else {
            return d;
        };
        let keep = |k: usize| {
            if k < self.components as usize {
                v[k]
            } else {
                d[k]
            }
        };
        Vec4::new(keep(0), keep(1), keep(2), keep(3))
    }
}

/// The mesh component: a cheap, shared handle to [`MeshData`]. Many entities may draw one
/// mesh; it is uploaded to the GPU once.
#[derive(Clone, Debug)]
pub struct Mesh(pub Arc<MeshData>);

impl Mesh {
    /// Wraps mesh data in a shared handle.
    pub fn new(data: MeshData) -> Self {
        Self(Arc::new(data))
    }
}

impl std::ops::Deref for Mesh {
    type Target = MeshData;
    fn deref(&self) -> &MeshData {
        &self.0
    }
}

/// Converts a triangle strip's vertex order into triangle-list indices with D3D9's winding
/// rule (odd triangles swap their first two vertices so all keep the strip's winding).
pub fn strip_to_list(vertex_count: u32) -> Vec<u32> {
    let mut out = Vec::new();
    for i in 0..vertex_count.saturating_sub(2) {
        if i % 2 == 0 {
            out.extend_from_slice(&[i, i + 1, i + 2]);
        } else {
            out.extend_from_slice(&[i + 1, i, i + 2]);
        }
    }
    out
}
