//! The scene file format (RON). Every field may be omitted and takes D3D9's default.
//! See the README's "Scene files" section for a full example.
//!
//! The render states, lights, materials and wave sources are the components themselves
//! ([`RenderStates`], [`Light`], [`Material`], [`WaveSource`]), which derive `Deserialize`
//! with their `Default`s and per-field domain checks: a field added to a component is a
//! file field at once. This module holds only what has no component of its own (the camera,
//! meshes, transforms, programs), which the loader converts.

use glam::Vec4;
use serde::Deserialize;

use super::checked;
use crate::light::Light;
use crate::material::Material;
use crate::render_states::RenderStates;
use crate::water::{SinCos, WaveSource};

mod texture;
pub use texture::{TextureFile, TextureTransformFile};

/// A whole scene file.
#[derive(Debug, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct SceneFile {
    /// Default render size (width, height) in pixels, each side at least 1.
    #[serde(deserialize_with = "checked::size_opt")]
    pub size: Option<(u32, u32)>,
    /// Clear colour.
    #[serde(deserialize_with = "checked::finite_vec4")]
    pub clear_color: Vec4,
    /// The depth the depth buffer is cleared to, 0..=1 (absent: 1; D3D9 `Clear`'s Z).
    pub clear_depth: Option<f32>,
    /// The stencil clear value, 0..=255 (default 0; D3D9 `Clear`'s Stencil).
    pub clear_stencil: u8,
    /// Render states.
    pub states: RenderStates,
    /// The camera (absent: a whole glTF scene's first camera if an object imports one, else
    /// the default look-at camera).
    pub camera: Option<CameraFile>,
    /// Lights (any number: more than D3D9's 8 is an engine extension).
    pub lights: Vec<Light>,
    /// Drawn objects.
    pub objects: Vec<ObjectFile>,
    /// Scene time in seconds (what animated programs such as the water draw at), at most
    /// [`crate::Time::MAX_SECONDS`] from 0.
    #[serde(deserialize_with = "checked::time")]
    pub time: f64,
}

fn up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}
fn fov() -> f32 {
    60.0
}
fn near() -> f32 {
    0.1
}
fn far() -> f32 {
    100.0
}

/// The camera. Default: identity view and projection (D3D9's default).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum CameraFile {
    /// Perspective camera at `eye` looking at `target`; `fov_y_deg` in degrees.
    LookAt {
        /// Eye position, world units.
        #[serde(deserialize_with = "checked::finite3")]
        eye: [f32; 3],
        /// Point looked at.
        #[serde(deserialize_with = "checked::finite3")]
        target: [f32; 3],
        /// Up direction (default +y).
        #[serde(default = "up", deserialize_with = "checked::finite3")]
        up: [f32; 3],
        /// Vertical field of view, degrees, (0, 180). Default 60.
        #[serde(default = "fov", deserialize_with = "checked::positive")]
        fov_y_deg: f32,
        /// Near plane (default 0.1).
        #[serde(default = "near", deserialize_with = "checked::positive")]
        near: f32,
        /// Far plane (default 100).
        #[serde(default = "far", deserialize_with = "checked::positive")]
        far: f32,
    },
    /// Orthographic camera, `height` world units tall.
    Ortho {
        /// Eye position.
        #[serde(deserialize_with = "checked::finite3")]
        eye: [f32; 3],
        /// Point looked at.
        #[serde(deserialize_with = "checked::finite3")]
        target: [f32; 3],
        /// Up direction.
        #[serde(default = "up", deserialize_with = "checked::finite3")]
        up: [f32; 3],
        /// View volume height.
        #[serde(deserialize_with = "checked::positive")]
        height: f32,
        /// Near plane.
        #[serde(default = "near", deserialize_with = "checked::finite")]
        near: f32,
        /// Far plane.
        #[serde(default = "far", deserialize_with = "checked::finite")]
        far: f32,
    },
    /// Explicit D3D9 matrices, row-vector convention, `_11 .. _44`.
    Matrices {
        /// View matrix.
        #[serde(deserialize_with = "checked::matrix")]
        view: [f32; 16],
        /// Projection matrix.
        #[serde(deserialize_with = "checked::matrix")]
        projection: [f32; 16],
    },
}

const IDENTITY: [f32; 16] = [
    1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
];

impl Default for CameraFile {
    fn default() -> Self {
        Self::Matrices {
            view: IDENTITY,
            projection: IDENTITY,
        }
    }
}

/// How vertices are assembled into triangles.
#[derive(Debug, Deserialize, Default, Clone, Copy, PartialEq, Eq)]
pub enum Topology {
    /// Three indices per triangle.
    #[default]
    TriangleList,
    /// D3DPT_TRIANGLESTRIP over the vertices in order (indices must be omitted).
    TriangleStrip,
    /// D3DPT_POINTLIST: each vertex a point of the point states' size (`engine::points`;
    /// indices and texture-coordinate sets must be omitted).
    PointList,
}

/// The mesh of an object.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum MeshFile {
    /// Subdivided grid in the xy plane facing -z.
    Grid {
        /// Cells along x (>= 1).
        columns: u32,
        /// Cells along y (>= 1).
        rows: u32,
        /// Width in world units.
        #[serde(deserialize_with = "checked::positive")]
        width: f32,
        /// Height in world units.
        #[serde(deserialize_with = "checked::positive")]
        height: f32,
    },
    /// Axis-aligned cube.
    Cube {
        /// Edge length.
        #[serde(deserialize_with = "checked::positive")]
        size: f32,
    },
    /// UV sphere.
    Sphere {
        /// Radius.
        #[serde(deserialize_with = "checked::positive")]
        radius: f32,
        /// Latitude bands (>= 2).
        rings: u32,
        /// Longitude slices (>= 3).
        segments: u32,
    },
    /// Explicit vertex streams, as a D3D9 vertex buffer would hold them.
    Vertices {
        /// Positions: object space, or with `rhw` the screen position (x, y in pixels of
        /// the render target, pixel centres at integers; z the depth, 0..1).
        positions: Vec<[f32; 3]>,
        /// `D3DFVF_XYZRHW`: one reciprocal w per vertex; present, the vertices are
        /// pre-transformed (no transform, no lighting, no normals; `engine::MeshData::pretransformed`).
        #[serde(default)]
        rhw: Option<Vec<f32>>,
        /// Normals (absent: zero normals, as a D3DFVF without D3DFVF_NORMAL).
        #[serde(default)]
        normals: Option<Vec<[f32; 3]>>,
        /// Diffuse colours (D3DFVF_DIFFUSE).
        #[serde(default)]
        color1: Option<Vec<[f32; 4]>>,
        /// Specular colours (D3DFVF_SPECULAR).
        #[serde(default)]
        color2: Option<Vec<[f32; 4]>>,
        /// Texture-coordinate set 0, (u, v) per vertex (absent: zeros).
        #[serde(default)]
        texcoords: Option<Vec<[f32; 2]>>,
        /// Texture-coordinate sets 1..=7, each 1 to 4 components per vertex.
        #[serde(default)]
        texcoord_sets: Vec<TexcoordSetFile>,
        /// Indices (omit for a strip or a list in vertex order).
        #[serde(default)]
        indices: Option<Vec<u32>>,
        /// Topology.
        #[serde(default)]
        topology: Topology,
    },
    /// Ripple.vsh's grid: (x, z) in the position's x and y.
    RippleGrid {
        /// Quads per side (>= 1).
        cells: u32,
        /// Side length, world units.
        #[serde(deserialize_with = "checked::positive")]
        size: f32,
    },
    /// A flat xz grid facing +y for the lit water to displace.
    WaterGrid {
        /// Quads per side (>= 1).
        cells: u32,
        /// Side length, world units.
        #[serde(deserialize_with = "checked::positive")]
        size: f32,
    },
    /// Every primitive of a glTF 2.0 file (`.gltf` or `.glb`), node transforms applied,
    /// converted to the engine's left-handed, clockwise convention.
    Gltf {
        /// Path relative to the scene file.
        path: String,
        /// The whole glTF scene instead of its merged meshes: every mesh node as an object
        /// with its material and textures, its cameras and `KHR_lights_punctual` lights
        /// (`engine::load_gltf_scene`), all moved by this object's transform; the object's
        /// own material, textures and program are not used.
        #[serde(default)]
        scene: bool,
    },
}

/// One extra texture-coordinate set of a `Vertices` mesh.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TexcoordSetFile {
    /// Components per vertex, 1..=4 (the rest read as D3D9's defaults: 0, 0, 1).
    pub components: u8,
    /// One value per vertex, `components` numbers each.
    pub values: Vec<Vec<f32>>,
}

/// An object's world transform.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum TransformFile {
    /// Scale, then rotate (Euler degrees about x, then y, then z), then translate.
    Trs {
        /// Translation.
        #[serde(default, deserialize_with = "checked::finite3")]
        translation: [f32; 3],
        /// Rotation in degrees.
        #[serde(default, deserialize_with = "checked::finite3")]
        rotation_deg: [f32; 3],
        /// Scale (default 1).
        #[serde(default = "unit_scale", deserialize_with = "checked::finite3")]
        scale: [f32; 3],
    },
    /// A D3D9 world matrix, `_11 .. _44`.
    Matrix(#[serde(deserialize_with = "checked::matrix")] [f32; 16]),
}

fn unit_scale() -> [f32; 3] {
    [1.0; 3]
}

impl Default for TransformFile {
    fn default() -> Self {
        Self::Matrix(IDENTITY)
    }
}

/// Built-in programs by name, or a WGSL file relative to the scene file.
#[derive(Debug, Deserialize, Default, Clone, PartialEq)]
pub enum ProgramFile {
    /// D3D9 fixed-function lighting.
    #[default]
    FixedFunction,
    /// Unlit vertex colour.
    Unlit,
    /// The seed's Ripple.vsh (use a `RippleGrid` mesh).
    Ripple,
    /// Lit water displaced by `waves` (use a `WaterGrid` mesh).
    Water,
    /// A custom WGSL program with its own entry points (`ProgramKind::Raw`; path relative
    /// to the scene file).
    Wgsl(String),
    /// A custom lit WGSL body (`ProgramKind::Lit`: defines `object_surface` and
    /// `probe_color1`; the engine adds the entry points).
    LitWgsl(String),
    /// A custom unlit WGSL body (`ProgramKind::Unlit`: defines `unlit_vertex`).
    UnlitWgsl(String),
    /// Shader assembly: a vs_1_1 vertex shader (`engine::vs_asm`), a ps_1_x pixel shader
    /// (`engine::ps_asm`), or both; the fixed-function stage stands in for the absent half.
    Asm {
        /// The `.vsh` file, relative to the scene file (absent: the fixed-function vertex
        /// stage).
        #[serde(default, deserialize_with = "plain_some")]
        vs: Option<String>,
        /// The `.psh` file, relative to the scene file (absent: the fixed-function texture
        /// stages).
        #[serde(default, deserialize_with = "plain_some")]
        ps: Option<String>,
        /// The pixel shader's host constants `(register, (r, g, b, a))`, c0..c7, as
        /// SetPixelShaderConstantF (its `def`s override them; all are clamped to [-1, 1]).
        #[serde(default)]
        ps_constants: Vec<(u8, [f32; 4])>,
        /// Host constants `(register, (x, y, z, w))`, as SetVertexShaderConstantF (the
        /// program's `def`s override them).
        #[serde(default)]
        constants: Vec<(u16, [f32; 4])>,
        /// Bind the transposed world-view-projection to c[n..n+4].
        #[serde(default)]
        bind_world_view_projection: Option<u16>,
        /// Bind the scene time (seconds) to c[n].x.
        #[serde(default)]
        bind_time: Option<u16>,
        /// Bind the transposed world matrix to c[n..n+4].
        #[serde(default)]
        bind_world: Option<u16>,
        /// Bind the transposed world-view matrix to c[n..n+4].
        #[serde(default)]
        bind_world_view: Option<u16>,
        /// Bind the entity's material to c[n..n+5] (diffuse, ambient, specular, emissive,
        /// (power, 0, 0, 0)).
        #[serde(default)]
        bind_material: Option<u16>,
        /// `(n, k)`: bind the scene's light `k` (entity order) to c[n..n+6] (camera-space
        /// position and direction, diffuse, specular, ambient, (att0, att1, att2, range)).
        #[serde(default)]
        bind_light: Option<(u16, u8)>,
        /// A DirectX 8 (`vs.1.1`) program's vertex declaration: `dcl_usageN vK` lines
        /// (`"dcl_position v0\ndcl_texcoord1 v2"`); none: the FVF order.
        #[serde(default)]
        declaration: Option<String>,
    },
}

/// A path written plainly (`vs: "ripple.vsh"`) as `Some`.
fn plain_some<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<String>, D::Error> {
    String::deserialize(d).map(Some)
}

/// A drawn object.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectFile {
    /// Its mesh.
    pub mesh: MeshFile,
    /// Constant colour1 for every vertex of a built-in mesh.
    #[serde(default, deserialize_with = "checked::finite4_opt")]
    pub color1: Option<[f32; 4]>,
    /// Constant colour2 for every vertex of a built-in mesh.
    #[serde(default, deserialize_with = "checked::finite4_opt")]
    pub color2: Option<[f32; 4]>,
    /// Material.
    #[serde(default)]
    pub material: Material,
    /// World transform.
    #[serde(default)]
    pub transform: TransformFile,
    /// Program.
    #[serde(default)]
    pub program: ProgramFile,
    /// Wave sources (water objects).
    #[serde(default)]
    pub waves: Vec<WaveSource>,
    /// sin/cos mode of the water programs.
    #[serde(default)]
    pub sincos: SinCos,
    /// Texture stages 0.. (at most 8).
    #[serde(default)]
    pub textures: Vec<TextureFile>,
    /// Its draw states (alpha test, blending, colour writes, stencil, depth bias; D3D9
    /// names and defaults: `engine::DrawStates`).
    #[serde(default)]
    pub draw: Option<crate::DrawStates>,
    /// Its vertex-shader constants `(register, (x, y, z, w))` over its `Asm` program's
    /// (`engine::ShaderConstants`, as SetVertexShaderConstantF before its draw).
    #[serde(default)]
    pub shader_constants: Vec<(u16, [f32; 4])>,
    /// Its pixel-shader constants `(register 0..=7, (x, y, z, w))` over its `Asm` program's
    /// `ps_constants` (`engine::ShaderConstants::set_pixel`, as SetPixelShaderConstantF
    /// before its draw; the shader clamps them to [-1, 1]).
    #[serde(default)]
    pub pixel_constants: Vec<(u16, [f32; 4])>,
    /// Whether it casts and receives shadows (`engine::ShadowFlags`; absent: both).
    #[serde(default)]
    pub shadows: Option<crate::ShadowFlags>,
}
