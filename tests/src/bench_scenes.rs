//! The batching benchmark's scenes, shared by the bench and the equality tests.

use engine::glam::{Vec3, Vec4};
use engine::{primitives, Camera, Light, LightKind, Material, Mesh, Scene, Transform};

/// Four materials (distinct diffuse colours, some specular).
pub fn materials() -> [Material; 4] {
    let m = |r: f32, g: f32, b: f32, spec: f32| Material {
        diffuse: Vec4::new(r, g, b, 1.0),
        ambient: Vec4::new(r, g, b, 1.0),
        specular: Vec4::splat(spec),
        power: 16.0,
        ..Default::default()
    };
    [
        m(0.9, 0.3, 0.2, 0.5),
        m(0.2, 0.8, 0.3, 0.0),
        m(0.3, 0.4, 0.9, 0.8),
        m(0.8, 0.8, 0.7, 0.2),
    ]
}

fn camera(scene: &mut Scene) {
    // Looking down over the grid at an angle: the far part of the grid leaves the frustum.
    scene.world.spawn((Camera::look_at_perspective(
        Vec3::new(0.0, 30.0, -60.0),
        Vec3::new(0.0, 0.0, 10.0),
        Vec3::Y,
        45f32.to_radians(),
        0.5,
        200.0,
    ),));
}

/// `n` cubes (two cube meshes, four materials) on a square grid of spacing 1 centred on
/// the origin.
fn cubes(scene: &mut Scene, n: usize) {
    let meshes = [
        Mesh::new(primitives::cube(0.6)),
        Mesh::new(primitives::cube(0.35)),
    ];
    let materials = materials();
    let side = (n as f32).sqrt().ceil() as usize;
    for i in 0..n {
        let (x, z) = ((i % side) as f32, (i / side) as f32);
        let half = side as f32 * 0.5;
        scene.world.spawn((
            meshes[i % 2].clone(),
            materials[(i / 2) % 4],
            Transform::from_translation(Vec3::new(x - half, 0.3, z - half)),
        ));
    }
}

/// A warm point light over the grid at `x` and a cool spot light shining down from behind
/// it (the cube scenes' local lights).
fn point_and_spot(scene: &mut Scene, x: f32) {
    scene.world.spawn((Light {
        kind: LightKind::Point,
        diffuse: Vec4::new(1.0, 0.8, 0.5, 1.0),
        specular: Vec4::ONE,
        position: Vec3::new(x, 4.0, 0.0),
        range: 30.0,
        attenuation0: 0.5,
        attenuation1: 0.05,
        ..Default::default()
    },));
    scene.world.spawn((Light {
        kind: LightKind::Spot,
        diffuse: Vec4::new(0.5, 0.7, 1.0, 1.0),
        specular: Vec4::ONE,
        position: Vec3::new(x, 10.0, 20.0),
        direction: Vec3::new(0.0, -1.0, 0.2),
        range: 40.0,
        attenuation0: 1.0,
        theta: 0.4,
        phi: 0.9,
        falloff: 1.0,
        ..Default::default()
    },));
}

/// 10,000 cubes lit by 8 mixed lights (2 directional, 3 point, 3 spot), specular on.
pub fn cubes_mixed_lights(n: usize) -> Scene {
    let mut scene = Scene::new();
    scene.states.specular_enable = true;
    scene.states.ambient = Vec4::splat(0.1);
    camera(&mut scene);
    cubes(&mut scene, n);
    for (i, dir) in [Vec3::new(0.3, -1.0, 0.5), Vec3::new(-0.6, -0.4, -0.2)]
        .into_iter()
        .enumerate()
    {
        scene.world.spawn((Light {
            kind: LightKind::Directional,
            diffuse: Vec4::splat(0.3 + 0.1 * i as f32),
            specular: Vec4::splat(0.3),
            direction: dir,
            ..Default::default()
        },));
    }
    for i in 0..3 {
        let x = (i as f32 - 1.0) * 25.0;
        point_and_spot(&mut scene, x);
    }
    scene
}

/// 10,000 cubes lit by 1 directional, 4 point and 4 spot lights, specular on: Bevy's
/// `many_cubes` shape, for the peer comparison (`peers/`).
pub fn cubes_one_directional_eight_local(n: usize) -> Scene {
    let mut scene = Scene::new();
    scene.states.specular_enable = true;
    scene.states.ambient = Vec4::splat(0.1);
    camera(&mut scene);
    cubes(&mut scene, n);
    scene.world.spawn((Light {
        kind: LightKind::Directional,
        diffuse: Vec4::splat(0.35),
        specular: Vec4::splat(0.3),
        direction: Vec3::new(0.3, -1.0, 0.5),
        ..Default::default()
    },));
    for i in 0..4 {
        let x = (i as f32 - 1.5) * 20.0;
        point_and_spot(&mut scene, x);
    }
    scene
}

/// 10,000 cubes lit by 64 point lights of small range (8 x 8 over the grid).
pub fn cubes_point_lights(n: usize) -> Scene {
    let mut scene = Scene::new();
    scene.states.ambient = Vec4::splat(0.05);
    camera(&mut scene);
    cubes(&mut scene, n);
    let side = (n as f32).sqrt();
    for i in 0..64 {
        let (x, z) = ((i % 8) as f32 + 0.5, (i / 8) as f32 + 0.5);
        let hue = i as f32 * 0.7;
        scene.world.spawn((Light {
            kind: LightKind::Point,
            diffuse: Vec4::new(
                0.6 + 0.4 * hue.cos(),
                0.6 + 0.4 * (hue + 2.0).cos(),
                0.6 + 0.4 * (hue + 4.0).cos(),
                1.0,
            ),
            position: Vec3::new((x / 8.0 - 0.5) * side, 1.5, (z / 8.0 - 0.5) * side),
            range: side / 14.0,
            attenuation0: 0.1,
            attenuation2: 0.08,
            ..Default::default()
        },));
    }
    scene
}

/// 1,000 spheres, specular off, three directional lights only.
pub fn spheres_directional(n: usize) -> Scene {
    let mut scene = Scene::new();
    scene.states.ambient = Vec4::splat(0.1);
    camera(&mut scene);
    let sphere = Mesh::new(primitives::uv_sphere(0.4, 8, 16));
    let materials = materials();
    let side = (n as f32).sqrt().ceil() as usize;
    for i in 0..n {
        let (x, z) = ((i % side) as f32, (i / side) as f32);
        let half = side as f32 * 0.5;
        scene.world.spawn((
            sphere.clone(),
            materials[i % 4],
            Transform::from_translation(Vec3::new((x - half) * 2.0, 0.4, (z - half) * 2.0)),
        ));
    }
    for dir in [
        Vec3::new(0.3, -1.0, 0.5),
        Vec3::new(-0.6, -0.4, -0.2),
        Vec3::new(0.0, -0.2, 1.0),
    ] {
        scene.world.spawn((Light {
            kind: LightKind::Directional,
            diffuse: Vec4::splat(0.4),
            direction: dir,
            ..Default::default()
        },));
    }
    scene
}

/// The three bench scenes with their names, at `scale` (1.0: the bench's sizes).
pub fn all(scale: f32) -> Vec<(&'static str, Scene)> {
    let n = |full: usize| ((full as f32 * scale) as usize).max(4);
    vec![
        ("10k cubes, 8 mixed lights", cubes_mixed_lights(n(10_000))),
        (
            "10k cubes, 64 small point lights",
            cubes_point_lights(n(10_000)),
        ),
        (
            "1k spheres, directional, no specular",
            spheres_directional(n(1_000)),
        ),
    ]
}
