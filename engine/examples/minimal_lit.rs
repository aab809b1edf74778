//! A minimal lit scene built in Rust code: a camera, a floor, 25 spheres sharing one
//! uploaded mesh, and a spot light that circles with the scene time. Renders headless to PNG.
//!
//! ```text
//! cargo run -p engine --example minimal_lit -- [OUT.png] [--time SECONDS] [--per-pixel]
//! ```

use std::f32::consts::TAU;

use engine::glam::{Vec3, Vec4};
use engine::{
    primitives, Camera, Light, LightKind, LightingMode, Material, Mesh, Renderer, Scene, Transform,
};

/// Marks the light that [`update`] moves.
pub struct Circling {
    /// Radius of the circle, world units.
    pub radius: f32,
    /// Seconds per turn.
    pub period: f32,
}

/// Builds the scene: everything a frame needs lives in the world as components.
pub fn build_scene() -> Scene {
    let mut scene = Scene::new();
    scene.clear_color = Vec4::new(0.02, 0.02, 0.04, 1.0);
    scene.states.ambient = Vec4::new(0.08, 0.08, 0.1, 1.0);
    scene.states.specular_enable = true;
    scene.world.spawn((Camera::look_at_perspective(
        Vec3::new(0.0, 6.0, -9.0),
        Vec3::ZERO,
        Vec3::Y,
        45f32.to_radians(),
        0.1,
        100.0,
    ),));
    scene.world.spawn((
        Light {
            kind: LightKind::Spot,
            diffuse: Vec4::new(1.0, 0.95, 0.8, 1.0),
            specular: Vec4::ONE,
            position: Vec3::new(0.0, 5.0, 0.0),
            direction: Vec3::new(0.0, -1.0, 0.0),
            range: 30.0,
            attenuation0: 1.0,
            theta: 0.5,
            phi: 0.9,
            falloff: 1.0,
            ..Default::default()
        },
        Circling {
            radius: 2.0,
            period: 8.0,
        },
    ));
    scene.world.spawn((
        Mesh::new(primitives::grid(16, 16, 14.0, 14.0)),
        Material {
            diffuse: Vec4::new(0.5, 0.6, 0.5, 1.0),
            ambient: Vec4::ONE,
            ..Default::default()
        },
        // The grid faces -z; tip it over to face up.
        Transform::from_scale_rotation_translation(
            Vec3::ONE,
            engine::glam::Quat::from_rotation_x(90f32.to_radians()),
            Vec3::ZERO,
        ),
    ));
    // One mesh, uploaded once, drawn by 25 entities (Mesh is a shared handle).
    let sphere = Mesh::new(primitives::uv_sphere(0.4, 12, 24));
    for i in 0..25 {
        let (x, z) = ((i % 5) as f32 - 2.0, (i / 5) as f32 - 2.0);
        let hue = i as f32 / 25.0 * TAU;
        scene.world.spawn((
            sphere.clone(),
            Material {
                diffuse: Vec4::new(
                    0.55 + 0.45 * hue.cos(),
                    0.55 + 0.45 * (hue + 2.1).cos(),
                    0.55 + 0.45 * (hue + 4.2).cos(),
                    1.0,
                ),
                ambient: Vec4::ONE,
                specular: Vec4::splat(0.6),
                power: 24.0,
                ..Default::default()
            },
            Transform::from_translation(Vec3::new(x * 1.5, 0.4, z * 1.5)),
        ));
    }
    scene
}

/// A system: advances the scene time and moves every `Circling` light along its circle.
pub fn update(scene: &mut Scene, dt: f64) {
    scene.time.delta = dt;
    scene.time.seconds += dt;
    let t = scene.time.seconds;
    for (light, circle) in scene.world.query_mut::<(&mut Light, &Circling)>() {
        let angle = (t / circle.period as f64).fract() as f32 * TAU;
        light.position.x = circle.radius * angle.cos();
        light.position.z = circle.radius * angle.sin();
    }
}

#[allow(dead_code)] // reason: the test includes this file as a module and calls the parts
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut out = String::from("minimal_lit.png");
    let mut time = 0.0;
    let mut scene = build_scene();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--time" => time = args.next().ok_or("--time needs seconds")?.parse()?,
            "--per-pixel" => scene.states.lighting_mode = LightingMode::PerPixel,
            other => out = other.to_string(),
        }
    }
    update(&mut scene, time);
    let mut renderer = Renderer::headless()?;
    let image = renderer.render(&scene, 640, 480)?;
    engine::image_io::save_png(&image, std::path::Path::new(&out))?;
    println!(
        "t = {time} s: {} draws, {} mesh uploads on {} -> {out}",
        renderer.stats().draws,
        renderer.mesh_uploads(),
        renderer.gpu.describe()
    );
    Ok(())
}
