//! Per-pixel lighting against the f64 reference.
//!
//! 1. G-buffer: the GPU's interpolated inputs (camera-space position, normal + length,
//!    colours) and its lit outputs are read back as f32; the same equations are evaluated in
//!    f64 on those inputs. Bound 1e-4 per channel, for the same reasons as the vertex probe
//!    (f32 light vectors ~1e-7 relative, amplified by the specular power <= 50).
//! 2. 8-bit images against the f64 CPU raster (independent interpolation): <= 1 LSB away
//!    from silhouettes.

use engine::glam::{DVec3, Vec3, Vec4};
use engine::reference::{self, RefVertex};
use engine::{
    load_scene_file, Light, LightKind, LightingMode, Material, Mesh, Scene, ShaderProgram,
    Transform,
};
use scene_tests::{max_abs_diff, renderer, scene_files};

const BOUND: f64 = 1e-4;

struct GBufferError {
    max: f64,
    pixels: usize,
    /// Pixels whose error is over [`BOUND`].
    over: usize,
}

/// Max |gpu - f64| of the per-pixel lit colours over every covered pixel.
fn gbuffer_error(r: &mut engine::Renderer, scene: &Scene, w: u32, h: u32) -> GBufferError {
    let g = r.gbuffer(scene, w, h).unwrap_or_else(|e| panic!("{e}"));
    let mut inputs = std::collections::HashMap::new();
    let mut worst = GBufferError {
        max: 0.0,
        pixels: 0,
        over: 0,
    };
    for i in 0..(w * h) as usize {
        let Some(entity) = g.entity[i] else { continue };
        let inp = inputs
            .entry(entity)
            .or_insert_with(|| reference::entity_inputs(scene, entity).unwrap());
        let n = g.view_normal[i].as_dvec4();
        let pixel = RefVertex {
            position: g.view_position[i].as_dvec3(),
            normal: DVec3::new(n.x, n.y, n.z),
            color1: g.color1[i].as_dvec4(),
            color2: g.color2[i].as_dvec4(),
            ..inp.vertices[0]
        };
        let (c0, c1) = reference::light_pixel(inp, &scene.states, &pixel, n.w);
        assert!(
            g.lit0[i].is_finite() && g.lit1[i].is_finite(),
            "non-finite output at pixel {i}"
        );
        let err = max_abs_diff(g.lit0[i], c0).max(max_abs_diff(g.lit1[i], c1));
        worst.max = worst.max.max(err);
        worst.over += usize::from(err > BOUND);
        worst.pixels += 1;
    }
    worst
}

fn per_pixel(mut scene: Scene) -> Scene {
    scene.states.lighting_mode = LightingMode::PerPixel;
    scene
}

fn fixed_function_only(scene: &Scene) -> bool {
    scene
        .world
        .query::<Option<&ShaderProgram>>()
        .iter()
        .all(|p| p.is_none_or(|p| *p == ShaderProgram::FIXED_FUNCTION))
}

#[test]
fn gbuffer_lighting_matches_f64_on_every_example_scene() {
    let Some(mut r) = renderer() else { return };
    let mut overall = 0.0f64;
    let mut checked = 0;
    for file in scene_files("assets/scenes") {
        let scene = per_pixel(load_scene_file(&file).unwrap().scene);
        if !fixed_function_only(&scene) || scene_tests::casts_shadows(&scene) {
            continue;
        }
        let e = gbuffer_error(&mut r, &scene, 160, 120);
        println!(
            "{:<24} {:>6} px  max |gpu - f64| = {:.2e}",
            file.file_name().unwrap().to_string_lossy(),
            e.pixels,
            e.max
        );
        assert!(
            e.pixels > 1000,
            "{}: too few pixels covered",
            file.display()
        );
        assert!(e.max <= BOUND, "{}: {:e}", file.display(), e.max);
        overall = overall.max(e.max);
        checked += 1;
    }
    assert!(checked >= 8, "checked {checked} scenes");
    println!("overall max {overall:.2e} (bound {BOUND:e})");
}

fn quad_scene(light: Light, normal_scale: f32, normalize: bool) -> Scene {
    let mut scene = Scene::new();
    scene.world.spawn((engine::Camera::look_at_perspective(
        Vec3::new(0.0, 0.0, -3.0),
        Vec3::ZERO,
        Vec3::Y,
        60f32.to_radians(),
        0.1,
        100.0,
    ),));
    scene.world.spawn((light,));
    let mut mesh = engine::primitives::grid(4, 4, 3.0, 3.0);
    for v in &mut mesh.vertices {
        v.normal *= normal_scale;
    }
    scene.world.spawn((
        Mesh::new(mesh),
        Material {
            diffuse: Vec4::new(0.9, 0.8, 0.7, 1.0),
            specular: Vec4::ONE,
            power: 10.0,
            ..Default::default()
        },
        Transform::default(),
    ));
    scene.states.specular_enable = true;
    scene.states.normalize_normals = normalize;
    per_pixel(scene)
}

#[test]
fn gbuffer_edge_cases_stay_finite_and_match() {
    let Some(mut r) = renderer() else { return };
    let point = |att: [f32; 3], range: f32, z: f32| Light {
        kind: LightKind::Point,
        diffuse: Vec4::ONE,
        specular: Vec4::ONE,
        position: Vec3::new(0.0, 0.0, z),
        range,
        attenuation0: att[0],
        attenuation1: att[1],
        attenuation2: att[2],
        ..Default::default()
    };
    let spot = Light {
        kind: LightKind::Spot,
        direction: Vec3::Z,
        theta: 0.8,
        phi: 0.8, // theta == phi: a hard edge
        falloff: -2.0,
        ..point([1.0, 0.0, 0.0], 10.0, -1.0)
    };
    let cases = [
        (
            "all-zero attenuation",
            quad_scene(point([0.0; 3], 10.0, -1.0), 1.0, false),
        ),
        (
            "light on the surface (d = 0 at a pixel)",
            quad_scene(point([1.0, 0.0, 0.0], 10.0, 0.0), 1.0, false),
        ),
        (
            "zero-length normals",
            quad_scene(point([1.0, 0.0, 0.0], 10.0, -1.0), 0.0, false),
        ),
        (
            "zero-length normals, NORMALIZENORMALS",
            quad_scene(point([1.0, 0.0, 0.0], 10.0, -1.0), 0.0, true),
        ),
        (
            "normals x3 (brighter, as D3D9)",
            quad_scene(point([1.0, 0.0, 0.0], 10.0, -1.0), 3.0, false),
        ),
        (
            "theta == phi, negative falloff",
            quad_scene(spot, 1.0, false),
        ),
    ];
    for (name, scene) in cases {
        let e = gbuffer_error(&mut r, &scene, 64, 64);
        println!(
            "{name:<42} max {:.2e} over {} px, {} px over the bound",
            e.max, e.pixels, e.over
        );
        assert!(e.pixels > 0, "{name}: no pixel compared");
        if name.starts_with("theta") {
            // theta == phi is a step: only a pixel whose rho sits on the cone within f32
            // rounding may fall on the other side in f64 (measured: none of 3025 at 64x64).
            assert!(e.over <= 4, "{name}: {} px over the bound", e.over);
            continue;
        }
        assert!(e.max <= BOUND, "{name}: {:e}", e.max);
    }
}

#[test]
fn per_pixel_images_match_the_cpu_raster() {
    let Some(mut r) = renderer() else { return };
    for file in scene_files("assets/scenes") {
        let loaded = load_scene_file(&file).unwrap();
        if loaded.scene.states.shade_mode != engine::ShadeMode::Gouraud {
            continue;
        }
        if scene_tests::casts_shadows(&loaded.scene) {
            println!(
                "{:<24} not rastered (shadow maps: tests/tests/shadows.rs, the ray cast)",
                file.display()
            );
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
        let scene = per_pixel(loaded.scene);
        let (w, h) = loaded.size.unwrap_or((320, 240));
        let img = r.render(&scene, w, h).unwrap();
        let d = scene_tests::raster::compare_with_reference(&scene, &img);
        println!(
            "{:<24} {} px, max {} LSB, rms {:.3} LSB, {} over 1 LSB, {} silhouette px",
            file.file_name().unwrap().to_string_lossy(),
            d.compared,
            d.max_lsb,
            d.rms_lsb,
            d.over_one_lsb,
            d.silhouette
        );
        assert!(d.compared > (w * h) as usize / 2, "{d:?}");
        assert_eq!(d.over_one_lsb, 0, "{}: {d:?}", file.display());
    }
}

#[test]
fn per_pixel_finds_the_spot_that_per_vertex_misses() {
    let Some(mut r) = renderer() else { return };
    let scene = load_scene_file(scene_tests::root().join("assets/scenes/pixel_quad.ron"))
        .unwrap()
        .scene;
    let vertex = r.render(&scene, 160, 120).unwrap();
    let pixel = r.render(&per_pixel(scene), 160, 120).unwrap();
    // The floor's centre is under the spot, 3 units below it: fully inside theta.
    let centre = |img: &image::RgbaImage| img.get_pixel(80, 60).0[0];
    // Per vertex: only ambient (0.1 * 0.8 = 0.08 -> 20); per pixel: 0.08 + 0.8 / 1 -> 224.
    assert!(centre(&vertex) < 30, "{}", centre(&vertex));
    assert!(centre(&pixel) > 200, "{}", centre(&pixel));
}
