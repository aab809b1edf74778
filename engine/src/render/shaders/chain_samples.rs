//! Texturings that cover every code path of the combiner (`combiner.rs`) for naga's CPU
//! validation: every op in every stage position, every argument selector with every
//! modifier in every argument slot and position, TEMP results, bump stages before every
//! position, untextured chains (stages past the layout reading their texel) and the
//! run-time combiner for every layout size.

use super::variant::Variant;
use crate::render::frame::texture_sets::Texturing;
use crate::render_states::ShadeMode;
use crate::stage_ops::{
    resolve_chain, ArgSource, ResultArg, StageStates, TextureArg, TextureOp, OP_TABLE,
};

/// Eight bound stages (manual sampling on odd stages) running `states`.
fn eight_stages(states: &StageStates) -> Texturing {
    let mut t = Texturing {
        stages: 8,
        bound: 0xff,
        manual: 0b1010_1010,
        chain: resolve_chain(states, 0xff),
        ..Texturing::default()
    };
    for s in (1..8).step_by(2) {
        t.manual_codes[s] = 0x444 | 0x122 << 12;
    }
    t
}

/// Every argument form: each selector, plain, complemented, alpha-replicated and both.
pub fn every_arg() -> Vec<TextureArg> {
    let mut out = Vec::new();
    for source in ArgSource::ALL {
        for (complement, alpha_replicate) in
            [(false, false), (true, false), (false, true), (true, true)]
        {
            out.push(TextureArg {
                source,
                complement,
                alpha_replicate,
            });
        }
    }
    out
}

/// The texturings of the combiner's coverage (see the module doc).
pub fn combiner_texturings() -> Vec<Texturing> {
    let mut out = Vec::new();
    // every op as COLOROP and ALPHAOP in all eight positions (DISABLE only ends chains)
    for r in &OP_TABLE[1..] {
        let mut st = StageStates::default();
        for (s, o) in st.0.iter_mut().enumerate() {
            let arg = |k: usize| every_arg()[(s * 3 + k) % 28];
            o.color_op = r.op;
            o.alpha_op = r.op;
            o.color_args = [arg(0), arg(1), arg(2)];
            o.alpha_args = [arg(2), arg(0), arg(1)];
        }
        out.push(eight_stages(&st));
    }
    // every argument form in every slot and position (LERP reads all three), the result
    // in TEMP on every other stage
    for arg in every_arg() {
        let mut st = StageStates::default();
        for (s, o) in st.0.iter_mut().enumerate() {
            *o = o.color(TextureOp::Lerp, arg, arg);
            o.alpha_op = TextureOp::MultiplyAdd;
            o.color_args[0] = arg;
            o.alpha_args = [arg; 3];
            if s % 2 == 1 {
                o.result = ResultArg::Temp;
            }
        }
        out.push(eight_stages(&st));
    }
    // a bump stage before every position, with and without luminance, read by MODULATE
    for op in [TextureOp::BumpEnvMap, TextureOp::BumpEnvMapLuminance] {
        for bump in 0..7 {
            let mut st = StageStates::default();
            for o in st.0.iter_mut().skip(1) {
                *o = o.color(
                    TextureOp::Modulate,
                    TextureArg::new(ArgSource::Texture),
                    TextureArg::new(ArgSource::Current),
                );
            }
            st.0[bump].color_op = op;
            out.push(eight_stages(&st));
        }
    }
    // untextured chains: CONSTANT, TFACTOR, SPECULAR and TEMP without a layout
    let mut st = StageStates::default();
    let t = TextureArg::new;
    st.0[0] = st.0[0].color(
        TextureOp::Add,
        t(ArgSource::TFactor),
        t(ArgSource::Constant),
    );
    st.0[0].result = ResultArg::Temp;
    st.0[1] = st.0[1].color(
        TextureOp::Modulate,
        t(ArgSource::Temp),
        t(ArgSource::Specular),
    );
    // past the layout: an op reading the (absent) texel implicitly, and a PREMODULATE
    let (cur, dif) = (t(ArgSource::Current), t(ArgSource::Diffuse));
    st.0[2] = st.0[2].color(TextureOp::BlendTextureAlpha, cur, dif);
    st.0[3] = st.0[3].color(TextureOp::PreModulate, cur, dif);
    st.0[4] = st.0[4].color(TextureOp::Add, cur, dif);
    out.push(Texturing {
        chain: resolve_chain(&st, 0),
        ..Texturing::default()
    });
    // the run-time combiner with 0..=8 stages in the layout
    for stages in 0..=8u8 {
        let all = ((1u16 << stages) - 1) as u8;
        out.push(
            Texturing {
                stages,
                bound: all,
                ..Texturing::default()
            }
            .dynamic(),
        );
    }
    out
}

/// [`combiner_texturings`] in the Gouraud per-vertex and per-pixel variants.
pub fn combiner_samples() -> Vec<Variant> {
    let base: Vec<Variant> = Variant::all()
        .filter(|v| v.shade == ShadeMode::Gouraud)
        .collect();
    combiner_texturings()
        .into_iter()
        .flat_map(|texturing| base.iter().map(move |b| Variant { texturing, ..*b }))
        .collect()
}
