//! A scene file's texture stage entry (`objects[i].textures[k]`): the texture file, its
//! sampler states, coordinate processing and operation states, every field defaulting to
//! D3D9's.

use glam::Vec4;
use serde::Deserialize;

use crate::sampler::{SamplerStates, TextureAddress, TextureFilter};
use crate::scene::checked;
use crate::stage_ops::{BumpEnv, ResultArg, StageOps, TextureArg, TextureOp};
use crate::texcoord::{StageCoords, TexCoordGen, TextureTransform, TransformCount};

use super::IDENTITY;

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
    #[serde(default)]
    pub mag_filter: TextureFilter,
    /// MINFILTER (default Point).
    #[serde(default)]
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
