//! Render targets as textures (`engine::RenderTarget`), through
//! `engine/examples/security_camera.rs`: its golden image; the target holds exactly what
//! the camera sees (a screen-filling quad showing the target texel for pixel equals the
//! camera's own frame, byte for byte); a target view runs before the main pass in one
//! graph, and only while something samples it.

#[path = "../../engine/examples/security_camera.rs"]
mod example;

use engine::glam::Vec2;
use engine::golden::{self, Tolerance};
use engine::{Camera, Mesh, RenderTarget, SamplerStates, Textures};
use scene_tests::{renderer, root, screen_quad};

/// The entity drawing the monitor (the one entity with a Textures component).
fn monitor(scene: &engine::Scene) -> engine::hecs::Entity {
    scene
        .world
        .query::<(engine::hecs::Entity, &Textures)>()
        .iter()
        .map(|(e, _)| e)
        .next()
        .unwrap()
}

#[test]
fn the_security_camera_example_matches_its_golden() {
    let Some(mut r) = renderer() else { return };
    let image = r.render(&example::build_scene(), 640, 480).unwrap();
    assert_eq!(r.stats().target_views, 1);
    let path = root().join("tests/golden/example_security_camera.png");
    let tol = Tolerance::with_outlier_fraction(2, 0.001, 640, 480);
    let report = golden::check(&image, path, tol).unwrap_or_else(|e| panic!("{e}"));
    println!("{report}");
}

#[test]
fn the_target_holds_the_cameras_frame_exactly() {
    let Some(mut r) = renderer() else { return };
    let (w, h) = example::TARGET_SIZE;
    // shown: the main camera becomes the identity and the monitor a quad over the whole
    // target at depth 0 (in front of everything), point-sampled texel for pixel
    let mut shown = example::build_scene();
    let main = shown
        .world
        .query::<(engine::hecs::Entity, &Camera)>()
        .without::<&RenderTarget>()
        .iter()
        .map(|(e, _)| e)
        .next()
        .unwrap();
    let identity = engine::d3d_from_mat4(&engine::glam::Mat4::IDENTITY);
    *shown.world.get::<&mut Camera>(main).unwrap() = Camera::from_d3d(&identity, &identity);
    let m = monitor(&shown);
    let texture = shown.world.get::<&Textures>(m).unwrap().stages[0]
        .as_ref()
        .unwrap()
        .texture
        .clone();
    let mut quad = screen_quad(Vec2::ZERO, Vec2::ONE, -0.5, w);
    for v in &mut quad.vertices {
        v.position.z = 0.0;
        // screen_quad shifts by half a pixel of a square target: redo it for w x h
        v.position.y += 1.0 / w as f32 - 1.0 / h as f32;
    }
    shown.world.despawn(m).unwrap();
    shown.world.spawn((
        Mesh::new(quad),
        engine::Material {
            emissive: engine::glam::Vec4::ONE,
            ..Default::default()
        },
        Textures::single(texture, SamplerStates::default()),
        engine::Transform::default(),
    ));
    let shown_image = r.render(&shown, w, h).unwrap();
    assert_eq!(r.stats().target_views, 1);
    // direct: the security camera as the only camera, without the monitor (a target's own
    // view leaves out what samples it)
    let mut direct = example::build_scene();
    let m = monitor(&direct);
    direct.world.despawn(m).unwrap();
    direct.world.despawn(main).unwrap();
    let cam = direct
        .world
        .query::<(engine::hecs::Entity, &RenderTarget)>()
        .iter()
        .map(|(e, _)| e)
        .next()
        .unwrap();
    let clear = direct.world.get::<&RenderTarget>(cam).unwrap().clear_color;
    direct.world.remove_one::<RenderTarget>(cam).unwrap();
    direct.clear_color = clear;
    let direct_image = r.render(&direct, w, h).unwrap();
    assert_eq!(r.stats().target_views, 0);
    let diff = scene_tests::max_lsb_diff(&shown_image, &direct_image, 4);
    assert_eq!(
        diff, 0,
        "the target differs from the camera's own frame by {diff} LSB"
    );
}

#[test]
fn a_target_view_runs_first_and_only_when_sampled() {
    let Some(mut r) = renderer() else { return };
    r.keep_graph_dump(true);
    let scene = example::build_scene();
    r.render(&scene, 320, 240).unwrap();
    let dump = r.last_graph_dump().unwrap().to_string();
    println!("{dump}");
    // the executed order, and the main pass reading what the target pass wrote
    assert!(dump.contains("order: render target -> main"), "{dump}");
    assert!(dump.contains("main reads [target texture@1]"), "{dump}");
    // nobody samples it: no view, no pass
    let mut unsampled = example::build_scene();
    let m = monitor(&unsampled);
    unsampled.world.remove_one::<Textures>(m).unwrap();
    r.render(&unsampled, 320, 240).unwrap();
    assert_eq!(r.stats().target_views, 0);
    let dump = r.last_graph_dump().unwrap().to_string();
    assert!(!dump.contains("render target"), "{dump}");
    // the camera with a target is never the active camera, whatever its entity id
    let mut only_target = example::build_scene();
    let cams: Vec<_> = only_target
        .world
        .query::<(engine::hecs::Entity, &Camera)>()
        .without::<&RenderTarget>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    for e in cams {
        only_target.world.despawn(e).unwrap();
    }
    assert!(Camera::active(&only_target.world).is_none());
    assert!(matches!(
        r.render(&only_target, 64, 48),
        Err(engine::RenderError::NoCamera)
    ));
}

/// A target whose one sampler is frustum-culled in the main view is still drawn, on a
/// renderer that never made it resident: the target views the stats count are the passes
/// that ran (its content stays current for the frame the sampler comes back into view).
#[test]
fn a_target_sampled_by_a_culled_entity_is_drawn_all_the_same() {
    let Some(mut r) = renderer() else { return };
    r.keep_graph_dump(true);
    let mut scene = example::build_scene();
    let m = monitor(&scene);
    let far = engine::Transform::from_translation(engine::glam::Vec3::new(1.0e4, 0.0, 0.0));
    scene.world.insert_one(m, far).unwrap();
    r.render(&scene, 320, 240).unwrap();
    assert_eq!(r.stats().target_views, 1);
    assert!(r.stats().frustum_culled >= 1, "the monitor is culled");
    let dump = r.last_graph_dump().unwrap().to_string();
    assert!(dump.contains("order: render target -> main"), "{dump}");
}

/// The views share the mesh buffers: new meshes (with extra texture-coordinate sets, which
/// grow the shared texcoord buffer) arriving after both views cached their bind groups
/// render exactly as a fresh renderer draws them, in the main view and the target.
#[test]
fn views_stay_right_when_the_shared_mesh_buffers_move() {
    let Some(mut warm) = renderer() else { return };
    let Some(mut fresh) = renderer() else { return };
    let mut scene = example::build_scene();
    warm.render(&scene, 320, 240).unwrap();
    let texture =
        engine::texture::Texture::from_rgba8(2, 2, [255, 0, 0, 255, 0, 255, 0, 255].repeat(2))
            .unwrap();
    for i in 0..60 {
        let mut data = engine::primitives::cube(0.2);
        let n = data.vertices.len();
        data = data
            .with_texcoord_set(engine::TexcoordSet {
                components: 3,
                values: vec![engine::glam::Vec4::new(i as f32 * 0.37, 0.25, 0.0, 0.0); n],
            })
            .unwrap();
        let mut textures = Textures::single(texture.clone(), SamplerStates::default());
        textures.stages[0].as_mut().unwrap().texcoord_index = 1;
        let (x, z) = ((i % 10) as f32 * 0.5 - 2.2, (i / 10) as f32 * 0.5 - 1.5);
        scene.world.spawn((
            Mesh::new(data),
            textures,
            engine::Transform::from_translation(engine::glam::Vec3::new(x, 0.1, z)),
        ));
    }
    let warm_image = warm.render(&scene, 320, 240).unwrap();
    let fresh_image = fresh.render(&scene, 320, 240).unwrap();
    assert_eq!(warm.stats().target_views, 1);
    assert!(warm.mesh_relocations() > 0, "the shared buffers moved");
    assert_eq!(scene_tests::max_lsb_diff(&warm_image, &fresh_image, 4), 0);
}
