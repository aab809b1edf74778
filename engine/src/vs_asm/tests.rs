//! The assembler's rules, one error per rule (with its line, column and token), and the
//! f64 interpreter: D3D9's special cases, and Ripple.vsh from its own text against the
//! ripple program's f64 reference.

use super::*;
use crate::reference::vs_interp::{self, FLT_MAX};

fn err(text: &str) -> AsmError {
    match assemble(text, "t.vsh") {
        Ok(p) => panic!("assembled, expected an error:\n{text}\n{p:?}"),
        Err(e) => e,
    }
}

#[test]
fn every_rule_is_an_error_naming_line_column_token_and_rule() {
    for (text, line, column, token, needle) in [
        ("mov r0, v0", 1, 1, "mov", "starts with its version"),
        ("vs_1_1\nfoo r0, r1", 2, 1, "foo", "unknown instruction"),
        ("vs_1_1\nfract r0.xy, c0.x", 2, 1, "fract", "frc"),
        ("vs_1_1\nmov r0", 2, 1, "mov", "takes 2 operand"),
        ("vs_1_1\nmov r12, c0", 2, 1, "mov", "12 such registers"),
        ("vs_1_1\nmov r0, c96", 2, 1, "mov", "96 such registers"),
        ("vs_1_1\nmov r0, v0", 2, 1, "mov", "without a dcl_"),
        ("vs_1_1\nmov r0.yx, c0", 2, 5, "r0.yx", "write mask"),
        ("vs_1_1\nmov r0, c0.xq", 2, 9, "c0.xq", "swizzle"),
        (
            "vs_1_1\nadd r0, r1, c0",
            2,
            1,
            "add",
            "reads r1.xyzw before",
        ),
        (
            "vs_1_1\nadd r0, c0, c1",
            2,
            1,
            "add",
            "one constant read port",
        ),
        ("vs_1_1\nmov v0, c0", 2, 1, "mov", "read-only"),
        ("vs_1_1\nmov r0, oPos", 2, 1, "mov", "write-only"),
        ("vs_1_1\nadd a0.x, c0, c0", 2, 1, "add", "mov a0.x"),
        ("vs_1_1\nrcp r0, c0", 2, 1, "rcp", "replicate swizzle"),
        ("vs_1_1\nmov oFog.y, c0", 2, 1, "mov", "scalars"),
        (
            "vs_1_1\ndcl_position v0\nm4x4 r0, v0, c93",
            3,
            1,
            "m4x4",
            "passes c95",
        ),
        (
            "vs_1_1\ndcl_position v0\nm4x3 r0, v0, c0",
            3,
            1,
            "m4x3",
            "writes .xyz",
        ),
        ("vs_1_1\nm4x4 r0, c0, c4", 2, 1, "m4x4", "not a constant"),
        (
            "vs_1_1\nmov r0, c0\nm4x4 r0, r0, c4",
            3,
            1,
            "m4x4",
            "cannot write",
        ),
        (
            "vs_1_1\nmov r0, c0\nm4x4 r1, r0, -c4",
            3,
            1,
            "m4x4",
            "no modifier",
        ),
        ("vs_1_1\nvs_1_1 ; again", 2, 1, "vs_1_1", "second version"),
        ("vs_1_1\ndef c0, 1.0, 2.0, inf, 0.0", 2, 19, "inf", "finite"),
        ("vs.1.1\ndcl_position v0", 2, 1, "dcl_position", "DirectX 8"),
        ("vs_1_1\ndcl_wobble v0", 2, 1, "dcl_wobble", "unknown usage"),
        (
            "vs_1_1\nmov r0, c[a0.y + 2]",
            2,
            9,
            "c[a0.y + 2]",
            "relative addressing",
        ),
        ("vs_1_1\nvs_1_1", 2, 1, "vs_1_1", "second version"),
        ("vs_1_1\n  frc r0.x, c0", 2, 3, "frc", ".y or .xy"),
    ] {
        let e = err(text);
        assert_eq!((e.line, e.column), (line, column), "{text}: {e}");
        assert_eq!(e.token, token, "{text}: {e}");
        assert!(e.rule.contains(needle), "{text}: {e}");
        assert!(e
            .to_string()
            .starts_with(&format!("t.vsh:{line}:{column}: `{token}`")));
    }
    // the slot limit counts macros as their expansion: 32 m4x4 = 128 slots fit, one more not
    let body = "m4x4 r0, v0, c0\n".repeat(32);
    let ok = format!("vs_1_1\ndcl_position v0\n{body}");
    assert_eq!(assemble(&ok, "t.vsh").unwrap().slots, 128);
    let e = err(&format!("{ok}mov r0, c0\n"));
    assert!(e.rule.contains("129 instruction slots"), "{e}");
}

#[test]
fn comments_swizzles_masks_negation_and_relative_addressing_parse() {
    let text = "vs_1_1 // the version\ndcl_position v0 ; a comment\ndef c5, 1, 2, 3, 4\n\
                mov a0.x, c5.y\nmov r0.xw, -c[a0.x + 3].zy\nmov r1, c[2 + a0.x]\nnop\n";
    let p = assemble(text, "t.vsh").unwrap();
    assert_eq!(p.defs, vec![(5, [1.0, 2.0, 3.0, 4.0])]);
    assert_eq!(p.decls[0].usage, Usage::Position);
    let src = p.instrs[1].src[0];
    assert!(src.negate && src.relative && src.index == 3);
    assert_eq!(src.swizzle, [2, 1, 1, 1]);
    assert_eq!(p.instrs[1].dst.unwrap().mask, 0b1001);
    assert_eq!(p.slots, 4, "nop takes a slot");
    // case-insensitive masks and swizzles; a byte-order mark before the version
    let p = assemble(
        "\u{feff}VS_1_1\nMOV A0.X, C0.Y\nmov r0.XW, c1.ZYXW\n",
        "t.vsh",
    )
    .unwrap();
    assert_eq!(p.instrs[1].src[0].swizzle, [2, 1, 0, 3]);
    // dst reads src0.yz and src1.yw only
    assemble(
        "vs_1_1\nmov r4.yz, c0\nmov r5.yw, c0\ndst r3, r4, r5\n",
        "t.vsh",
    )
    .unwrap();
}

fn run1(text: &str, c: &[(usize, [f64; 4])]) -> vs_interp::VsOutputs {
    let p = assemble(text, "t.vsh").unwrap();
    let mut constants = [[0.0; 4]; 96];
    for &(i, v) in c {
        constants[i] = v;
    }
    vs_interp::run(&p, &[[0.0, 0.0, 0.0, 1.0]; 16], &constants)
}

#[test]
fn the_interpreter_keeps_d3d9s_special_cases() {
    let out = run1(
        "vs_1_1\nrcp oT0, c0.x\nrsq oT1, c0.y\nrcp oT2.x, c0.z\nrsq oT2.y, c0.z\n\
         log oT3, c0.x\nlog oT4, c0.w\nrsq oT5, c0.w\nmov oPos, c0",
        &[(0, [0.0, 1.0, 1.0, -4.0])],
    );
    assert_eq!(out.tex[0], [FLT_MAX; 4], "rcp(0) = FLT_MAX");
    assert_eq!(out.tex[1], [1.0; 4], "rsq(1) = 1 exactly");
    assert_eq!(out.tex[2][..2], [1.0, 1.0], "rcp(1) = rsq(1) = 1");
    assert_eq!(out.tex[3], [-FLT_MAX; 4], "log(0) = -FLT_MAX");
    assert_eq!(out.tex[4], [2.0; 4], "log uses |x|");
    assert_eq!(out.tex[5], [0.5; 4], "rsq uses |x|");
    // unwritten colours: oD0 white, oD1 black; oFog 0 (fully fogged)
    assert_eq!(out.color, [[1.0; 4], [0.0; 4]]);
    assert_eq!(out.fog, 0.0);
    // frc of negatives, mova floors, a relative read past c95 reads 0, lit's clamp
    let out = run1(
        "vs_1_1\nfrc oT0.xy, c0\nmov a0.x, c1.x\nmov oT1, c[a0.x + 1]\nmov a0.x, c1.y\n\
         mov oT2, c[a0.x + 95]\nlit oT3, c3\nexpp oT4, c1.z\nlogp oT5, c1.w\nmov r1, c4\ndst oT6, r1, c5\n\
         mov oD0, c6\nmov a0.x, c1.w\nmov oT7, c[a0.x + 95]\nmov oPos, c0",
        &[
            (0, [-0.25, -1.75, 0.0, 0.0]),
            (1, [1.7, -0.5, 2.5, 6.0]),
            (3, [0.5, 0.5, 0.0, 300.0]),
            (4, [9.0, 2.0, 4.0, 9.0]),
            (5, [9.0, 3.0, 9.0, 0.25]),
            (6, [2.0, -1.0, 0.5, 1.0]),
            (94, [7.0; 4]),
        ],
    );
    assert_eq!(out.tex[0][..2], [0.75, 0.25], "frc(-0.25), frc(-1.75)");
    assert_eq!(
        out.tex[1],
        [0.0, 0.0, 0.0, 0.0],
        "a0 = floor(1.7) = 1: c2 (zeros)"
    );
    assert_eq!(
        out.tex[2], [7.0; 4],
        "a0 = floor(-0.5) = -1: c[-1 + 95] = c94"
    );
    assert_eq!(
        out.tex[3],
        [1.0, 0.5, 0.5f64.powf(vs_interp::LIT_POWER_MAX), 1.0],
        "lit clamps the power to 127.9961"
    );
    assert_eq!(out.tex[4], [4.0, 0.5, 2.5f64.exp2(), 1.0], "expp");
    assert_eq!(out.tex[5], [6.0f64.log2(); 4], "logp: log2 |x| replicated");
    assert_eq!(out.tex[6], [1.0, 6.0, 4.0, 0.25], "dst");
    assert_eq!(out.color[0], [1.0, 0.0, 0.5, 1.0], "oD0 saturated");
    assert_eq!(out.tex[7], [0.0; 4], "c[6 + 95] is past c95: zeros");
}

/// Ripple.vsh from `assets/shaders/ripple.vsh` (the seed's lines and the completion):
/// its interpreted height and colour match the ripple program's f64 reference (the seed's
/// wrapped Taylor series) at grid points and times, within 1e-12.
#[test]
fn ripple_vsh_from_its_text_matches_the_ripple_reference() {
    let text = include_str!("../../../assets/shaders/ripple.vsh");
    let p = assemble(text, "ripple.vsh").unwrap();
    use std::f64::consts::PI;
    let mut c = [[0.0; 4]; 96];
    for (k, row) in c.iter_mut().take(4).enumerate() {
        row[k] = 1.0; // identity view-projection (rows c0..c3)
    }
    c[7] = [PI, 1.0 / (2.0 * PI), 2.0 * PI, 0.05];
    c[10] = [1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0];
    c[11] = [1.0, -1.0 / 2.0, 1.0 / 24.0, -1.0 / 720.0];
    let mut worst = 0.0f64;
    for t in [0.0, 0.5, 12.0, 1000.0] {
        c[4] = [t, 0.0, 0.5, 1.0];
        for (x, z) in [(0.0, 0.0), (0.3, -0.7), (-1.0, 1.0), (0.05, 0.9)] {
            let mut v = [[0.0, 0.0, 0.0, 1.0]; 16];
            v[0] = [x, z, 0.0, 1.0];
            let out = vs_interp::run(&p, &v, &c);
            let (height, colour, _) = crate::reference::water::ripple_vertex(x, z, t, false);
            worst = worst
                .max((out.pos[1] - height).abs())
                .max((out.color[0][0] - colour.clamp(0.0, 1.0)).abs());
            assert_eq!((out.pos[0], out.pos[2], out.pos[3]), (x, z, 1.0));
        }
    }
    assert!(worst < 1e-12, "worst {worst:e}");
}

/// Every instruction, relative addressing, each binding, a nop-only program and the DX8
/// form translate to WGSL that naga validates in every variant (no GPU needed); bad
/// bindings and constants are refused.
#[test]
fn translations_validate_with_naga_and_bad_bindings_are_refused() {
    use crate::vs_asm::wgsl::VsBindings;
    let every_op = "vs_1_1\ndcl_position v0\ndcl_normal v3\ndcl_color v5\ndcl_texcoord v7\n\
        def c20, 1, 2, 3, 4\nmov r0, v0\nadd r1, r0, c20\nsub r1, r1, v3\nmul r2, r1, c20\n\
        mad r2, r2, r1, c20\nmin r3, r2, r1\nmax r3, r3, -r2\nsge r4, r3, c20\nslt r4, r4, v5\n\
        dp3 r5, r4, c20\ndp4 r5, r5, v7\ndst r6, r5, r4\nfrc r6.xy, r6\nlit r7, r6\n\
        rcp r7.x, r7.y\nrsq r7.y, r7.x\nexp r7.z, r7.w\nlog r7.w, r7.z\nexpp r8, r7.x\n\
        logp r8.y, r8.x\nmov a0.x, r8.x\nmov r9, c[a0.x + 20]\nm3x2 r10.xy, r9, c0\n\
        m3x3 r10.xyz, r9, c4\nm3x4 r11, r9, c8\nm4x3 r11.xyz, r9, c12\nm4x4 oPos, r9, c0\n\
        mov oD0, r11\nmov oD1.xyz, r10\nmov oT0, r9\nmov oFog, r8.x\nmov oPts, r7.x\nnop\n";
    let nop_only = "vs_1_1\nnop\n";
    let dx8 = "vs.1.1\nmov oPos, v0\nmov oD0, v5\n";
    let all = VsBindings {
        world_view_projection: Some(0),
        world: Some(4),
        time: Some(30),
        world_view: Some(40),
        material: Some(50),
        light: Some((60, 1)),
    };
    let zero = [[0.0f32; 4]; 96];
    let mut library = crate::ProgramLibrary::new();
    for (text, bindings) in [
        (every_op, all),
        (nop_only, VsBindings::default()),
        (dx8, all),
    ] {
        library
            .register_vertex_assembly("t.vsh", text, &zero, bindings)
            .unwrap_or_else(|e| panic!("{text}: {e}"));
    }
    for (bindings, needle) in [
        (
            VsBindings {
                time: Some(96),
                ..VsBindings::default()
            },
            "passes c95",
        ),
        (
            VsBindings {
                world: Some(65533),
                ..VsBindings::default()
            },
            "passes c95",
        ),
        (
            VsBindings {
                world: Some(2),
                world_view_projection: Some(0),
                ..VsBindings::default()
            },
            "overlap",
        ),
    ] {
        let e = library
            .register_vertex_assembly("t.vsh", nop_only, &zero, bindings)
            .unwrap_err();
        assert!(e.to_string().contains(needle), "{bindings:?}: {e}");
    }
    let mut bad = zero;
    bad[3][1] = f32::NAN;
    let e = library
        .register_vertex_assembly("t.vsh", nop_only, &bad, VsBindings::default())
        .unwrap_err();
    assert!(e.to_string().contains("c3 is not finite"), "{e}");
}

/// A vertex shader's forms past the plain one: its constants per entity
/// (`ENTITY_CONSTANTS`), oFog as the fog factor or table fog over it, texture stages
/// reading oT#; with direct and relative reads, every binding and `def`s over bindings.
#[test]
fn entity_constant_fog_and_textured_forms_validate_with_naga() {
    use crate::fog::{FogMode, FogSource};
    use crate::render::shaders::{validate_variant, Variant};
    use crate::vs_asm::wgsl::VsBindings;
    let direct = "vs_1_1\ndcl_position v0\ndcl_texcoord v7\ndef c1, 1, 2, 3, 4\n\
        m4x4 oPos, v0, c0\nmov oD0, c8\nmov r0, c9\nmul r1, r0, c50\nadd oD1, r1, c4\n\
        mov oT0, v7\nmov oT1, c61\nmov oFog, c4.y\nmov oT2, c1\n";
    let relative = "vs_1_1\ndcl_position v0\ndef c41, 1, 2, 3, 4\nm4x4 oPos, v0, c0\n\
        mov a0.x, c8.x\nmov oD0, c[a0.x + 40]\nmov oT0, c[a0.x + 3]\nmov oFog, c4.x\n";
    let bindings = VsBindings {
        world_view_projection: Some(0),
        time: Some(4),
        world_view: Some(40),
        material: Some(50),
        light: Some((60, 0)),
        ..VsBindings::default()
    };
    let textured = crate::render::shaders::chain_samples::combiner_texturings()[3];
    let mut library = crate::ProgramLibrary::new();
    let mut count = 0;
    for text in [direct, relative] {
        let p = library
            .register_vertex_assembly("t.vsh", text, &[[0.5; 4]; 96], bindings)
            .unwrap_or_else(|e| panic!("{e}"));
        let source = library.get(p.0).unwrap().clone();
        assert_eq!(source.kind, crate::ProgramKind::VertexShader);
        for base in Variant::all() {
            for entity_constants in [false, true] {
                for fog in [
                    FogSource::Off,
                    FogSource::Shader,
                    FogSource::Table {
                        mode: FogMode::Linear,
                        w: false,
                    },
                ] {
                    for (texturing, points) in [(Default::default(), false), (textured, true)] {
                        let v = Variant {
                            entity_constants,
                            fog,
                            texturing,
                            points,
                            ..base
                        };
                        validate_variant(&source, v)
                            .unwrap_or_else(|e| panic!("{}: {e}", v.name()));
                        count += 1;
                    }
                }
            }
        }
    }
    assert_eq!(count, 2 * 4 * 2 * 3 * 2);
    // the entity block: c4 (time's y, z, w), c8 and c9; c61 (the light binding is
    // c60..c65) and c50 (material) are bound, c1 is def'd
    let asm = crate::vs_asm::VsAsm::new(
        crate::vs_asm::assemble(direct, "t.vsh").unwrap(),
        [[0.5; 4]; 96],
        bindings,
    );
    assert_eq!(asm.entity_registers, vec![4, 8, 9]);
    // a def wins over a binding (c41 inside the world-view binding)
    let asm = crate::vs_asm::VsAsm::new(
        crate::vs_asm::assemble(relative, "t.vsh").unwrap(),
        [[0.5; 4]; 96],
        bindings,
    );
    let values = crate::vs_asm::bindings::BoundValues {
        view_from_object: glam::DMat4::from_cols_array(&[7.0; 16]),
        ..Default::default()
    };
    let c = asm.constant_file(None, &values);
    assert_eq!(
        (c[41], c[40], c[8]),
        ([1.0, 2.0, 3.0, 4.0], [7.0; 4], [0.5; 4])
    );
    assert_eq!(asm.entity_registers.len(), 96);
}

/// A DirectX 8 program's declaration: its own `dcl_` lines, checked and located; the
/// program may read only what it binds; a vs_1_1 program takes none.
#[test]
fn a_dx8_declaration_binds_the_inputs_and_its_errors_are_located() {
    use crate::vs_asm::{assemble_declared, parse_declaration, Usage};
    let decl = parse_declaration("dcl_position v0 ; the corners\ndcl_texcoord1 v2\n", "d").unwrap();
    let text = "vs.1.1\nmov oPos, v0\nmov oD0, v2\n";
    let program = assemble_declared(text, "t.vsh", &decl).unwrap();
    assert_eq!(program.input_usage(2), Some((Usage::Texcoord, 1)));
    assert_eq!(
        program.input_usage(5),
        None,
        "no FVF defaults with a declaration"
    );
    // without one: the FVF order
    let fvf = assemble_declared(text, "t.vsh", &[]).unwrap();
    assert_eq!(fvf.input_usage(5), Some((Usage::Color, 0)));
    for (declaration, needle) in [
        (
            "dcl_position v0\ndcl_normal v0\n",
            "d:2:1: `dcl_normal`: v0 is declared twice",
        ),
        (
            "dcl_position v0\nmov r0, v0\n",
            "d:2:1: `mov`: a declaration holds dcl_ lines only",
        ),
        ("dcl_position v16\n", "d:1:1"),
    ] {
        let e = parse_declaration(declaration, "d").unwrap_err().to_string();
        assert!(e.starts_with(needle), "{e}");
    }
    let only_position = parse_declaration("dcl_position v0\n", "d").unwrap();
    let e = assemble_declared(text, "t.vsh", &only_position).unwrap_err();
    assert_eq!(
        e.to_string(),
        "t.vsh:3:1: `v2`: reads v2 that the declaration does not bind"
    );
    let e =
        assemble_declared("vs_1_1\ndcl_position v0\nmov oPos, v0\n", "t.vsh", &decl).unwrap_err();
    assert!(
        e.to_string().contains("a declaration goes with the vs.1.1"),
        "{e}"
    );
}
