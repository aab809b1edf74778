//! The WGSL translation of a ps_1_x program: `pixel_shader(v0, v1, instance, coord0..)`,
//! called where the fixed-function texture stages would be (`render::shaders::compose`),
//! so the fog, alpha test, blending and output stages follow it as in D3D9. Straight-line
//! code, one statement per instruction, mirroring `reference::ps_interp` operation for
//! operation. The constants are compiled in (clamped to [-1, 1]), or, for a draw with
//! `ShaderConstants` (`ENTITY_CONSTANTS`), read from the instance's block and clamped
//! there (a `def`'d register stays a literal); a stage is sampled with
//! its `sample_stage{s}_at` (its sampler states and PROJECTED; 1_4 coordinates come with
//! w = 1), a stage without a texture reads (0, 0, 0, 1). `texkill` sets `d3d9_killed` and
//! the depth instructions `d3d9_shader_depth`; `d3d9_output_ps` (here) discards and writes
//! them after every sample, where derivatives are still defined.

use std::fmt::Write;

use super::isa::Op;
use super::program::{PixelProgram, PsDst, PsFile, PsInstr, PsSrc, PsVersion, SrcMod};
use super::PsAsm;

/// A WGSL f32 literal of `x` (finite).
fn lit(x: f64) -> String {
    format!("{:?}", x as f32)
}

fn vec4(v: [f64; 4]) -> String {
    format!(
        "vec4<f32>({}, {}, {}, {})",
        lit(v[0]),
        lit(v[1]),
        lit(v[2]),
        lit(v[3])
    )
}

const COMPONENTS: [char; 4] = ['x', 'y', 'z', 'w'];

/// The register a source or destination names.
fn register(file: PsFile, index: u8, version: PsVersion) -> String {
    match file {
        PsFile::Const => format!("c{index}"),
        PsFile::Temp => format!("r{index}"),
        PsFile::Texture if version == PsVersion::Ps14 => format!("coord{index}"),
        PsFile::Texture => format!("t{index}"),
        PsFile::Color => format!("v{index}"),
    }
}

/// A source read: swizzle, modifier, negation.
fn source(s: &PsSrc, version: PsVersion) -> String {
    let mut e = register(s.file, s.index, version);
    if s.swizzle != [0, 1, 2, 3] {
        e.push('.');
        e.extend(s.swizzle.iter().map(|&c| COMPONENTS[c as usize]));
    }
    e = match s.modifier {
        SrcMod::Complement => format!("(vec4<f32>(1.0) - {e})"),
        SrcMod::Bias => format!("({e} - vec4<f32>(0.5))"),
        SrcMod::Bx2 => format!("(2.0 * {e} - vec4<f32>(1.0))"),
        SrcMod::X2 => format!("(2.0 * {e})"),
        SrcMod::None | SrcMod::Dz | SrcMod::Dw => e,
    };
    if s.negate {
        format!("(-{e})")
    } else {
        e
    }
}

/// The stage block of stage `n`.
fn block(n: u8) -> String {
    format!("stage_params[instances[instance].stage_offset + {n}u]")
}

/// The expression of an arithmetic instruction's result.
fn arith(i: &PsInstr, version: PsVersion) -> String {
    let s: Vec<String> = i.src.iter().map(|s| source(s, version)).collect();
    match i.op {
        Op::Add => format!("{} + {}", s[0], s[1]),
        Op::Sub => format!("{} - {}", s[0], s[1]),
        Op::Mul => format!("{} * {}", s[0], s[1]),
        Op::Mad => format!("{} * {} + {}", s[0], s[1], s[2]),
        Op::Lrp => format!("{0} * {1} + (vec4<f32>(1.0) - {0}) * {2}", s[0], s[1], s[2]),
        Op::Mov => s[0].clone(),
        Op::Dp3 => format!("vec4<f32>(dot({}.xyz, {}.xyz))", s[0], s[1]),
        Op::Dp4 => format!("vec4<f32>(dot({}, {}))", s[0], s[1]),
        Op::Cmp => format!("select({2}, {1}, {0} >= vec4<f32>(0.0))", s[0], s[1], s[2]),
        Op::Cnd if version == PsVersion::Ps14 => {
            format!("select({2}, {1}, {0} > vec4<f32>(0.5))", s[0], s[1], s[2])
        }
        Op::Cnd => format!("select({2}, {1}, {0}.w > 0.5)", s[0], s[1], s[2]),
        Op::Bem => {
            let d = i.dst.map_or(0, |d| d.index);
            format!("ps_bem({}, {}, {}.bump_matrix)", s[0], s[1], block(d))
        }
        _ => "vec4<f32>(0.0)".into(),
    }
}

/// The statements writing `value` to `d` with its scale, saturation and mask.
fn write(out: &mut String, d: &PsDst, value: &str, version: PsVersion) {
    let reg = register(d.file, d.index, version);
    let mut v = value.to_string();
    if d.shift != 0 {
        v = format!("({v}) * {}", lit(2f64.powi(i32::from(d.shift))));
    }
    v = format!("ps_clamp({v})");
    if d.saturate {
        v = format!("saturate({v})");
    }
    if d.mask == 0xf {
        let _ = writeln!(out, "    {reg} = {v};");
        return;
    }
    let _ = writeln!(out, "    {{\n        let w = {v};");
    for (k, c) in COMPONENTS.iter().enumerate() {
        if d.mask & (1 << k) != 0 {
            let _ = writeln!(out, "        {reg}.{c} = w.{c};");
        }
    }
    out.push_str("    }\n");
}

/// The sample of stage `n` at `coord` moved by `offset`.
fn sample(n: u8, coord: &str, offset: &str) -> String {
    format!("ps_sample{n}({coord}, {offset}, instance)")
}

/// A texture instruction's statements.
fn texture(out: &mut String, i: &PsInstr, version: PsVersion, rows: &mut u8) {
    let Some(d) = i.dst else { return };
    let n = d.index;
    let c = format!("coord{n}");
    // the coordinate as a dot product's operand: within MAX_VALUE, as every register
    let cc = format!("ps_clamp(coord{n})");
    let from = i
        .src
        .first()
        .map(|s| source(s, version))
        .unwrap_or_default();
    let zero = "vec2<f32>(0.0)";
    let reg = register(d.file, n, version);
    let mut set = |e: String| {
        let _ = writeln!(out, "    {reg} = ps_clamp({e});");
    };
    match i.op {
        Op::Tex => set(sample(n, &c, zero)),
        Op::Texcoord => set(format!("saturate(vec4<f32>({c}.xyz, 1.0))")),
        Op::Texkill => {
            let x = if d.file == PsFile::Temp {
                reg.clone()
            } else {
                c
            };
            let _ = writeln!(
                out,
                "    d3d9_killed = d3d9_killed || any({x}.xyz < vec3<f32>(0.0));"
            );
        }
        Op::Texbem | Op::Texbeml => {
            let b = block(n);
            let t = sample(n, &c, &format!("d3d9_bump_offset({from}, {b})"));
            if i.op == Op::Texbeml {
                set(format!(
                    "{t} * saturate({from}.z * {b}.bump_luminance.x + {b}.bump_luminance.y)"
                ));
            } else {
                set(t);
            }
        }
        Op::Texreg2ar => set(sample(
            n,
            &format!("vec4<f32>({from}.w, {from}.x, 0.0, 1.0)"),
            zero,
        )),
        Op::Texreg2gb => set(sample(
            n,
            &format!("vec4<f32>({from}.y, {from}.z, 0.0, 1.0)"),
            zero,
        )),
        Op::Texreg2rgb => set(sample(n, &format!("vec4<f32>({from}.xyz, 1.0)"), zero)),
        Op::Texdp3 => set(format!("vec4<f32>(dot({cc}.xyz, {from}.xyz))")),
        Op::Texdp3tex => set(sample(
            n,
            &format!("vec4<f32>(dot({cc}.xyz, {from}.xyz), 0.0, 0.0, 1.0)"),
            zero,
        )),
        Op::Texm3x2pad | Op::Texm3x3pad => {
            let _ = writeln!(out, "    let row{} = dot({cc}.xyz, {from}.xyz);", *rows);
            *rows += 1;
        }
        Op::Texm3x2tex => {
            *rows = 0;
            set(sample(
                n,
                &format!("vec4<f32>(row0, dot({cc}.xyz, {from}.xyz), 0.0, 1.0)"),
                zero,
            ));
        }
        Op::Texm3x2depth => {
            *rows = 0;
            let _ = writeln!(
                out,
                "    d3d9_shader_depth = ps_depth(row0, dot({cc}.xyz, {from}.xyz));"
            );
        }
        Op::Texm3x3 | Op::Texm3x3tex | Op::Texm3x3spec | Op::Texm3x3vspec => {
            *rows = 0;
            let v = format!("vec3<f32>(row0, row1, dot({cc}.xyz, {from}.xyz))");
            match i.op {
                Op::Texm3x3 => set(format!("vec4<f32>({v}, 1.0)")),
                Op::Texm3x3tex => set(sample(n, &format!("vec4<f32>({v}, 1.0)"), zero)),
                _ => {
                    let e = if i.op == Op::Texm3x3spec {
                        format!("{}.xyz", source(&i.src[1], version))
                    } else {
                        format!(
                            "ps_clamp(vec4<f32>(coord{}.w, coord{}.w, {c}.w, 0.0)).xyz",
                            n - 2,
                            n - 1
                        )
                    };
                    set(sample(
                        n,
                        &format!("vec4<f32>(ps_reflect({v}, {e}), 1.0)"),
                        zero,
                    ));
                }
            }
        }
        Op::Texld | Op::Texcrd => {
            let s = &i.src[0];
            let raw = register(s.file, s.index, version);
            let p: String = s.swizzle[..3]
                .iter()
                .map(|&k| COMPONENTS[k as usize])
                .collect();
            let coord = match s.modifier {
                SrcMod::Dz => format!(
                    "vec4<f32>(ps_divide({raw}.{p}, {raw}.{}), 1.0)",
                    COMPONENTS[s.swizzle[2] as usize]
                ),
                SrcMod::Dw => format!("vec4<f32>(ps_divide({raw}.{p}, {raw}.w), 1.0)"),
                _ => format!("vec4<f32>({raw}.{p}, {raw}.w)"),
            };
            if i.op == Op::Texcrd {
                let _ = writeln!(out, "    {{\n        let w = ps_clamp({coord});");
                for (k, comp) in COMPONENTS.iter().enumerate() {
                    if d.mask & (1 << k) != 0 {
                        let _ = writeln!(out, "        {reg}.{comp} = w.{comp};");
                    }
                }
                out.push_str("    }\n");
            } else {
                set(sample(n, &format!("vec4<f32>(({coord}).xyz, 1.0)"), zero));
            }
        }
        Op::Texdepth => {
            let _ = writeln!(out, "    d3d9_shader_depth = ps_depth(r5.x, r5.y);");
        }
        _ => {}
    }
}

/// `pixel_shader` and its helpers for `asm`, in a layout of `stages` stages whose bit `s`
/// of `bound` has a texture. Stages the program reads must be in the layout (`stages` is at
/// least [`PixelProgram::stage_count`]). `entity`: the constants are read from
/// `vs_constants[constant_offset + entity ..]` (the pixel part of the instance's block,
/// after `entity` vertex registers) instead of compiled in.
pub fn translate(asm: &PsAsm, stages: u8, bound: u8, entity: Option<u32>) -> String {
    let p = &asm.program;
    let v = p.version;
    let mut out = String::new();
    let _ = writeln!(out, "\n// A {} pixel shader (ps_asm::wgsl).", v.name());
    for s in 0..stages.min(8) {
        if p.sampled_stages() & (1 << s) == 0 {
            continue;
        }
        let body = if bound & (1 << s) != 0 {
            format!("sample_stage{s}_at(c, o, instance)")
        } else {
            "vec4<f32>(0.0, 0.0, 0.0, 1.0)".into()
        };
        let _ = writeln!(
            out,
            "fn ps_sample{s}(c: vec4<f32>, o: vec2<f32>, instance: u32) -> vec4<f32> {{\n    return {body};\n}}"
        );
    }
    let mut params = String::new();
    for s in 0..stages {
        let _ = write!(params, ", coord{s}: vec4<f32>");
    }
    let _ = writeln!(
        out,
        "fn pixel_shader(v0_in: vec4<f32>, v1_in: vec4<f32>, instance: u32{params}) -> vec4<f32> {{"
    );
    out.push_str("    let v0 = saturate(v0_in);\n    let v1 = saturate(v1_in);\n");
    constant_lets(&mut out, asm, entity);
    for k in 0..v.temps() {
        let _ = writeln!(out, "    var r{k} = vec4<f32>(0.0);");
    }
    if v != PsVersion::Ps14 {
        for k in 0..4 {
            let _ = writeln!(out, "    var t{k} = vec4<f32>(0.0);");
        }
    }
    body(&mut out, p);
    out.push_str("    return saturate(r0);\n}\n");
    out.push_str(HELPERS);
    let _ = writeln!(
        out,
        "const PS_MAX_VALUE: f32 = {};",
        lit(f64::from(super::isa::MAX_VALUE))
    );
    out.push_str(&output_function(p));
    out
}

/// The `let c{k}` of c0..c7: literals, or the instance's block clamped to [-1, 1] with
/// `entity` for the registers the program does not `def`.
fn constant_lets(out: &mut String, asm: &PsAsm, entity: Option<u32>) {
    let defined = |k: usize| asm.program.defs.iter().any(|(r, _)| *r as usize == k);
    if entity.is_some() {
        out.push_str("    let ps_block = instances[instance].constant_offset;\n");
    }
    for (k, c) in asm.constant_file(None).iter().enumerate() {
        match entity {
            Some(base) if !defined(k) => {
                let _ = writeln!(
                    out,
                    "    let c{k} = clamp(vs_constants[ps_block + {}u], vec4<f32>(-1.0), vec4<f32>(1.0));",
                    base + k as u32
                );
            }
            _ => {
                let _ = writeln!(out, "    let c{k} = {};", vec4(*c));
            }
        }
    }
}

/// `d3d9_output_ps`, which the fragment entry point calls instead of `d3d9_output`
/// (output.wgsl): texkill's discard and the written depth, after every sample. A program
/// that writes depth is composed with the depth output (the DEPTH_BIAS form).
fn output_function(p: &PixelProgram) -> String {
    let mut out = String::from(
        "\n// texkill's discard and texdepth's depth, after every sample (ps_asm::wgsl)\n\
         var<private> d3d9_killed: bool = false;\nvar<private> d3d9_shader_depth: f32 = 1.0;\n\
         fn d3d9_output_ps(c: vec4<f32>, p: vec4<f32>) -> D3d9Output {\n    var out = d3d9_output(c, p);\n",
    );
    if p.writes_depth() {
        out.push_str("    out.depth = d3d9_shader_depth;\n");
    }
    if p.kills() {
        out.push_str("    if (d3d9_killed) {\n        discard;\n    }\n");
    }
    out.push_str("    return out;\n}\n");
    out
}

fn body(out: &mut String, p: &PixelProgram) {
    let v = p.version;
    let mut rows = 0u8;
    let mut pending: Option<(PsDst, String)> = None;
    for (k, i) in p.instrs.iter().enumerate() {
        let is_arith = !super::program::is_texture_op(i.op);
        if !is_arith || i.op == Op::Nop {
            if let Some((d, name)) = pending.take() {
                write(out, &d, &name, v);
            }
            if i.op != Op::Nop {
                texture(out, i, v, &mut rows);
            }
            continue;
        }
        let Some(d) = i.dst else { continue };
        let name = format!("p{k}");
        let _ = writeln!(out, "    let {name} = {};", arith(i, v));
        let next_coissues = p.instrs.get(k + 1).is_some_and(|n| n.coissue);
        match pending.take() {
            // the pair's second: both wrote nothing yet
            Some((pd, pname)) => {
                write(out, &pd, &pname, v);
                write(out, &d, &name, v);
            }
            None if next_coissues => pending = Some((d, name)),
            None => write(out, &d, &name, v),
        }
    }
    if let Some((d, name)) = pending {
        write(out, &d, &name, v);
    }
}

const HELPERS: &str = "
// PixelShader1xMaxValue: every result within +-2^60 (ps_asm::isa::MAX_VALUE)
fn ps_clamp(v: vec4<f32>) -> vec4<f32> {
    return clamp(v, vec4<f32>(-PS_MAX_VALUE), vec4<f32>(PS_MAX_VALUE));
}
// bem: a.rg + BUMPENVMAT b.rg (m = 00, 01, 10, 11)
fn ps_bem(a: vec4<f32>, b: vec4<f32>, m: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(a.x + m.x * b.x + m.z * b.y, a.y + m.y * b.x + m.w * b.y, 0.0, 0.0);
}

// _dz / _dw: p / d, signed FLT_MAX where d is 0
fn ps_divide(p: vec3<f32>, d: f32) -> vec3<f32> {
    if (d == 0.0) {
        return sign(p) * FLT_MAX;
    }
    return clamp(p / d, vec3<f32>(-FLT_MAX), vec3<f32>(FLT_MAX));
}

// the depth z / w clamped to [0, 1], 1 where w is 0
fn ps_depth(z: f32, w: f32) -> f32 {
    if (w == 0.0) {
        return 1.0;
    }
    return saturate(z / w);
}

// the eye ray e reflected about the normal n: 2 (n . e) / (n . n) n - e
fn ps_reflect(n: vec3<f32>, e: vec3<f32>) -> vec3<f32> {
    let nn = dot(n, n);
    var k = 0.0;
    if (nn != 0.0) {
        k = 2.0 * dot(n, e) / nn;
    }
    return k * n - e;
}
";
