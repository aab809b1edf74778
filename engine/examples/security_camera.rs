//! Render-to-texture: a security camera in the corner of a lit room draws its view into a
//! render target each frame, and a monitor on the wall shows it in the same frame (the
//! graph runs the camera's pass first because the main pass samples its texture). The
//! monitor is left out of the camera's own view (a texture is never drawn and sampled by
//! one pass).
//!
//! ```text
//! cargo run -p engine --example security_camera -- [OUT.png]
//! ```

use engine::glam::{Quat, Vec3, Vec4};
use engine::{
    primitives, Camera, Light, LightKind, Material, Mesh, RenderTarget, Renderer, SamplerStates,
    Scene, TextureFilter, Textures, Transform,
};

/// The monitor's size in world units and the target's in pixels (4:3 both).
pub const TARGET_SIZE: (u32, u32) = (160, 120);

fn material(rgb: Vec3) -> Material {
    Material {
        diffuse: rgb.extend(1.0),
        ambient: rgb.extend(1.0),
        specular: Vec4::splat(0.3),
        power: 16.0,
        ..Default::default()
    }
}

/// The room, the security camera with its target, and the monitor showing it.
pub fn build_scene() -> Scene {
    let mut scene = Scene::new();
    scene.clear_color = Vec4::new(0.03, 0.03, 0.05, 1.0);
    scene.states.ambient = Vec4::new(0.15, 0.15, 0.17, 1.0);
    scene.states.specular_enable = true;
    scene.world.spawn((Camera::look_at_perspective(
        Vec3::new(0.0, 2.2, -6.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::Y,
        55f32.to_radians(),
        0.1,
        100.0,
    ),));
    scene.world.spawn((Light {
        kind: LightKind::Point,
        diffuse: Vec4::new(1.0, 0.95, 0.85, 1.0),
        specular: Vec4::ONE,
        position: Vec3::new(-1.5, 3.5, -2.0),
        range: 30.0,
        attenuation0: 0.6,
        attenuation1: 0.08,
        ..Default::default()
    },));
    let floor = Transform::from_scale_rotation_translation(
        Vec3::ONE,
        Quat::from_rotation_x(90f32.to_radians()),
        Vec3::ZERO,
    );
    scene.world.spawn((
        Mesh::new(primitives::grid(8, 8, 10.0, 10.0)),
        material(Vec3::new(0.45, 0.45, 0.5)),
        floor,
    ));
    let cube = Mesh::new(primitives::cube(1.0));
    for (i, (x, z, c)) in [
        (-1.6, 0.5, Vec3::new(0.9, 0.3, 0.2)),
        (0.2, 1.5, Vec3::new(0.2, 0.7, 0.3)),
        (1.7, 0.2, Vec3::new(0.25, 0.4, 0.9)),
    ]
    .into_iter()
    .enumerate()
    {
        scene.world.spawn((
            cube.clone(),
            material(c),
            Transform::from_scale_rotation_translation(
                Vec3::splat(0.9),
                Quat::from_rotation_y(0.4 * i as f32),
                Vec3::new(x, 0.45, z),
            ),
        ));
    }
    // the security camera, high in a corner, and its target
    let mut target = RenderTarget::new(TARGET_SIZE.0, TARGET_SIZE.1).expect("a small target");
    target.clear_color = Vec4::new(0.0, 0.05, 0.02, 1.0);
    scene.world.spawn((
        Camera::look_at_perspective(
            Vec3::new(3.5, 3.0, -2.5),
            Vec3::new(0.0, 0.5, 1.0),
            Vec3::Y,
            60f32.to_radians(),
            0.1,
            100.0,
        ),
        target.clone(),
    ));
    // the monitor: a quad on the back wall, lit only by its emissive colour
    let bilinear = SamplerStates {
        mag_filter: TextureFilter::Linear,
        min_filter: TextureFilter::Linear,
        ..SamplerStates::default()
    }
    .with_address(engine::TextureAddress::Clamp);
    scene.world.spawn((
        Mesh::new(primitives::grid(1, 1, 2.4, 1.8)),
        Material {
            emissive: Vec4::ONE,
            ..Default::default()
        },
        Textures::single(target.texture().clone(), bilinear),
        Transform::from_translation(Vec3::new(-0.3, 2.1, 3.0)),
    ));
    scene
}

#[allow(dead_code)] // reason: the test includes this file as a module and calls the parts
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "security_camera.png".into());
    let mut renderer = Renderer::headless()?;
    let image = renderer.render(&build_scene(), 640, 480)?;
    engine::image_io::save_png(&image, std::path::Path::new(&out))?;
    println!(
        "wrote {out} ({} target view)",
        renderer.stats().target_views
    );
    Ok(())
}
