//! `RenderStates`: the D3D9 render states the engine honours, as a scene resource.

use glam::Vec4;
use serde::{Deserialize, Serialize};

use crate::fog::FogMode;
use crate::material::MaterialSource;
use crate::scene::checked;

/// `D3DRS_CULLMODE`. D3D9's front faces are clockwise on screen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CullMode {
    /// `D3DCULL_NONE`: draw both windings.
    None,
    /// `D3DCULL_CW`: cull triangles that are clockwise on screen (the front faces).
    Cw,
    /// `D3DCULL_CCW` (default): cull counter-clockwise triangles (the back faces).
    #[default]
    Ccw,
}

impl CullMode {
    /// The mode that culls the same triangles of a mirrored view (CW and CCW swap).
    pub fn flipped(self) -> Self {
        match self {
            CullMode::Cw => CullMode::Ccw,
            CullMode::Ccw => CullMode::Cw,
            CullMode::None => CullMode::None,
        }
    }
}

/// `D3DRS_SHADEMODE`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ShadeMode {
    /// `D3DSHADE_FLAT`: every pixel of a triangle takes its first vertex's colours.
    Flat,
    /// `D3DSHADE_GOURAUD` (default): colours interpolated across the triangle.
    #[default]
    Gouraud,
}

/// Where the lighting equations are evaluated (an engine extension; D3D9 has per-vertex only).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum LightingMode {
    /// D3D9 (default): light each vertex, interpolate the lit colours.
    #[default]
    PerVertex,
    /// Light each pixel with the same equations, from the interpolated camera-space
    /// position, normal and vertex colours. The interpolated normal is renormalised to the
    /// interpolated length of the vertex normals, so unit normals stay unit and D3D9's
    /// scaled-normal behaviour (NORMALIZENORMALS off) carries over.
    PerPixel,
}

/// `D3DCMPFUNC` for the depth test.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CompareFunc {
    /// Never passes.
    Never,
    /// Passes if the incoming depth is less.
    Less,
    /// Passes if equal.
    Equal,
    /// `D3DCMP_LESSEQUAL` (default).
    #[default]
    LessEqual,
    /// Passes if greater.
    Greater,
    /// Passes if not equal.
    NotEqual,
    /// Passes if greater or equal.
    GreaterEqual,
    /// Always passes.
    Always,
}

/// The render states of a scene, with D3D9's defaults.
///
/// This is also a scene file's `states: (..)` block: every field may be omitted and takes
/// its [`Default`] (D3D9's).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RenderStates {
    /// `D3DRS_LIGHTING` (default on): fixed-function vertex lighting.
    pub lighting: bool,
    /// `D3DRS_AMBIENT` global ambient colour `Ga` (default 0).
    #[serde(deserialize_with = "checked::finite_vec4")]
    pub ambient: Vec4,
    /// `D3DRS_SPECULARENABLE` (default off): compute and add the specular colour.
    pub specular_enable: bool,
    /// `D3DRS_LOCALVIEWER` (default on): camera-relative halfway vectors.
    pub local_viewer: bool,
    /// `D3DRS_COLORVERTEX` (default on): vertex colours may feed the material sources.
    pub color_vertex: bool,
    /// `D3DRS_NORMALIZENORMALS` (default off): renormalise camera-space normals.
    pub normalize_normals: bool,
    /// `D3DRS_DIFFUSEMATERIALSOURCE` (default colour1).
    pub diffuse_source: MaterialSource,
    /// `D3DRS_SPECULARMATERIALSOURCE` (default colour2).
    pub specular_source: MaterialSource,
    /// `D3DRS_AMBIENTMATERIALSOURCE` (default material).
    pub ambient_source: MaterialSource,
    /// `D3DRS_EMISSIVEMATERIALSOURCE` (default material).
    pub emissive_source: MaterialSource,
    /// `D3DRS_CULLMODE` (default CCW).
    pub cull_mode: CullMode,
    /// `D3DRS_ZENABLE` (default on).
    pub z_enable: bool,
    /// `D3DRS_ZWRITEENABLE` (default on).
    pub z_write: bool,
    /// `D3DRS_ZFUNC` (default less-equal).
    pub z_func: CompareFunc,
    /// `D3DRS_SHADEMODE` (default Gouraud).
    pub shade_mode: ShadeMode,
    /// Lighting frequency (engine extension, default per-vertex as D3D9).
    pub lighting_mode: LightingMode,
    /// `D3DRS_TEXTUREFACTOR` RGBA in [0, 1] (default opaque white, D3D9's 0xffffffff): the
    /// texture stages' TFACTOR argument and BLENDFACTORALPHA's alpha.
    #[serde(deserialize_with = "checked::unit_vec4")]
    pub texture_factor: Vec4,
    /// `D3DRS_FOGENABLE` (default off): fog after the texture stages and the specular add.
    pub fog_enable: bool,
    /// `D3DRS_FOGCOLOR` RGBA in [0, 1] (default 0; its alpha is unused: alpha is not fogged).
    #[serde(deserialize_with = "checked::unit_vec4")]
    pub fog_color: Vec4,
    /// `D3DRS_FOGVERTEXMODE` (default None): per-vertex fog from the camera-space |z| (or the
    /// distance with `range_fog_enable`).
    pub fog_vertex_mode: FogMode,
    /// `D3DRS_FOGTABLEMODE` (default None): per-pixel fog from the depth (affine
    /// projections) or w; overrides the vertex mode.
    pub fog_table_mode: FogMode,
    /// `D3DRS_FOGSTART` (default 0): LINEAR's start, in camera-space units (vertex fog, w
    /// fog) or depth units 0..1 (table fog with an affine projection). Finite.
    #[serde(deserialize_with = "checked::finite")]
    pub fog_start: f32,
    /// `D3DRS_FOGEND` (default 1): LINEAR's end (units as `fog_start`). Finite.
    #[serde(deserialize_with = "checked::finite")]
    pub fog_end: f32,
    /// `D3DRS_FOGDENSITY` (default 1): EXP / EXP2's density per unit. Finite.
    #[serde(deserialize_with = "checked::finite")]
    pub fog_density: f32,
    /// `D3DRS_RANGEFOGENABLE` (default off): vertex fog from the eye distance, not |z|.
    pub range_fog_enable: bool,
    /// Draw the transparent phase (entities with `DrawStates::alpha_blend_enable`, after
    /// every opaque one) back to front by the camera-space z of their bounding sphere's
    /// centre, ties in entity order (an engine extension; default off: entity order, as
    /// D3D9 submits them).
    pub sort_blended: bool,
    /// The point states (`D3DRS_POINTSIZE` and the rest: [`crate::points`]).
    pub points: crate::points::PointStates,
    /// The shadow-map settings of the lights that cast shadows (an engine extension,
    /// [`crate::shadow`]).
    pub shadows: crate::shadow::ShadowSettings,
}

impl Default for RenderStates {
    fn default() -> Self {
        Self {
            lighting: true,
            ambient: Vec4::ZERO,
            specular_enable: false,
            local_viewer: true,
            color_vertex: true,
            normalize_normals: false,
            diffuse_source: MaterialSource::Color1,
            specular_source: MaterialSource::Color2,
            ambient_source: MaterialSource::Material,
            emissive_source: MaterialSource::Material,
            cull_mode: CullMode::Ccw,
            z_enable: true,
            z_write: true,
            z_func: CompareFunc::LessEqual,
            shade_mode: ShadeMode::Gouraud,
            lighting_mode: LightingMode::PerVertex,
            texture_factor: Vec4::ONE,
            fog_enable: false,
            fog_color: Vec4::ZERO,
            fog_vertex_mode: FogMode::None,
            fog_table_mode: FogMode::None,
            fog_start: 0.0,
            fog_end: 1.0,
            fog_density: 1.0,
            range_fog_enable: false,
            sort_blended: false,
            points: crate::points::PointStates::default(),
            shadows: crate::shadow::ShadowSettings::default(),
        }
    }
}
