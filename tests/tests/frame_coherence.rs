//! A renderer's second frame after the world changed equals a fresh renderer's first frame
//! of the changed world. The renderer keeps per-entity data between frames (derived normal
//! matrices and bounding spheres, instance data uploaded only when it changed, light lists,
//! materials, batches); a cache that misses a change shows here as a different picture.
//! Bound: 1 LSB per channel (both renderers run the same pipelines on the same device, so
//! any difference is a stale input, not rounding: measured 0 on lavapipe).

use engine::glam::{Quat, Vec3, Vec4};
use engine::{Camera, Light, Material, Mesh, Scene, Transform};
use scene_tests::{max_lsb_diff, renderer};

const W: u32 = 160;
const H: u32 = 120;

/// Four spheres (radius 0.6) in a row at x = -2.4 .. 2.4 under a dim directional light, plus
/// a bright point light of range 1 at (4, 0, -1) that reaches none of them at first (the
/// nearest sphere's surface is 1.29 away).
fn scene() -> (Scene, Vec<engine::hecs::Entity>) {
    let mut scene = Scene::new();
    scene.world.spawn((Camera::look_at_perspective(
        Vec3::new(0.0, 1.5, -7.0),
        Vec3::ZERO,
        Vec3::Y,
        0.9,
        0.1,
        50.0,
    ),));
    scene.world.spawn((Light::directional(
        Vec3::new(0.3, -1.0, 0.5),
        Vec4::new(0.3, 0.3, 0.35, 1.0),
    ),));
    scene.world.spawn((Light::point(
        Vec3::new(4.0, 0.0, -1.0),
        Vec4::new(1.0, 0.8, 0.2, 1.0),
        1.0,
        [0.0, 1.0, 0.0],
    ),));
    let mesh = Mesh::new(engine::primitives::uv_sphere(0.6, 12, 24));
    let spheres = (0..4)
        .map(|i| {
            let material = Material {
                diffuse: Vec4::new(0.8, 0.5 + 0.1 * i as f32, 0.4, 1.0),
                ..Default::default()
            };
            let at = Vec3::new(-2.4 + 1.6 * i as f32, 0.0, 0.0);
            scene
                .world
                .spawn((mesh.clone(), material, Transform::from_translation(at)))
        })
        .collect();
    (scene, spheres)
}

#[test]
fn a_second_frame_after_changes_equals_a_fresh_render() {
    let Some(mut r) = renderer() else { return };
    let (mut scene, spheres) = scene();
    let before = r.render(&scene, W, H).unwrap();
    let stats = r.stats().clone();
    assert_eq!(stats.instances, 4, "{stats:?}");
    assert_eq!(
        stats.derived_recomputed, 4,
        "a first frame derives every entity"
    );

    // 0: rotated and scaled non-uniformly (stale normal matrix or bounding sphere shows)
    let t0 = Transform::from_scale_rotation_translation(
        Vec3::new(1.6, 0.5, 1.0),
        Quat::from_rotation_z(0.7) * Quat::from_rotation_y(0.4),
        Vec3::new(-2.4, 0.3, 0.2),
    );
    *scene.world.get::<&mut Transform>(spheres[0]).unwrap() = t0;
    // 1: a new material
    *scene.world.get::<&mut Material>(spheres[1]).unwrap() = Material {
        diffuse: Vec4::new(0.1, 0.9, 0.9, 1.0),
        specular: Vec4::ONE,
        power: 20.0,
        ..Default::default()
    };
    // 2: despawned
    scene.world.despawn(spheres[2]).unwrap();
    // 3: moved into the short-range point light (its light list must grow)
    *scene.world.get::<&mut Transform>(spheres[3]).unwrap() =
        Transform::from_translation(Vec3::new(4.0, 0.0, -0.2));

    let second = r.render(&scene, W, H).unwrap();
    let uploaded = r.stats().instances_uploaded;
    assert_eq!(
        r.stats().derived_recomputed,
        2,
        "spheres 0 and 3 moved; the material swap keeps sphere 1's derived data"
    );
    let mut fresh_renderer = renderer().unwrap();
    let fresh = fresh_renderer.render(&scene, W, H).unwrap();
    let diff = max_lsb_diff(&second, &fresh, 4);
    println!("second frame vs fresh render: {diff} LSB; {uploaded} instances re-uploaded");
    assert!(diff <= 1, "a stale cache: {diff} LSB");
    assert!(
        max_lsb_diff(&before, &second, 3) > 20,
        "the changes are visible"
    );
    assert_eq!(r.stats().instances, 3);
    // light culling: first the directional light on each of 4 spheres; then on 3 spheres,
    // plus the point light on sphere 3
    assert_eq!(stats.light_refs, 4, "{stats:?}");
    assert_eq!(r.stats().light_refs, 3 + 1, "{:?}", r.stats());

    // and a third frame with nothing changed uploads nothing and draws the same
    let third = r.render(&scene, W, H).unwrap();
    assert_eq!(r.stats().instances_uploaded, 0, "{:?}", r.stats());
    assert_eq!(r.stats().derived_recomputed, 0, "{:?}", r.stats());
    assert_eq!(max_lsb_diff(&third, &second, 4), 0);
}

#[test]
fn a_second_frame_after_the_camera_moved_equals_a_fresh_render() {
    // Nothing in the world changes but the camera: derived data kept in camera space (the
    // bounding spheres frustum and light culling read) must follow the view. The camera
    // first looks left of the row, so the rightmost spheres are outside the frustum, then
    // turns to them.
    let Some(mut r) = renderer() else { return };
    let (scene, _) = scene();
    let look = |target: Vec3| {
        Camera::look_at_perspective(Vec3::new(0.0, 1.5, -7.0), target, Vec3::Y, 0.5, 0.1, 50.0)
    };
    let camera = scene
        .world
        .query::<(engine::hecs::Entity, &Camera)>()
        .iter()
        .map(|(e, _)| e)
        .next()
        .unwrap();
    *scene.world.get::<&mut Camera>(camera).unwrap() = look(Vec3::new(-6.0, 0.0, 0.0));
    r.render(&scene, W, H).unwrap();
    let culled_before = r.stats().frustum_culled;
    *scene.world.get::<&mut Camera>(camera).unwrap() = look(Vec3::new(6.0, 0.0, 0.0));
    let second = r.render(&scene, W, H).unwrap();
    let stats = r.stats().clone();
    let mut fresh_renderer = renderer().unwrap();
    let fresh = fresh_renderer.render(&scene, W, H).unwrap();
    let diff = max_lsb_diff(&second, &fresh, 4);
    println!(
        "camera turned: {diff} LSB; culled {culled_before} then {}",
        stats.frustum_culled
    );
    assert!(culled_before > 0, "the first view leaves spheres out");
    assert_eq!(stats.instances, fresh_renderer.stats().instances);
    assert_eq!(stats.light_refs, fresh_renderer.stats().light_refs);
    assert!(diff <= 1, "a stale camera-space cache: {diff} LSB");
}
