//! Entities that share a texture set and a pipeline share one draw: draws grow with the
//! distinct (mesh, texture set) pairs, not with the entities; untextured pipelines bind
//! nothing; textures upload once and are freed with their last handle.

use engine::glam::{Vec3, Vec4};
use engine::texture::Texture;
use engine::{
    load_scene_str, primitives, Light, LightKind, Material, Mesh, SamplerStates, Scene,
    TextureData, Textures, Transform,
};
use scene_tests::renderer;

fn flat_texture(rgba: [u8; 4]) -> Texture {
    Texture::new(TextureData::from_rgba8(4, 4, rgba.repeat(16)).unwrap())
}

fn grid_scene(n: usize, textures: &[Texture], untextured_every: usize) -> Scene {
    let mut scene = load_scene_str(
        "(camera: LookAt(eye: (0.0, 0.0, -150.0), target: (0.0, 0.0, 0.0), fov_y_deg: 60.0, far: 400.0))",
        "texture_batching.ron",
    )
    .unwrap()
    .scene;
    scene.world.spawn((Light {
        kind: LightKind::Directional,
        diffuse: Vec4::ONE,
        direction: Vec3::new(0.0, 0.0, 1.0),
        ..Default::default()
    },));
    let cube = Mesh::new(primitives::cube(0.8));
    let side = (n as f32).sqrt().ceil() as usize;
    for i in 0..n {
        let p = Vec3::new(
            (i % side) as f32 - side as f32 / 2.0,
            (i / side) as f32 - side as f32 / 2.0,
            0.0,
        );
        let e = scene.world.spawn((
            cube.clone(),
            Material {
                diffuse: Vec4::ONE,
                ..Default::default()
            },
            Transform::from_translation(p),
        ));
        if untextured_every == 0 || i % untextured_every != 0 {
            let t = &textures[i % textures.len()];
            let _ = scene
                .world
                .insert_one(e, Textures::single(t.clone(), SamplerStates::default()));
        }
    }
    scene
}

#[test]
fn ten_thousand_entities_over_four_textures_make_four_draws() {
    let Some(mut r) = renderer() else { return };
    let textures: Vec<Texture> = [
        [255, 0, 0, 255],
        [0, 255, 0, 255],
        [0, 0, 255, 255],
        [255, 255, 0, 255],
    ]
    .into_iter()
    .map(flat_texture)
    .collect();
    let scene = grid_scene(10_000, &textures, 0);
    r.render(&scene, 320, 240).unwrap();
    let stats = r.stats();
    assert_eq!(stats.instances, 10_000);
    assert!(
        stats.draws <= 4,
        "{} draws for 4 textures on one mesh",
        stats.draws
    );
    // the same with every fifth entity untextured: one more draw, no more
    let scene = grid_scene(10_000, &textures, 5);
    r.render(&scene, 320, 240).unwrap();
    assert!(r.stats().draws <= 5, "{} draws", r.stats().draws);
    assert_eq!(r.texture_uploads(), 4, "each texture uploads once");
}

#[test]
fn textures_are_freed_with_their_last_handle() {
    let Some(mut r) = renderer() else { return };
    let textures: Vec<Texture> = (0..6u8)
        .map(|k| flat_texture([k * 40, 0, 0, 255]))
        .collect();
    let scene = grid_scene(60, &textures, 0);
    r.render(&scene, 64, 48).unwrap();
    assert_eq!(r.textures_resident(), 6);
    drop(scene);
    drop(textures);
    let scene = grid_scene(10, &[flat_texture([9, 9, 9, 255])], 0);
    r.render(&scene, 64, 48).unwrap();
    assert_eq!(
        r.textures_resident(),
        1,
        "textures no handle holds are freed"
    );
}

/// A texture set's bind group is made once and reused by every frame that binds it. One
/// that no frame used for `KEEP_BIND_GROUPS` (120) frames is freed at the next (the 121st
/// idle one), and one whose texture lost its last handle at the next frame.
#[test]
fn bind_groups_are_reused_and_freed_when_idle_or_orphaned() {
    let Some(mut r) = renderer() else { return };
    let (a, b) = (
        flat_texture([200, 0, 0, 255]),
        flat_texture([0, 200, 0, 255]),
    );
    let (scene_a, scene_b) = (
        grid_scene(4, std::slice::from_ref(&a), 0),
        grid_scene(4, &[b], 0),
    );
    let mut render = |s: &Scene| {
        r.render(s, 16, 16).unwrap();
        (r.texture_bind_groups(), r.texture_bind_groups_made())
    };
    assert_eq!(render(&scene_a), (1, 1), "frame 1: a's group");
    for frame in 2..=121 {
        // a's group last used 1..=120 frames ago: kept; b's made once
        assert_eq!(render(&scene_b), (2, 2), "frame {frame}");
    }
    assert_eq!(
        render(&scene_b),
        (1, 2),
        "frame 122: a's group idle 121 frames, freed"
    );
    assert_eq!(render(&scene_a), (2, 3), "a's group made again");
    drop(scene_a);
    drop(a);
    assert_eq!(
        render(&scene_b),
        (1, 3),
        "a's texture has no handle: its group goes"
    );
}
