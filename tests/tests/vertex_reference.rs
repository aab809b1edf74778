//! GPU vertex outputs against the independent f64 reference, without quantisation: each
//! mesh is drawn as a point list into Rgba32Float targets (one texel per vertex).
//!
//! Bound: 1e-4 per channel. The shader works in f32: matrices, normals and light vectors
//! carry ~1e-7 relative error, `pow(n.h, P)` amplifies it by P (power <= 50 in these scenes
//! gives ~5e-6), and saturation only shrinks differences; 1e-4 leaves a 10x margin.

use engine::glam::Vec3;
use engine::{load_scene_file, Light, LightKind, Material, Mesh, Renderer, Scene, Transform};
use scene_tests::{max_abs_diff, renderer, scene_files};

const BOUND: f64 = 1e-4;

/// Example scenes with no entity the vertex reference models, in file order (water and
/// Ripple programs: tests/water.rs; vertex shader assembly: the vs_asm tests).
const NOT_MODELLED: &[&str] = &[
    "point_vsh.ron",
    "ripple.ron",
    "ripple_vsh.ron",
    "vsh_stages.ron",
    "water.ron",
];

/// Max |gpu - reference| over every vertex of every mesh entity of the scene, and the
/// number of vertices compared (entities the reference does not model, the water programs,
/// are skipped: tests/water.rs compares those).
fn scene_error(r: &mut Renderer, scene: &Scene) -> (f64, usize) {
    let entities: Vec<hecs::Entity> = scene
        .world
        .query::<(hecs::Entity, &Mesh)>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    let mut worst = 0.0f64;
    let mut compared = 0;
    for e in entities {
        let gpu = r.probe_vertices(scene, e).unwrap();
        let Some(reference) = engine::reference::light_entity(scene, e) else {
            continue; // the water programs probe other outputs (tests/water.rs)
        };
        assert_eq!(gpu.len(), reference.len());
        for (g, (c0, c1)) in gpu.iter().zip(&reference) {
            assert!(
                g.color0.is_finite() && g.color1.is_finite(),
                "non-finite GPU output"
            );
            worst = worst
                .max(max_abs_diff(g.color0, *c0))
                .max(max_abs_diff(g.color1, *c1));
            compared += 1;
        }
    }
    (worst, compared)
}

#[test]
fn example_and_wine_scenes_match_reference() {
    let Some(mut r) = renderer() else { return };
    let mut files = scene_files("assets/scenes");
    assert!(files.len() >= 5, "at least five example scenes");
    files.extend(scene_files("tests/scenes/wine"));
    let mut overall = 0.0f64;
    let mut not_modelled = Vec::new();
    for file in files {
        let loaded = load_scene_file(&file).unwrap_or_else(|e| panic!("{e}"));
        let (err, compared) = scene_error(&mut r, &loaded.scene);
        let name = file.file_name().unwrap().to_string_lossy().into_owned();
        if compared == 0 {
            println!("{name:<40} not modelled by the vertex reference");
            not_modelled.push(name);
            continue;
        }
        println!("{name:<40} max |gpu - f64| = {err:.3e} over {compared} vertices");
        assert!(
            err <= BOUND,
            "{}: max error {err:e} > {BOUND:e}",
            file.display()
        );
        overall = overall.max(err);
    }
    println!("overall max error {overall:.3e} (bound {BOUND:e})");
    // scenes drawn only by programs the reference does not model: exactly the known ones
    assert_eq!(not_modelled, NOT_MODELLED, "scenes with no vertex compared");
}

/// A sphere lit by `n` mixed lights, with every state that changes the code path on.
fn many_lights_scene(n: usize) -> Scene {
    let mut scene = Scene::new();
    scene.states.specular_enable = true;
    scene.states.ambient = engine::glam::Vec4::new(0.05, 0.04, 0.03, 1.0);
    scene.world.spawn((engine::Camera::look_at_perspective(
        Vec3::new(0.0, 1.0, -4.0),
        Vec3::ZERO,
        Vec3::Y,
        1.0,
        0.1,
        50.0,
    ),));
    for i in 0..n {
        let a = i as f32 * 2.399; // golden angle spreads the lights around the sphere
        let pos = Vec3::new(a.cos() * 2.5, (i as f32 * 0.37).sin() * 2.0, a.sin() * 2.5);
        let colour = engine::glam::Vec4::new(
            0.3 + 0.1 * (i % 3) as f32,
            0.25,
            0.2 + 0.05 * (i % 4) as f32,
            1.0,
        ) * (8.0 / n.max(8) as f32);
        let mut light = match i % 3 {
            0 => Light::point(pos, colour, 6.0, [0.5, 0.2, 0.05]),
            1 => Light::spot(pos, -pos, colour, 8.0, [1.0, 0.0, 0.1], 0.4, 0.9, 1.5),
            _ => Light::directional(-pos, colour * 0.3),
        };
        light.specular = colour;
        light.ambient = colour * 0.1;
        assert!(matches!(
            light.kind,
            LightKind::Point | LightKind::Spot | LightKind::Directional
        ));
        scene.world.spawn((light,));
    }
    scene.world.spawn((
        Mesh::new(engine::primitives::uv_sphere(1.0, 12, 24)),
        Material {
            diffuse: engine::glam::Vec4::new(0.8, 0.7, 0.6, 1.0),
            ambient: engine::glam::Vec4::ONE,
            specular: engine::glam::Vec4::splat(0.5),
            emissive: engine::glam::Vec4::ZERO,
            power: 20.0,
        },
        Transform::IDENTITY,
    ));
    scene
}

#[test]
fn one_eight_and_sixty_four_lights_match_reference() {
    let Some(mut r) = renderer() else { return };
    for n in [1, 8, 64] {
        let scene = many_lights_scene(n);
        let (err, compared) = scene_error(&mut r, &scene);
        println!("{n:>2} lights: max |gpu - f64| = {err:.3e} over {compared} vertices");
        assert!(compared > 0);
        assert!(err <= BOUND, "{n} lights: {err:e}");
        r.render(&scene, 64, 64).unwrap();
        assert_eq!(r.stats().lights, n);
    }
}

#[test]
fn eight_bit_images_match_the_cpu_raster_of_the_reference() {
    // Gouraud scenes only (flat shading's provoking vertex is checked in render_states.rs).
    let Some(mut r) = renderer() else { return };
    for file in scene_files("assets/scenes") {
        let loaded = load_scene_file(&file).unwrap();
        if loaded.scene.states.shade_mode != engine::ShadeMode::Gouraud {
            continue;
        }
        if !scene_tests::raster_texture::raster_covers(&loaded.scene) {
            // generated coordinates and cube maps: per vertex in texcoord_reference.rs
            println!(
                "{:<24} not rastered (generated coordinates or a cube map)",
                file.display()
            );
            continue;
        }
        if scene_tests::casts_shadows(&loaded.scene) {
            println!(
                "{:<24} not rastered (shadow maps: tests/tests/shadows.rs, the ray cast)",
                file.display()
            );
            continue;
        }
        let (w, h) = loaded.size.unwrap_or((320, 240));
        let img = r.render(&loaded.scene, w, h).unwrap();
        let d = scene_tests::raster::compare_with_reference(&loaded.scene, &img);
        println!(
            "{:<24} {} px compared, max {} LSB, {} over 1 LSB, {} silhouette px skipped",
            file.file_name().unwrap().to_string_lossy(),
            d.compared,
            d.max_lsb,
            d.over_one_lsb,
            d.silhouette
        );
        assert!(d.compared > (w * h) as usize / 2, "{d:?}");
        assert_eq!(d.over_one_lsb, 0, "{}: {d:?}", file.display());
    }
}
