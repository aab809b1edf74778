//! f64 mirror of the pixel pipeline's end (`render/shaders/output.wgsl` and the pipeline
//! state of `render/shaders/draw_key.rs`): D3D9's alpha test, alpha blending against an
//! 8-bit UNORM target (the destination is what the target stores: 8-bit steps), colour
//! writes and depth bias.

use glam::{DVec3, DVec4};

use crate::draw_states::{BlendEquation, BlendFactor, BlendOp, DrawStates};
use crate::render_states::CompareFunc;

/// The value an 8-bit UNORM channel stores for `c` (round to nearest of the saturated
/// value), back in 0..1.
pub fn quantize(c: DVec4) -> DVec4 {
    (c.clamp(DVec4::ZERO, DVec4::ONE) * 255.0).round() / 255.0
}

/// Whether `a` passes D3D9's alpha test `roundEven(a * 255) FUNC reference` (output.wgsl's
/// `d3d9_alpha_passes`).
pub fn alpha_passes(func: CompareFunc, reference: u8, a: f64) -> bool {
    let a8 = (a.clamp(0.0, 1.0) * 255.0).round_ties_even() as u32;
    let r = u32::from(reference);
    match func {
        CompareFunc::Never => false,
        CompareFunc::Less => a8 < r,
        CompareFunc::Equal => a8 == r,
        CompareFunc::LessEqual => a8 <= r,
        CompareFunc::Greater => a8 > r,
        CompareFunc::NotEqual => a8 != r,
        CompareFunc::GreaterEqual => a8 >= r,
        CompareFunc::Always => true,
    }
}

/// A blend factor's (rgb, alpha) for source `s`, destination `d` and the blend constant
/// `k` (all in 0..1).
pub fn factor(f: BlendFactor, s: DVec4, d: DVec4, k: DVec4) -> (DVec3, f64) {
    let v = |c: DVec4| (c.truncate(), c.w);
    let inv = |c: DVec4| v(DVec4::ONE - c);
    match f {
        BlendFactor::Zero => (DVec3::ZERO, 0.0),
        BlendFactor::One => (DVec3::ONE, 1.0),
        BlendFactor::SrcColor => v(s),
        BlendFactor::InvSrcColor => inv(s),
        BlendFactor::SrcAlpha | BlendFactor::BothSrcAlpha => v(DVec4::splat(s.w)),
        BlendFactor::InvSrcAlpha | BlendFactor::BothInvSrcAlpha => inv(DVec4::splat(s.w)),
        BlendFactor::DestAlpha => v(DVec4::splat(d.w)),
        BlendFactor::InvDestAlpha => inv(DVec4::splat(d.w)),
        BlendFactor::DestColor => v(d),
        BlendFactor::InvDestColor => inv(d),
        BlendFactor::SrcAlphaSat => (DVec3::splat(s.w.min(1.0 - d.w)), 1.0),
        BlendFactor::BlendFactor => v(k),
        BlendFactor::InvBlendFactor => inv(k),
    }
}

fn apply(op: BlendOp, s: f64, sf: f64, d: f64, df: f64) -> f64 {
    match op {
        BlendOp::Add => s * sf + d * df,
        BlendOp::Subtract => s * sf - d * df,
        BlendOp::RevSubtract => d * df - s * sf,
        BlendOp::Min => s.min(d),
        BlendOp::Max => s.max(d),
    }
}

/// The colour an 8-bit target holds after a pixel of colour `src` is written over `dst`
/// (what it held, 0..1) under `states` (before the target's own 8-bit rounding: see
/// [`quantize`]): the source saturated as a UNORM target takes it, blended when
/// ALPHABLENDENABLE (D3D9's rules: [`DrawStates::blend`]), saturated, then the channels
/// COLORWRITEENABLE leaves out keep `dst`.
pub fn write_pixel(states: &DrawStates, src: DVec4, dst: DVec4) -> DVec4 {
    let s = src.clamp(DVec4::ZERO, DVec4::ONE);
    let blended = match states.blend() {
        None => s,
        Some((color, alpha)) => blend(color, alpha, s, dst, states.blend_factor.as_dvec4()),
    };
    let out = blended.clamp(DVec4::ZERO, DVec4::ONE);
    let mask = states.color_write_enable;
    DVec4::from_array(std::array::from_fn(|i| {
        if mask & (1 << i) != 0 {
            out[i]
        } else {
            dst[i]
        }
    }))
}

/// The blend equations `color` (rgb) and `alpha` of source `s` over destination `d` with
/// blend constant `k`.
pub fn blend(color: BlendEquation, alpha: BlendEquation, s: DVec4, d: DVec4, k: DVec4) -> DVec4 {
    let (sf, _) = factor(color.src, s, d, k);
    let (df, _) = factor(color.dst, s, d, k);
    let (_, sa) = factor(alpha.src, s, d, k);
    let (_, da) = factor(alpha.dst, s, d, k);
    DVec4::new(
        apply(color.op, s.x, sf.x, d.x, df.x),
        apply(color.op, s.y, sf.y, d.y, df.y),
        apply(color.op, s.z, sf.z, d.z, df.z),
        apply(alpha.op, s.w, sa, d.w, da),
    )
}

/// D3D9's biased depth of a pixel at depth `z` on a triangle of screen depth slopes
/// (`dz_dx`, `dz_dy`, per pixel): `z + DEPTHBIAS + SLOPESCALEDEPTHBIAS * max(|dz/dx|,
/// |dz/dy|)`, clamped to [0, 1] (output.wgsl's `d3d9_biased_depth`).
pub fn biased_depth(states: &DrawStates, z: f64, dz_dx: f64, dz_dy: f64) -> f64 {
    let slope = dz_dx.abs().max(dz_dy.abs());
    let bias = f64::from(states.depth_bias) + f64::from(states.slope_scale_depth_bias) * slope;
    (z + bias).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d3d9s_blend_rules_and_the_alpha_test_compare() {
        // BOTHSRCALPHA: the destination state is ignored
        let s = DrawStates {
            alpha_blend_enable: true,
            src_blend: BlendFactor::BothSrcAlpha,
            dest_blend: BlendFactor::One,
            ..DrawStates::default()
        };
        let out = write_pixel(
            &s,
            DVec4::new(1.0, 0.0, 0.0, 0.25),
            DVec4::new(0.0, 1.0, 0.0, 1.0),
        );
        assert!((out - DVec4::new(0.25, 0.75, 0.0, 0.25 * 0.25 + 0.75)).length() < 1e-12);
        // MIN ignores the factors
        let m = DrawStates {
            blend_op: BlendOp::Min,
            src_blend: BlendFactor::Zero,
            ..s
        };
        let out = write_pixel(
            &m,
            DVec4::new(0.5, 0.2, 0.9, 1.0),
            DVec4::new(0.3, 0.4, 0.5, 0.6),
        );
        assert_eq!(out, DVec4::new(0.3, 0.2, 0.5, 0.6));
        // the 8-bit compare: 0x80 is 128/255 exactly; 0.5 rounds to 128 (127.5, ties even)
        assert!(alpha_passes(CompareFunc::Equal, 0x80, 128.0 / 255.0));
        assert!(alpha_passes(CompareFunc::Equal, 0x80, 0.5));
        assert!(!alpha_passes(CompareFunc::Less, 0x80, 0.5));
        // colour writes: only green
        let w = DrawStates {
            color_write_enable: 0b0010,
            ..DrawStates::default()
        };
        assert_eq!(
            write_pixel(&w, DVec4::ONE, DVec4::splat(0.25)),
            DVec4::new(0.25, 1.0, 0.25, 0.25)
        );
    }
}
