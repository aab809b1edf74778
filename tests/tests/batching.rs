//! Batching, specialisation and culling: the optimised path draws the naive path's picture
//! (<= 1 LSB, i.e. 1/255), with draws that depend on groups, not entities, and uploads only
//! what changed.

use engine::glam::{Vec3, Vec4};
use engine::{
    primitives, Camera, Light, LightKind, Material, Mesh, RenderOptions, Renderer, Scene, Transform,
};
use scene_tests::{bench_scenes, renderer};

const W: u32 = 160;
const H: u32 = 120;

fn max_diff(a: &image::RgbaImage, b: &image::RgbaImage) -> u8 {
    scene_tests::max_lsb_diff(a, b, 4)
}

fn render_with(r: &mut Renderer, scene: &Scene, options: RenderOptions) -> image::RgbaImage {
    r.options = options;
    r.render(scene, W, H).unwrap()
}

#[test]
fn every_optimisation_draws_the_naive_picture_on_the_bench_scenes() {
    let Some(mut r) = renderer() else { return };
    let alone = |f: fn(&mut RenderOptions)| {
        let mut o = RenderOptions::NAIVE;
        f(&mut o);
        o
    };
    let variants = [
        ("batching", alone(|o| o.batching = true)),
        ("specialisation", alone(|o| o.specialisation = true)),
        ("light culling", alone(|o| o.light_culling = true)),
        ("frustum culling", alone(|o| o.frustum_culling = true)),
        ("all", RenderOptions::OPTIMISED),
    ];
    for (name, scene) in bench_scenes::all(1.0) {
        let naive = render_with(&mut r, &scene, RenderOptions::NAIVE);
        let naive_stats = r.stats().clone();
        assert!(
            naive.pixels().filter(|p| p.0[0] > 40).count() > 500,
            "{name}: lit"
        );
        for (what, options) in variants {
            let img = render_with(&mut r, &scene, options);
            let d = max_diff(&naive, &img);
            let s = r.stats();
            println!(
                "{name:<38} {what:<16} draws {:>5} (naive {:>5}), light refs {:>6} (naive {:>6}), culled {:>5}, max diff {d} LSB",
                s.draws, naive_stats.draws, s.light_refs, naive_stats.light_refs, s.frustum_culled
            );
            assert!(d <= 1, "{name} / {what}: {d} LSB");
        }
        let s = r.stats();
        assert!(s.draws <= 4, "{name}: {} draws", s.draws);
        assert!(s.frustum_culled > 0, "{name}: the far grid is culled");
    }
}

#[test]
fn draws_follow_the_grouping_rules() {
    let Some(mut r) = renderer() else { return };
    // 10,000 entities, 4 materials, 2 meshes -> 2 draws (materials are per instance).
    let scene = bench_scenes::cubes_mixed_lights(10_000);
    r.options = RenderOptions {
        frustum_culling: false,
        ..RenderOptions::OPTIMISED
    };
    r.render(&scene, 64, 48).unwrap();
    assert_eq!(r.stats().instances, 10_000);
    assert_eq!(r.stats().draws, 2);

    // A different program or mesh colour layout forces its own pipeline, so its own draw.
    let mut scene = small_scene();
    let cube = Mesh::new(primitives::cube(0.3));
    let coloured = Mesh::new(primitives::cube(0.3).with_color1(Vec4::new(1.0, 0.0, 0.0, 1.0)));
    for i in 0..6 {
        let t = Transform::from_translation(Vec3::new(i as f32 * 0.4 - 1.0, 0.0, 2.0));
        match i % 3 {
            0 => scene.world.spawn((cube.clone(), Material::default(), t)),
            1 => scene
                .world
                .spawn((coloured.clone(), Material::default(), t)),
            _ => scene
                .world
                .spawn((cube.clone(), engine::ShaderProgram::UNLIT, t)),
        };
    }
    r.options = RenderOptions::OPTIMISED;
    r.render(&scene, 64, 48).unwrap();
    assert_eq!((r.stats().draws, r.stats().instances), (3, 6));

    // Depth test off: the draw order is the picture, so only consecutive runs merge.
    scene.states.z_enable = false;
    r.render(&scene, 64, 48).unwrap();
    assert_eq!(
        r.stats().draws,
        6,
        "alternating groups in entity order do not merge"
    );
}

fn small_scene() -> Scene {
    let mut scene = Scene::new();
    scene.world.spawn((Camera::look_at_perspective(
        Vec3::new(0.0, 1.0, -2.0),
        Vec3::new(0.0, 0.0, 2.0),
        Vec3::Y,
        60f32.to_radians(),
        0.1,
        50.0,
    ),));
    scene.world.spawn((Light {
        kind: LightKind::Point,
        diffuse: Vec4::ONE,
        position: Vec3::new(0.0, 2.0, 0.0),
        range: 10.0,
        attenuation0: 1.0,
        ..Default::default()
    },));
    scene.states.ambient = Vec4::splat(0.2);
    scene
}

#[test]
fn moving_changing_adding_and_removing_upload_only_what_changed() {
    let Some(mut r) = renderer() else { return };
    let mut scene = bench_scenes::cubes_point_lights(2_500);
    r.options = RenderOptions::OPTIMISED;
    r.render(&scene, W, H).unwrap();
    let first = r.stats().instances_uploaded;
    assert!(
        first >= r.stats().instances,
        "the first frame uploads every instance slot"
    );
    r.render(&scene, W, H).unwrap();
    assert_eq!(
        r.stats().instances_uploaded,
        0,
        "nothing changed, nothing uploaded"
    );

    // Move one cube and change another's material.
    let entities: Vec<hecs::Entity> = scene
        .world
        .query::<(hecs::Entity, &Mesh)>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    let (mover, recolour) = (entities[1_200], entities[1_300]);
    scene
        .world
        .get::<&mut Transform>(mover)
        .unwrap()
        .world_from_object *= engine::glam::Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0));
    scene.world.get::<&mut Material>(recolour).unwrap().diffuse = Vec4::new(1.0, 1.0, 0.0, 1.0);
    let img = r.render(&scene, W, H).unwrap();
    let uploaded = r.stats().instances_uploaded;
    println!(
        "moved + recoloured: {uploaded} of {} instances uploaded",
        r.stats().instances
    );
    assert!((1..=2).contains(&uploaded), "{uploaded}");
    let naive = render_with(&mut r, &scene, RenderOptions::NAIVE);
    assert!(max_diff(&img, &naive) <= 1);

    // Remove the last entity of a bucket and add one with a shared mesh: it lands at the end
    // of its bucket's range, so only a few slots are written.
    r.options = RenderOptions::OPTIMISED;
    r.render(&scene, W, H).unwrap();
    let last = *entities.last().unwrap();
    let shared: Mesh = (*scene.world.get::<&Mesh>(entities[0]).unwrap()).clone();
    scene.world.despawn(last).unwrap();
    scene.world.spawn((
        shared,
        Material {
            diffuse: Vec4::ONE,
            ambient: Vec4::ONE,
            ..Default::default()
        },
        Transform::from_translation(Vec3::new(0.0, 1.0, -10.0)),
    ));
    let img = r.render(&scene, W, H).unwrap();
    let uploaded = r.stats().instances_uploaded;
    println!("remove last + add (shared mesh): {uploaded} instance slots uploaded");
    assert!(uploaded <= 4, "{uploaded}");
    let naive = render_with(&mut r, &scene, RenderOptions::NAIVE);
    assert!(max_diff(&img, &naive) <= 1);

    // Remove one from the middle and add one with a new mesh: its bucket's tail shifts and
    // the new bucket gets its own range; the picture still equals the naive path.
    r.options = RenderOptions::OPTIMISED;
    r.render(&scene, W, H).unwrap();
    scene.world.despawn(entities[2000]).unwrap();
    scene.world.spawn((
        Mesh::new(primitives::cube(0.8)),
        Material {
            diffuse: Vec4::ONE,
            ambient: Vec4::ONE,
            ..Default::default()
        },
        Transform::from_translation(Vec3::new(2.0, 1.0, -10.0)),
    ));
    let img = r.render(&scene, W, H).unwrap();
    println!(
        "remove middle + add (new mesh): {} instance slots uploaded, {} meshes uploaded",
        r.stats().instances_uploaded,
        r.mesh_uploads()
    );
    assert!(r.stats().instances_uploaded < 400);
    let naive = render_with(&mut r, &scene, RenderOptions::NAIVE);
    assert!(max_diff(&img, &naive) <= 1);
    assert_ne!(
        img,
        render_with(
            &mut r,
            &bench_scenes::cubes_point_lights(2_500),
            RenderOptions::NAIVE
        )
    );
}

/// A point light of `colour` at `position` reaching `range`, unattenuated inside it (the
/// light-culling tests' lights).
fn point_light(colour: Vec4, position: Vec3, range: f32) -> Light {
    Light {
        kind: LightKind::Point,
        diffuse: colour,
        position,
        range,
        attenuation0: 1.0,
        ..Default::default()
    }
}

/// Spawns the light-culling tests' object: a white cube of edge 0.3 (bounding sphere radius
/// 0.2598) at (0, 0, 2).
fn spawn_cube(scene: &mut Scene) {
    scene.world.spawn((
        Mesh::new(primitives::cube(0.3)),
        Material {
            diffuse: Vec4::ONE,
            ambient: Vec4::ONE,
            ..Default::default()
        },
        Transform::from_translation(Vec3::new(0.0, 0.0, 2.0)),
    ));
}

#[test]
fn a_light_culled_by_range_contributes_exactly_nothing() {
    let Some(mut r) = renderer() else { return };
    let mut scene = small_scene();
    // A second light whose range ends just short of the cube's bounding sphere (the
    // cube's half-diagonal is 0.2598).
    scene.world.spawn((point_light(
        Vec4::new(0.0, 0.0, 1.0, 1.0),
        Vec3::new(3.0, 0.0, 2.0),
        3.0 - 0.26,
    ),));
    spawn_cube(&mut scene);
    let culled = render_with(&mut r, &scene, RenderOptions::OPTIMISED);
    assert_eq!(r.stats().light_refs, 1);
    let all = render_with(&mut r, &scene, RenderOptions::NAIVE);
    assert_eq!(r.stats().light_refs, 2);
    assert_eq!(culled, all, "bit-identical");
}

#[test]
fn a_light_that_partly_reaches_an_object_is_kept() {
    let Some(mut r) = renderer() else { return };
    let mut scene = small_scene();
    // A second light whose range sphere covers the cube's near face (2.85 from the light)
    // but not its centre (3.0): the bounding sphere (radius 0.2598) overlaps the range.
    scene.world.spawn((point_light(
        Vec4::new(0.0, 0.0, 1.0, 1.0),
        Vec3::new(3.0, 0.0, 2.0),
        2.9,
    ),));
    spawn_cube(&mut scene);
    let culled = render_with(&mut r, &scene, RenderOptions::OPTIMISED);
    assert_eq!(r.stats().light_refs, 2, "both lights kept for the cube");
    let all = render_with(&mut r, &scene, RenderOptions::NAIVE);
    assert_eq!(culled, all, "bit-identical");
}

#[test]
fn a_light_past_the_first_64_reaches_its_object() {
    // The culler keeps a bit mask of lights, 64 to a word: light 69 sits in the second
    // word. 69 point lights far off (reaching nothing), then a blue one beside the cube.
    let Some(mut r) = renderer() else { return };
    let mut scene = small_scene();
    for i in 0..69 {
        scene.world.spawn((point_light(
            Vec4::new(1.0, 0.0, 0.0, 1.0),
            Vec3::new(-50.0 - i as f32, 0.0, 2.0),
            1.0,
        ),));
    }
    scene.world.spawn((point_light(
        Vec4::new(0.0, 0.0, 1.0, 1.0),
        Vec3::new(0.0, 0.0, 1.0),
        5.0,
    ),));
    spawn_cube(&mut scene);
    let culled = render_with(&mut r, &scene, RenderOptions::OPTIMISED);
    let refs = r.stats().light_refs;
    let all = render_with(&mut r, &scene, RenderOptions::NAIVE);
    assert_eq!(culled, all, "bit-identical");
    assert!(
        refs >= 2,
        "the cube keeps the blue light: {refs} light refs"
    );
}
