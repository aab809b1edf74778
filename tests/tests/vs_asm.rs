//! vs_1_1 assembly on the GPU (`ProgramLibrary::register_vertex_assembly`): the seed's
//! Ripple.vsh from its own text (`assets/shaders/ripple.vsh`) against the built-in ripple
//! program and against the f64 raster driving the interpreter, and Wine's vs_1_1 conformance shaders (`test_mova`, `test_constant_clamp_vs`,
//! `test_compare_instructions`) at Wine's pixels and tolerances. The same shaders run on
//! the f64 interpreter in `engine/src/vs_asm/wine_tests.rs`.

use engine::glam::{Mat4, Vec3};
use engine::vs_asm::wgsl::VsBindings;
use engine::{Mesh, MeshData, RenderStates, Scene, ShaderProgram, Vertex};
use scene_tests::{color_match, pixel, renderer, root};

const ZERO: [[f32; 4]; 96] = [[0.0; 4]; 96];

/// Ripple.vsh's constants (c4 with the time bound into x, c7, the Taylor c10 / c11; c0-c3
/// bound to the world-view-projection).
fn ripple_constants() -> [[f32; 4]; 96] {
    use std::f32::consts::PI;
    let mut c = ZERO;
    c[4] = [0.0, 0.0, 0.5, 1.0];
    c[7] = [PI, 1.0 / (2.0 * PI), 2.0 * PI, 0.05];
    c[10] = [1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0];
    c[11] = [1.0, -1.0 / 2.0, 1.0 / 24.0, -1.0 / 720.0];
    c
}

#[test]
fn ripple_vsh_from_its_text_draws_what_the_ripple_program_draws() {
    let Some(mut r) = renderer() else { return };
    let path = root().join("assets/scenes/ripple.ron");
    let text = std::fs::read_to_string(root().join("assets/shaders/ripple.vsh")).unwrap();
    for t in [0.5, 12.0, 1000.0] {
        let mut builtin = engine::load_scene_file(&path).unwrap().scene;
        builtin.time.set_seconds(t).unwrap();
        let reference = r.render(&builtin, 320, 240).unwrap();
        let mut asm = engine::load_scene_file(&path).unwrap().scene;
        asm.time.set_seconds(t).unwrap();
        let bindings = VsBindings {
            world_view_projection: Some(0),
            time: Some(4),
            ..VsBindings::default()
        };
        let program = asm
            .programs
            .register_vertex_assembly("ripple.vsh", &text, &ripple_constants(), bindings)
            .unwrap_or_else(|e| panic!("{e}"));
        let entities: Vec<_> = asm
            .world
            .query::<(engine::hecs::Entity, &ShaderProgram)>()
            .iter()
            .map(|(e, _)| e)
            .collect();
        for e in entities {
            asm.world.insert_one(e, program).unwrap();
        }
        let img = r.render(&asm, 320, 240).unwrap();
        let worst = scene_tests::max_lsb_diff(&img, &reference, 3);
        assert!(worst <= 1, "t = {t}: {worst} LSB from the built-in program");
        // and the f64 raster driving the interpreter over the same text
        let diff = scene_tests::raster::rasterize(&asm, 320, 240).compare(&img);
        assert!(
            diff.compared > 20_000 && diff.max_lsb <= 1,
            "t = {t}: against the interpreter: {diff:?}"
        );
    }
}

/// A D3D9 scene (identity matrices, LIGHTING off) cleared to `clear`.
fn scene(clear: u32) -> Scene {
    let mut s = Scene::new();
    s.clear_color = scene_tests::d3dcolor(clear);
    s.states = RenderStates {
        lighting: false,
        cull_mode: engine::CullMode::None,
        ..RenderStates::default()
    };
    let id = engine::d3d_from_mat4(&Mat4::IDENTITY);
    s.world.spawn((engine::Camera::from_d3d(&id, &id),));
    s
}

/// A z = 0.1 quad over [x0, x1] x [y0, y1] (NDC) drawn by `program`.
fn quad(s: &mut Scene, (x0, x1): (f32, f32), (y0, y1): (f32, f32), program: ShaderProgram) {
    let v = |x, y| Vertex::new(Vec3::new(x, y, 0.1), Vec3::ZERO);
    let vertices = vec![v(x0, y0), v(x0, y1), v(x1, y0), v(x1, y1)];
    let mesh = MeshData::new(vertices, engine::mesh::strip_to_list(4), false, false);
    s.world.spawn((Mesh::new(mesh), program));
}

fn register(s: &mut Scene, text: &str, c: &[(usize, [f32; 4])]) -> ShaderProgram {
    let mut constants = ZERO;
    for &(i, v) in c {
        constants[i] = v;
    }
    s.programs
        .register_vertex_assembly("wine.vsh", text, &constants, VsBindings::default())
        .unwrap_or_else(|e| panic!("{e}"))
}

fn check(img: &image::RgbaImage, (x, y): (u32, u32), want: u32, tol: u32, case: &str) {
    let got = pixel(img, x, y);
    assert!(
        color_match(got, want, tol),
        "{case}: ({x}, {y}) is 0x{got:06x}, Wine expects 0x{want:06x} (tolerance {tol})"
    );
}

#[test]
fn test_mova_vs_1_1_rows() {
    let Some(mut r) = renderer() else { return };
    let shader = "vs_1_1\ndcl_position v0\ndef c0, 1, 0, 0, 1\ndef c1, 1, 1, 0, 1\n\
                  def c2, 0, 1, 0, 1\ndef c3, 0, 1, 1, 1\ndef c4, 0, 0, 1, 1\n\
                  def c5, 1, 0, 1, 1\ndef c6, 1, 1, 1, 1\nmov a0.x, c7.x\n\
                  mov oD0, c[a0.x + 3]\nmov oPos, v0\n";
    for (x, want) in [
        (-2.4, 0xff0000),
        (-1.6, 0xffff00),
        (-0.4, 0x00ff00),
        (0.4, 0x00ffff),
        (1.6, 0x0000ff),
        (2.4, 0xff00ff),
    ] {
        let mut s = scene(0x00000000);
        let p = register(&mut s, shader, &[(7, [x, 0.0, 0.0, 0.0])]);
        quad(&mut s, (-1.0, 1.0), (-1.0, 1.0), p);
        let img = r.render(&s, 640, 480).unwrap();
        check(
            &img,
            (320, 240),
            want,
            0,
            &format!("mov a0.x floors c7.x = {x}"),
        );
    }
}

#[test]
fn test_constant_clamp_vs_vs_1_1_quads() {
    let Some(mut r) = renderer() else { return };
    let body = "dcl_position v0\nmov r1, c1\nadd oD0, r1, c2\nmov oPos, v0\n";
    let api = [(1, [1.25, -0.5, -1.5, 1.0]), (2, [-0.5, 1.25, 2.0, 1.0])];
    let with_defs =
        format!("vs_1_1\ndef c1, 1.25, -0.5, -1.5, 1.0\ndef c2, -0.5, 1.25, 2.0, 1.0\n{body}");
    let mut s = scene(0xff00ffff);
    let p11 = register(&mut s, &format!("vs_1_1\n{body}"), &api);
    let p11_2 = register(&mut s, &with_defs, &api);
    quad(&mut s, (-1.0, 0.0), (-1.0, 0.0), p11);
    quad(&mut s, (0.0, 1.0), (-1.0, 0.0), p11_2);
    let img = r.render(&s, 640, 480).unwrap();
    check(&img, (160, 360), 0xbfbf80, 1, "API constants, not clamped");
    check(&img, (480, 360), 0xbfbf80, 1, "def constants, not clamped");
}

#[test]
fn test_compare_instructions_all_four() {
    let Some(mut r) = renderer() else { return };
    let head = "vs_1_1\ndcl_position v0\nmov oPos, v0\nmov r0, c0\n";
    let c = [(0, [0.8, 0.2, 0.2, 0.2]), (1, [0.2, 0.8, 0.2, 0.2])];
    let mut s = scene(0xffffffff);
    let bodies = [
        "sge oD0, r0, c1\n",
        "slt oD0, r0, c1\n",
        "sge oD0.x, r0.x, c1.y\nsge oD0.y, r0.y, c1.z\nsge oD0.z, r0.z, c1.x\n",
        "slt oD0.x, r0.x, c1.z\nslt oD0.y, r0.y, c1.x\nslt oD0.z, r0.z, c1.y\n",
    ];
    let quads = [
        ((-1.0, 0.0), (-1.0, 0.0)),
        ((0.0, 1.0), (-1.0, 0.0)),
        ((-1.0, 0.0), (0.0, 1.0)),
        ((0.0, 1.0), (0.0, 1.0)),
    ];
    for (body, (xs, ys)) in bodies.iter().zip(quads) {
        let p = register(&mut s, &format!("{head}{body}"), &c);
        quad(&mut s, xs, ys, p);
    }
    let img = r.render(&s, 640, 480).unwrap();
    check(&img, (160, 360), 0xff00ff, 0, "sge vector");
    check(&img, (480, 360), 0x00ff00, 0, "slt vector");
    check(&img, (160, 120), 0xffffff, 0, "sge scalar");
    check(&img, (480, 160), 0x0000ff, 0, "slt scalar");
}

/// `assets/scenes/point_vsh.ron`: D3D9's per-vertex point light in vs_1_1 assembly draws
/// `point.ron`'s fixed-function picture within 1 LSB, and the raster driving the
/// interpreter agrees.
#[test]
fn a_point_light_in_assembly_matches_the_fixed_function() {
    let Some(mut r) = renderer() else { return };
    let load = |f: &str| engine::load_scene_file(root().join("assets/scenes").join(f)).unwrap();
    let fixed = r.render(&load("point.ron").scene, 320, 240).unwrap();
    let asm = load("point_vsh.ron").scene;
    let img = r.render(&asm, 320, 240).unwrap();
    let worst = scene_tests::max_lsb_diff(&img, &fixed, 3);
    assert!(worst <= 1, "{worst} LSB from the fixed function");
    let diff = scene_tests::raster::rasterize(&asm, 320, 240).compare(&img);
    assert!(diff.compared > 20_000 && diff.max_lsb <= 1, "{diff:?}");
}

/// An oD0 written only in part keeps 1 in its other components (Wine's
/// `test_uninitialized_varyings`: an unwritten oD0 component reads 1.0), on the GPU and
/// in the interpreter.
#[test]
fn a_partly_written_od0_keeps_one_elsewhere() {
    let Some(mut r) = renderer() else { return };
    let text = "vs_1_1\ndcl_position v0\nmov oPos, v0\nmov oD0.y, c0.x\n";
    let mut s = scene(0x00000000);
    let p = register(&mut s, text, &[(0, [0.25, 0.0, 0.0, 0.0])]);
    quad(&mut s, (-1.0, 1.0), (-1.0, 1.0), p);
    let img = r.render(&s, 64, 48).unwrap();
    check(
        &img,
        (32, 24),
        0xff40ff,
        1,
        "oD0.y written, x and z unwritten",
    );
    let program = engine::vs_asm::assemble(text, "t.vsh").unwrap();
    let mut c = [[0.0; 4]; 96];
    c[0][0] = 0.25;
    let out = engine::reference::vs_interp::run(&program, &[[0.0, 0.0, 0.0, 1.0]; 16], &c);
    assert_eq!(out.color[0], [1.0, 0.25, 1.0, 1.0]);
}
