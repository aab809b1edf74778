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
use crate::sampler::{SamplerStates, TextureAddress, TextureFilter};
use crate::stage_ops::{BumpEnv, ResultArg, StageOps, TextureArg, TextureOp};
use crate::texcoord::{StageCoords, TexCoordGen, TextureTransform, TransformCount};
use crate::water::{SinCos, WaveSource};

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
        /// Positions.
        positions: Vec<[f32; 3]>,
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

/// One texture stage of an object: the texture file, its D3D9 sampler states and its
/// operation states (every state defaults to D3D9's; see [`SamplerStates`] and
/// [`crate::StageOps`]). Stage `k` is the `k`-th entry; an entry without `path` or
/// `faces` is a stage without a texture (its ops may still read DIFFUSE, TFACTOR, ...).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TextureFile {
    /// Image or DDS file, relative to the scene file (a cube DDS makes a cube texture);
    /// leave it out when `faces` is given.
    #[serde(default)]
    pub path: String,
    /// A cube texture from six images, relative to the scene file, in D3D9's face order
    /// +x, -x, +y, -y, +z, -z (instead of `path`).
    #[serde(default)]
    pub faces: Vec<String>,
    /// `D3DTSS_TCI_*` coordinate generation (default PassThru).
    #[serde(default)]
    pub texcoord_gen: TexCoordGen,
    /// `D3DTS_TEXTUREn` and `D3DTSS_TEXTURETRANSFORMFLAGS` (default: no transform).
    #[serde(default)]
    pub transform: Option<TextureTransformFile>,
    /// Mip levels kept or generated: 0 (default) the full chain, 1 none, n at most n.
    #[serde(default)]
    pub mip_levels: u32,
    /// `D3DTSS_TEXCOORDINDEX` (default: the stage's own index).
    #[serde(default)]
    pub texcoord_index: Option<u32>,
    /// ADDRESSU.
    #[serde(default)]
    pub address_u: TextureAddress,
    /// ADDRESSV.
    #[serde(default)]
    pub address_v: TextureAddress,
    /// ADDRESSW.
    #[serde(default)]
    pub address_w: TextureAddress,
    /// BORDERCOLOR, RGBA in [0, 1].
    #[serde(default, deserialize_with = "checked::finite_vec4")]
    pub border_color: Vec4,
    /// MAGFILTER (default Point).
    #[serde(default = "point")]
    pub mag_filter: TextureFilter,
    /// MINFILTER (default Point).
    #[serde(default = "point")]
    pub min_filter: TextureFilter,
    /// MIPFILTER (default None).
    #[serde(default = "none")]
    pub mip_filter: TextureFilter,
    /// MIPMAPLODBIAS, mip levels.
    #[serde(default, deserialize_with = "checked::finite")]
    pub mip_lod_bias: f32,
    /// MAXMIPLEVEL.
    #[serde(default)]
    pub max_mip_level: u32,
    /// MAXANISOTROPY, 1..=16.
    #[serde(default = "one")]
    pub max_anisotropy: u32,
    /// `D3DTSS_COLOROP` (default: MODULATE on stage 0, DISABLE after).
    #[serde(default)]
    pub color_op: Option<TextureOp>,
    /// `D3DTSS_COLORARG0` (default CURRENT).
    #[serde(default)]
    pub color_arg0: Option<TextureArg>,
    /// `D3DTSS_COLORARG1` (default TEXTURE).
    #[serde(default)]
    pub color_arg1: Option<TextureArg>,
    /// `D3DTSS_COLORARG2` (default CURRENT).
    #[serde(default)]
    pub color_arg2: Option<TextureArg>,
    /// `D3DTSS_ALPHAOP` (default: SELECTARG1 on stage 0, DISABLE after).
    #[serde(default)]
    pub alpha_op: Option<TextureOp>,
    /// `D3DTSS_ALPHAARG0` (default CURRENT).
    #[serde(default)]
    pub alpha_arg0: Option<TextureArg>,
    /// `D3DTSS_ALPHAARG1` (default TEXTURE).
    #[serde(default)]
    pub alpha_arg1: Option<TextureArg>,
    /// `D3DTSS_ALPHAARG2` (default CURRENT).
    #[serde(default)]
    pub alpha_arg2: Option<TextureArg>,
    /// `D3DTSS_RESULTARG` (default Current).
    #[serde(default)]
    pub result_arg: ResultArg,
    /// `D3DTSS_CONSTANT`, RGBA in [0, 1] (default 0).
    #[serde(default, deserialize_with = "checked::unit_vec4")]
    pub constant: Vec4,
    /// `BUMPENVMAT00..11`, `BUMPENVLSCALE`, `BUMPENVLOFFSET` (default 0).
    #[serde(default)]
    pub bump_env: BumpEnv,
}

fn point() -> TextureFilter {
    TextureFilter::Point
}
fn none() -> TextureFilter {
    TextureFilter::None
}
fn one() -> u32 {
    1
}

/// A stage's texture transform in a file: `(matrix: [_11, .., _44], count: Count2,
/// projected: false)`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TextureTransformFile {
    /// `D3DTS_TEXTUREn`, row-vector `_11.._44` (default identity).
    #[serde(default = "identity", deserialize_with = "checked::matrix")]
    pub matrix: [f32; 16],
    /// `D3DTTFF_COUNTn` (default Disable).
    #[serde(default)]
    pub count: TransformCount,
    /// `D3DTTFF_PROJECTED` (default false).
    #[serde(default)]
    pub projected: bool,
}

fn identity() -> [f32; 16] {
    IDENTITY
}

impl TextureFile {
    /// Whether the entry names a texture (`path` or `faces`).
    pub fn has_texture(&self) -> bool {
        !self.path.is_empty() || !self.faces.is_empty()
    }

    /// The operation states of stage `stage` (D3D9's defaults where a field is left out).
    pub fn ops(&self, stage: usize) -> StageOps {
        let d = StageOps::default_for(stage);
        let pick = |given: Option<TextureArg>, default| given.unwrap_or(default);
        StageOps {
            color_op: self.color_op.unwrap_or(d.color_op),
            color_args: [
                pick(self.color_arg0, d.color_args[0]),
                pick(self.color_arg1, d.color_args[1]),
                pick(self.color_arg2, d.color_args[2]),
            ],
            alpha_op: self.alpha_op.unwrap_or(d.alpha_op),
            alpha_args: [
                pick(self.alpha_arg0, d.alpha_args[0]),
                pick(self.alpha_arg1, d.alpha_args[1]),
                pick(self.alpha_arg2, d.alpha_args[2]),
            ],
            result: self.result_arg,
            constant: self.constant,
            bump_env: self.bump_env,
        }
    }

    /// The coordinate generation and transform (a struct literal, as [`Self::sampler`]).
    pub fn coords(&self) -> StageCoords {
        StageCoords {
            generate: self.texcoord_gen,
            transform: self
                .transform
                .as_ref()
                .map_or_else(TextureTransform::default, |t| TextureTransform {
                    matrix: crate::mat4_from_d3d(&t.matrix),
                    count: t.count,
                    projected: t.projected,
                }),
        }
    }

    /// The sampler states (a struct literal: a state added to [`SamplerStates`] fails to
    /// compile here until the file has it).
    pub fn sampler(&self) -> SamplerStates {
        SamplerStates {
            address_u: self.address_u,
            address_v: self.address_v,
            address_w: self.address_w,
            border_color: self.border_color,
            mag_filter: self.mag_filter,
            min_filter: self.min_filter,
            mip_filter: self.mip_filter,
            mip_lod_bias: self.mip_lod_bias,
            max_mip_level: self.max_mip_level,
            max_anisotropy: self.max_anisotropy,
        }
    }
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
#[derive(Debug, Deserialize, Default, Clone, PartialEq, Eq)]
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
}
