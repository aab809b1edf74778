//! vs_1_1 to WGSL: a [`VertexProgram`] as the body of a vertex-shader program
//! (`ProgramKind::VertexShader`: `shader_vertex(input)` gives oPos, oD0, oD1, oT0..oT7,
//! oFog and oPts, and the fixed-function pixel stage follows), instruction for instruction, with D3D9's special cases as `reference::vs_interp` has
//! them (the f64 mirror the GPU is held to).
//!
//! Registers: `r#` are a function-local array (zero at the start: reading one before a
//! write is refused by the checker anyway); `v#` come from the mesh by their `dcl_` usage
//! (position `(x, y, z, 1)`, normal `(x, y, z, 1)`, color0 / color1 the diffuse and
//! specular streams with D3D9's white / black defaults, texcoord0 `(u, v, 0, 1)`; other
//! usages read D3D9's default `(0, 0, 0, 1)`); the DirectX 8 form binds the fixed-function
//! FVF order (v0 position, v3 normal, v5 diffuse, v6 specular, v7 texcoord0). `c#` are the
//! host's constants with the program's `def`s over them, baked into the module, and the
//! engine's [`VsBindings`] over those. Unwritten outputs: oD0 white, oD1 black, oT# and
//! oFog 0 (fully fogged), oPts D3DRS_POINTSIZE.

use std::fmt::Write;

use super::isa::{self, Op};
use super::program::{RegFile, Src, Usage, VertexProgram};

use super::bindings::Bound;
pub use super::bindings::VsBindings;
use super::wgsl_constants::Ctx;

/// The WGSL body of `program` with host constants `constants` and `bindings` (checked).
pub fn translate(
    program: &VertexProgram,
    constants: &[[f32; 4]; isa::CONSTANTS as usize],
    bindings: VsBindings,
) -> String {
    let mut c = *constants;
    let mut defined = [false; isa::CONSTANTS as usize];
    for &(i, v) in &program.defs {
        c[i as usize] = v;
        defined[i as usize] = true;
    }
    let ctx = Ctx {
        c: &c,
        defined,
        bindings,
        entity: super::wgsl_constants::entity_registers(program, &bindings),
        direct: super::wgsl_constants::direct_reads(program, &bindings),
    };
    let relative = program
        .instrs
        .iter()
        .any(|i| i.src.iter().any(|s| s.relative));
    let mut out = String::new();
    out.push_str("// vs_1_1, translated (vs_asm/wgsl.rs)\n");
    if relative {
        // only c[a0.x + n] reads index the table at run time; every other read is a
        // literal, a binding or the entity's value in place
        out.push_str(&ctx.relative_reader());
    }
    out.push_str(HELPERS);
    out.push_str(super::bindings::BINDING_HELPERS);
    out.push_str("fn shader_vertex(input: VertexInput) -> ShaderVertex {\n");
    out.push_str("    let inst = instances[input.instance];\n");
    out.push_str("    let wvp = frame.clip_from_world * inst.world_from_object;\n");
    // the bindings' values, only those the program reads (all for relative reads)
    let bound: Vec<Bound> = bindings.ranges().into_iter().map(|(_, b, _)| b).collect();
    let needs = |b: Bound| relative || bound.contains(&b);
    if needs(Bound::World) {
        out.push_str("    let world = frame.world_from_instance * inst.world_from_object;\n");
    }
    if needs(Bound::WorldView) {
        out.push_str("    let wv = frame.view_from_world * inst.world_from_object;\n");
    }
    if needs(Bound::Material) {
        out.push_str("    let mat = materials[inst.material];\n");
    }
    out.push_str(&ctx.lets());
    out.push_str("    var r: array<vec4<f32>, 12>;\n    var a0 = 0;\n");
    out.push_str("    var opos = vec4<f32>(0.0);\n    var od0 = vec4<f32>(1.0);\n");
    out.push_str("    var od1 = vec4<f32>(0.0);\n    var ot: array<vec4<f32>, 8>;\n");
    // an unwritten oPts is D3DRS_POINTSIZE
    out.push_str("    var ofog = 0.0;\n    var opts = frame.point.x;\n");
    for k in 0..isa::INPUTS {
        if let Some(expr) = input_expr(program, k) {
            let _ = writeln!(out, "    let v{k} = {expr};");
        }
    }
    for instr in &program.instrs {
        let Some(d) = instr.dst else { continue };
        let value = op_expr(&ctx, instr.op, &instr.src);
        let _ = writeln!(out, "    // line {}", instr.line);
        let _ = writeln!(out, "    {{\n        let t = {value};");
        let _ = writeln!(
            out,
            "        {}\n    }}",
            write_stmt(d.file, d.index, d.mask)
        );
    }
    out.push_str("    return ShaderVertex(opos, od0, od1, ot, ofog, opts);\n}\n");
    out
}

/// D3D9's special cases (reference/vs_interp.rs's `rcp`, `rsq`, `log`, `lit`).
const HELPERS: &str = "
fn vsasm_rcp(x: f32) -> f32 {
    if (x == 1.0) { return 1.0; }
    if (x == 0.0) { return FLT_MAX; }
    return 1.0 / x;
}
fn vsasm_rsq(x: f32) -> f32 {
    let a = abs(x);
    if (a == 1.0) { return 1.0; }
    if (a == 0.0) { return FLT_MAX; }
    return inverseSqrt(a);
}
fn vsasm_log(x: f32) -> f32 {
    let a = abs(x);
    if (a == 0.0) { return -FLT_MAX; }
    return log2(a);
}
fn vsasm_lit(s: vec4<f32>) -> vec4<f32> {
    let p = clamp(s.w, -127.99609375, 127.99609375);
    var z = 0.0;
    if (s.x > 0.0 && s.y > 0.0) { z = pow(s.y, p); }
    return vec4<f32>(1.0, max(s.x, 0.0), z, 1.0);
}
fn vsasm_expp(x: f32) -> vec4<f32> {
    let f = floor(x);
    return vec4<f32>(exp2(f), x - f, exp2(x), 1.0);
}
";

/// The WGSL of input register `v{k}`, `None` when the program does not read it: the
/// mesh stream of its usage ([`VertexProgram::input_usage`]): position and normal as
/// `(x, y, z, 1)`, color0 / color1 the diffuse and specular streams (D3D9's white / black
/// when absent), texcoordN the mesh's set N (`(u, v, 0, 1)` for set 0; `(0, 0, 0, 1)`
/// when absent); anything else D3D9's default `(0, 0, 0, 1)`.
fn input_expr(program: &VertexProgram, k: u16) -> Option<String> {
    let reads = program.instrs.iter().any(|i| {
        i.src
            .iter()
            .any(|s| s.file == RegFile::Input && s.index == k)
    });
    if !reads {
        return None;
    }
    Some(match program.input_usage(k) {
        Some((Usage::Position, 0)) => "vec4<f32>(input.position, 1.0)".into(),
        Some((Usage::Normal, 0)) => "vec4<f32>(input.normal, 1.0)".into(),
        Some((Usage::Color, 0)) => "vertex_color1(input)".into(),
        Some((Usage::Color, 1)) => "vertex_color2(input)".into(),
        Some((Usage::Texcoord, n)) if n < 8 => format!("vertex_texcoord(input, {n}u)"),
        _ => "vec4<f32>(0.0, 0.0, 0.0, 1.0)".into(),
    })
}

fn src_expr(ctx: &Ctx<'_>, s: &Src) -> String {
    let base = match s.file {
        RegFile::Temp => format!("r[{}]", s.index),
        RegFile::Input => format!("v{}", s.index),
        RegFile::Const if s.relative => {
            format!(
                "vsasm_c(a0 + {}, wvp, world, wv, mat, inst.constant_offset)",
                s.index
            )
        }
        RegFile::Const => format!("({})", ctx.constant(s.index)),
        _ => "vec4<f32>(0.0)".into(),
    };
    let sw: String = s
        .swizzle
        .iter()
        .map(|&k| ['x', 'y', 'z', 'w'][k as usize])
        .collect();
    let e = format!("{base}.{sw}");
    if s.negate {
        format!("(-{e})")
    } else {
        e
    }
}

/// Row `row` of a matrix operand (the next constant registers).
fn row_expr(ctx: &Ctx<'_>, m: &Src, row: u16) -> String {
    src_expr(
        ctx,
        &Src {
            index: m.index + row,
            ..*m
        },
    )
}

fn op_expr(ctx: &Ctx<'_>, op: Op, src: &[Src]) -> String {
    let s = |i: usize| src_expr(ctx, &src[i]);
    let splat = |e: String| format!("vec4<f32>({e})");
    let matrix = |rows: u16, three: bool| {
        let comps: Vec<String> = (0..4)
            .map(|k| {
                if k >= rows {
                    return "0.0".to_string();
                }
                let (a, b) = (s(0), row_expr(ctx, &src[1], k));
                if three {
                    format!("dot(({a}).xyz, ({b}).xyz)")
                } else {
                    format!("dot({a}, {b})")
                }
            })
            .collect();
        format!("vec4<f32>({})", comps.join(", "))
    };
    match op {
        Op::Add => format!("{} + {}", s(0), s(1)),
        Op::Sub => format!("{} - {}", s(0), s(1)),
        Op::Mul => format!("{} * {}", s(0), s(1)),
        Op::Mad => format!("{} * {} + {}", s(0), s(1), s(2)),
        Op::Min => format!("min({}, {})", s(0), s(1)),
        Op::Max => format!("max({}, {})", s(0), s(1)),
        Op::Sge => format!(
            "select(vec4<f32>(0.0), vec4<f32>(1.0), {} >= {})",
            s(0),
            s(1)
        ),
        Op::Slt => format!(
            "select(vec4<f32>(0.0), vec4<f32>(1.0), {} < {})",
            s(0),
            s(1)
        ),
        Op::Mov => s(0),
        Op::Dp3 => splat(format!("dot(({}).xyz, ({}).xyz)", s(0), s(1))),
        Op::Dp4 => splat(format!("dot({}, {})", s(0), s(1))),
        Op::Dst => format!(
            "vec4<f32>(1.0, ({a}).y * ({b}).y, ({a}).z, ({b}).w)",
            a = s(0),
            b = s(1)
        ),
        Op::Frc => format!("{a} - floor({a})", a = s(0)),
        Op::Lit => format!("vsasm_lit({})", s(0)),
        Op::Rcp => splat(format!("vsasm_rcp(({}).x)", s(0))),
        Op::Rsq => splat(format!("vsasm_rsq(({}).x)", s(0))),
        Op::Exp => splat(format!("exp2(({}).x)", s(0))),
        Op::Log | Op::Logp => splat(format!("vsasm_log(({}).x)", s(0))),
        Op::Expp => format!("vsasm_expp(({}).x)", s(0)),
        Op::M3x2 => matrix(2, true),
        Op::M3x3 => matrix(3, true),
        Op::M3x4 => matrix(4, true),
        Op::M4x3 => matrix(3, false),
        Op::M4x4 => matrix(4, false),
        Op::Nop => "vec4<f32>(0.0)".into(),
    }
}

/// The statement writing `t`'s components `mask` into a register.
fn write_stmt(file: RegFile, index: u16, mask: u8) -> String {
    let target = match file {
        RegFile::Temp => format!("r[{index}]"),
        RegFile::Pos => "opos".into(),
        RegFile::Color if index == 0 => "od0".into(),
        RegFile::Color => "od1".into(),
        RegFile::Tex => format!("ot[{index}]"),
        RegFile::Fog => return "ofog = t.x;".into(),
        RegFile::PointSize => return "opts = t.x;".into(),
        // floor, clamped; NaN reads as 0 (as the interpreter's)
        RegFile::Addr => {
            return "a0 = select(i32(clamp(floor(t.x), -1e9, 1e9)), 0, \
                    (bitcast<u32>(t.x) & 0x7fffffffu) > 0x7f800000u);"
                .into()
        }
        RegFile::Input | RegFile::Const => return String::new(),
    };
    let comps: Vec<String> = (0..4)
        .map(|k| {
            let c = ['x', 'y', 'z', 'w'][k];
            if mask & (1 << k) != 0 {
                format!("t.{c}")
            } else {
                format!("{target}.{c}")
            }
        })
        .collect();
    format!("{target} = vec4<f32>({});", comps.join(", "))
}
