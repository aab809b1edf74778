//! ps_1_x assembly against what it matches, in pairs: each pixel shader example beside the
//! fixed-function texture stages drawing the same effect (texbem water and BUMPENVMAP water,
//! DOT3 by ps_1_1 and by D3DTOP_DOTPRODUCT3, the ps_1_4 two-phase dependent read and the
//! ps_1_1 texbem of the same sky), and the textured floor by its default MODULATE stage and
//! by the same MODULATE written as `tex t0; mul r0, t0, v0` (the cost of the pixel shader
//! path itself). At 640x360, with each image's error against the f64 raster (the
//! interpreter drives the assembly's).
//! Timing as the fog bench: median of 30 frames until `device.poll` reports the GPU
//! finished, rows round-robin over 3 rounds.
//!
//! `cargo bench -p scene-tests --bench ps_asm` (writes target/bench/ps_asm.md and
//! ps_asm.png).

use engine::{PsSource, Renderer, Scene};
use scene_tests::root;

const W: u32 = 640;
const H: u32 = 360;

fn load(file: &str) -> Scene {
    engine::load_scene_file(root().join("assets/scenes").join(file))
        .unwrap()
        .scene
}

/// `file`'s scene with every drawn entity's program replaced by the ps_1_1 `text`.
fn with_pixel_shader(file: &str, text: &str) -> Scene {
    let mut s = load(file);
    let ps = PsSource {
        text,
        constants: &[[0.0; 4]; 8],
    };
    let p = s
        .programs
        .register_assembly("bench.psh", None, Some(ps))
        .unwrap();
    let entities: Vec<engine::hecs::Entity> = s
        .world
        .query::<(engine::hecs::Entity, &engine::Mesh)>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    for e in entities {
        s.world.insert_one(e, p).unwrap();
    }
    s
}

fn main() {
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    let rows: Vec<(String, Scene)> = vec![
        ("BUMPENVMAP water (stages)".into(), load("bump_water.ron")),
        ("texbem water (ps_1_1)".into(), load("psh_texbem_water.ron")),
        ("DOT3 bump (stages)".into(), load("dot3_bump.ron")),
        ("DOT3 bump (ps_1_1)".into(), load("psh_dot3.ron")),
        (
            "texbem water (ps_1_1), again".into(),
            load("psh_texbem_water.ron"),
        ),
        ("two-phase read (ps_1_4)".into(), load("psh_two_phase.ron")),
        (
            "textured floor, MODULATE stage".into(),
            load("textured_floor.ron"),
        ),
        (
            "textured floor, tex + mul (ps_1_1)".into(),
            with_pixel_shader("textured_floor.ron", "ps_1_1\ntex t0\nmul r0, t0, v0"),
        ),
    ];
    scene_tests::paired_bench(
        &mut r,
        &rows,
        (W, H),
        ("ps_asm.md", "ps_asm.png"),
        (
            "ps_1_x assembly",
            "each pixel shader beside what it matches",
        ),
    );
}
