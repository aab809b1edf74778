//! The edge cases, each on the GPU (vertex probe) and the f64 reference: no NaN or
//! inf anywhere, and the values D3D9 (DXVK's clamps) gives.

use engine::glam::{Vec3, Vec4};
use engine::{Camera, Light, Material, Mesh, MeshData, Scene, Transform, Vertex};
use scene_tests::{max_abs_diff, renderer};

fn scene_with(
    lights: Vec<Light>,
    vertices: Vec<Vertex>,
    material: Material,
) -> (Scene, hecs::Entity) {
    let mut scene = Scene::new();
    scene.world.spawn((Camera::default(),));
    for l in lights {
        scene.world.spawn((l,));
    }
    let n = vertices.len() as u32;
    let mesh = MeshData::new(vertices, (0..n / 3 * 3).collect(), false, false);
    let e = scene
        .world
        .spawn((Mesh::new(mesh), material, Transform::IDENTITY));
    (scene, e)
}

fn probe(scene: &Scene, e: hecs::Entity) -> Option<Vec<(Vec4, Vec4)>> {
    let mut r = renderer()?;
    let gpu = r.probe_vertices(scene, e).unwrap();
    let reference = engine::reference::light_entity(scene, e).unwrap();
    assert_eq!(
        gpu.len(),
        reference.len(),
        "one reference output per GPU vertex"
    );
    assert!(!gpu.is_empty(), "the mesh has vertices");
    for (g, (c0, c1)) in gpu.iter().zip(&reference) {
        assert!(
            g.color0.is_finite() && g.color1.is_finite(),
            "GPU produced {g:?}"
        );
        assert!(
            c0.is_finite() && c1.is_finite(),
            "reference produced {c0:?} {c1:?}"
        );
        let err = max_abs_diff(g.color0, *c0).max(max_abs_diff(g.color1, *c1));
        assert!(err <= 1e-4, "gpu {g:?} vs reference {c0:?} {c1:?}");
    }
    Some(gpu.iter().map(|g| (g.color0, g.color1)).collect())
}

fn facing(p: Vec3) -> Vertex {
    Vertex::new(p, Vec3::NEG_Z)
}

#[test]
fn all_zero_attenuation_two_lights_zero_channel_stays_finite() {
    // 1/0 -> FLT_MAX per light; two of them would sum to inf, and inf * 0 (the zero green
    // channel of the material) would be NaN. Sums are clamped to FLT_MAX, so green is 0.
    let mut l = Light::point(Vec3::new(0.0, 0.0, -1.0), Vec4::ONE, 10.0, [0.0, 0.0, 0.0]);
    l.ambient = Vec4::ONE;
    let material = Material {
        diffuse: Vec4::new(1.0, 0.0, 1.0, 1.0),
        ambient: Vec4::new(0.0, 0.0, 1.0, 0.0),
        ..Default::default()
    };
    let verts = vec![
        facing(Vec3::new(-1.0, -1.0, 1.0)),
        facing(Vec3::new(-1.0, 1.0, 1.0)),
        facing(Vec3::new(1.0, 1.0, 1.0)),
    ];
    let (scene, e) = scene_with(vec![l, l], verts, material);
    let Some(out) = probe(&scene, e) else { return };
    for (c0, _) in out {
        assert_eq!(c0, Vec4::new(1.0, 0.0, 1.0, 1.0));
    }
}

#[test]
fn vertex_at_light_position_gets_no_direction() {
    // d = 0: the zero vector stays zero (a documented deviation from DXVK's undefined
    // normalize), so N.L = 0: only the ambient term lights the vertex.
    let mut l = Light::point(Vec3::new(0.0, 0.0, 1.0), Vec4::ONE, 10.0, [1.0, 0.0, 0.0]);
    l.ambient = Vec4::splat(0.25);
    let material = Material {
        diffuse: Vec4::ONE,
        ambient: Vec4::ONE,
        ..Default::default()
    };
    let verts = vec![
        facing(Vec3::new(0.0, 0.0, 1.0)),
        facing(Vec3::new(1.0, 0.0, 1.0)),
        facing(Vec3::new(0.0, 1.0, 1.0)),
    ];
    let (mut scene, e) = scene_with(vec![l], verts, material);
    scene.states.specular_enable = true;
    let Some(out) = probe(&scene, e) else { return };
    assert!((out[0].0.x - 0.25).abs() <= 1e-6, "{:?}", out[0]);
    assert_eq!(out[0].1, Vec4::ZERO);
}

#[test]
fn theta_equal_phi_is_a_hard_edge() {
    // Spot straight down +z from the origin with theta = phi = 60 degrees: inside the
    // 30-degree half angle the factor is 1, outside 0, and no division by zero happens.
    let half = 30f32.to_radians();
    let spot = Light::spot(
        Vec3::ZERO,
        Vec3::Z,
        Vec4::ONE,
        100.0,
        [1.0, 0.0, 0.0],
        2.0 * half,
        2.0 * half,
        1.0,
    );
    let material = Material {
        diffuse: Vec4::ONE,
        ..Default::default()
    };
    // Angles 10 and 50 degrees off axis, at distance 1 on the z = cos plane facing the light.
    let at = |deg: f32| {
        let a = deg.to_radians();
        Vertex::new(
            Vec3::new(a.sin(), 0.0, a.cos()),
            Vec3::new(-a.sin(), 0.0, -a.cos()),
        )
    };
    let (scene, e) = scene_with(vec![spot], vec![at(10.0), at(50.0), at(29.0)], material);
    let Some(out) = probe(&scene, e) else { return };
    assert!((out[0].0.x - 1.0).abs() <= 1e-6);
    assert_eq!(out[1].0.x, 0.0);
    assert!((out[2].0.x - 1.0).abs() <= 1e-6);
}

#[test]
fn negative_falloff_clamps_spot_factor_to_one() {
    let spot = Light::spot(
        Vec3::ZERO,
        Vec3::Z,
        Vec4::splat(0.5),
        100.0,
        [1.0, 0.0, 0.0],
        0.2,
        1.6,
        -3.0,
    );
    let material = Material {
        diffuse: Vec4::ONE,
        ..Default::default()
    };
    let a = 0.5f32; // between the half angles 0.1 and 0.8
    let v = Vertex::new(
        Vec3::new(a.sin(), 0.0, a.cos()),
        Vec3::new(-a.sin(), 0.0, -a.cos()),
    );
    let (scene, e) = scene_with(vec![spot], vec![v, v, v], material);
    let Some(out) = probe(&scene, e) else { return };
    // ((rho - cos phi/2) / (cos theta/2 - cos phi/2))^-3 > 1 is clamped to 1: 0.5 * N.L(=1).
    assert!((out[0].0.x - 0.5).abs() <= 1e-6, "{:?}", out[0]);
}

#[test]
fn zero_length_normal_is_unlit_not_nan() {
    let l = Light::directional(Vec3::Z, Vec4::ONE);
    let material = Material {
        diffuse: Vec4::ONE,
        specular: Vec4::ONE,
        ..Default::default()
    };
    let v = Vertex::new(Vec3::new(0.0, 0.0, 1.0), Vec3::ZERO);
    for normalize in [false, true] {
        let (mut scene, e) = scene_with(vec![l], vec![v, v, v], material);
        scene.states.normalize_normals = normalize;
        scene.states.specular_enable = true;
        let Some(out) = probe(&scene, e) else { return };
        assert_eq!(out[0].0.truncate(), Vec3::ZERO);
        assert_eq!(out[0].1, Vec4::ZERO);
    }
}

#[test]
fn scaled_world_changes_brightness_unless_normalized() {
    // Inverse transpose of a uniform scale 2 shrinks normals to length 1/2: diffuse halves.
    let l = Light::directional(Vec3::Z, Vec4::ONE);
    let material = Material {
        diffuse: Vec4::ONE,
        ..Default::default()
    };
    let v = facing(Vec3::new(0.0, 0.0, 1.0));
    let (mut scene, e) = scene_with(vec![l], vec![v, v, v], material);
    scene
        .world
        .insert_one(
            e,
            Transform::from_scale_rotation_translation(
                Vec3::splat(2.0),
                Default::default(),
                Vec3::ZERO,
            ),
        )
        .unwrap();
    let Some(out) = probe(&scene, e) else { return };
    assert!((out[0].0.x - 0.5).abs() <= 1e-6);
    scene.states.normalize_normals = true;
    let Some(out) = probe(&scene, e) else { return };
    assert!((out[0].0.x - 1.0).abs() <= 1e-6);
}

#[test]
fn lighting_off_passes_colours_through_with_defaults() {
    let v = facing(Vec3::new(0.0, 0.0, 1.0));
    let (mut scene, e) = scene_with(vec![], vec![v, v, v], Material::default());
    scene.states.lighting = false;
    let Some(out) = probe(&scene, e) else { return };
    assert_eq!(out[0], (Vec4::ONE, Vec4::ZERO)); // colour1 white, colour2 black when absent
    let mesh = MeshData::new(vec![v; 3], vec![0, 1, 2], false, false)
        .with_color1(Vec4::new(2.0, 0.5, -1.0, 1.0))
        .with_color2(Vec4::new(0.0, 0.25, 0.0, 0.0));
    scene.world.insert_one(e, Mesh::new(mesh)).unwrap();
    let Some(out) = probe(&scene, e) else { return };
    assert_eq!(
        out[0],
        (
            Vec4::new(1.0, 0.5, 0.0, 1.0),
            Vec4::new(0.0, 0.25, 0.0, 0.0)
        )
    );
}

#[test]
fn point_light_at_exact_range_is_lit_beyond_is_not() {
    let l = Light::point(Vec3::ZERO, Vec4::ONE, 2.0, [1.0, 0.0, 0.0]);
    let material = Material {
        diffuse: Vec4::ONE,
        ..Default::default()
    };
    let (scene, e) = scene_with(
        vec![l],
        vec![
            facing(Vec3::new(0.0, 0.0, 2.0)),
            facing(Vec3::new(0.0, 0.0, 2.5)),
            facing(Vec3::new(0.0, 0.0, 1.0)),
        ],
        material,
    );
    let Some(out) = probe(&scene, e) else { return };
    assert!((out[0].0.x - 1.0).abs() <= 1e-6);
    assert_eq!(out[1].0.x, 0.0);
}

#[test]
fn light_directions_of_any_finite_length_light_like_unit_ones() {
    // 1e-30 squared underflows and 1e30 squared overflows f32: the light's direction used to
    // normalise to zero and the light lit nothing. Now it is scaled by a power of two first.
    let material = Material {
        diffuse: Vec4::ONE,
        ..Default::default()
    };
    let verts = || {
        vec![
            facing(Vec3::new(-1.0, -1.0, 1.0)),
            facing(Vec3::new(-1.0, 1.0, 1.0)),
            facing(Vec3::new(1.0, 1.0, 1.0)),
        ]
    };
    let lit = |direction: Vec3| {
        let l = Light::directional(direction, Vec4::ONE);
        let (scene, e) = scene_with(vec![l], verts(), material);
        probe(&scene, e)
    };
    let Some(unit) = lit(Vec3::new(0.0, 0.0, 1.0)) else {
        return;
    };
    assert_eq!(unit[0].0, Vec4::ONE);
    for d in [1e-30, 1e30, 3e38, 1e-44] {
        assert_eq!(
            lit(Vec3::new(0.0, 0.0, d)),
            Some(unit.clone()),
            "direction z = {d}"
        );
    }
    let tilted = lit(Vec3::new(0.0, 0.6, 0.8)).unwrap();
    assert_eq!(lit(Vec3::new(0.0, 0.6e-30, 0.8e-30)), Some(tilted));
}

fn one_cube(camera: Camera) -> Scene {
    let mut scene = Scene::new();
    scene.world.spawn((camera,));
    scene.world.spawn((
        Mesh::new(engine::primitives::cube(1.0)),
        Material::default(),
        Transform::IDENTITY,
    ));
    scene
}

#[test]
fn frames_that_would_be_blank_are_render_errors() {
    let Some(mut r) = renderer() else { return };
    // A time beyond the f32 range (and beyond Time::MAX_SECONDS) set directly in Rust.
    let mut scene = one_cube(Camera::default());
    scene.time.seconds = 1e39;
    let e = r.render(&scene, 8, 8).unwrap_err();
    assert!(matches!(e, engine::RenderError::Time(_)), "{e}");
    assert!(e.to_string().contains("out of range"), "{e}");
    // Explicit matrices whose view-projection product overflows f32.
    let big = engine::glam::Mat4::from_diagonal(engine::glam::Vec4::new(1e30, 1e30, 1e30, 1.0));
    let camera = Camera {
        projection: engine::Projection::Matrix(big),
        view_from_world: big,
        ..Camera::default()
    };
    let e = r.render(&one_cube(camera), 8, 8).unwrap_err();
    assert!(matches!(e, engine::RenderError::Camera(_)), "{e}");
    // A look-at camera built without its checks (up parallel to the view direction).
    let camera = Camera::look_at(Vec3::new(0.0, 0.0, -5.0), Vec3::ZERO, Vec3::Z, {
        engine::Projection::Orthographic {
            height: 2.0,
            near: 0.1,
            far: 10.0,
        }
    });
    let e = r.render(&one_cube(camera), 8, 8).unwrap_err();
    assert!(matches!(e, engine::RenderError::Camera(_)), "{e}");
    // The renderer still works afterwards.
    let ok = Camera::look_at_perspective(
        Vec3::new(0.0, 0.0, -5.0),
        Vec3::ZERO,
        Vec3::Y,
        1.0,
        0.1,
        10.0,
    );
    r.render(&one_cube(ok), 8, 8).unwrap();
}

#[test]
fn target_memory_budget_is_checked_before_allocating() {
    let Some(mut r) = renderer() else { return };
    let scene = one_cube(Camera::default());
    // An 8192 x 8192 f32 G-buffer is 20.25 GiB of targets and readbacks.
    let e = r.gbuffer(&scene, 8192, 8192).unwrap_err();
    match &e {
        engine::RenderError::TargetTooLarge { needed, limit, .. } => {
            assert_eq!(*needed, 8192 * 8192 * 324);
            assert_eq!(*limit, engine::render::TARGET_MEMORY_BUDGET);
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("8192x8192 G-buffer"), "{e}");
    assert_eq!(r.target_allocations(), 0, "nothing was allocated");
    r.gbuffer(&scene, 16, 16).unwrap();
}

/// A renderer on the same adapter with `max_buffer_size` (and the binding sizes) at 1 MiB.
fn small_renderer() -> Option<engine::Renderer> {
    let gpu = renderer()?.gpu;
    let mut limits = gpu.adapter.limits();
    limits.max_buffer_size = limits.max_buffer_size.min(1 << 20);
    limits.max_storage_buffer_binding_size = limits.max_storage_buffer_binding_size.min(1 << 20);
    limits.max_uniform_buffer_binding_size = limits.max_uniform_buffer_binding_size.min(1 << 20);
    let gpu = engine::GpuContext::from_adapter_with_limits(gpu.adapter.clone(), limits).unwrap();
    Some(engine::Renderer::new(gpu))
}

fn sphere_scene(rings: u32, segments: u32) -> (Scene, hecs::Entity) {
    let mut scene = Scene::new();
    scene.world.spawn((Camera::look_at_perspective(
        Vec3::new(0.0, 0.0, -5.0),
        Vec3::ZERO,
        Vec3::Y,
        1.0,
        0.1,
        10.0,
    ),));
    let e = scene.world.spawn((
        Mesh::new(engine::primitives::uv_sphere(1.0, rings, segments)),
        Material {
            emissive: Vec4::ONE,
            ..Default::default()
        },
        Transform::IDENTITY,
    ));
    (scene, e)
}

#[test]
fn meshes_beyond_max_buffer_size_are_errors_naming_the_entity() {
    let Some(mut r) = small_renderer() else {
        return;
    };
    // 129 x 129 vertices x 64 bytes = 1,065,024 bytes > 1 MiB.
    let (scene, e) = sphere_scene(128, 128);
    let err = r.render(&scene, 8, 8).unwrap_err();
    match &err {
        engine::RenderError::MeshTooLarge {
            entity,
            vertices,
            buffer,
            needed,
            limit,
            ..
        } => {
            assert_eq!(entity, &format!("{e:?}"));
            assert_eq!((*vertices, *buffer), (129 * 129, "vertex"));
            assert_eq!((*needed, *limit), (129 * 129 * 64, 1 << 20));
        }
        other => panic!("{other}"),
    }
    assert!(err.to_string().contains("max_buffer_size"), "{err}");
    assert_eq!(r.mesh_uploads(), 0);
}

/// Extra texture-coordinate sets live in the mesh cache's storage buffer: one past the
/// device's limits is an error naming the entity and the buffer, before anything uploads.
#[test]
fn texcoord_sets_beyond_the_storage_limits_are_errors_naming_the_entity() {
    let Some(mut r) = small_renderer() else {
        return;
    };
    // 100 x 100 vertices: 640,000 bytes of vertices fit 1 MiB; 7 extra sets x 16 bytes x
    // 10,000 = 1,120,000 do not.
    let (mut scene, e) = sphere_scene(99, 99);
    let mesh: engine::Mesh = (*scene.world.get::<&engine::Mesh>(e).unwrap()).clone();
    let n = mesh.vertices.len();
    let mut data = engine::MeshData::new(mesh.vertices.clone(), mesh.indices.clone(), false, false);
    for _ in 0..7 {
        data = data
            .with_texcoord_set(engine::TexcoordSet {
                components: 2,
                values: vec![engine::glam::Vec4::ZERO; n],
            })
            .unwrap();
    }
    let _ = scene.world.insert_one(e, engine::Mesh::new(data));
    let err = r.render(&scene, 8, 8).unwrap_err();
    match &err {
        engine::RenderError::MeshTooLarge {
            entity,
            buffer,
            needed,
            ..
        } => {
            assert_eq!(entity, &format!("{e:?}"));
            assert_eq!((*buffer, *needed), ("texcoord", (n * 7 * 16) as u64));
        }
        other => panic!("{other}"),
    }
    assert_eq!(r.mesh_uploads(), 0);
}

#[test]
fn mesh_growth_is_capped_at_max_buffer_size() {
    let Some(mut r) = small_renderer() else {
        return;
    };
    // 97 x 97 vertices = 602,176 bytes: twice that (the growth's slack) would be 2 MiB
    // after rounding to a power of two, over the limit; capped, the mesh renders.
    let (scene, _) = sphere_scene(96, 96);
    let image = r.render(&scene, 16, 16).unwrap();
    // Emissive white (alpha is the material's diffuse alpha, 0).
    assert_eq!(image.get_pixel(8, 8).0, [255, 255, 255, 0]);
    assert_eq!(r.mesh_uploads(), 1);
}

#[test]
fn an_object_scaled_past_f32_squares_keeps_its_lights() {
    // Found by the scene_render fuzz target: a world matrix whose axis length squared
    // overflows f32 (scale 2e19) made the culling sphere's radius r + 0 * inf = NaN, which
    // culled every light: the vertex beside the light went dark. Such a sphere now culls
    // nothing.
    let mut light = Light::point(Vec3::new(0.0, 0.0, 3.0), Vec4::ONE, 100.0, [1.0, 0.0, 0.0]);
    light.ambient = Vec4::splat(0.5);
    let material = Material {
        ambient: Vec4::ONE,
        ..Default::default()
    };
    let s = 2e19f32;
    let verts = [(0.0, 0.0, 4.0), (1.0, 0.0, 4.0), (0.0, 1.0, 4.0)]
        .map(|(x, y, z)| facing(Vec3::new(x, y, z) / s))
        .to_vec();
    let (scene, e) = scene_with(vec![light], verts, material);
    scene
        .world
        .get::<&mut Transform>(e)
        .unwrap()
        .world_from_object = engine::glam::Mat4::from_scale(Vec3::splat(s));
    let Some(out) = probe(&scene, e) else { return };
    // d = 1, attenuation 1: the light's ambient 0.5 (diffuse: N.L of a 5e-20 normal ~ 0)
    assert!((out[0].0.x - 0.5).abs() < 1e-6, "{out:?}");
}

#[test]
fn a_sheared_object_keeps_the_short_range_light_beside_its_far_corner() {
    // Found by the stress suite: the culling sphere was scaled by the longest column of the
    // world matrix, but a shear stretches the diagonal further (x + y by 1.618 for
    // [1 1; 0 1]), so a light 0.3 beyond the sheared corner (2, 1) was culled.
    let corner = Vec3::new(2.0, 1.0, 0.0);
    let light_at = corner * (1.0 + 0.3 / corner.length()) + Vec3::new(0.0, 0.0, 5.0);
    let mut light = Light::point(light_at, Vec4::ONE, 0.35, [1.0, 0.0, 0.0]);
    light.ambient = Vec4::splat(0.5);
    let material = Material {
        ambient: Vec4::ONE,
        ..Default::default()
    };
    let verts = vec![
        facing(Vec3::new(1.0, 1.0, 0.0)),
        facing(Vec3::new(-1.0, -1.0, 0.0)),
        facing(Vec3::new(1.0, -1.0, 0.0)),
    ];
    let (scene, e) = scene_with(vec![light], verts, material);
    let shear = engine::glam::Mat4::from_cols(
        Vec4::X,
        Vec4::new(1.0, 1.0, 0.0, 0.0),
        Vec4::Z,
        Vec4::new(0.0, 0.0, 5.0, 1.0),
    );
    scene
        .world
        .get::<&mut Transform>(e)
        .unwrap()
        .world_from_object = shear;
    let Some(out) = probe(&scene, e) else { return };
    assert!(
        (out[0].0.x - 0.5).abs() < 1e-6,
        "the corner keeps its light: {out:?}"
    );
}

#[test]
fn the_cone_boundary_on_the_axis_of_a_zero_width_spot() {
    // A spot at the eye pointing +z, a vertex on its axis facing it: l = -z exactly, so
    // rho = 1 exactly. D3D9: full light when rho > cos(theta/2), none when
    // rho <= cos(phi/2), the falloff curve between.
    let material = Material {
        diffuse: Vec4::ONE,
        ..Default::default()
    };
    let v = facing(Vec3::new(0.0, 0.0, 1.0));
    let cases = [
        // theta == phi == 0: rho == cos(theta/2) == cos(phi/2) == 1 is not > 1, and is <= 1
        (0.0, 0.0, 0.0),
        // theta == 0 < phi: rho == cos(theta/2) is not > it; the curve at its inner end is 1
        (0.0, 0.2, 1.0),
        // theta > 0: rho = 1 > cos(theta/2)
        (0.2, 0.2, 1.0),
    ];
    for (theta, phi, lit) in cases {
        let spot = Light::spot(
            Vec3::ZERO,
            Vec3::Z,
            Vec4::ONE,
            10.0,
            [1.0, 0.0, 0.0],
            theta,
            phi,
            1.0,
        );
        let (scene, e) = scene_with(vec![spot], vec![v, v, v], material);
        let Some(out) = probe(&scene, e) else { return };
        assert_eq!(out.len(), 3);
        for (c0, _) in out {
            assert_eq!(c0.x, lit, "theta {theta}, phi {phi}: {c0}");
        }
    }
}

#[test]
fn colour0_is_composed_as_d3d9_documents_it() {
    // Hand-derived, not mirrored: colour0 = emissive + global ambient * ambient
    // + light ambient * ambient + light diffuse * diffuse * N.L, alpha the diffuse alpha.
    // One directional light at N.L = 0.6 (light travelling along (0, -0.8, 0.6), a vertex
    // facing the camera):
    //   r = 0.1  + 0.3 * 0.5 + 0.2 * 0.5 + 0.8 * 0.5  * 0.6 = 0.59
    //   g = 0.0  + 0.2 * 1.0 + 0.1 * 1.0 + 0.4 * 0.25 * 0.6 = 0.36
    //   b = 0.05 + 0.1 * 0.2 + 0.4 * 0.2 + 0.2 * 1.0  * 0.6 = 0.27
    //   a = 0.6
    let mut l = Light::directional(Vec3::new(0.0, -0.8, 0.6), Vec4::new(0.8, 0.4, 0.2, 1.0));
    l.ambient = Vec4::new(0.2, 0.1, 0.4, 1.0);
    let material = Material {
        emissive: Vec4::new(0.1, 0.0, 0.05, 0.0),
        ambient: Vec4::new(0.5, 1.0, 0.2, 1.0),
        diffuse: Vec4::new(0.5, 0.25, 1.0, 0.6),
        ..Default::default()
    };
    let v = facing(Vec3::new(0.0, 0.0, 2.0));
    let (mut scene, e) = scene_with(vec![l], vec![v, v, v], material);
    scene.states.ambient = Vec4::new(0.3, 0.2, 0.1, 1.0);
    let Some(out) = probe(&scene, e) else { return };
    let want = Vec4::new(0.59, 0.36, 0.27, 0.6);
    for (c0, _) in out {
        assert!((c0 - want).abs().max_element() <= 1e-6, "{c0} vs {want}");
    }
}
