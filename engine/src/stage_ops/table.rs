//! The one table of D3D9's texture operations: each op's `D3DTOP_*` value, which arguments
//! it reads and its formula as WGSL, for the colour (rgb) and the alpha channel. The
//! specialised shaders paste the formulas per stage, the run-time ("uber") shader switches
//! over them, and `reference::combiner` mirrors each row in f64.
//!
//! In the formulas `a0`, `a1`, `a2` are the stage's arguments after their modifiers (vec4),
//! `tex` its texel, `diffuse` the diffuse colour, `tfactor` TEXTUREFACTOR and `current`
//! the register before the stage. Formulas follow wined3d's `shader_glsl_ffp_fragment_op`
//! and DXVK's fixed-function shaders, which agree on every op but PREMODULATE (wined3d
//! does not implement it; this follows DXVK). Every stage's result is saturated after its
//! formula (`render::shaders::combiner`), as the D3D9 rule has it: DXVK saturates
//! every op; wined3d leaves SELECT, MODULATE, BLEND*ALPHA and LERP unclamped, which differs
//! only for inputs outside [0, 1] (SNORM texels).

use super::TextureOp;

/// One texture operation.
#[derive(Clone, Copy, Debug)]
pub struct OpRow {
    /// The op.
    pub op: TextureOp,
    /// Its `D3DTOP_*` value (1..=26), also its code in the shaders.
    pub d3d: u32,
    /// D3D9's name (`MODULATE2X`).
    pub name: &'static str,
    /// Bit `i`: the op reads argument `i` (`arg0` only for MULTIPLYADD and LERP).
    pub args: u8,
    /// The colour formula, a WGSL `vec3<f32>` expression.
    pub color: &'static str,
    /// The alpha formula, a WGSL `f32` expression.
    pub alpha: &'static str,
}

const fn row(
    op: TextureOp,
    d3d: u32,
    name: &'static str,
    args: u8,
    color: &'static str,
    alpha: &'static str,
) -> OpRow {
    OpRow {
        op,
        d3d,
        name,
        args,
        color,
        alpha,
    }
}

use TextureOp as T;

/// Reads arg1 and arg2.
const A12: u8 = 0b110;

/// Every texture operation, in `D3DTOP_*` order.
#[rustfmt::skip]
pub const OP_TABLE: &[OpRow] = &[
    row(T::Disable, 1, "DISABLE", 0, "current.rgb", "current.a"),
    row(T::SelectArg1, 2, "SELECTARG1", 0b010, "a1.rgb", "a1.a"),
    row(T::SelectArg2, 3, "SELECTARG2", 0b100, "a2.rgb", "a2.a"),
    row(T::Modulate, 4, "MODULATE", A12, "a1.rgb * a2.rgb", "a1.a * a2.a"),
    row(T::Modulate2x, 5, "MODULATE2X", A12, "2.0 * (a1.rgb * a2.rgb)", "2.0 * (a1.a * a2.a)"),
    row(T::Modulate4x, 6, "MODULATE4X", A12, "4.0 * (a1.rgb * a2.rgb)", "4.0 * (a1.a * a2.a)"),
    row(T::Add, 7, "ADD", A12, "a1.rgb + a2.rgb", "a1.a + a2.a"),
    row(T::AddSigned, 8, "ADDSIGNED", A12, "a1.rgb + a2.rgb - 0.5", "a1.a + a2.a - 0.5"),
    row(T::AddSigned2x, 9, "ADDSIGNED2X", A12, "2.0 * (a1.rgb + a2.rgb - 0.5)", "2.0 * (a1.a + a2.a - 0.5)"),
    row(T::Subtract, 10, "SUBTRACT", A12, "a1.rgb - a2.rgb", "a1.a - a2.a"),
    row(T::AddSmooth, 11, "ADDSMOOTH", A12, "a1.rgb + (1.0 - a1.rgb) * a2.rgb", "a1.a + (1.0 - a1.a) * a2.a"),
    row(T::BlendDiffuseAlpha, 12, "BLENDDIFFUSEALPHA", A12, "mix(a2.rgb, a1.rgb, diffuse.a)", "mix(a2.a, a1.a, diffuse.a)"),
    row(T::BlendTextureAlpha, 13, "BLENDTEXTUREALPHA", A12, "mix(a2.rgb, a1.rgb, tex.a)", "mix(a2.a, a1.a, tex.a)"),
    row(T::BlendFactorAlpha, 14, "BLENDFACTORALPHA", A12, "mix(a2.rgb, a1.rgb, tfactor.a)", "mix(a2.a, a1.a, tfactor.a)"),
    row(T::BlendTextureAlphaPm, 15, "BLENDTEXTUREALPHAPM", A12, "a1.rgb + a2.rgb * (1.0 - tex.a)", "a1.a + a2.a * (1.0 - tex.a)"),
    row(T::BlendCurrentAlpha, 16, "BLENDCURRENTALPHA", A12, "mix(a2.rgb, a1.rgb, current.a)", "mix(a2.a, a1.a, current.a)"),
    // arg1, and the next stage's CURRENT reads are modulated by its texel (DXVK; wined3d:
    // "PREMODULATE not implemented")
    row(T::PreModulate, 17, "PREMODULATE", 0b010, "a1.rgb", "a1.a"),
    row(T::ModulateAlphaAddColor, 18, "MODULATEALPHA_ADDCOLOR", A12, "a1.rgb + a1.a * a2.rgb", "a1.a + a1.a * a2.a"),
    row(T::ModulateColorAddAlpha, 19, "MODULATECOLOR_ADDALPHA", A12, "a1.rgb * a2.rgb + a1.a", "a1.a * a2.a + a1.a"),
    row(T::ModulateInvAlphaAddColor, 20, "MODULATEINVALPHA_ADDCOLOR", A12, "(1.0 - a1.a) * a2.rgb + a1.rgb", "(1.0 - a1.a) * a2.a + a1.a"),
    row(T::ModulateInvColorAddAlpha, 21, "MODULATEINVCOLOR_ADDALPHA", A12, "(1.0 - a1.rgb) * a2.rgb + a1.a", "(1.0 - a1.a) * a2.a + a1.a"),
    // the bump ops write nothing (the combiner skips them); their texel moves the next
    // stage's coordinates
    row(T::BumpEnvMap, 22, "BUMPENVMAP", 0, "current.rgb", "current.a"),
    row(T::BumpEnvMapLuminance, 23, "BUMPENVMAPLUMINANCE", 0, "current.rgb", "current.a"),
    row(T::DotProduct3, 24, "DOTPRODUCT3", A12, "vec3<f32>(saturate(4.0 * dot(a1.rgb - 0.5, a2.rgb - 0.5)))", "saturate(4.0 * dot(a1.rgb - 0.5, a2.rgb - 0.5))"),
    row(T::MultiplyAdd, 25, "MULTIPLYADD", 0b111, "a0.rgb + a1.rgb * a2.rgb", "a0.a + a1.a * a2.a"),
    row(T::Lerp, 26, "LERP", 0b111, "mix(a2.rgb, a1.rgb, a0.rgb)", "mix(a2.a, a1.a, a0.a)"),
];

impl TextureOp {
    /// Its row of [`OP_TABLE`].
    pub fn row(self) -> &'static OpRow {
        OP_TABLE
            .iter()
            .find(|r| r.op == self)
            .unwrap_or(&OP_TABLE[0])
    }

    /// Its `D3DTOP_*` value (1..=26).
    pub fn code(self) -> u32 {
        self.row().d3d
    }

    /// The op of a `D3DTOP_*` value (`None` outside 1..=26).
    pub fn from_code(code: u32) -> Option<TextureOp> {
        OP_TABLE.iter().find(|r| r.d3d == code).map(|r| r.op)
    }

    /// Whether the op perturbs the next stage's coordinates.
    pub fn is_bump(self) -> bool {
        matches!(self, TextureOp::BumpEnvMap | TextureOp::BumpEnvMapLuminance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_in_d3d_order_and_codes_round_trip() {
        for (i, r) in OP_TABLE.iter().enumerate() {
            assert_eq!(r.d3d as usize, i + 1, "{}", r.name);
            assert_eq!(TextureOp::from_code(r.d3d), Some(r.op));
            assert_eq!(r.op.code(), r.d3d);
        }
        assert_eq!(OP_TABLE.len(), 26);
    }
}
