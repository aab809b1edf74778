//! Every vs_1_1 instruction of `isa::INSTRUCTIONS` on the GPU against the f64 interpreter
//! (`reference::vs_interp`), on edge and random inputs, through the texture-coordinate
//! probe (oT0 and oT1 exactly as the vertex stage wrote them: texture coordinates are not
//! clamped). Each instruction runs twice per vertex: plainly into oT0, and with negation,
//! swizzles (repeats included) and a write mask into oT1; relative addressing has its own
//! program. Inputs: v0, v1 the colour streams (unbounded floats), v2 the normal (w = 1), v1 and v2 read through r1 and r2 (an instruction reads one input register).
//!
//! Bounds, per instruction, in units of `u = 2^-24` times the operation's magnitude `m`
//! (the largest |term| the f32 computation rounds: |a|, |b|, |a b|, |c|, the products of a
//! dot product), from the Vulkan / WGSL precision rules lavapipe meets:
//! - mov, min, max, sge, slt, frc, dst, the floor of `mov a0.x`: exact (0, plus 1 u for
//!   frc's and dst's one rounding);
//! - add, sub, mul: 1 u (one rounding); mad: 2 u (unfused); dp3, dp4 and the matrix
//!   macros: 2 u per term (8 u);
//! - rcp: 2.5 ulp (5 u of the result), rsq: 2 ulp (4 u);
//! - exp, and expp's z: 3 + 2|x| ulp of the result; log, logp: 3 ulp, or 2^-21 absolute
//!   for |x| in [0.5, 2];
//! - lit's pow: exp2(p log2 y): (3 + 2|p log2 y|) ulp plus |p| times log2's error.
//!
//! Results beyond f32's range overflow: the GPU's inf or +-FLT_MAX matches a reference
//! past FLT_MAX of the same sign. Denormal inputs are not used (Vulkan may flush them).

use engine::glam::{Vec3, Vec4};
use engine::reference::vs_interp;
use engine::vs_asm::isa::{self, Op};
use engine::vs_asm::wgsl::VsBindings;
use engine::{Mesh, MeshData, Scene, Vertex};
use rand::{Rng, SeedableRng};
use scene_tests::renderer;

const U: f64 = 1.0 / 16_777_216.0;
const FLT_MAX: f64 = f32::MAX as f64;

/// Edge values of every source component.
const EDGES: [f32; 16] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    -0.5,
    2.0,
    0.999_999_9,
    1e-20,
    -1e-20,
    1e18,
    -1e18,
    127.99,
    128.0,
    -200.0,
    3.5,
];

/// The per-vertex sources (v0, v1, v2): every pair of edges, then random values.
fn cases() -> Vec<[[f32; 4]; 3]> {
    let mut out = Vec::new();
    for &a in &EDGES {
        for &b in &EDGES {
            out.push([[a, b, b, a], [b, a, -b, a], [a, -b, 0.5, 1.0]]);
        }
    }
    let mut rng = rand_pcg::Pcg64::seed_from_u64(21);
    let value = |rng: &mut rand_pcg::Pcg64| -> f32 {
        let magnitude = 10f32.powf(rng.random_range(-4.0..4.0));
        if rng.random_bool(0.5) {
            magnitude
        } else {
            -magnitude
        }
    };
    for _ in 0..512 {
        let mut v = [[0.0f32; 4]; 3];
        for (r, reg) in v.iter_mut().enumerate() {
            for (k, c) in reg.iter_mut().enumerate() {
                *c = if r == 2 && k == 3 {
                    1.0
                } else {
                    value(&mut rng)
                };
            }
        }
        out.push(v);
    }
    out
}

/// The plain and modified instruction of `info` (into oT0 and oT1).
fn program(info: &isa::OpInfo) -> String {
    let n = info.name;
    let (plain, modified) = match (info.op, info.sources) {
        (Op::Frc, _) => (format!("{n} oT0.xy, v0"), format!("{n} oT1.y, -r1.wzyx")),
        _ if info.matrix_rows > 0 => {
            let mask = &"xyzw"[..info.matrix_rows as usize];
            (
                format!("{n} oT0.{mask}, v0, c0"),
                format!("{n} oT1.{mask}, -r1.yzwx, c0"),
            )
        }
        _ if info.scalar => (format!("{n} oT0, v0.x"), format!("{n} oT1.xzw, -r1.w")),
        (_, 1) => (format!("{n} oT0, v0"), format!("{n} oT1.xyw, -r1.yxwz")),
        (_, 2) => (
            format!("{n} oT0, v0, r1"),
            format!("{n} oT1.xz, -r1.zwxy, v0.yyxw"),
        ),
        _ => (
            format!("{n} oT0, v0, r1, r2"),
            format!("{n} oT1.yzw, -v0.wzyx, r1.yxwz, -r2.zxyw"),
        ),
    };
    format!(
        "vs_1_1\ndcl_color0 v0\ndcl_color1 v1\ndcl_normal v2\ndcl_position v3\n\
         mov oPos, v3\nmov r1, v1\nmov r2, v2\n{plain}\n{modified}\n"
    )
}

/// The matrix rows (c0..c3) of the macros.
const MATRIX: [[f32; 4]; 4] = [
    [0.5, -2.0, 3.0, 0.25],
    [1.5, 0.75, -1.0, 2.0],
    [-0.125, 4.0, 0.5, -3.0],
    [2.5, 1.0, -0.5, 1.0],
];

/// The bound of output component `k` of `op` whose reference is `r`, from its sources `s`
/// (swizzled and negated) and the magnitude `m` of its terms.
fn bound(op: Op, k: usize, r: f64, s: &[[f64; 4]], m: f64) -> f64 {
    let ulp = |v: f64| v.abs() * 2.0 * U;
    let x = s.first().map_or(0.0, |s| s[0]);
    // log2's error at y: 2^-21 absolute in [0.5, 2], else 3 ulp; none at 0, whose log is
    // exactly -FLT_MAX (3 ulp of log2(0) = -inf would accept anything)
    let log_error = |y: f64| {
        if y == 0.0 {
            0.0
        } else if (0.5..=2.0).contains(&y.abs()) {
            2f64.powi(-21)
        } else {
            3.0 * ulp(y.abs().log2())
        }
    };
    let tiny = 1e-37;
    // a rounding's error is relative to the larger of the terms and the result
    let m = if op == Op::Lit { m } else { m.max(r.abs()) };
    tiny + match op {
        Op::Mov | Op::Min | Op::Max | Op::Sge | Op::Slt | Op::Nop => 0.0,
        Op::Frc | Op::Dst | Op::Add | Op::Sub | Op::Mul => m * U,
        Op::Mad => 2.0 * m * U,
        Op::Dp3 | Op::Dp4 | Op::M3x2 | Op::M3x3 | Op::M3x4 | Op::M4x3 | Op::M4x4 => 8.0 * m * U,
        Op::Rcp => 2.5 * ulp(r),
        Op::Rsq => 2.0 * ulp(r),
        Op::Exp => (3.0 + 2.0 * x.abs()) * ulp(r),
        Op::Expp if k == 2 => (3.0 + 2.0 * x.abs()) * ulp(r),
        // frac(x) = x - floor(x): frc's one rounding; 2^floor(x) and 1 exact
        Op::Expp if k == 1 => x.abs().max(1.0) * U,
        Op::Expp => 0.0,
        Op::Log | Op::Logp => log_error(x),
        // pow(y, p) = exp2(e), e = p log2 y: exp2's (3 + 2|e|) ulp, and e's error (|p|
        // times log2's, one rounding of the product) times ln 2, relative
        Op::Lit if k == 2 && s[0][0] > 0.0 && s[0][1] > 0.0 => {
            let (y, p) = (s[0][1], m);
            let e = p * y.abs().log2();
            let de = p.abs() * log_error(y) + e.abs() * U;
            (3.0 + 2.0 * e.abs()) * ulp(r) + std::f64::consts::LN_2 * de * r.abs()
        }
        Op::Lit => 0.0,
    }
}

/// Whether `gpu` matches `reference` within `b` (overflow past FLT_MAX matches inf or
/// FLT_MAX of the same sign).
fn matches(gpu: f32, reference: f64, b: f64) -> bool {
    if reference.abs() > FLT_MAX {
        return gpu.abs() >= f32::MAX && (gpu > 0.0) == (reference > 0.0);
    }
    let g = f64::from(gpu);
    g.is_finite() && (g - reference).abs() <= b
}

/// The magnitude of the terms behind output component `k` of `op` (sources `s`, already
/// swizzled and negated, matrix rows from `c`).
fn magnitude(op: Op, k: usize, s: &[[f64; 4]], matrix: &[[f64; 4]; 4]) -> f64 {
    let dot = |a: &[f64; 4], b: &[f64; 4], n: usize| -> f64 {
        (0..n).map(|i| (a[i] * b[i]).abs()).fold(0.0, f64::max)
    };
    match op {
        Op::Add | Op::Sub | Op::Min | Op::Max => s[0][k].abs().max(s[1][k].abs()),
        Op::Mul => (s[0][k] * s[1][k]).abs(),
        Op::Mad => (s[0][k] * s[1][k]).abs().max(s[2][k].abs()),
        Op::Dst => (s[0][1] * s[1][1]).abs(),
        Op::Frc => s[0][k].abs().max(1.0),
        Op::Dp3 => dot(&s[0], &s[1], 3),
        Op::Dp4 => dot(&s[0], &s[1], 4),
        Op::M3x2 | Op::M3x3 | Op::M3x4 => dot(&s[0], &matrix[k], 3),
        Op::M4x3 | Op::M4x4 => dot(&s[0], &matrix[k], 4),
        // the clamped power
        Op::Lit => s[0][3].clamp(-127.996_093_75, 127.996_093_75),
        _ => 0.0,
    }
}

/// A mesh of one vertex per case (v0, v1 the colour streams, v2 the normal).
fn mesh(cases: &[[[f32; 4]; 3]]) -> Mesh {
    let vertices: Vec<Vertex> = cases
        .iter()
        .map(|[a, b, n]| Vertex {
            color1: Vec4::from_array(*a),
            color2: Vec4::from_array(*b),
            ..Vertex::new(Vec3::new(0.0, 0.0, 0.5), Vec3::new(n[0], n[1], n[2]))
        })
        .collect();
    let count = vertices.len() as u32 / 3 * 3;
    Mesh::new(MeshData::new(vertices, (0..count).collect(), true, true))
}

/// An empty scene with a camera (the probe ignores it: its points cover one texel each).
fn probe_scene() -> Scene {
    let mut s = Scene::new();
    let id = engine::d3d_from_mat4(&engine::glam::Mat4::IDENTITY);
    s.world.spawn((engine::Camera::from_d3d(&id, &id),));
    s
}

/// The interpreter's inputs of `case`.
fn inputs(case: &[[f32; 4]; 3]) -> [[f64; 4]; 16] {
    let mut v = [[0.0, 0.0, 0.0, 1.0]; 16];
    for r in 0..3 {
        v[r] = case[r].map(f64::from);
    }
    v[3] = [0.0, 0.0, 0.5, 1.0];
    v
}

#[test]
fn every_instruction_and_modifier_matches_the_interpreter_on_the_gpu() {
    let Some(mut r) = renderer() else { return };
    let cases = cases();
    let mut constants = [[0.0f32; 4]; 96];
    constants[..4].copy_from_slice(&MATRIX);
    let matrix = MATRIX.map(|row| row.map(f64::from));
    let mut report = Vec::new();
    for info in isa::INSTRUCTIONS.iter().filter(|i| i.op != Op::Nop) {
        let text = program(info);
        let mut scene = probe_scene();
        let program = scene
            .programs
            .register_vertex_assembly(info.name, &text, &constants, VsBindings::default())
            .unwrap_or_else(|e| panic!("{}: {e}", info.name));
        let e = scene.world.spawn((mesh(&cases), program));
        let gpu = r.probe_texcoords(&scene, e).unwrap();
        let asm = engine::vs_asm::assemble(&text, info.name).unwrap();
        let host = constants.map(|c| c.map(f64::from));
        let (mut worst, mut compared) = (0.0f64, 0usize);
        for (case, g) in cases.iter().zip(&gpu) {
            let v = inputs(case);
            let out = vs_interp::run(&asm, &v, &host);
            for (t, gv) in [(0usize, g.color0), (1, g.color1)] {
                let sources: Vec<[f64; 4]> = asm.instrs[3 + t]
                    .src
                    .iter()
                    .map(|s| {
                        // v0, and v1 / v2 through r1 / r2 (one input port)
                        let reg = v[s.index as usize];
                        let sw = std::array::from_fn(|k| reg[s.swizzle[k] as usize]);
                        sw.map(|x: f64| if s.negate { -x } else { x })
                    })
                    .collect();
                for k in 0..4 {
                    let want = out.tex[t][k];
                    let m = magnitude(info.op, k, &sources, &matrix);
                    let b = bound(info.op, k, want, &sources, m);
                    assert!(
                        want.abs() > FLT_MAX || b.is_finite(),
                        "{} (oT{t}[{k}]) of {case:?}: no finite bound for {want}",
                        info.name
                    );
                    assert!(
                        matches(gv[k], want, b),
                        "{} (oT{t}[{k}]) of {case:?}: GPU {} vs {want} (bound {b:e})",
                        info.name,
                        gv[k]
                    );
                    if want.abs() <= FLT_MAX && b > 1e-37 {
                        worst = worst.max((f64::from(gv[k]) - want).abs() / b);
                    }
                    compared += 1;
                }
            }
        }
        assert_eq!(compared, cases.len() * 8, "{}", info.name);
        report.push(format!("{:5} {:.3}", info.name, worst));
    }
    println!(
        "worst error / bound per instruction:\n{}",
        report.join("\n")
    );
}

#[test]
fn relative_addressing_floors_and_reads_zero_outside_the_file() {
    let Some(mut r) = renderer() else { return };
    let text = "vs_1_1\ndcl_color0 v0\ndcl_position v3\nmov oPos, v3\nmov a0.x, v0.x\n\
                mov oT0, c[a0.x + 10]\nmov oT1.xzw, -c[a0.x + 2].wzyx\n";
    let mut constants = [[0.0f32; 4]; 96];
    for (i, c) in constants.iter_mut().enumerate() {
        let f = i as f32;
        *c = [f, -f, 0.5 * f, 1.0 / (f + 1.0)];
    }
    let xs: Vec<f32> = (-140..=1000).map(|k| k as f32 * 0.1 - 0.05).collect();
    let cases: Vec<[[f32; 4]; 3]> = xs.iter().map(|&x| [[x, 0.0, 0.0, 0.0]; 3]).collect();
    let mut scene = probe_scene();
    let program = scene
        .programs
        .register_vertex_assembly("relative", text, &constants, VsBindings::default())
        .unwrap();
    let e = scene.world.spawn((mesh(&cases), program));
    let gpu = r.probe_texcoords(&scene, e).unwrap();
    let asm = engine::vs_asm::assemble(text, "relative").unwrap();
    let host = constants.map(|c| c.map(f64::from));
    let mut outside = 0;
    for (case, g) in cases.iter().zip(&gpu) {
        let out = vs_interp::run(&asm, &inputs(case), &host);
        let index = case[0][0].floor() as i64 + 10;
        outside += usize::from(!(0..96).contains(&index));
        for k in 0..4 {
            assert_eq!(f64::from(g.color0[k]), out.tex[0][k], "{case:?}");
            assert_eq!(f64::from(g.color1[k]), out.tex[1][k], "{case:?}");
        }
        if (0..96).contains(&index) {
            assert_eq!(
                f64::from(g.color0[0]),
                index as f64,
                "a0.x floors {}",
                case[0][0]
            );
        } else {
            assert_eq!(g.color0, Vec4::ZERO, "c[{index}] reads 0");
        }
    }
    assert!(gpu.len() == cases.len() && outside > 50, "{outside}");
}

/// The interpreter's special cases against D3D9's definitions, worked by hand (no GPU):
/// `lit` writes pow(N.H, power) only when N.L > 0 and N.H > 0 (so N.H = 0 with power 0
/// gives 0, not pow(0, 0) = 1), with the power clamped to +-(128 - 1/256); `log` of 0
/// is -FLT_MAX and of -8 is log2(8) = 3.
#[test]
fn the_interpreter_special_cases_are_d3d9_s() {
    assert_eq!(vs_interp::lit([0.5, 0.0, 0.0, 0.0]), [1.0, 0.5, 0.0, 1.0]);
    assert_eq!(vs_interp::lit([0.5, 0.5, 0.0, 2.0]), [1.0, 0.5, 0.25, 1.0]);
    assert_eq!(vs_interp::lit([-0.5, 0.5, 0.0, 2.0]), [1.0, 0.0, 0.0, 1.0]);
    let clamped = vs_interp::lit([1.0, 0.5, 0.0, 1000.0])[2];
    assert_eq!(clamped, 0.5f64.powf(128.0 - 1.0 / 256.0));
    assert_eq!(vs_interp::log(0.0), -FLT_MAX);
    assert_eq!(vs_interp::log(-8.0), 3.0);
}
