//! The texture stages' combiner in f64, line for line the WGSL `texture_chain` that
//! `render::shaders::combiner` generates (and its run-time form): every texel first (a stage
//! after a bump stage at the perturbed coordinates, scaled by BUMPENVMAPLUMINANCE's
//! luminance), then each active stage's ops on its arguments, saturated, into CURRENT or
//! TEMP, then SPECULARENABLE's add. The op formulas mirror [`crate::stage_ops::OP_TABLE`].

use glam::{DVec2, DVec3, DVec4};

use crate::stage_ops::{ArgSource, BumpEnv, ResolvedChain, StageStates, TextureArg, TextureOp};

/// What a pixel's combiner reads besides its texels.
#[derive(Clone, Copy, Debug)]
pub struct CombinerInput {
    /// The lit diffuse colour (saturated here, as the WGSL does).
    pub diffuse: DVec4,
    /// The lit specular colour (saturated here).
    pub specular: DVec4,
    /// TEXTUREFACTOR.
    pub tfactor: DVec4,
    /// SPECULARENABLE.
    pub specular_enable: bool,
}

impl CombinerInput {
    /// The input of a pixel with lit colours `diffuse`, `specular` under `states` (their
    /// TEXTUREFACTOR and SPECULARENABLE).
    pub fn new(diffuse: DVec4, specular: DVec4, states: &crate::RenderStates) -> Self {
        Self {
            diffuse,
            specular,
            tfactor: states.texture_factor.as_dvec4(),
            specular_enable: states.specular_enable,
        }
    }
}

/// WGSL `saturate` per channel.
fn saturate4(v: DVec4) -> DVec4 {
    v.clamp(DVec4::ZERO, DVec4::ONE)
}

/// WGSL `mix(a, b, t)`: `a (1 - t) + b t`.
fn mix(a: f64, b: f64, t: f64) -> f64 {
    a * (1.0 - t) + b * t
}

/// `combiner.wgsl`'s `bump_offset`: the next stage's (u, v) offset.
pub fn bump_offset(bump_texel: DVec4, bump: &BumpEnv) -> DVec2 {
    let m = bump.matrix.map(f64::from);
    let (du, dv) = (bump_texel.x, bump_texel.y);
    DVec2::new(m[0] * du + m[2] * dv, m[1] * du + m[3] * dv)
}

/// `combiner.wgsl`'s `bump_luminance`: the next stage's texel (all four channels) scaled
/// by `saturate(blue * lscale + loffset)`.
pub fn bump_luminance(texel: DVec4, bump_texel: DVec4, bump: &BumpEnv) -> DVec4 {
    let l = (bump_texel.z * f64::from(bump.lscale) + f64::from(bump.loffset)).clamp(0.0, 1.0);
    texel * l
}

/// The registers a stage's arguments read.
#[derive(Clone, Copy)]
struct Registers {
    diffuse: DVec4,
    current: DVec4,
    tex: DVec4,
    tfactor: DVec4,
    specular: DVec4,
    temp: DVec4,
    constant: DVec4,
}

/// An argument with its modifiers (WGSL `arg_expr`): COMPLEMENT, then ALPHAREPLICATE.
fn arg(a: TextureArg, r: &Registers) -> DVec4 {
    let mut x = match a.source {
        ArgSource::Diffuse => r.diffuse,
        ArgSource::Current => r.current,
        ArgSource::Texture => r.tex,
        ArgSource::TFactor => r.tfactor,
        ArgSource::Specular => r.specular,
        ArgSource::Temp => r.temp,
        ArgSource::Constant => r.constant,
    };
    if a.complement {
        x = DVec4::ONE - x;
    }
    if a.alpha_replicate {
        x = DVec4::splat(x.w);
    }
    x
}

/// The colour formula of `op` (an [`crate::stage_ops::OpRow::color`]).
fn color_op(op: TextureOp, a: [DVec4; 3], r: &Registers) -> DVec3 {
    let [a0, a1, a2] = a.map(|v| v.truncate());
    let (a1a, tex_a) = (a[1].w, r.tex.w);
    let blend = |t: f64| DVec3::new(mix(a2.x, a1.x, t), mix(a2.y, a1.y, t), mix(a2.z, a1.z, t));
    use TextureOp as T;
    match op {
        T::Disable | T::BumpEnvMap | T::BumpEnvMapLuminance => r.current.truncate(),
        T::SelectArg1 | T::PreModulate => a1,
        T::SelectArg2 => a2,
        T::Modulate => a1 * a2,
        T::Modulate2x => 2.0 * (a1 * a2),
        T::Modulate4x => 4.0 * (a1 * a2),
        T::Add => a1 + a2,
        T::AddSigned => a1 + a2 - 0.5,
        T::AddSigned2x => 2.0 * (a1 + a2 - 0.5),
        T::Subtract => a1 - a2,
        T::AddSmooth => a1 + (1.0 - a1) * a2,
        T::BlendDiffuseAlpha => blend(r.diffuse.w),
        T::BlendTextureAlpha => blend(tex_a),
        T::BlendFactorAlpha => blend(r.tfactor.w),
        T::BlendTextureAlphaPm => a1 + a2 * (1.0 - tex_a),
        T::BlendCurrentAlpha => blend(r.current.w),
        T::ModulateAlphaAddColor => a1 + a1a * a2,
        T::ModulateColorAddAlpha => a1 * a2 + a1a,
        T::ModulateInvAlphaAddColor => (1.0 - a1a) * a2 + a1,
        T::ModulateInvColorAddAlpha => (1.0 - a1) * a2 + a1a,
        T::DotProduct3 => DVec3::splat(dot3(a1, a2)),
        T::MultiplyAdd => a0 + a1 * a2,
        T::Lerp => DVec3::new(
            mix(a2.x, a1.x, a0.x),
            mix(a2.y, a1.y, a0.y),
            mix(a2.z, a1.z, a0.z),
        ),
    }
}

/// DOTPRODUCT3: `saturate(4 ((a - 0.5) . (b - 0.5)))`.
fn dot3(a: DVec3, b: DVec3) -> f64 {
    (4.0 * (a - 0.5).dot(b - 0.5)).clamp(0.0, 1.0)
}

/// The alpha formula of `op` (an [`crate::stage_ops::OpRow::alpha`]).
fn alpha_op(op: TextureOp, a: [DVec4; 3], r: &Registers) -> f64 {
    let [a0, a1, a2] = a.map(|v| v.w);
    use TextureOp as T;
    match op {
        T::Disable | T::BumpEnvMap | T::BumpEnvMapLuminance => r.current.w,
        T::SelectArg1 | T::PreModulate => a1,
        T::SelectArg2 => a2,
        T::Modulate => a1 * a2,
        T::Modulate2x => 2.0 * (a1 * a2),
        T::Modulate4x => 4.0 * (a1 * a2),
        T::Add => a1 + a2,
        T::AddSigned => a1 + a2 - 0.5,
        T::AddSigned2x => 2.0 * (a1 + a2 - 0.5),
        T::Subtract => a1 - a2,
        T::AddSmooth => a1 + (1.0 - a1) * a2,
        T::BlendDiffuseAlpha => mix(a2, a1, r.diffuse.w),
        T::BlendTextureAlpha => mix(a2, a1, r.tex.w),
        T::BlendFactorAlpha => mix(a2, a1, r.tfactor.w),
        T::BlendTextureAlphaPm => a1 + a2 * (1.0 - r.tex.w),
        T::BlendCurrentAlpha => mix(a2, a1, r.current.w),
        T::ModulateAlphaAddColor => a1 + a1 * a2,
        T::ModulateColorAddAlpha => a1 * a2 + a1,
        T::ModulateInvAlphaAddColor | T::ModulateInvColorAddAlpha => (1.0 - a1) * a2 + a1,
        T::DotProduct3 => dot3(a[1].truncate(), a[2].truncate()),
        T::MultiplyAdd => a0 + a1 * a2,
        T::Lerp => mix(a2, a1, a0),
    }
}

/// The combined pixel colour. `layout` is the number of stages with a texture binding
/// (the stages below it that sample read `texel(stage, offset)`: the stage's texel at its
/// coordinates moved by `offset` after the projective divide); `states` gives each stage's
/// CONSTANT and bump states.
pub fn combine(
    chain: &ResolvedChain,
    layout: usize,
    states: &StageStates,
    input: &CombinerInput,
    texel: &mut dyn FnMut(usize, DVec2) -> DVec4,
) -> DVec4 {
    let len = chain.len();
    let mut tex = [DVec4::ONE; 8];
    for s in (0..len).filter(|&s| s < layout && chain.samples(s)) {
        if chain.perturbed(s) {
            let bump = &states.0[s - 1].bump_env;
            let raw = texel(s, bump_offset(tex[s - 1], bump));
            tex[s] = if chain.0[s - 1].color_op() == TextureOp::BumpEnvMapLuminance {
                bump_luminance(raw, tex[s - 1], bump)
            } else {
                raw
            };
        } else {
            tex[s] = texel(s, DVec2::ZERO);
        }
    }
    let diffuse = saturate4(input.diffuse);
    let specular = saturate4(input.specular);
    let mut r = Registers {
        diffuse,
        current: diffuse,
        tex: DVec4::ONE,
        tfactor: input.tfactor,
        specular,
        temp: DVec4::ZERO,
        constant: DVec4::ZERO,
    };
    for (s, c) in chain.0[..len].iter().enumerate() {
        if c.color_op().is_bump() {
            continue; // writes nothing
        }
        r.tex = tex[s];
        r.constant = states.0[s].constant.as_dvec4();
        // CURRENT as the stage's arguments read it (modulated after a PREMODULATE)
        let mut reads = r;
        if chain.premodulated(s) {
            reads.current = r.current * r.tex;
        }
        let cargs = [0, 1, 2].map(|i| arg(c.color_arg(i), &reads));
        let aargs = [0, 1, 2].map(|i| arg(c.alpha_arg(i), &reads));
        let rgb = color_op(c.color_op(), cargs, &r);
        let alpha = if c.alpha_op() == TextureOp::Disable {
            // keeps the destination's alpha
            if c.writes_temp() {
                r.temp.w
            } else {
                r.current.w
            }
        } else {
            alpha_op(c.alpha_op(), aargs, &r)
        };
        let out = saturate4(rgb.extend(alpha));
        if c.writes_temp() {
            r.temp = out;
        } else {
            r.current = out;
        }
    }
    let mut rgb = r.current.truncate();
    if input.specular_enable {
        rgb += specular.truncate();
    }
    saturate4(rgb.extend(r.current.w))
}
