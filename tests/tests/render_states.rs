//! Rasteriser-side render states: flat shading, culling, depth, and resource reuse.

use engine::glam::{Vec3, Vec4};
use engine::{Camera, CullMode, Mesh, MeshData, Scene, ShadeMode, Transform, Vertex};
use scene_tests::{pixel, renderer};

/// One clockwise (front-facing) triangle covering the centre, colours red, green, blue.
fn triangle_scene() -> Scene {
    let mut scene = Scene::new();
    scene.states.lighting = false;
    scene.world.spawn((Camera::default(),));
    let v = |x: f32, y: f32, c: Vec4| Vertex {
        color1: c,
        ..Vertex::new(Vec3::new(x, y, 0.5), Vec3::NEG_Z)
    };
    let mesh = MeshData::new(
        vec![
            v(-0.8, -0.8, Vec4::new(1.0, 0.0, 0.0, 1.0)),
            v(0.0, 0.8, Vec4::new(0.0, 1.0, 0.0, 1.0)),
            v(0.8, -0.8, Vec4::new(0.0, 0.0, 1.0, 1.0)),
        ],
        vec![0, 1, 2],
        true,
        false,
    );
    scene.world.spawn((Mesh::new(mesh), Transform::IDENTITY));
    scene
}

#[test]
fn gouraud_interpolates_and_flat_takes_the_first_vertex() {
    let Some(mut r) = renderer() else { return };
    let mut scene = triangle_scene();
    let img = r.render(&scene, 64, 64).unwrap();
    let c = pixel(&img, 32, 36);
    assert!(
        c != 0xff0000 && (c >> 16) & 0xff > 0 && (c >> 8) & 0xff > 0 && c & 0xff > 0,
        "0x{c:06x}"
    );
    scene.states.shade_mode = ShadeMode::Flat;
    let img = r.render(&scene, 64, 64).unwrap();
    for (x, y) in [(32, 36), (20, 50), (44, 50), (32, 20)] {
        assert_eq!(pixel(&img, x, y), 0xff0000, "flat pixel ({x}, {y})");
    }
}

#[test]
fn cull_modes_follow_d3d9_clockwise_front_faces() {
    let Some(mut r) = renderer() else { return };
    let mut scene = triangle_scene();
    for (mode, drawn) in [
        (CullMode::Ccw, true),
        (CullMode::None, true),
        (CullMode::Cw, false),
    ] {
        scene.states.cull_mode = mode;
        let img = r.render(&scene, 64, 64).unwrap();
        assert_eq!(pixel(&img, 32, 40) != 0, drawn, "{mode:?}");
    }
}

#[test]
fn depth_test_less_equal_keeps_the_nearer_surface() {
    let Some(mut r) = renderer() else { return };
    let mut scene = Scene::new();
    scene.states.lighting = false;
    scene.world.spawn((Camera::default(),));
    for (z, colour) in [
        (0.3, Vec4::new(1.0, 0.0, 0.0, 1.0)),
        (0.6, Vec4::new(0.0, 1.0, 0.0, 1.0)),
    ] {
        let quad = engine::primitives::grid(1, 1, 1.0, 1.0).with_color1(colour);
        scene.world.spawn((
            Mesh::new(quad),
            Transform::from_translation(Vec3::new(0.0, 0.0, z)),
        ));
    }
    let img = r.render(&scene, 32, 32).unwrap();
    assert_eq!(pixel(&img, 16, 16), 0xff0000);
    scene.states.z_enable = false; // later draw wins
    let img = r.render(&scene, 32, 32).unwrap();
    assert_eq!(pixel(&img, 16, 16), 0x00ff00);
}

#[test]
fn targets_and_shared_meshes_are_allocated_once() {
    let Some(mut r) = renderer() else { return };
    let mut scene = Scene::new();
    scene.world.spawn((Camera::default(),));
    let mesh = Mesh::new(engine::primitives::cube(0.2));
    for i in 0..10 {
        scene.world.spawn((
            mesh.clone(),
            Transform::from_translation(Vec3::new(i as f32 * 0.1 - 0.5, 0.0, 0.5)),
        ));
    }
    r.render(&scene, 48, 48).unwrap();
    let (targets, uploads) = (r.target_allocations(), r.mesh_uploads());
    assert_eq!(uploads, 1, "ten entities share one uploaded mesh");
    for _ in 0..3 {
        r.render(&scene, 48, 48).unwrap();
    }
    assert_eq!(
        r.target_allocations(),
        targets,
        "transient targets are reused across frames"
    );
    assert_eq!(r.mesh_uploads(), 1);
    assert_eq!(r.stats().passes, vec!["main", "readback"]);
    assert_eq!(r.stats().draws, 1, "one instanced draw");
    assert_eq!(r.stats().instances, 10);
    r.options = engine::RenderOptions::NAIVE;
    r.render(&scene, 48, 48).unwrap();
    assert_eq!(r.stats().draws, 10, "naive: one draw per entity");
}

/// Targets of a size no frame uses any more are freed: after a resize and
/// `aged_cache::KEEP_FRAMES` more frames, only the new size's targets remain.
#[test]
fn targets_of_sizes_no_longer_used_are_freed() {
    let Some(mut r) = renderer() else { return };
    let scene = triangle_scene();
    r.render(&scene, 40, 30).unwrap();
    let held = r.targets_held();
    assert_eq!(held, 2, "colour and depth");
    for _ in 0..=engine::render::KEEP_FRAMES {
        r.render(&scene, 64, 48).unwrap();
    }
    assert_eq!(r.targets_held(), held, "the 40x30 targets are gone");
    let made = r.target_allocations();
    r.render(&scene, 64, 48).unwrap();
    assert_eq!(r.target_allocations(), made, "the 64x48 ones are reused");
}

/// The graph dumps of a frame with an overlay and of a G-buffer frame: every pass with the
/// versions it reads and writes, the resources and the order.
#[test]
fn graph_dumps_show_passes_versions_and_order() {
    let Some(mut r) = renderer() else { return };
    let scene = triangle_scene();
    r.keep_graph_dump(true);
    let font =
        engine::overlay::Font::load(scene_tests::root().join("assets/fonts/font5x7.png")).unwrap();
    let mut text = engine::overlay::OverlayText::default();
    text.line("hi", (2.0, 2.0), 1.0, [1.0, 1.0, 1.0, 1.0]);
    r.render_frame(
        &scene,
        32,
        32,
        engine::FrameRequest {
            overlay: Some((&font, &text)),
            read_back: true,
            ..Default::default()
        },
    )
    .unwrap();
    let dump = r.last_graph_dump().unwrap().to_string();
    println!("{dump}");
    for line in [
        "0: main reads [] writes [color@1 depth@1] -> runs 1",
        "1: overlay reads [color@1] writes [color@2] -> runs 2",
        "2: readback reads [color@2] writes [image@1] -> runs 3",
        "color: transient 32x32 Rgba8Unorm, versions 0..=2, used",
        "order: main -> overlay -> readback",
    ] {
        assert!(dump.contains(line), "missing `{line}` in\n{dump}");
    }
    assert_eq!(r.stats().passes, vec!["main", "overlay", "readback"]);
    // Without a readback or surface, the colour target itself is the output.
    r.render_and_wait(&scene, 32, 32).unwrap();
    let dump = r.last_graph_dump().unwrap().to_string();
    assert!(
        dump.contains("order: main\n") && dump.contains("outputs: color@1"),
        "{dump}"
    );
    // The G-buffer: four passes (the lighting inputs, the lit colours, the combined colour)
    // and eight copies in one graph; the passes share one depth target, written in turn.
    r.gbuffer(&scene, 16, 16).unwrap();
    let dump = r.last_graph_dump().unwrap().to_string();
    println!("{dump}");
    for line in [
        "gbuffer0 reads [] writes [gbuffer0.0@1 gbuffer0.1@1 float_depth@1] -> runs 1",
        "gbuffer1 reads [] writes [gbuffer1.0@1 gbuffer1.1@1 float_depth@2]",
        "gbuffer2 reads [] writes [gbuffer2.0@1 gbuffer2.1@1 float_depth@3]",
        "gbuffer5 reads [] writes [gbuffer5.0@1 gbuffer5.1@1 float_depth@4]",
        "float_depth: transient 16x16 Depth32FloatStencil8, versions 0..=4, used",
    ] {
        assert!(dump.contains(line), "missing `{line}` in\n{dump}");
    }
    // untextured: no texture-probe passes
    assert_eq!(dump.matches("float_readback reads").count(), 8, "{dump}");
}

#[test]
fn a_scene_without_camera_or_with_a_bad_size_is_an_error_not_a_panic() {
    let Some(mut r) = renderer() else { return };
    let scene = Scene::new();
    assert!(matches!(
        r.render(&scene, 8, 8),
        Err(engine::RenderError::NoCamera)
    ));
    let scene = triangle_scene();
    assert!(matches!(
        r.render(&scene, 0, 8),
        Err(engine::RenderError::BadSize { .. })
    ));
}
