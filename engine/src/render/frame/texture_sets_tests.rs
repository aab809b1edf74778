//! The texture set's pure decisions, by hand: the border colours wgpu has, which states
//! sample through the manual sampler, and when the pixel stage reads the stage blocks.

use super::*;
use crate::sampler::TextureAddress as A;
use crate::stage_ops::{ArgSource, TextureArg, TextureOp};
use glam::Vec4;

#[test]
fn native_borders_are_wgpu_s_three_colours() {
    use wgpu::SamplerBorderColor as B;
    let cases = [
        (Vec4::ZERO, Some(B::TransparentBlack)),
        (Vec4::new(0.0, 0.0, 0.0, 1.0), Some(B::OpaqueBlack)),
        (Vec4::ONE, Some(B::OpaqueWhite)),
        (Vec4::new(1.0, 1.0, 1.0, 0.0), None),
        (Vec4::new(0.5, 0.0, 0.0, 1.0), None),
    ];
    for (c, want) in cases {
        assert_eq!(native_border(c), want, "{c}");
    }
}

#[test]
fn the_manual_sampler_is_for_mirroronce_and_borders_wgpu_lacks() {
    let red = Vec4::new(1.0, 0.0, 0.0, 1.0);
    // (u, v, w, border colour, the device has CLAMP_TO_BORDER, manual)
    let cases = [
        (A::Wrap, A::Wrap, A::Wrap, red, true, false),
        (A::MirrorOnce, A::Wrap, A::Wrap, Vec4::ZERO, true, true),
        (A::Wrap, A::MirrorOnce, A::Wrap, Vec4::ZERO, true, true),
        // W is for cube and volume textures, which never sample manually
        (A::Wrap, A::Wrap, A::MirrorOnce, red, false, false),
        (A::Border, A::Wrap, A::Wrap, Vec4::ZERO, true, false),
        (A::Border, A::Wrap, A::Wrap, Vec4::ZERO, false, true),
        (A::Wrap, A::Border, A::Wrap, red, true, true),
        (A::Clamp, A::Mirror, A::Wrap, red, false, false),
    ];
    for (u, v, w, border_color, native, want) in cases {
        let s = SamplerStates {
            address_u: u,
            address_v: v,
            address_w: w,
            border_color,
            ..SamplerStates::default()
        };
        assert_eq!(
            needs_manual(&s, native),
            want,
            "{u:?} {v:?} {w:?} {border_color} {native}"
        );
    }
}

#[test]
fn the_pixel_stage_reads_the_blocks_for_textures_the_run_time_chain_constants_and_bumps() {
    let none = Texturing::default();
    assert!(!none.reads_blocks(), "no stage, no chain: {none:?}");
    let chain = |op: TextureOp, a: ArgSource| {
        let mut st = StageStates::default();
        st.0[0] = st.0[0].color(op, TextureArg::new(a), TextureArg::new(ArgSource::Diffuse));
        resolve_chain(&st, 0b1)
    };
    let cases = [
        Texturing { stages: 1, ..none },
        Texturing {
            pixel_instance: true,
            ..none
        },
        Texturing {
            chain: chain(TextureOp::Add, ArgSource::Constant),
            ..none
        },
        Texturing {
            chain: chain(TextureOp::BumpEnvMap, ArgSource::Texture),
            ..none
        },
        none.dynamic(),
    ];
    for t in cases {
        assert!(t.reads_blocks(), "{t:?}");
    }
    // a texture-free chain without CONSTANT or a bump op reads none
    let plain = Texturing {
        chain: chain(TextureOp::Add, ArgSource::TFactor),
        ..none
    };
    assert!(!plain.chain.0[0].color_op().is_bump() && plain.chain.len() == 1);
    assert!(!plain.reads_blocks(), "{plain:?}");
}

#[test]
fn dynamic_keeps_the_layout_and_drops_the_chain() {
    let mut st = StageStates::default();
    st.0[0] = st.0[0].color(
        TextureOp::Modulate,
        TextureArg::new(ArgSource::Texture),
        TextureArg::new(ArgSource::Diffuse),
    );
    let t = Texturing {
        stages: 2,
        bound: 0b11,
        manual: 0b10,
        chain: resolve_chain(&st, 0b11),
        ..Texturing::default()
    };
    let d = t.dynamic();
    assert!(d.dynamic_ops);
    assert_eq!(d.chain, ResolvedChain::default());
    assert_eq!((d.stages, d.bound, d.manual), (2, 0b11, 0b10));
}
