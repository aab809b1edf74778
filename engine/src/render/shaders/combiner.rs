//! The texture stages' combiner as WGSL: `texture_chain(diffuse, specular, instance,
//! t0..)`, generated per [`Texturing`]. Specialised, each active stage becomes straight-line
//! code with its ops and arguments pasted from [`OP_TABLE`] (inactive stages, unread
//! textures and unused arguments are not there at all); with `dynamic_ops` one shader
//! samples every stage of its layout and switches over the same table at run time. The
//! f64 mirror is `reference::combiner`.

use std::fmt::Write;

use crate::render::frame::texture_sets::Texturing;
use crate::stage_ops::{ArgSource, TextureArg, TextureOp, OP_TABLE};

/// The WGSL expression of a selector (`p` is the stage's block; `premodulated`: the
/// previous stage is PREMODULATE, so CURRENT reads come modulated by this stage's texel).
fn source_expr(source: ArgSource, premodulated: bool) -> &'static str {
    match source {
        ArgSource::Diffuse => "diffuse",
        ArgSource::Current if premodulated => "(current * tex)",
        ArgSource::Current => "current",
        ArgSource::Texture => "tex",
        ArgSource::TFactor => "tfactor",
        ArgSource::Specular => "specular",
        ArgSource::Temp => "temp",
        ArgSource::Constant => "p.constant",
    }
}

/// An argument with its modifiers: COMPLEMENT, then ALPHAREPLICATE.
fn arg_expr(a: TextureArg, premodulated: bool) -> String {
    let mut e = source_expr(a.source, premodulated).to_string();
    if a.complement {
        e = format!("(vec4<f32>(1.0) - {e})");
    }
    if a.alpha_replicate {
        e = format!("vec4<f32>({e}.a)");
    }
    e
}

/// The call of [`chain_function`] for a fragment input `input` whose colours are
/// `colors` and whose instance field is `instance` (`None` when the outputs carry none).
pub fn chain_call(t: Texturing, colors: &str, instance: Option<&str>) -> String {
    let mut out = format!("texture_chain({colors}, {}", instance.unwrap_or("0u"));
    for s in 0..t.stages {
        let _ = write!(out, ", input.texcoord{s}");
    }
    out.push(')');
    out
}

/// `texture_chain` and, with `dynamic_ops`, the run-time combiner it calls.
pub fn chain_function(t: Texturing) -> String {
    let mut params = String::new();
    for s in 0..t.stages {
        let _ = write!(params, ", t{s}: vec4<f32>");
    }
    let body = if t.dynamic_ops {
        dynamic_body(t)
    } else {
        specialised_body(t)
    };
    let mut out = format!(
        "
// The texture stages (D3D9's COLOROP / ALPHAOP chain), then SPECULARENABLE's add.
fn texture_chain(diffuse_in: vec4<f32>, specular_in: vec4<f32>, instance: u32{params}) -> vec4<f32> {{
    let diffuse = saturate(diffuse_in);
    let specular = saturate(specular_in);
    let tfactor = frame.texture_factor;
    var current = diffuse;
    var temp = vec4<f32>(0.0);
{body}    var rgb = current.rgb;
    if ((frame.flags & STATE_SPECULAR_ENABLE) != 0u) {{
        rgb = rgb + specular.rgb;
    }}
    return saturate(vec4<f32>(rgb, current.a));
}}
"
    );
    if t.dynamic_ops {
        out.push_str(&dynamic_functions());
    }
    out
}

/// Whether stage `s` samples in the specialised chain (it is in the layout and its op or
/// an argument reads its texture).
fn sampled(t: Texturing, s: usize) -> bool {
    s < t.stages as usize && t.chain.samples(s)
}

/// The texel expression of stage `s`: sampled where the previous stage bumps at the
/// perturbed coordinates, scaled by its luminance for BUMPENVMAPLUMINANCE.
fn texel_line(s: usize, perturbed: Option<TextureOp>) -> String {
    match perturbed {
        None => format!("    let tex{s} = sample_stage{s}(t{s}, instance);\n"),
        Some(op) => {
            let prev = s - 1;
            let mut line = format!(
                "    let tex{s}_raw = sample_stage{s}_at(t{s}, d3d9_bump_offset(tex{prev}, stage_params[base + {prev}u]), instance);\n"
            );
            if op == TextureOp::BumpEnvMapLuminance {
                let _ = writeln!(
                    line,
                    "    let tex{s} = d3d9_bump_luminance(tex{s}_raw, tex{prev}, stage_params[base + {prev}u]);"
                );
            } else {
                let _ = writeln!(line, "    let tex{s} = tex{s}_raw;");
            }
            line
        }
    }
}

fn specialised_body(t: Texturing) -> String {
    let chain = t.chain;
    let mut out = String::new();
    let len = chain.len();
    let blocks = chain.0[..len]
        .iter()
        .any(|c| c.reads(ArgSource::Constant) || c.color_op().is_bump());
    if blocks {
        out.push_str("    let base = instances[instance].stage_offset;\n");
    }
    // every texel first, in uniform control flow (the sampler takes derivatives); a
    // stage after a bump stage reads at coordinates the bump stage's texel moves (the bump
    // stage samples: its op reads its texture)
    for s in (0..len).filter(|&s| sampled(t, s)) {
        let perturbed = chain.perturbed(s).then(|| chain.0[s - 1].color_op());
        out.push_str(&texel_line(s, perturbed));
    }
    for s in 0..len {
        out.push_str(&stage_block(t, s));
    }
    out
}

/// One active stage's straight-line code.
fn stage_block(t: Texturing, s: usize) -> String {
    let c = t.chain.0[s];
    let (cop, aop) = (c.color_op().row(), c.alpha_op().row());
    if c.color_op().is_bump() {
        return format!("    // stage {s}: {} (writes nothing)\n", cop.name);
    }
    let mut out = format!(
        "    // stage {s}: COLOROP {}, ALPHAOP {}\n    {{\n",
        cop.name, aop.name
    );
    if c.reads(ArgSource::Constant) {
        let _ = writeln!(out, "        let p = stage_params[base + {s}u];");
    }
    if t.chain.samples(s) && s < t.stages as usize {
        let _ = writeln!(out, "        let tex = tex{s};");
    } else if t.chain.samples(s) {
        // a stage past the layout has no texture: the dummy reads opaque white
        out.push_str("        let tex = vec4<f32>(1.0);\n");
    }
    let pre = t.chain.premodulated(s);
    let args = |get: &dyn Fn(usize) -> TextureArg, mask: u8| {
        let mut a = String::new();
        for i in 0..3 {
            if mask & (1 << i) != 0 {
                let _ = write!(a, "let a{i} = {}; ", arg_expr(get(i), pre));
            }
        }
        a
    };
    let dst = if c.writes_temp() { "temp" } else { "current" };
    let _ = writeln!(
        out,
        "        var rgb: vec3<f32>;\n        {{ {}rgb = {}; }}",
        args(&|i| c.color_arg(i), cop.args),
        cop.color
    );
    // ALPHAOP DISABLE keeps the destination's alpha
    let alpha = if c.alpha_op() == TextureOp::Disable {
        format!("{dst}.a")
    } else {
        aop.alpha.to_string()
    };
    let _ = writeln!(
        out,
        "        var alpha: f32;\n        {{ {}alpha = {alpha}; }}",
        args(&|i| c.alpha_arg(i), aop.args),
    );
    let _ = write!(
        out,
        "        {dst} = saturate(vec4<f32>(rgb, alpha));\n    }}\n"
    );
    out
}

/// The run-time chain: every layout stage sampled (at coordinates the previous stage's
/// block may perturb), then up to 8 stages decoded from their blocks.
fn dynamic_body(t: Texturing) -> String {
    let mut out = String::from(
        "    let base = instances[instance].stage_offset;\n    let len = stage_params[base].chain.z;\n",
    );
    let mut texels = Vec::new();
    for s in 0..t.stages as usize {
        if s == 0 {
            out.push_str("    let tex0 = sample_stage0(t0, instance);\n");
        } else {
            let prev = s - 1;
            let _ = writeln!(
                out,
                "    let prev{s} = stage_params[base + {prev}u];\n    \
                 let tex{s} = dynamic_bump(sample_stage{s}_at(t{s}, dynamic_offset(tex{prev}, prev{s}), instance), tex{prev}, prev{s});"
            );
        }
        texels.push(format!("tex{s}"));
    }
    while texels.len() < 8 {
        texels.push("vec4<f32>(1.0)".to_string());
    }
    let _ = writeln!(
        out,
        "    var texels = array<vec4<f32>, 8>({});",
        texels.join(", ")
    );
    let _ = write!(
        out,
        "    for (var s = 0u; s < min(len, 8u); s = s + 1u) {{
        let p = stage_params[base + s];
        let tex = texels[s];
        let code = p.chain.xy;
        let cop = code.x & 31u;
        let aop = (code.x >> 5u) & 31u;
        let to_temp = ((code.y >> 8u) & 1u) != 0u;
        // CURRENT as this stage reads it: modulated by its texel after a PREMODULATE
        var cur = current;
        if (s > 0u && (stage_params[base + s - 1u].chain.x & 31u) == {premodulate}u) {{
            cur = current * tex;
        }}
        let c0 = dynamic_arg(code, 10u, diffuse, cur, tex, tfactor, specular, temp, p.constant);
        let c1 = dynamic_arg(code, 15u, diffuse, cur, tex, tfactor, specular, temp, p.constant);
        let c2 = dynamic_arg(code, 20u, diffuse, cur, tex, tfactor, specular, temp, p.constant);
        let l0 = dynamic_arg(code, 25u, diffuse, cur, tex, tfactor, specular, temp, p.constant);
        let l1 = dynamic_arg(code, 30u, diffuse, cur, tex, tfactor, specular, temp, p.constant);
        let l2 = dynamic_arg(code, 35u, diffuse, cur, tex, tfactor, specular, temp, p.constant);
        let rgb = dynamic_color(cop, c0, c1, c2, tex, diffuse, tfactor, current);
        // ALPHAOP DISABLE keeps the destination's alpha
        var alpha = select(current.a, temp.a, to_temp);
        if (aop != {disable}u) {{
            alpha = dynamic_alpha(aop, l0, l1, l2, tex, diffuse, tfactor, current);
        }}
        let r = saturate(vec4<f32>(rgb, alpha));
        if (cop == {bump}u || cop == {bump_l}u) {{
            // a bump stage writes nothing
        }} else if (to_temp) {{
            temp = r;
        }} else {{
            current = r;
        }}
    }}
",
        premodulate = TextureOp::PreModulate.code(),
        disable = TextureOp::Disable.code(),
        bump = TextureOp::BumpEnvMap.code(),
        bump_l = TextureOp::BumpEnvMapLuminance.code(),
    );
    out
}

/// The run-time combiner's decoders and op switches (from [`OP_TABLE`]).
fn dynamic_functions() -> String {
    let mut color = String::new();
    let mut alpha = String::new();
    for r in OP_TABLE {
        let _ = writeln!(color, "        case {}u: {{ return {}; }}", r.d3d, r.color);
        let _ = writeln!(alpha, "        case {}u: {{ return {}; }}", r.d3d, r.alpha);
    }
    format!(
        "
// An argument of a run-time stage: 5 bits of `code` (64 bits, lo | hi << 32) at `at`.
fn dynamic_arg(code: vec2<u32>, at: u32, diffuse: vec4<f32>, current: vec4<f32>, tex: vec4<f32>, tfactor: vec4<f32>, specular: vec4<f32>, temp: vec4<f32>, constant: vec4<f32>) -> vec4<f32> {{
    var bits: u32;
    if (at >= 32u) {{
        bits = (code.y >> (at - 32u)) & 31u;
    }} else if (at > 27u) {{
        bits = ((code.x >> at) | (code.y << (32u - at))) & 31u;
    }} else {{
        bits = (code.x >> at) & 31u;
    }}
    var x: vec4<f32>;
    switch (bits & 7u) {{
        case 0u: {{ x = diffuse; }}
        case 2u: {{ x = tex; }}
        case 3u: {{ x = tfactor; }}
        case 4u: {{ x = specular; }}
        case 5u: {{ x = temp; }}
        case 6u: {{ x = constant; }}
        default: {{ x = current; }}
    }}
    if ((bits & 8u) != 0u) {{
        x = vec4<f32>(1.0) - x;
    }}
    if ((bits & 16u) != 0u) {{
        x = vec4<f32>(x.a);
    }}
    return x;
}}

fn dynamic_color(op: u32, a0: vec4<f32>, a1: vec4<f32>, a2: vec4<f32>, tex: vec4<f32>, diffuse: vec4<f32>, tfactor: vec4<f32>, current: vec4<f32>) -> vec3<f32> {{
    switch (op) {{
{color}        default: {{ return current.rgb; }}
    }}
}}

fn dynamic_alpha(op: u32, a0: vec4<f32>, a1: vec4<f32>, a2: vec4<f32>, tex: vec4<f32>, diffuse: vec4<f32>, tfactor: vec4<f32>, current: vec4<f32>) -> f32 {{
    switch (op) {{
{alpha}        default: {{ return current.a; }}
    }}
}}

// The previous stage's perturbation of this stage's coordinates, 0 unless it is an active
// bump stage.
fn dynamic_offset(prev_texel: vec4<f32>, prev: StageParams) -> vec2<f32> {{
    let op = prev.chain.x & 31u;
    let on = op == {bump}u || op == {bump_l}u;
    return select(vec2<f32>(0.0), d3d9_bump_offset(prev_texel, prev), on);
}}

// The previous stage's luminance scale of this stage's texel (BUMPENVMAPLUMINANCE).
fn dynamic_bump(texel: vec4<f32>, prev_texel: vec4<f32>, prev: StageParams) -> vec4<f32> {{
    let on = (prev.chain.x & 31u) == {bump_l}u;
    return select(texel, d3d9_bump_luminance(texel, prev_texel, prev), on);
}}
",
        bump = TextureOp::BumpEnvMap.code(),
        bump_l = TextureOp::BumpEnvMapLuminance.code(),
    )
}
