//! Per-entity pixel-shader constants (`ShaderConstants::set_pixel`, D3D9's
//! SetPixelShaderConstantF before each draw): entities of one ps_1_x program with their
//! own c0..c7 batch into one instanced draw and draw what separately registered programs
//! with those values compiled in draw (0 LSB) and what the f64 raster draws (<= 1 LSB);
//! the shader clamps them to [-1, 1] as it clamps compiled-in ones; a `def` wins; a
//! changed value is drawn on the next frame; a vertex and a pixel half each read their
//! own part of one entity's block.

use engine::glam::{Mat4, Vec3};
use engine::vs_asm::wgsl::VsBindings;
use engine::{Camera, Mesh, PsSource, RenderOptions, Scene, ShaderConstants, Transform, VsSource};
use scene_tests::renderer;

/// A tint (c0, per entity) and an offset (c1, per entity) over the diffuse colour, and a
/// host-only blue lift (c2).
const TINT_PS: &str = "ps_1_1\nmad r0, v0, c0, c1\nadd r0.rgb, r0, c2\n";

/// Host pixel constants: white tint, no offset, a little blue.
fn host() -> [[f32; 4]; 8] {
    let mut c = [[0.0; 4]; 8];
    c[0] = [1.0; 4];
    c[2] = [0.0, 0.0, 0.125, 0.0];
    c
}

/// Entity `k`'s tint and offset (components inside [-1, 1]).
fn values(k: usize) -> ([f32; 4], [f32; 4]) {
    let (x, y) = ((k % 5) as f32, (k / 5) as f32);
    (
        [0.2 * x, 0.25 * y, 1.0 - 0.15 * x, 1.0],
        [0.05 * y, -0.1 * x, 0.0, 0.0],
    )
}

fn camera() -> Camera {
    Camera::look_at_perspective(
        Vec3::new(0.0, 0.0, -4.0),
        Vec3::ZERO,
        Vec3::Y,
        45f32.to_radians(),
        0.1,
        100.0,
    )
}

/// A lit quad's place in the 5 x 4 grid.
fn place(k: usize) -> Transform {
    let (x, y) = ((k % 5) as f32, (k / 5) as f32);
    Transform::from_translation(Vec3::new(x * 0.7 - 1.4, y * 0.6 - 0.9, 0.0))
}

/// A scene lit by one white directional light, its quads' diffuse a warm grey.
fn base() -> Scene {
    let mut s = Scene::new();
    s.world.spawn((camera(),));
    s.world.spawn((engine::Light::directional(
        Vec3::new(0.3, -0.2, 1.0),
        engine::glam::Vec4::ONE,
    ),));
    s
}

fn quad() -> (Mesh, engine::Material) {
    let material = engine::Material {
        diffuse: engine::glam::Vec4::new(0.9, 0.8, 0.7, 1.0),
        ..engine::Material::default()
    };
    (
        Mesh::new(engine::primitives::grid(1, 1, 0.5, 0.5)),
        material,
    )
}

fn register(s: &mut Scene, name: &str, text: &str, c: &[[f32; 4]; 8]) -> engine::ShaderProgram {
    let ps = PsSource { text, constants: c };
    s.programs.register_assembly(name, None, Some(ps)).unwrap()
}

/// 20 quads with their own pixel constants and 2 with the host's; with `compiled`, each
/// quad's values are instead its own program's host constants.
fn scene(compiled: bool) -> (Scene, Vec<engine::hecs::Entity>) {
    let mut s = base();
    let (mesh, material) = quad();
    let shared = register(&mut s, "tint.psh", TINT_PS, &host());
    let mut entities = Vec::new();
    for k in 0..20 {
        let (tint, offset) = values(k);
        let e = if compiled {
            let mut c = host();
            (c[0], c[1]) = (tint, offset);
            let own = register(&mut s, "tint.psh", TINT_PS, &c);
            s.world.spawn((mesh.clone(), material, own, place(k)))
        } else {
            let constants = ShaderConstants::new()
                .with_pixel(0, tint)
                .and_then(|c| c.with_pixel(1, offset))
                .unwrap();
            s.world
                .spawn((mesh.clone(), material, shared, constants, place(k)))
        };
        entities.push(e);
    }
    for x in [-2.2, 2.2] {
        let t = Transform::from_translation(Vec3::new(x, 1.2, 0.0));
        s.world.spawn((mesh.clone(), material, shared, t));
    }
    (s, entities)
}

#[test]
fn entities_with_their_own_pixel_constants_batch_and_draw_what_compiled_constants_draw() {
    let Some(mut r) = renderer() else { return };
    r.options = RenderOptions::OPTIMISED;
    for mode in [
        engine::LightingMode::PerVertex,
        engine::LightingMode::PerPixel,
    ] {
        let (mut per_entity, _) = scene(false);
        per_entity.states.lighting_mode = mode;
        let img = r.render(&per_entity, 160, 120).unwrap();
        // one instanced draw for the 20 with constants, one for the 2 without
        assert_eq!((r.stats().draws, r.stats().instances), (2, 22), "{mode:?}");
        let (mut compiled, _) = scene(true);
        compiled.states.lighting_mode = mode;
        let want = r.render(&compiled, 160, 120).unwrap();
        assert_eq!(scene_tests::max_lsb_diff(&img, &want, 4), 0, "{mode:?}");
        let diff = scene_tests::raster::rasterize(&per_entity, 160, 120).compare(&img);
        assert!(
            diff.compared > 5_000 && diff.max_lsb <= 1,
            "{mode:?} {diff:?}"
        );
    }
}

/// One full-screen quad, lighting off (v0 is opaque white), drawn by `text` with `c`.
fn full_screen(text: &str, c: ShaderConstants) -> Scene {
    let mut s = Scene::new();
    s.states.lighting = false;
    let id = engine::d3d_from_mat4(&Mat4::IDENTITY);
    s.world.spawn((Camera::from_d3d(&id, &id),));
    let p = register(&mut s, "one.psh", text, &host());
    s.world
        .spawn((Mesh::new(engine::primitives::grid(1, 1, 4.0, 4.0)), p, c));
    s
}

#[test]
fn pixel_constants_are_clamped_a_def_wins_and_a_change_is_drawn_next_frame() {
    let Some(mut r) = renderer() else { return };
    // c0 = (3, -2, 0.5, 1) reads as (1, -1, 0.5, 1) after the clamp; c1 = (-0.5, 0.75, 0, 0)
    // then gives red 1 - 0.5 = 0.5 (3 - 0.5 unclamped would saturate to 1) and green
    // -1 + 0.75 < 0 -> 0 (-2 + 0.75 alike: the clamp shows in red)
    let big = ShaderConstants::new()
        .with_pixel(0, [3.0, -2.0, 0.5, 1.0])
        .and_then(|c| c.with_pixel(1, [-0.5, 0.75, 0.0, 0.0]))
        .unwrap();
    let mut s = full_screen(TINT_PS, big);
    let img = r.render(&s, 32, 24).unwrap();
    let p = scene_tests::pixel(&img, 16, 12);
    let (red, green, blue) = (p >> 16 & 0xff, p >> 8 & 0xff, p & 0xff);
    // 0.5 -> 127 or 128; 0.5 + 0.125 = 0.625 -> 159 or 160 (the 8-bit rounding of 159.375)
    assert!((127..=128).contains(&red), "{red}");
    assert_eq!(green, 0);
    assert!((159..=160).contains(&blue), "{blue}");
    let diff = scene_tests::raster::rasterize(&s, 32, 24).compare(&img);
    assert!(diff.compared > 500 && diff.max_lsb <= 1, "{diff:?}");

    // a new value on the next frame equals a fresh renderer's first frame
    let e = scene_tests::drawn_entities(&s)[0];
    let moved = ShaderConstants::new()
        .with_pixel(0, [0.25, 0.5, 0.75, 1.0])
        .unwrap();
    s.world.insert_one(e, moved).unwrap();
    let second = r.render(&s, 32, 24).unwrap();
    let fresh = renderer().unwrap().render(&s, 32, 24).unwrap();
    assert_eq!(scene_tests::max_lsb_diff(&second, &fresh, 4), 0);
    assert_ne!(scene_tests::max_lsb_diff(&second, &img, 4), 0);

    // a def of c0 overrides the entity's c0 (green, not the entity's red)
    let text = "ps_1_1\ndef c0, 0, 1, 0, 1\nmad r0, v0, c0, c1\n";
    let red = ShaderConstants::new()
        .with_pixel(0, [1.0, 0.0, 0.0, 1.0])
        .unwrap();
    let s = full_screen(text, red);
    let img = r.render(&s, 32, 24).unwrap();
    assert_eq!(
        scene_tests::pixel(&img, 16, 12) & 0xffffff,
        0x00ff00,
        "def c0 wins"
    );
    let asm = s
        .programs
        .iter()
        .find_map(|(_, p)| p.pixel_asm.clone())
        .unwrap();
    let c = asm.constant_file(s.world.get::<&ShaderConstants>(e).ok().as_deref());
    assert_eq!(c[0], [0.0, 1.0, 0.0, 1.0]);
}

/// A vertex half with a per-entity offset (c8) and colour (c9), a pixel half with a
/// per-entity tint (c0): each reads its own part of the entity's block.
#[test]
fn a_vertex_and_pixel_pair_reads_both_parts_of_the_block() {
    let Some(mut r) = renderer() else { return };
    let vs = "vs_1_1\ndcl_position v0\nadd r0, v0, c8\nm4x4 oPos, r0, c0\nmov oD0, c9\n";
    let ps = "ps_1_1\nmul r0, v0, c0\n";
    let vs_host = [[0.0f32; 4]; 96];
    let bindings = VsBindings {
        world_view_projection: Some(0),
        ..VsBindings::default()
    };
    let build = |compiled: bool| {
        let mut s = Scene::new();
        s.world.spawn((camera(),));
        let mesh = Mesh::new(engine::primitives::grid(1, 1, 0.5, 0.5));
        let register = |s: &mut Scene, vc: &[[f32; 4]; 96], pc: &[[f32; 4]; 8]| {
            let v = VsSource {
                text: vs,
                declaration: &[],
                constants: vc,
                bindings,
            };
            let p = PsSource {
                text: ps,
                constants: pc,
            };
            s.programs
                .register_assembly("pair", Some(v), Some(p))
                .unwrap()
        };
        let shared = register(&mut s, &vs_host, &host());
        for k in 0..12 {
            let (colour, _) = values(k);
            let offset = [
                (k % 4) as f32 * 0.7 - 1.05,
                (k / 4) as f32 * 0.6 - 0.6,
                0.0,
                0.0,
            ];
            let tint = [1.0 - 0.08 * k as f32, 0.5, 0.08 * k as f32, 1.0];
            if compiled {
                let (mut vc, mut pc) = (vs_host, host());
                (vc[8], vc[9], pc[0]) = (offset, colour, tint);
                let own = register(&mut s, &vc, &pc);
                s.world.spawn((mesh.clone(), own));
            } else {
                let c = ShaderConstants::new()
                    .with(8, offset)
                    .and_then(|c| c.with(9, colour))
                    .and_then(|c| c.with_pixel(0, tint))
                    .unwrap();
                s.world.spawn((mesh.clone(), shared, c));
            }
        }
        s
    };
    r.options = RenderOptions::OPTIMISED;
    let per_entity = build(false);
    let img = r.render(&per_entity, 160, 120).unwrap();
    assert_eq!((r.stats().draws, r.stats().instances), (1, 12));
    let want = r.render(&build(true), 160, 120).unwrap();
    assert_eq!(scene_tests::max_lsb_diff(&img, &want, 4), 0);
    let diff = scene_tests::raster::rasterize(&per_entity, 160, 120).compare(&img);
    assert!(diff.compared > 5_000 && diff.max_lsb <= 1, "{diff:?}");
}

#[test]
fn scene_files_set_pixel_constants_and_name_a_bad_one() {
    let dir = std::env::temp_dir().join(format!("ps-constants-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("t.psh"), TINT_PS).unwrap();
    let scene = |constants: &str, program: &str| {
        format!(
            "(camera: LookAt(eye: (0.0, 0.0, -4.0), target: (0.0, 0.0, 0.0), fov_y_deg: 50.0), \
             objects: [(mesh: Vertices(positions: [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), \
             (0.0, 1.0, 0.0)]), program: {program}, {constants})])"
        )
    };
    let file = dir.join("s.ron");
    let asm = "Asm(ps: \"t.psh\")";
    let ok = engine::load_scene_str(&scene("pixel_constants: [(1, (0.5, 0, 0, 0))]", asm), &file)
        .unwrap();
    let c = ok
        .scene
        .world
        .query::<&ShaderConstants>()
        .iter()
        .next()
        .cloned()
        .unwrap();
    assert_eq!(c.get_pixel(1), Some([0.5, 0.0, 0.0, 0.0]));
    assert!(ok.warnings.is_empty(), "{:?}", ok.warnings);

    let bad = engine::load_scene_str(&scene("pixel_constants: [(8, (0, 0, 0, 0))]", asm), &file)
        .err()
        .unwrap()
        .to_string();
    assert!(
        bad.contains("s.ron:1:") && bad.contains("pixel_constants") && bad.contains("past c7"),
        "{bad}"
    );
    // a vertex-only program ignores pixel constants: a warning names the field
    std::fs::write(dir.join("t.vsh"), "vs_1_1\ndcl_position v0\nmov oPos, v0\n").unwrap();
    let warned = engine::load_scene_str(
        &scene(
            "pixel_constants: [(1, (0.5, 0, 0, 0))]",
            "Asm(vs: \"t.vsh\")",
        ),
        &file,
    )
    .unwrap();
    assert_eq!(warned.warnings.len(), 1, "{:?}", warned.warnings);
    assert_eq!(warned.warnings[0].field, "objects[0].pixel_constants");
    std::fs::remove_dir_all(&dir).unwrap();
}
