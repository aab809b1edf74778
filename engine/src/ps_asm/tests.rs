//! The assembler's rules, the interpreter on Wine's programs, and naga validation of the
//! translation in every form.

use super::*;
use crate::reference::ps_interp::{self, PsInputs, PsTextures};
use crate::stage_ops::BumpEnv;

fn asm(text: &str) -> PixelProgram {
    assemble(text, "test.psh").unwrap_or_else(|e| panic!("{e}"))
}

fn refused(text: &str) -> AsmError {
    assemble(text, "bad.psh").expect_err("refused")
}

/// Every stage's texel is its coordinate (x, y, z, 1) scaled by 1 + stage; the bump
/// matrix of stage s is (s, 0.5, -0.5, 0) / 2.
struct Coords;

impl PsTextures for Coords {
    fn sample(&mut self, stage: usize, c: [f64; 4], o: [f64; 2]) -> [f64; 4] {
        let k = 1.0 + stage as f64;
        [(c[0] + o[0]) * k, (c[1] + o[1]) * k, c[2] * k, 1.0]
    }
    fn bump(&self, stage: usize) -> BumpEnv {
        BumpEnv {
            matrix: [stage as f32 / 2.0, 0.25, -0.25, 0.0],
            lscale: 0.5,
            loffset: 0.25,
        }
    }
}

fn run(text: &str, constants: [[f32; 4]; 8], inputs: PsInputs) -> ps_interp::PsOutput {
    let a = PsAsm {
        program: asm(text),
        constants,
    };
    ps_interp::run(&a.program, &a.constant_file(None), &inputs, &mut Coords)
}

fn inputs(u: f64, v: f64) -> PsInputs {
    PsInputs {
        color: [[1.0, 1.0, 1.0, 1.0], [0.0; 4]],
        texcoord: [[u, v, 0.0, 1.0]; 6],
    }
}

#[test]
fn wine_constant_clamp_ps_test() {
    let mut c = [[0.0f32; 4]; 8];
    c[1] = [1.25, -0.5, -1.5, 1.0];
    c[2] = [-0.5, 1.25, 2.0, 1.0];
    for text in [
        "ps_1_1\nmov r1, c1\nadd r0, r1, c2",
        "ps_1_2\nmov r1, c1\nadd r0, r1, c2",
        "ps_1_4\ndef c2, -0.5, 1.25, 2.0, 1.0\nmov r1, c1\nadd r0, r1, c2",
    ] {
        let out = run(text, c, inputs(0.0, 0.0));
        assert_eq!(out.color[..3], [0.5, 0.5, 0.0], "{text}");
    }
}

#[test]
fn wine_test_color_clamping_temporaries_are_not_clamped() {
    let text = "ps_1_1\ndef c0, 0.25, 0.25, 0.25, 0.25\nadd r0, v0, v1\nmul r0, r0, c0";
    let mut i = inputs(0.0, 0.0);
    i.color = [[2.0; 4], [2.0; 4]]; // saturated on the way in
    assert_eq!(run(text, [[0.0; 4]; 8], i).color, [0.5; 4]);
}

#[test]
fn wine_cnd_test_programs() {
    let mut c = [[0.0f32; 4]; 8];
    c[2] = [1.0; 4];
    let legacy = "ps_1_1\ndef c0, 1, 0, 0, 0\ntexcoord t0\nmov r0, t0\ndp3 r1, r0, c0\nmov r0.a, r1.a\ncnd r0, r0.a, c1, c2";
    assert_eq!(run(legacy, c, inputs(0.49, 0.2)).color, [1.0; 4]);
    assert_eq!(run(legacy, c, inputs(0.51, 0.2)).color, [0.0; 4]);
    let v14 = "ps_1_4\ndef c0, 0, 0, 0, 1\ntexcrd r0.xyz, t0\nmov r0.a, c0.a\ncnd r0, r0, c1, c2";
    assert_eq!(run(v14, c, inputs(0.51, 0.49)).color[..3], [0.0, 1.0, 1.0]);
    // co-issued: the cnd reads r0.a from before the pair (1), so it picks its first choice
    c[1] = [0.0, 1.0, 0.0, 0.0];
    c[2] = [1.0, 0.0, 1.0, 1.0];
    let coissue = "ps_1_1\ndef c0, 1, 0, 0, 0\ndef c3, 0.5, 0.5, 0.5, 0\ntexcoord t0\nmov r0, t0\nsub r0, r0, c3\nadd r1, c0, c0\ndp3 r1, r0, r1\nmov r0.a, r1.a\n+cnd r0.xyz, r0.a, c1, c2";
    for u in [0.1, 0.9] {
        assert_eq!(run(coissue, c, inputs(u, 0.5)).color[..3], [0.0, 1.0, 0.0]);
    }
    let coissue2 = "ps_1_1\ndef c0, 1, 0, 0, 0\ndef c3, 0.5, 0.5, 0.5, 0\ntexcoord t0\nmov r0, t0\nsub r0, r0, c3\nadd r1, c0, c0\ndp3 r1, r0, r1\nmov r0, r1\nmov r0.xyz, r1.a\n+cnd r0.a, r0.a, c1, c2\nmov r0.xyz, r0.a";
    assert_eq!(run(coissue2, c, inputs(0.74, 0.5)).color[..3], [1.0; 3]);
    assert_eq!(run(coissue2, c, inputs(0.76, 0.5)).color[..3], [0.0; 3]);
}

#[test]
fn texkill_tests_xyz_and_texdepth_divides() {
    let kill = "ps_1_1\ndef c0, 1, 0, 0, 1\ntexkill t0\nmov r0, c0";
    let mut i = inputs(0.5, 0.5);
    i.texcoord[0] = [0.1, 0.2, 0.3, -1.0];
    assert!(!run(kill, [[0.0; 4]; 8], i).killed, "w is not tested");
    i.texcoord[0][2] = -0.01;
    assert!(run(kill, [[0.0; 4]; 8], i).killed);
    let depth = "ps_1_4\ndef c1, 0, 0, 1, 1\nmov r5, c0\nphase\ntexdepth r5\nmov r0, c1";
    for (c0, want) in [
        ([0.25, 2.0], 0.25),
        ([0.25, 0.5], 0.5),
        ([-1.0, 0.1], 0.0),
        ([1.0, 0.5], 1.0),
        ([0.5, 0.0], 1.0),
    ] {
        let mut c = [[0.0f32; 4]; 8];
        c[0] = [c0[0], c0[1], 0.0, 0.0];
        assert_eq!(run(depth, c, inputs(0.0, 0.0)).depth, Some(want), "{c0:?}");
    }
}

#[test]
fn texture_instructions_read_their_stage() {
    let i = inputs(0.25, 0.5);
    // texbem t1 by t0 = (0.25, 0.5, 0, 1): stage 1's matrix (0.5, 0.25, -0.25, 0)
    let out = run(
        "ps_1_1\ntex t0\ntexbem t1, t0\nmov r0, t1",
        [[0.0; 4]; 8],
        i,
    );
    let (du, dv) = (0.5 * 0.25 - 0.25 * 0.5, 0.25 * 0.25);
    assert_eq!(
        out.color,
        [
            ((0.25 + du) * 2.0f64).min(1.0),
            ((0.5 + dv) * 2.0f64).min(1.0),
            0.0,
            1.0
        ]
    );
    // texm3x2: (t1 . t0, t2 . t0) sampled by stage 2
    let out = run(
        "ps_1_1\ntexcoord t0\ntexm3x2pad t1, t0\ntexm3x2tex t2, t0\nmov r0, t2",
        [[0.0; 4]; 8],
        inputs(0.25, 0.5),
    );
    let d = 0.25 * 0.25 + 0.5 * 0.5;
    assert_eq!(out.color, [d * 3.0, d * 3.0, 0.0, 1.0]);
    // 1_4: texld from a phase-1 temporary, _dw divides
    let out = run(
        "ps_1_4\ntexcrd r1.rgb, t0\nphase\ntexld r2, r1\nmov r0, r2",
        [[0.0; 4]; 8],
        inputs(0.25, 0.125),
    );
    assert_eq!(out.color, [0.75, 0.375, 0.0, 1.0]);
}

#[test]
fn modifiers_scale_and_saturate() {
    let mut c = [[0.0f32; 4]; 8];
    c[0] = [0.75, 0.25, -0.5, 1.0];
    let out = run(
        "ps_1_4\nmov_x4 r1, c0_bx2\nmul_d8 r0, r1, r1",
        c,
        inputs(0.0, 0.0),
    );
    let bx2 = [0.5, -0.5, -2.0, 1.0];
    assert_eq!(
        out.color,
        bx2.map(|x: f64| ((4.0 * x) * (4.0 * x) / 8.0).clamp(0.0, 1.0))
    );
    let out = run("ps_1_1\nadd_sat r0, 1-c0, -c0_bias", c, inputs(0.0, 0.0));
    let want = [0.75f64, 0.25, -0.5, 1.0].map(|x| ((1.0 - x) - (x - 0.5)).clamp(0.0, 1.0));
    assert_eq!(out.color, want);
}

#[test]
fn errors_name_the_rule() {
    let cases = [
        ("ps_1_1\nmov r0, r1", 2, "reads r1 before anything writes it"),
        ("ps_1_1\nmov r0, c8", 2, "there are 8 constants"),
        ("ps_1_1\ndp4 r0, v0, v0", 2, "dp4 is not in ps_1_1"),
        ("ps_1_3\ntexld r0, t0", 2, "texld is not in ps_1_3"),
        ("ps_1_1\nmov r0, v0\ntex t0", 3, "texture instructions come before"),
        ("ps_1_1\nmov r0.rg, v0", 2, "write masks are .rgba, .rgb and .a"),
        ("ps_1_1\nmov_x8 r0, v0", 2, "_x8, _d4 and _d8 are ps_1_4's"),
        ("ps_1_1\nmov r0, v0.g", 2, "source swizzles"),
        ("ps_1_1\nmov r0.rgb, v0\n+mov r0.rgb, v1", 3, "co-issued pair"),
        ("ps_1_1\ncnd r0, v0.a, v0, v1", 2, "cnd compares r0.a"),
        ("ps_1_1\ntexm3x2pad t1, t0", 2, "t0 has no texture instruction before"),
        ("ps_1_1\ntex t0\ntexm3x2pad t1, t0\nmov r0, t1", 4, "texm2x2pad sequence"),
        ("ps_1_4\ntexld r0, t0\nphase\nmov r1, v0\nphase", 5, "one `phase`"),
        ("ps_1_4\nmov r1, v0\nphase\ntexld r0, t0", 2, "v0 and v1 in its last phase"),
        ("ps_1_4\nmov r0, t0", 2, "t# are coordinates"),
        ("ps_1_1\nmov r1, v0", 2, "never writes r0"),
        ("mov r0, v0", 1, "starts with its version"),
        ("ps_1_1\nmul r0, v0, v1\nmul r0, r0, v1\nmul r0, r0, v1\nmul r0, r0, v1\nmul r0, r0, v1\nmul r0, r0, v1\nmul r0, r0, v1\nmul r0, r0, v1\nmul r0, r0, v1", 10, "9 arithmetic instructions"),
        ("ps_1_1\ntex t0\ntex t1\ntex t2\ntex t3\ntexcoord t4\nmov r0, t0", 6, "t0..t3"),
        ("ps_1_1\nfoo r0, v0", 2, "unknown instruction"),
        ("ps_1_1\ntex t0\n+texbem t1, t0\nmov r0, t1", 3, "only arithmetic instructions co-issue"),
        ("ps_1_4\ntexld r1, t0\nmov r2.rgb, r1\nphase\n+mov r0.a, r1\nmov r0.rgb, r1", 5, "co-issues with an arithmetic instruction just before"),
        // fuzz: a multi-byte character where a register's letter goes
        ("ps_1_1\ntex t0\ndp3_sat r1,\u{78b}0_bx2, v0_bx2", 3, "not a pixel shader register"),
    ];
    for (text, line, rule) in cases {
        let e = refused(text);
        assert_eq!(e.line, line, "{text}: {e}");
        assert!(e.rule.contains(rule), "{text}: {e}");
        assert_eq!(e.file, "bad.psh");
    }
}

#[test]
fn every_stage_a_program_reads_is_in_its_layout() {
    // bem names its stage (it reads that stage's BUMPENVMAT); texcrd's and texdepth's
    // destinations and a texkill of a temporary do not
    let p = asm("ps_1_4\ntexld r1, t0\ntexcrd r2.rgb, t1\nbem r4.rg, r1, r2\nphase\ntexld r3, r4\nmov r0, r3");
    assert_eq!(p.stage_count(), 5);
    let p = asm("ps_1_4\ntexcrd r5.rgb, t0\nphase\ntexkill r5\ntexdepth r5\nmov r0, v0");
    assert_eq!(p.stage_count(), 1);
    let p = asm("ps_1_1\ntexkill t2\nmov r0, v0");
    assert_eq!(p.stage_count(), 3);
}

#[test]
fn wine_programs_assemble() {
    for text in [
        "ps_1_3\ntex t0\ntexbem t1, t0\ntex t2\ntexbem t3, t2\nadd r0, t1, t3",
        "ps_1_1\ntex t0\ntexm3x3pad t1, t0_bx2\ntexm3x3pad t2, t0_bx2\ntexm3x3spec t3, t0_bx2, c0\nmov r0, t3",
        "ps_1_4\ndef c0, 0, 0, 0, 1\ntexcrd r0.xyz, t0\nmov r0.a, r0.x\nmov r1.xyz, c0.a\n+cnd r1.a, r0.a, c1, c2\nmov r0.xyz, r1.a\nmov r0.a, c0.a",
        "ps.1.1\ntex t0\nmul r0, t0, v0 ; DX8 form",
        "ps_1_2\ntex t0\ntexreg2rgb t1, t0\ntexdp3 t2, t1\nmov r0, t2",
        "ps_1_4\ntexld r1, t0\ntexld r2, t1\nbem r3.rg, r1, r2\nphase\ntexld r3, r3\ntexkill t2\nmov r0, r3",
    ] {
        let p = asm(text);
        assert!(!p.instrs.is_empty(), "{text}");
    }
}

#[test]
fn the_translation_validates_in_every_form() {
    use crate::render::frame::texture_sets::Texturing;
    use crate::render::shaders::{validate_variant, Variant};
    let programs = [
        "ps_1_1\ntex t0\ntexbeml t1, t0\ntexcoord t2\ntexkill t3\nmad_x2 r0.rgb, t1, v0, t2\n+mov r0.a, 1-v1.b",
        "ps_1_3\ntex t0\ntexm3x2pad t1, t0_bx2\ntexm3x2depth t2, t0_bx2\ncmp r0, t0, v0, -v1",
        "ps_1_1\ntexcoord t0\ntexm3x3pad t1, t0\ntexm3x3pad t2, t0\ntexm3x3vspec t3, t0\nlrp r0, t3, v0, t0",
        "ps_1_4\ndef c0, 1, 0.5, 0, 1\ntexld r1, t0_dz.xyz\ntexcrd r2.rg, t1_dw.xyw\nmov r5, c0\nbem r1.rg, r1, r2\nphase\ntexld r1, r1\ntexdepth r5\ndp4 r0, r1_x2, c0\ncnd r0, r0, v0, v1",
    ];
    for text in programs {
        let a = PsAsm {
            program: asm(text),
            constants: [[0.5; 4]; 8],
        };
        for kind in [crate::ProgramKind::Lit, crate::ProgramKind::VertexShader] {
            let mut lib = crate::ProgramLibrary::new();
            let vs = crate::VsSource {
                text: "vs_1_1\ndcl_position v0\ndcl_texcoord v1\nm4x4 oPos, v0, c0\nmov oT0, v1\nmov oT1, v1\nmov oT2, v1\nmov oT3, v1\nmov oD0, v1",
                declaration: &[],
                constants: &[[0.0; 4]; 96],
                bindings: Default::default(),
            };
            let ps = crate::PsSource {
                text,
                constants: &a.constants,
            };
            let vs = (kind == crate::ProgramKind::VertexShader).then_some(vs);
            let id = lib
                .register_assembly("t", vs, Some(ps))
                .unwrap_or_else(|e| panic!("{text}: {e}"));
            let source = lib.get(id.0).unwrap();
            for mut variant in Variant::all() {
                for (bound, entity_constants) in [(0u8, false), (0x3f, false), (0x3f, true)] {
                    variant.texturing = Texturing {
                        stages: 6,
                        bound,
                        ..Texturing::default()
                    };
                    variant.entity_constants = entity_constants;
                    validate_variant(source, variant).unwrap_or_else(|e| panic!("{text}: {e}"));
                }
            }
        }
    }
}
