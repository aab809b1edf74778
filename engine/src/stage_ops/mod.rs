//! D3D9's texture stage operations (game-facing, no wgpu types): the per-stage colour and
//! alpha combiner states (`D3DTSS_COLOROP`, `COLORARG0..2`, `ALPHAOP`, `ALPHAARG0..2`,
//! `RESULTARG`, `CONSTANT`, `BUMPENVMAT00..11`, `BUMPENVLSCALE`, `BUMPENVLOFFSET`) with
//! D3D9's defaults. What a chain of them computes is fixed once in [`chain`] (wined3d's and
//! DXVK's rules); the WGSL is generated per chain by `render::shaders::combiner`, and its f64
//! mirror is `reference::combiner`.

pub mod chain;
pub mod table;

use glam::Vec4;
use serde::Deserialize;

pub use chain::{resolve_chain, ResolvedChain, StageCode};
pub use table::{OpRow, OP_TABLE};

/// `D3DTEXTUREOP`: what a stage computes from its arguments (`arg1`, `arg2`, and `arg0` for
/// the three-argument ops). Formulas per op are in [`OP_TABLE`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
pub enum TextureOp {
    /// `D3DTOP_DISABLE` (1): as COLOROP, ends the chain at this stage; as ALPHAOP with an
    /// enabled COLOROP, the stage leaves its destination's alpha as it was.
    #[default]
    Disable,
    /// `D3DTOP_SELECTARG1` (2): `arg1`.
    SelectArg1,
    /// `D3DTOP_SELECTARG2` (3): `arg2`.
    SelectArg2,
    /// `D3DTOP_MODULATE` (4): `arg1 * arg2`.
    Modulate,
    /// `D3DTOP_MODULATE2X` (5): `2 arg1 arg2`.
    Modulate2x,
    /// `D3DTOP_MODULATE4X` (6): `4 arg1 arg2`.
    Modulate4x,
    /// `D3DTOP_ADD` (7): `arg1 + arg2`.
    Add,
    /// `D3DTOP_ADDSIGNED` (8): `arg1 + arg2 - 0.5`.
    AddSigned,
    /// `D3DTOP_ADDSIGNED2X` (9): `2 (arg1 + arg2 - 0.5)`.
    AddSigned2x,
    /// `D3DTOP_SUBTRACT` (10): `arg1 - arg2`.
    Subtract,
    /// `D3DTOP_ADDSMOOTH` (11): `arg1 + arg2 - arg1 arg2`.
    AddSmooth,
    /// `D3DTOP_BLENDDIFFUSEALPHA` (12): `arg1 Da + arg2 (1 - Da)` (Da: diffuse alpha).
    BlendDiffuseAlpha,
    /// `D3DTOP_BLENDTEXTUREALPHA` (13): with the stage's texture alpha.
    BlendTextureAlpha,
    /// `D3DTOP_BLENDFACTORALPHA` (14): with TEXTUREFACTOR's alpha.
    BlendFactorAlpha,
    /// `D3DTOP_BLENDTEXTUREALPHAPM` (15): `arg1 + arg2 (1 - Ta)` (premultiplied).
    BlendTextureAlphaPm,
    /// `D3DTOP_BLENDCURRENTALPHA` (16): with CURRENT's alpha.
    BlendCurrentAlpha,
    /// `D3DTOP_PREMODULATE` (17): `arg1`, and the next stage's CURRENT reads are modulated
    /// by that stage's texel (DXVK; wined3d does not implement it).
    PreModulate,
    /// `D3DTOP_MODULATEALPHA_ADDCOLOR` (18): `arg1.rgb + arg1.a arg2.rgb`.
    ModulateAlphaAddColor,
    /// `D3DTOP_MODULATECOLOR_ADDALPHA` (19): `arg1.rgb arg2.rgb + arg1.a`.
    ModulateColorAddAlpha,
    /// `D3DTOP_MODULATEINVALPHA_ADDCOLOR` (20): `(1 - arg1.a) arg2.rgb + arg1.rgb`.
    ModulateInvAlphaAddColor,
    /// `D3DTOP_MODULATEINVCOLOR_ADDALPHA` (21): `(1 - arg1.rgb) arg2.rgb + arg1.a`.
    ModulateInvColorAddAlpha,
    /// `D3DTOP_BUMPENVMAP` (22): the stage's texel (du, dv) through BUMPENVMAT perturbs the
    /// next stage's coordinates; CURRENT is left as it is.
    BumpEnvMap,
    /// `D3DTOP_BUMPENVMAPLUMINANCE` (23): BUMPENVMAP, and the next stage's texel is scaled
    /// by `saturate(texel.b * lscale + loffset)`.
    BumpEnvMapLuminance,
    /// `D3DTOP_DOTPRODUCT3` (24): `saturate(4 ((arg1 - 0.5) . (arg2 - 0.5)))` over rgb,
    /// replicated to all four channels (it overrides the stage's ALPHAOP).
    DotProduct3,
    /// `D3DTOP_MULTIPLYADD` (25): `arg0 + arg1 arg2`.
    MultiplyAdd,
    /// `D3DTOP_LERP` (26): `arg0 arg1 + (1 - arg0) arg2`.
    Lerp,
}

/// `D3DTA_*` selector: where an argument reads.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
pub enum ArgSource {
    /// `D3DTA_DIFFUSE` (0): the (lit, saturated) diffuse colour.
    Diffuse,
    /// `D3DTA_CURRENT` (1, default): the previous stage's result (the diffuse in stage 0).
    #[default]
    Current,
    /// `D3DTA_TEXTURE` (2): the stage's texel.
    Texture,
    /// `D3DTA_TFACTOR` (3): `D3DRS_TEXTUREFACTOR`.
    TFactor,
    /// `D3DTA_SPECULAR` (4): the (lit, saturated) specular colour.
    Specular,
    /// `D3DTA_TEMP` (5): the temporary register (0 until a stage writes it).
    Temp,
    /// `D3DTA_CONSTANT` (6): the stage's `D3DTSS_CONSTANT`.
    Constant,
}

impl ArgSource {
    /// Every selector, in D3D9's numbering (`D3DTA_*` 0..6).
    pub const ALL: [ArgSource; 7] = [
        ArgSource::Diffuse,
        ArgSource::Current,
        ArgSource::Texture,
        ArgSource::TFactor,
        ArgSource::Specular,
        ArgSource::Temp,
        ArgSource::Constant,
    ];

    /// Its `D3DTA_*` value, 0..=6.
    pub fn code(self) -> u32 {
        ArgSource::ALL.iter().position(|a| *a == self).unwrap_or(1) as u32
    }
}

/// One argument: a selector with D3D9's modifiers. `COMPLEMENT` (`1 - x`) applies before
/// `ALPHAREPLICATE` (`x.aaaa`), as in wined3d's `shader_glsl_get_ffp_fragment_op_arg`.
///
/// In scene files: `Texture`, `Complement(Texture)`, `AlphaReplicate(Current)`,
/// `AlphaReplicate(Complement(Diffuse))` (the nesting order does not matter).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(from = "ArgFile")]
pub struct TextureArg {
    /// The selector.
    pub source: ArgSource,
    /// `D3DTA_COMPLEMENT`: `1 - x` per channel.
    pub complement: bool,
    /// `D3DTA_ALPHAREPLICATE`: the alpha in all four channels.
    pub alpha_replicate: bool,
}

impl TextureArg {
    /// A plain selector.
    pub const fn new(source: ArgSource) -> Self {
        Self {
            source,
            complement: false,
            alpha_replicate: false,
        }
    }

    /// The same argument with `D3DTA_COMPLEMENT`.
    pub const fn complement(mut self) -> Self {
        self.complement = true;
        self
    }

    /// The same argument with `D3DTA_ALPHAREPLICATE`.
    pub const fn alpha_replicate(mut self) -> Self {
        self.alpha_replicate = true;
        self
    }

    /// Its 5-bit code: selector | complement << 3 | alpha-replicate << 4.
    pub fn code(self) -> u32 {
        self.source.code() | u32::from(self.complement) << 3 | u32::from(self.alpha_replicate) << 4
    }

    /// The argument of a 5-bit [`TextureArg::code`] (an out-of-range selector reads CURRENT).
    pub fn from_code(code: u32) -> Self {
        Self {
            source: *ArgSource::ALL
                .get((code & 7) as usize)
                .unwrap_or(&ArgSource::Current),
            complement: code & 8 != 0,
            alpha_replicate: code & 16 != 0,
        }
    }
}

/// A scene file's argument: a selector or a modifier around one.
#[derive(Deserialize)]
enum ArgFile {
    Diffuse,
    Current,
    Texture,
    TFactor,
    Specular,
    Temp,
    Constant,
    Complement(Box<ArgFile>),
    AlphaReplicate(Box<ArgFile>),
}

impl From<ArgFile> for TextureArg {
    fn from(a: ArgFile) -> Self {
        let plain = TextureArg::new;
        match a {
            ArgFile::Diffuse => plain(ArgSource::Diffuse),
            ArgFile::Current => plain(ArgSource::Current),
            ArgFile::Texture => plain(ArgSource::Texture),
            ArgFile::TFactor => plain(ArgSource::TFactor),
            ArgFile::Specular => plain(ArgSource::Specular),
            ArgFile::Temp => plain(ArgSource::Temp),
            ArgFile::Constant => plain(ArgSource::Constant),
            ArgFile::Complement(inner) => TextureArg::from(*inner).complement(),
            ArgFile::AlphaReplicate(inner) => TextureArg::from(*inner).alpha_replicate(),
        }
    }
}

/// `D3DTSS_RESULTARG`: the register a stage writes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
pub enum ResultArg {
    /// `D3DTA_CURRENT` (default).
    #[default]
    Current,
    /// `D3DTA_TEMP` (the last active stage writes CURRENT whatever this says).
    Temp,
}

/// A stage's bump-environment states (read by BUMPENVMAP / BUMPENVMAPLUMINANCE).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BumpEnv {
    /// `BUMPENVMAT00, 01, 10, 11` (default 0): `u' = u + m00 du + m10 dv`,
    /// `v' = v + m01 du + m11 dv` (finite, any range; in scene files a tuple
    /// `(m00, m01, m10, m11)`).
    #[serde(deserialize_with = "crate::scene::checked::finite4")]
    pub matrix: [f32; 4],
    /// `BUMPENVLSCALE` (default 0; finite): BUMPENVMAPLUMINANCE scales the next stage's
    /// texel by `saturate(L * lscale + loffset)`, L the bump texel's blue channel.
    #[serde(deserialize_with = "crate::scene::checked::finite")]
    pub lscale: f32,
    /// `BUMPENVLOFFSET` (default 0; finite; see `lscale`).
    #[serde(deserialize_with = "crate::scene::checked::finite")]
    pub loffset: f32,
}

impl BumpEnv {
    /// D3D9's defaults: every state 0.
    pub const ZERO: BumpEnv = BumpEnv {
        matrix: [0.0; 4],
        lscale: 0.0,
        loffset: 0.0,
    };
}

impl Default for BumpEnv {
    fn default() -> Self {
        Self::ZERO
    }
}

/// One stage's operation states, D3D9's defaults from [`StageOps::default_for`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StageOps {
    /// `D3DTSS_COLOROP`.
    pub color_op: TextureOp,
    /// `D3DTSS_COLORARG0`, `COLORARG1`, `COLORARG2` (defaults CURRENT, TEXTURE, CURRENT).
    pub color_args: [TextureArg; 3],
    /// `D3DTSS_ALPHAOP`.
    pub alpha_op: TextureOp,
    /// `D3DTSS_ALPHAARG0..2` (defaults CURRENT, TEXTURE, CURRENT).
    pub alpha_args: [TextureArg; 3],
    /// `D3DTSS_RESULTARG` (default CURRENT).
    pub result: ResultArg,
    /// `D3DTSS_CONSTANT`, RGBA in [0, 1] (default 0; a D3DCOLOR).
    pub constant: Vec4,
    /// The bump-environment states.
    pub bump_env: BumpEnv,
}

/// D3D9's default arguments 0, 1, 2: CURRENT, TEXTURE, CURRENT.
pub const DEFAULT_ARGS: [TextureArg; 3] = [
    TextureArg::new(ArgSource::Current),
    TextureArg::new(ArgSource::Texture),
    TextureArg::new(ArgSource::Current),
];

impl StageOps {
    /// D3D9's defaults for stage `stage`: stage 0 COLOROP MODULATE, ALPHAOP SELECTARG1;
    /// stages 1-7 DISABLE both.
    pub const fn default_for(stage: usize) -> Self {
        let (color_op, alpha_op) = if stage == 0 {
            (TextureOp::Modulate, TextureOp::SelectArg1)
        } else {
            (TextureOp::Disable, TextureOp::Disable)
        };
        Self {
            color_op,
            color_args: DEFAULT_ARGS,
            alpha_op,
            alpha_args: DEFAULT_ARGS,
            result: ResultArg::Current,
            constant: Vec4::ZERO,
            bump_env: BumpEnv::ZERO,
        }
    }

    /// The same stage with COLOROP `op` on arguments `arg1`, `arg2`.
    pub fn color(mut self, op: TextureOp, arg1: TextureArg, arg2: TextureArg) -> Self {
        self.color_op = op;
        self.color_args[1] = arg1;
        self.color_args[2] = arg2;
        self
    }

    /// The same stage with ALPHAOP `op` on arguments `arg1`, `arg2`.
    pub fn alpha(mut self, op: TextureOp, arg1: TextureArg, arg2: TextureArg) -> Self {
        self.alpha_op = op;
        self.alpha_args[1] = arg1;
        self.alpha_args[2] = arg2;
        self
    }

    /// Checks the numeric states: CONSTANT in [0, 1] (a D3DCOLOR), the bump states finite.
    pub fn check(&self) -> Result<(), crate::sampler::SamplerStateError> {
        use crate::sampler::SamplerStateError as E;
        let c = self.constant;
        if !c.is_finite() || c.min_element() < 0.0 || c.max_element() > 1.0 {
            return Err(E::ConstantRange(c.to_array()));
        }
        let b = &self.bump_env;
        if !(b.matrix.iter().all(|m| m.is_finite())
            && b.lscale.is_finite()
            && b.loffset.is_finite())
        {
            return Err(E::NotFinite("bump_env"));
        }
        Ok(())
    }
}

/// The operation states of all eight stages (part of [`crate::Textures`]), D3D9's
/// defaults by [`Default`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StageStates(pub [StageOps; crate::sampler::MAX_TEXTURE_STAGES]);

impl Default for StageStates {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl StageStates {
    /// D3D9's defaults for all eight stages ([`StageOps::default_for`]).
    pub const DEFAULT: StageStates = StageStates([
        StageOps::default_for(0),
        StageOps::default_for(1),
        StageOps::default_for(2),
        StageOps::default_for(3),
        StageOps::default_for(4),
        StageOps::default_for(5),
        StageOps::default_for(6),
        StageOps::default_for(7),
    ]);

    /// The bits of every state (for hashing: equal bits, equal combining).
    pub fn bits(&self) -> Vec<u32> {
        let mut out = Vec::with_capacity(8 * 14);
        for s in &self.0 {
            out.push(StageCode::raw(s).0 as u32);
            out.push((StageCode::raw(s).0 >> 32) as u32);
            out.extend(s.constant.to_array().map(f32::to_bits));
            out.extend(s.bump_env.matrix.map(f32::to_bits));
            out.push(s.bump_env.lscale.to_bits());
            out.push(s.bump_env.loffset.to_bits());
        }
        out
    }
}
