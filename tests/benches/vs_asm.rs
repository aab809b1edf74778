//! vs_1_1 assembly against what it matches, in pairs: GPU frame time of Ripple.vsh
//! translated from its text (`assets/scenes/ripple_vsh.ron`) and of the built-in ripple
//! program (`assets/scenes/ripple.ron`) on grids of 64 and 256 cells a side; the point
//! light in assembly (`point_vsh.ron`) and the fixed function (`point.ron`); the fixed-
//! function pixel stage after a vertex shader (`vsh_stages.ron`: texture, specular, oFog)
//! and after the fixed function (`fog_floor.ron`); 400 quads of one program with their own
//! `ShaderConstants` (read per instance) and with its compiled-in constants (moved by
//! their transforms); 2,000 point sprites sized by the fixed function's POINTSIZE and by a
//! vertex shader's oPts. At 640x360, with each image's error against the f64 raster (the
//! interpreter drives the assembly's).
//! Timing as the fog bench: median of 30 frames until `device.poll` reports the GPU
//! finished, rows round-robin over 3 rounds.
//!
//! `cargo bench -p scene-tests --bench vs_asm` (writes target/bench/vs_asm.md and
//! vs_asm.png).

use engine::glam::Vec3;
use engine::vs_asm::wgsl::VsBindings;
use engine::{primitives, Camera, Mesh, Renderer, Scene, ShaderConstants, Transform};
use scene_tests::root;

const W: u32 = 640;
const H: u32 = 360;

/// `file`'s scene with its grid at `cells` a side.
fn scene(file: &str, cells: u32) -> Scene {
    let mut s = engine::load_scene_file(root().join("assets/scenes").join(file))
        .unwrap()
        .scene;
    for mesh in s.world.query_mut::<&mut Mesh>() {
        *mesh = Mesh::new(primitives::ripple_grid(cells, 2.0));
    }
    s
}

/// A program moving each quad by c8 and colouring it c9.
const TINT: &str = "vs_1_1\ndcl_position v0\nadd r0, v0, c8\nm4x4 oPos, r0, c0\nmov oD0, c9\n";

/// 400 quads in a 20x20 grid drawn by one program: placed and coloured by their own
/// constants (`per_entity`), or by their transforms with the program's constants.
fn quads(per_entity: bool) -> Scene {
    let mut s = Scene::new();
    s.world.spawn((Camera::look_at_perspective(
        Vec3::new(0.0, 0.0, -12.0),
        Vec3::ZERO,
        Vec3::Y,
        60f32.to_radians(),
        0.1,
        100.0,
    ),));
    let mut c = [[0.0f32; 4]; 96];
    c[9] = [0.8, 0.6, 0.3, 1.0];
    let bindings = VsBindings {
        world_view_projection: Some(0),
        ..VsBindings::default()
    };
    let p = s
        .programs
        .register_vertex_assembly("tint.vsh", TINT, &c, bindings)
        .unwrap();
    let quad = Mesh::new(primitives::grid(1, 1, 0.4, 0.4));
    for k in 0..400 {
        let at = [
            (k % 20) as f32 * 0.5 - 4.75,
            (k / 20) as f32 * 0.5 - 4.75,
            0.0,
            0.0,
        ];
        if per_entity {
            let constants = ShaderConstants::from_values(&[(8, at), (9, c[9])]).unwrap();
            s.world.spawn((quad.clone(), p, constants));
        } else {
            let t = Transform::from_translation(Vec3::new(at[0], at[1], 0.0));
            s.world.spawn((quad.clone(), p, t));
        }
    }
    s
}

/// 2,000 additive glow sprites of 12 pixels in a box in front of the camera: sized by
/// POINTSIZE (`shader` false) or by a vs_1_1 program's oPts.
fn sprites(shader: bool) -> Scene {
    let mut s = engine::load_scene_file(root().join("assets/scenes/point_sprites.ron"))
        .unwrap()
        .scene;
    s.states.points.scale_enable = false;
    s.states.points.size = 12.0;
    let points: Vec<engine::Vertex> = (0..2000u32)
        .map(|k| {
            let h = |salt: f32| {
                let v = (k as f32 * 12.9898 + salt * 78.233).sin() * 43758.545;
                v - v.floor()
            };
            engine::Vertex {
                color1: engine::glam::Vec4::new(1.0, 0.5 + 0.5 * h(4.0), 0.3, 1.0),
                ..engine::Vertex::new(
                    Vec3::new(h(1.0) * 6.0 - 3.0, h(2.0) * 3.0 - 1.5, h(3.0) * 4.0),
                    Vec3::ZERO,
                )
            }
        })
        .collect();
    let mesh = Mesh::new(engine::MeshData::points(&points, true, false).unwrap());
    let e = s
        .world
        .query::<(engine::hecs::Entity, &Mesh)>()
        .iter()
        .map(|(e, _)| e)
        .next()
        .unwrap();
    s.world.insert_one(e, mesh).unwrap();
    if shader {
        let text = "vs_1_1\ndcl_position v0\ndcl_color v5\nm4x4 oPos, v0, c0\nmov oD0, v5\n\
                    mov oPts, c4.x\n";
        let mut c = [[0.0f32; 4]; 96];
        c[4] = [12.0, 0.0, 0.0, 0.0];
        let bindings = VsBindings {
            world_view_projection: Some(0),
            ..VsBindings::default()
        };
        let p = s
            .programs
            .register_vertex_assembly("sprites.vsh", text, &c, bindings)
            .unwrap();
        s.world.insert_one(e, p).unwrap();
    }
    s
}

fn main() {
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    let mut rows = Vec::new();
    for cells in [64, 256] {
        rows.push((
            format!("built-in ripple, {cells}x{cells}"),
            scene("ripple.ron", cells),
        ));
        rows.push((
            format!("ripple.vsh, {cells}x{cells}"),
            scene("ripple_vsh.ron", cells),
        ));
    }
    let load = |f: &str| {
        engine::load_scene_file(root().join("assets/scenes").join(f))
            .unwrap()
            .scene
    };
    rows.push(("fixed-function point light".into(), load("point.ron")));
    rows.push(("point_light.vsh".into(), load("point_vsh.ron")));
    rows.push(("fog floor, fixed function".into(), load("fog_floor.ron")));
    rows.push((
        "tide_floor.vsh (oT0, oD1, oFog)".into(),
        load("vsh_stages.ron"),
    ));
    rows.push(("400 quads, compiled constants".into(), quads(false)));
    rows.push(("400 quads, ShaderConstants".into(), quads(true)));
    rows.push(("2,000 sprites, POINTSIZE".into(), sprites(false)));
    rows.push(("2,000 sprites, oPts".into(), sprites(true)));
    scene_tests::paired_bench(
        &mut r,
        &rows,
        (W, H),
        ("vs_asm.md", "vs_asm.png"),
        ("vs_1_1 assembly", "each program beside what it matches"),
    );
}
