//! Composing a program variant's WGSL: the engine prelude (`interface.wgsl`,
//! `lighting.wgsl`, `sincos.wgsl`) plus the program body, with `#if FEATURE` /
//! `#if !FEATURE` / `#else` / `#endif` applied for the variant (dropped lines become empty,
//! so line numbers in errors stay those of the source) and the `@COLOR_INTERP` and
//! `@SOURCES` placeholders filled in.

use super::combiner::{chain_call, chain_function};
use super::fog_code::{fog_arg, fog_constants, fog_expr, fog_field};
use super::texturing::{
    shaded_texcoord_args, stage_functions, texcoord_args, texcoord_fields, texcoord_probes,
    texture_probes,
};
use super::variant::{feature_names, Variant};
use super::{templates, PRELUDE};
use crate::program_library::ProgramKind;
use crate::render::frame::texture_sets::Texturing;
use crate::render_states::ShadeMode;
use crate::shader_program::ProgramSource;

/// Lines of the prelude that [`compose`] puts before a program body.
pub fn prelude_lines() -> u32 {
    // preprocess() ends every line with a newline; the prelude is joined with one more.
    let lines: usize = PRELUDE.iter().map(|f| f.lines().count()).sum();
    (lines + PRELUDE.len() - 1) as u32
}

/// A preprocessor error: 1-based line in the text given to [`preprocess`] and a message.
#[derive(Debug, PartialEq)]
pub struct PreprocessError {
    /// 1-based line.
    pub line: u32,
    /// What is wrong.
    pub message: String,
}

/// Applies `#if` / `#else` / `#endif` for `variant`; dropped and directive lines become
/// empty so the output has the input's line numbers.
pub fn preprocess(text: &str, variant: Variant) -> Result<String, PreprocessError> {
    // Each open block: (line it opened on, this branch kept, some enclosing block drops).
    let mut stack: Vec<(u32, bool, bool)> = Vec::new();
    let mut out = String::with_capacity(text.len());
    for (i, line) in text.lines().enumerate() {
        let n = i as u32 + 1;
        let err = |message: String| PreprocessError { line: n, message };
        let dropping = stack.iter().any(|(_, keep, _)| !keep);
        let trimmed = line.trim();
        if let Some(rest) = trimmed.strip_prefix("#if") {
            let cond = rest.trim();
            let (negate, name) = match cond.strip_prefix('!') {
                Some(name) => (true, name.trim()),
                None => (false, cond),
            };
            let on = variant.feature(name).ok_or_else(|| {
                err(format!(
                    "unknown shader feature `{name}` (known: {})",
                    feature_names()
                ))
            })?;
            stack.push((n, on != negate, dropping));
        } else if trimmed == "#else" {
            let top = stack
                .last_mut()
                .ok_or_else(|| err("`#else` without `#if`".into()))?;
            top.1 = !top.1;
        } else if trimmed == "#endif" {
            stack
                .pop()
                .ok_or_else(|| err("`#endif` without `#if`".into()))?;
        } else if trimmed.starts_with('#') {
            return Err(err(format!("unknown directive `{trimmed}`")));
        } else if !dropping {
            out.push_str(line);
        }
        out.push('\n');
    }
    if let Some((line, _, _)) = stack.last() {
        return Err(PreprocessError {
            line: *line,
            message: "`#if` without `#endif`".into(),
        });
    }
    Ok(out)
}

/// The complete WGSL module of a program variant: prelude, body, then its kind's entry
/// points ([`super::templates`]; errors there name the template's line).
pub fn compose(source: &ProgramSource, variant: Variant) -> Result<String, PreprocessError> {
    let ps = source.pixel_asm.as_deref();
    let mut variant = variant;
    if let Some(ps) = ps {
        // the stages the pixel shader reads are in the layout (extract adds them); a
        // depth-writing program has the depth output (bias 0 unless the draw sets one)
        variant.texturing.stages = variant.texturing.stages.max(ps.program.stage_count());
        if ps.program.writes_depth() && variant.depth_bias.is_none() {
            variant.depth_bias = Some((0, 0));
        }
        // its constant block is found through the instance
        variant.texturing.pixel_instance = variant.entity_constants;
    }
    let variant = variant;
    let interp = match variant.shade {
        ShadeMode::Gouraud => "@interpolate(perspective, center)",
        ShadeMode::Flat => "@interpolate(flat)",
    };
    let prelude = preprocess(&PRELUDE.join("\n"), variant).map_err(|e| PreprocessError {
        line: 0,
        message: format!("engine prelude line {}: {}", e.line, e.message),
    })?;
    let body = preprocess(&source.wgsl, variant)?;
    let mut out = String::with_capacity(prelude.len() + body.len());
    out.push_str(&prelude);
    // fog: lit programs only (fog.wgsl reads the constants in every program)
    // the fixed-function pixel stage: lit programs and vertex shaders
    let fixed_pixel = matches!(source.kind, ProgramKind::Lit | ProgramKind::VertexShader);
    let fog = if fixed_pixel {
        variant.fog
    } else {
        crate::fog::FogSource::Off
    };
    out.push_str(&body);
    for (name, text) in templates(source.kind) {
        let entry_points = preprocess(text, variant).map_err(|e| PreprocessError {
            line: 0,
            message: format!("engine template {name} line {}: {}", e.line, e.message),
        })?;
        out.push_str(&entry_points);
    }
    // Texture stages: lit programs and vertex shaders only (other kinds ignore a Textures
    // component).
    let lit = source.kind == ProgramKind::Lit;
    let t = if fixed_pixel {
        variant.texturing
    } else {
        Texturing::default()
    };
    out.push_str(&stage_functions(t));
    // after the body, so error lines in the body stay the body's
    out.push_str(&fog_constants(fog));
    out.push_str(&super::output_code::output_constants(variant));
    out.push_str(&format!(
        "const MAX_POINT_SIZE: f32 = {:?};\n",
        crate::points::MAX_POINT_SIZE
    ));
    if fixed_pixel {
        out.push_str(&chain_function(t));
    }
    if let Some(ps) = ps {
        // with ENTITY_CONSTANTS the pixel registers follow the vertex block
        let entity = variant.entity_constants.then(|| {
            source
                .vertex_asm
                .as_ref()
                .map_or(0, |vs| vs.entity_registers.len() as u32)
        });
        out.push_str(&crate::ps_asm::wgsl::translate(
            ps, t.stages, t.bound, entity,
        ));
    }
    if lit {
        out.push_str(&texcoord_probes(t));
    }
    if lit && variant.per_pixel() {
        out.push_str(&texture_probes(t));
    }
    // the prelude's lit vertex outputs (unused by a vertex shader, whose fog is oFog): the
    // same fog field, filled from the specular alpha
    let prelude_fog = match fog {
        crate::fog::FogSource::Shader => crate::fog::FogSource::Specular,
        other => other,
    };
    let sources = if variant.features.dynamic {
        "inst.sources".to_string()
    } else {
        format!("{}u", variant.features.sources)
    };
    let out = match ps {
        // the pixel shader replaces the texture stages in the colour pass
        // (and in the G-buffer's combined colour, fs_gbuffer5)
        Some(_) => out
            .replace(
                "d3d9_output(d3d9_apply_fog(@",
                "d3d9_output_ps(d3d9_apply_fog(@PS_",
            )
            .replace(
                "GBufferTargets(d3d9_apply_fog(@PIXEL_CHAIN",
                "GBufferTargets(d3d9_apply_fog(@PS_PIXEL_CHAIN",
            ),
        None => out,
    };
    let out = if ps.is_some() {
        ps_placeholders(out, source, t)
    } else {
        out
    };
    Ok(shaded_placeholders(out, source, t, fog)
        .replace("@COLOR_INTERP", interp)
        .replace("@SOURCES", &sources)
        .replace("@TEXCOORD_FIELDS_AT_2", &texcoord_fields(t, 2, true))
        .replace("@TEXCOORD_FIELDS_AT_5", &texcoord_fields(t, 5, false))
        .replace("@LIT_TEXCOORD_ARGS", &texcoord_args(t, true))
        .replace(
            "@FOG_FIELD_LIT",
            &fog_field(fog, 2 + t.stages as u32 + u32::from(t.reads_blocks())),
        )
        .replace("@FOG_FIELD_PIXEL", &fog_field(fog, 5 + t.stages as u32))
        // VERTEX_SUMS' three fields after the fog's location (at most 7 stages: the batch
        // lights receivers with 8 per pixel)
        .replace("@SUMS_LOCATION_0", &format!("@location({})", 6 + t.stages))
        .replace("@SUMS_LOCATION_1", &format!("@location({})", 7 + t.stages))
        .replace("@SUMS_LOCATION_2", &format!("@location({})", 8 + t.stages))
        .replace(
            "@LIT_FOG_ARG",
            &fog_arg(prelude_fog, "saturate(vertex_color2(input).a)"),
        )
        .replace(
            "@PIXEL_FOG_ARG",
            &fog_arg(prelude_fog, "saturate(vertex_color2(input).a)"),
        )
        .replace("@FOG_FACTOR", fog_expr(fog))
        .replace(
            "@LIT_CHAIN",
            &chain_call(
                t,
                "input.color0, input.color1",
                t.reads_blocks().then_some("input.tex_instance"),
            ),
        )
        .replace(
            "@PIXEL_CHAIN",
            &chain_call(t, "l.color0, l.color1", Some("input.instance")),
        )
        .replace("@PIXEL_TEXCOORD_ARGS", &texcoord_args(t, false))
        .replace("@POINT_SPRITE_COORDS", &sprite_coords(t)))
}

/// `out` with the vertex-shader template's placeholders filled (`templates/shaded.wgsl`):
/// its texture coordinates, fog, and the specular varying, which a shader that never
/// writes oD1 does not have (its black adds nothing).
fn shaded_placeholders(
    out: String,
    source: &ProgramSource,
    t: Texturing,
    fog: crate::fog::FogSource,
) -> String {
    let writes_od1 = source
        .vertex_asm
        .as_ref()
        .is_none_or(|a| a.program.writes(crate::vs_asm::RegFile::Color, 1));
    let (field, arg, colours) = if writes_od1 {
        (
            "    @location(1) @COLOR_INTERP color1: vec4<f32>,",
            ", saturate(v.specular)",
            "input.color0, input.color1",
        )
    } else {
        ("", "", "input.color0, vec4<f32>(0.0)")
    };
    let blocks = t.reads_blocks().then_some("input.tex_instance");
    out.replace("@SHADED_COLOR1_FIELD", field)
        .replace("@SHADED_COLOR1_ARG", arg)
        .replace("@SHADED_TEXCOORD_ARGS", &shaded_texcoord_args(t))
        .replace("@SHADED_CHAIN", &chain_call(t, colours, blocks))
        .replace("@SHADED_FOG_ARG", &fog_arg(fog, "saturate(v.specular.a)"))
}

/// The pixel shader's calls in the colour pass (`@PS_LIT_CHAIN` ...): `pixel_shader` with
/// the chain's arguments (`ps_asm::wgsl`).
fn ps_placeholders(out: String, source: &ProgramSource, t: Texturing) -> String {
    let ps = |colors: &str, instance: Option<&str>| {
        chain_call(t, colors, instance).replacen("texture_chain(", "pixel_shader(", 1)
    };
    let blocks = t.reads_blocks().then_some("input.tex_instance");
    let writes_od1 = source
        .vertex_asm
        .as_ref()
        .is_none_or(|a| a.program.writes(crate::vs_asm::RegFile::Color, 1));
    let shaded = if writes_od1 {
        "input.color0, input.color1"
    } else {
        "input.color0, vec4<f32>(0.0)"
    };
    out.replace("@PS_LIT_CHAIN", &ps("input.color0, input.color1", blocks))
        .replace(
            "@PS_PIXEL_CHAIN",
            &ps("l.color0, l.color1", Some("input.instance")),
        )
        .replace("@PS_SHADED_CHAIN", &ps(shaded, blocks))
}

/// POINTSPRITEENABLE's replacement of every stage's coordinate in a POINTS vertex stage.
fn sprite_coords(t: Texturing) -> String {
    (0..t.stages)
        .map(|s| format!("    out.texcoord{s} = d3d9_sprite_coord(input, out.texcoord{s});\n"))
        .collect()
}
