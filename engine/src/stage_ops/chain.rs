//! What a chain of stage states computes, in canonical form: D3D9's rules as wined3d
//! (`wined3d_ffp_get_fs_settings`, utils.c) and DXVK (`D3D9FFShaderKeyFS`,
//! d3d9_fixed_function.cpp) resolve them, applied once here so the specialised shaders,
//! the run-time shader and the f64 reference all see the same chain. Equal chains have
//! equal codes, so the pipeline key is the codes.

use super::{ArgSource, ResultArg, StageOps, StageStates, TextureArg, TextureOp};
use crate::sampler::MAX_TEXTURE_STAGES;

/// One resolved stage, packed: COLOROP (5 bits, 0: inactive) | ALPHAOP << 5 | colour
/// arguments 0..2 (5 bits each, [`TextureArg::code`]) << 10 | alpha arguments << 25 |
/// writes TEMP << 40. Arguments an op does not read are 0.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct StageCode(pub(crate) u64);

impl StageCode {
    /// The packed 64-bit code.
    pub fn bits(self) -> u64 {
        self.0
    }

    /// The packed states as given (no rules applied; for hashing the raw states).
    pub fn raw(s: &StageOps) -> StageCode {
        Self::pack(
            s.color_op,
            s.color_args,
            s.alpha_op,
            s.alpha_args,
            s.result == ResultArg::Temp,
        )
    }

    /// Packs resolved states (unused arguments must already be 0 for a canonical code).
    fn pack(
        cop: TextureOp,
        cargs: [TextureArg; 3],
        aop: TextureOp,
        aargs: [TextureArg; 3],
        temp: bool,
    ) -> StageCode {
        let mut c = u64::from(cop.code()) | u64::from(aop.code()) << 5;
        for i in 0..3 {
            c |= u64::from(cargs[i].code()) << (10 + 5 * i);
            c |= u64::from(aargs[i].code()) << (25 + 5 * i);
        }
        StageCode(c | u64::from(temp) << 40)
    }

    /// Whether the stage is part of the chain.
    pub fn active(self) -> bool {
        self.0 & 31 != 0
    }

    /// COLOROP (DISABLE for an inactive stage).
    pub fn color_op(self) -> TextureOp {
        TextureOp::from_code((self.0 & 31) as u32).unwrap_or(TextureOp::Disable)
    }

    /// ALPHAOP.
    pub fn alpha_op(self) -> TextureOp {
        TextureOp::from_code((self.0 >> 5 & 31) as u32).unwrap_or(TextureOp::Disable)
    }

    /// COLORARG `i` (0..=2).
    pub fn color_arg(self, i: usize) -> TextureArg {
        TextureArg::from_code((self.0 >> (10 + 5 * i) & 31) as u32)
    }

    /// ALPHAARG `i` (0..=2).
    pub fn alpha_arg(self, i: usize) -> TextureArg {
        TextureArg::from_code((self.0 >> (25 + 5 * i) & 31) as u32)
    }

    /// Whether the stage writes TEMP (else CURRENT).
    pub fn writes_temp(self) -> bool {
        self.0 >> 40 & 1 != 0
    }

    /// Whether an argument the stage reads (colour or alpha) selects `source`.
    pub fn reads(self, source: ArgSource) -> bool {
        let (c, a) = (self.color_op().row().args, self.alpha_op().row().args);
        (0..3).any(|i| {
            (c & (1 << i) != 0 && self.color_arg(i).source == source)
                || (a & (1 << i) != 0 && self.alpha_arg(i).source == source)
        })
    }

    /// Whether the stage samples its texture: an argument reads it, or the op does
    /// (BLENDTEXTUREALPHA(PM), the bump ops).
    pub fn samples(self) -> bool {
        let implicit = |op: TextureOp| {
            op.is_bump()
                || matches!(
                    op,
                    TextureOp::BlendTextureAlpha | TextureOp::BlendTextureAlphaPm
                )
        };
        self.active()
            && (self.reads(ArgSource::Texture)
                || implicit(self.color_op())
                || implicit(self.alpha_op()))
    }

    /// The two halves of the code, as the stage block's `chain` holds them (the run-time
    /// shader decodes them).
    pub fn halves(self) -> [u32; 2] {
        [self.0 as u32, (self.0 >> 32) as u32]
    }
}

/// The resolved chain: stage `s` at index `s`, inactive from the first disabled stage on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ResolvedChain(pub(crate) [StageCode; MAX_TEXTURE_STAGES]);

impl ResolvedChain {
    /// Stage `s` (0..=7; inactive past the chain).
    pub fn stage(&self, s: usize) -> StageCode {
        self.0.get(s).copied().unwrap_or_default()
    }

    /// Number of active stages (0..=8).
    pub fn len(&self) -> usize {
        self.0.iter().take_while(|c| c.active()).count()
    }

    /// Whether no stage is active (the output is the diffuse colour, plus specular).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether stage `s` samples at coordinates the previous (bump) stage perturbs.
    pub fn perturbed(&self, s: usize) -> bool {
        s > 0 && self.0[s - 1].color_op().is_bump()
    }

    /// Whether stage `s` follows a PREMODULATE stage: its CURRENT reads are modulated by
    /// its own texel (DXVK's `premodulate`; wined3d leaves PREMODULATE unimplemented).
    pub fn premodulated(&self, s: usize) -> bool {
        s > 0 && self.0[s - 1].color_op() == TextureOp::PreModulate
    }

    /// Whether stage `s` reads its texel (its own reads, or a PREMODULATE before it).
    pub fn samples(&self, s: usize) -> bool {
        self.0[s].samples() || (self.0[s].active() && self.premodulated(s))
    }
}

/// wined3d's `is_invalid_op`: an op whose arguments read TEXTURE on a stage without a
/// texture (arg1 unless SELECTARG2, arg2 unless SELECTARG1, arg0 for MULTIPLYADD / LERP).
fn reads_missing_texture(op: TextureOp, args: &[TextureArg; 3]) -> bool {
    let tex = |i: usize| args[i].source == ArgSource::Texture;
    (tex(1) && op != TextureOp::SelectArg2)
        || (tex(2) && op != TextureOp::SelectArg1)
        || (tex(0) && matches!(op, TextureOp::MultiplyAdd | TextureOp::Lerp))
}

/// SELECTARG1(CURRENT), unused arguments zeroed (canonical): what wined3d rewrites an op
/// reading a missing texture to.
fn pass_through() -> (TextureOp, [TextureArg; 3]) {
    let mut args = [TextureArg::from_code(0); 3];
    args[1] = TextureArg::new(ArgSource::Current);
    (TextureOp::SelectArg1, args)
}

/// Arguments the op does not read, zeroed (canonical form).
fn used_only(op: TextureOp, args: [TextureArg; 3]) -> [TextureArg; 3] {
    let mask = op.row().args;
    std::array::from_fn(|i| {
        if mask & (1 << i) != 0 {
            args[i]
        } else {
            TextureArg::from_code(0)
        }
    })
}

/// Resolves `states` for a set whose stage `s` has a texture where bit `s` of `bound` is
/// set. The rules (wined3d `wined3d_ffp_get_fs_settings`, DXVK `D3D9FFShaderKeyFS`):
/// - the first stage whose COLOROP is DISABLE ends the chain (stage 0 disabled: diffuse);
/// - an op reading TEXTURE on a stage without one becomes SELECTARG1(CURRENT) (wined3d's
///   `is_invalid_op`; Wine's `test_per_stage_constant` fails if it read (0, 0, 0, 0));
/// - ALPHAOP DISABLE with an enabled COLOROP leaves the destination's alpha as it was
///   (wined3d writes only `.xyz`; test_texture_blending #1, #16);
/// - COLOROP DOTPRODUCT3 replicates to alpha: it overrides the stage's ALPHAOP (wined3d
///   `shader_glsl_generate_ffp_fragment_shader`: "dot3 ... into alpha");
/// - a bump COLOROP writes nothing: CURRENT and TEMP stay, its ALPHAOP and RESULTARG are
///   ignored (wined3d skips both ops; test_texture_blending #7-#18);
/// - the last active stage writes CURRENT whatever its RESULTARG (DXVK: "the last stage
///   always writes to current"; wined3d leaves such a result unused; no Wine test tells
///   them apart).
pub fn resolve_chain(states: &StageStates, bound: u8) -> ResolvedChain {
    let len = states
        .0
        .iter()
        .position(|s| s.color_op == TextureOp::Disable)
        .unwrap_or(MAX_TEXTURE_STAGES);
    let mut out = ResolvedChain::default();
    for s in 0..len {
        let o = &states.0[s];
        let has_texture = bound & (1 << s) != 0;
        let (mut cop, mut cargs) = (o.color_op, o.color_args);
        if !has_texture && reads_missing_texture(cop, &cargs) {
            (cop, cargs) = pass_through();
        }
        let (mut aop, mut aargs) = (o.alpha_op, o.alpha_args);
        if aop.is_bump() {
            aop = TextureOp::Disable; // a bump ALPHAOP writes nothing (wined3d)
        }
        if aop != TextureOp::Disable && !has_texture && reads_missing_texture(aop, &aargs) {
            (aop, aargs) = pass_through();
        }
        if cop == TextureOp::DotProduct3 {
            (aop, aargs) = (cop, cargs);
        }
        let mut temp = o.result == ResultArg::Temp && s + 1 < len;
        if cop.is_bump() {
            // writes nothing: its ALPHAOP and RESULTARG are ignored (test_texture_blending
            // #7-#18)
            (aop, temp) = (cop, false);
        }
        out.0[s] = StageCode::pack(cop, used_only(cop, cargs), aop, used_only(aop, aargs), temp);
    }
    // trailing stages that copy CURRENT to CURRENT change nothing: dropped, so an
    // untextured default chain is the empty chain
    let (op, args) = pass_through();
    let identities = [
        StageCode::pack(op, args, op, args, false),
        StageCode::pack(
            op,
            args,
            TextureOp::Disable,
            [TextureArg::from_code(0); 3],
            false,
        ),
    ];
    for s in (0..len).rev() {
        if !identities.contains(&out.0[s]) || out.premodulated(s) {
            break;
        }
        out.0[s] = StageCode::default();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_chain_modulates_with_a_texture_and_passes_diffuse_without() {
        let d = StageStates::default();
        let with = resolve_chain(&d, 1);
        assert_eq!(with.len(), 1);
        assert_eq!(with.0[0].color_op(), TextureOp::Modulate);
        assert_eq!(with.0[0].alpha_op(), TextureOp::SelectArg1);
        assert_eq!(with.0[0].alpha_arg(1).source, ArgSource::Texture);
        let without = resolve_chain(&d, 0);
        assert!(without.is_empty(), "SELECTARG1(CURRENT) alone is dropped");
    }

    #[test]
    fn hand_resolved_chains() {
        let t = TextureArg::new;
        // a missing texture: COLOROP and ALPHAOP each become SELECTARG1(CURRENT) when they
        // read it; ALPHAOP DISABLE stays (it keeps the destination's alpha)
        let mut st = StageStates::default();
        st.0[0] = st.0[0]
            .color(
                TextureOp::Modulate,
                t(ArgSource::Diffuse),
                t(ArgSource::Texture),
            )
            .alpha(
                TextureOp::Add,
                t(ArgSource::Diffuse),
                t(ArgSource::Constant),
            );
        st.0[1] = st.0[1].color(TextureOp::Add, t(ArgSource::Current), t(ArgSource::TFactor));
        let c = resolve_chain(&st, 0);
        assert_eq!(c.len(), 2);
        assert_eq!(c.0[0].color_op(), TextureOp::SelectArg1);
        assert_eq!(c.0[0].color_arg(1), t(ArgSource::Current));
        assert_eq!(
            c.0[0].alpha_op(),
            TextureOp::Add,
            "the alpha reads no texture"
        );
        assert_eq!(c.0[1].alpha_op(), TextureOp::Disable);
        assert_eq!(c.0[1].color_arg(2), t(ArgSource::TFactor));
        // SELECTARG2 does not read arg1: TEXTURE there is no missing read
        let mut st = StageStates::default();
        st.0[0] = st.0[0].color(
            TextureOp::SelectArg2,
            t(ArgSource::Texture),
            t(ArgSource::Diffuse),
        );
        let c = resolve_chain(&st, 0);
        assert_eq!(c.0[0].color_op(), TextureOp::SelectArg2);
        // trailing pass-through stages go; one before a non-identity stays
        let mut st = StageStates::default();
        st.0[1] = st.0[1].color(
            TextureOp::SelectArg1,
            t(ArgSource::Current),
            t(ArgSource::Current),
        );
        assert_eq!(resolve_chain(&st, 0b01).len(), 1);
        st.0[2] = st.0[2].color(
            TextureOp::Add,
            t(ArgSource::Current),
            t(ArgSource::Specular),
        );
        assert_eq!(resolve_chain(&st, 0b01).len(), 3);
        // a DISABLE ends the chain whatever follows
        st.0[1].color_op = TextureOp::Disable;
        assert_eq!(resolve_chain(&st, 0b01).len(), 1);
    }

    #[test]
    fn rules_dot3_alpha_last_stage_temp_and_canonical_args() {
        let mut st = StageStates::default();
        st.0[0].result = ResultArg::Temp;
        st.0[1] = st.0[1].color(
            TextureOp::DotProduct3,
            TextureArg::new(ArgSource::Texture),
            TextureArg::new(ArgSource::Diffuse),
        );
        st.0[1].result = ResultArg::Temp;
        let c = resolve_chain(&st, 0b11);
        assert_eq!(c.len(), 2);
        assert!(c.0[0].writes_temp());
        assert!(!c.0[1].writes_temp(), "the last stage writes CURRENT");
        assert_eq!(c.0[1].alpha_op(), TextureOp::DotProduct3);
        // a bump stage writes nothing, whatever its RESULTARG and ALPHAOP
        let mut b = StageStates::default();
        b.0[0].color_op = TextureOp::BumpEnvMap;
        b.0[0].result = ResultArg::Temp;
        b.0[1].color_op = TextureOp::SelectArg1;
        let c = resolve_chain(&b, 0b11);
        assert!(!c.0[0].writes_temp() && c.perturbed(1) && c.0[1].samples());
        // SELECTARG1 does not read arg2: it is zeroed, so keys match
        let mut other = st;
        other.0[0].color_args[2] = TextureArg::new(ArgSource::Specular).complement();
        other.0[0].color_op = TextureOp::SelectArg1;
        let mut same = st;
        same.0[0].color_op = TextureOp::SelectArg1;
        assert_eq!(resolve_chain(&other, 0b11), resolve_chain(&same, 0b11));
    }
}
