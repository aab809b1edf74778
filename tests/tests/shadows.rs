//! Shadow maps against the f64 ray cast (`engine::reference::shadow`): a box on a floor
//! under a directional and under a spot light, every filter; no acne at grazing angles;
//! with nothing in shadow, per-vertex mode with every light shadowed draws per-pixel mode;
//! a culled pass and a scene without casting lights draw what no shadows draw; a camera
//! pan leaves the directional map's shadow where it was.
//!
//! The floor is white, lit by one white light at `N.L = cos(tilt)`, nothing else: a pixel's
//! red channel is `255 S N.L`, so the GPU's shadow factor is read back from the picture.
//! Its world point is the floor point under the pixel's D3D9 centre (`2 x / w - 1`).

use engine::glam::{Vec3, Vec4};
use engine::{
    Camera, Light, LightingMode, Material, Scene, ShadowFilter, ShadowFlags, ShadowSettings,
};
use scene_tests::renderer;
use scene_tests::shadow_scenes::*;

#[test]
fn a_box_shadows_the_floor_as_the_ray_cast_does_with_every_filter() {
    let Some(mut r) = renderer() else { return };
    let light = sun(35.0);
    let lit = r
        .render(&scene(not_casting(light), ShadowSettings::default()), W, H)
        .unwrap();
    for filter in [
        ShadowFilter::Hardware2x2,
        ShadowFilter::Tent4,
        ShadowFilter::Pcf { size: 3 },
    ] {
        let settings = ShadowSettings {
            filter,
            ..ShadowSettings::default()
        };
        let s = scene(light, settings);
        let img = r.render(&s, W, H).unwrap();
        assert_eq!(r.stats().shadow_maps, 1);
        assert!(r.stats().passes.contains(&"shadow map"));
        // a filter reaches (size + 1) / 2 texels; the band adds the normal offset
        let band = texel_world(&settings) * 3.5;
        let c = compare(&s, (&img, &lit), &light, band);
        println!("{filter:?}: {c:?}");
        assert!(c.compared > 5000, "{c:?}");
        assert!(c.disagree * 1000 <= c.compared * 5, "{filter:?}: {c:?}");
        // lit regions are lit exactly (no acne, no leak of the filter)
        assert_eq!(c.lit_error, 0.0, "{filter:?}: {c:?}");
    }
}

#[test]
fn a_spot_lights_shadow_matches_the_ray_cast() {
    let Some(mut r) = renderer() else { return };
    let light = spot();
    let mut s = scene(light, ShadowSettings::default());
    let img = r.render(&s, W, H).unwrap();
    assert_eq!(r.stats().shadow_maps, 1);
    let lit = render_unshadowed(&mut r, &mut s);
    // a spot map's texel grows with the distance: under 0.03 world units on this floor
    let c = compare(&s, (&img, &lit), &light, 0.12);
    println!("spot: {c:?}");
    assert!(c.compared > 3000, "{c:?}");
    assert!(c.disagree * 1000 <= c.compared * 5, "{c:?}");
    assert_eq!(c.lit_error, 0.0, "{c:?}");
}

/// A caster drawn by a vertex shader casts where the program puts it: the box moved 1.5
/// along x by its vs_1_1 program shadows the floor as the ray cast of a box there does.
#[test]
fn a_vertex_shader_caster_casts_where_its_program_draws_it() {
    let Some(mut r) = renderer() else { return };
    let light = sun(35.0);
    let mut s = scene(light, ShadowSettings::default());
    let mut c = [[0.0f32; 4]; 96];
    c[8] = [1.5, 0.0, 0.0, 0.0];
    let bindings = engine::vs_asm::wgsl::VsBindings {
        world_view_projection: Some(0),
        ..Default::default()
    };
    let vs = "vs_1_1\ndcl_position v0\nadd r0, v0, c8\nm4x4 oPos, r0, c0\nmov oD0, c9\n";
    let program = s
        .programs
        .register_vertex_assembly("moved.vsh", vs, &c, bindings)
        .unwrap();
    let boxes: Vec<_> = s
        .world
        .query::<(engine::hecs::Entity, &ShadowFlags)>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    s.world.insert_one(boxes[0], program).unwrap();
    let img = r.render(&s, W, H).unwrap();
    assert_eq!(r.stats().shadow_maps, 1);
    // the reference: a plain box 1.5 along x
    let mut moved = scene(light, ShadowSettings::default());
    for (_, t) in moved
        .world
        .query_mut::<(&ShadowFlags, &mut engine::Transform)>()
    {
        t.world_from_object = engine::glam::Mat4::from_translation(Vec3::new(1.5, 0.5, 0.0));
    }
    let lit = render_unshadowed(&mut r, &mut moved);
    let band = texel_world(&ShadowSettings::default()) * 3.5;
    let c = compare(&moved, (&img, &lit), &light, band);
    println!("vs caster: {c:?}");
    assert!(
        c.compared > 5000 && c.disagree * 1000 <= c.compared * 5,
        "{c:?}"
    );
    assert_eq!(c.lit_error, 0.0, "{c:?}");
}

/// No acne: a floor lit at grazing angles down to 5 degrees with nothing above it draws
/// exactly what it draws without shadows.
#[test]
fn grazing_light_down_to_five_degrees_leaves_no_self_shadowed_pixel() {
    let Some(mut r) = renderer() else { return };
    for elevation in [5.0f32, 10.0, 30.0, 60.0, 90.0] {
        let light = sun(90.0 - elevation);
        let mut s = scene(light, ShadowSettings::default());
        // no box: only the floor casts (onto itself)
        let boxes: Vec<_> = s
            .world
            .query::<(engine::hecs::Entity, &ShadowFlags)>()
            .iter()
            .map(|(e, _)| e)
            .collect();
        for e in boxes {
            s.world.despawn(e).unwrap();
        }
        let img = r.render(&s, W, H).unwrap();
        assert_eq!(r.stats().shadow_maps, 1, "{elevation}");
        for l in s.world.query_mut::<&mut Light>() {
            l.casts_shadows = false;
        }
        let want = r.render(&s, W, H).unwrap();
        assert_eq!(
            scene_tests::max_lsb_diff(&img, &want, 4),
            0,
            "acne at {elevation} degrees"
        );
    }
}

/// Every light shadowed, nothing in shadow: per-vertex mode (the shadowed lights per
/// pixel) draws what per-pixel mode without shadows draws.
#[test]
fn with_every_light_shadowed_and_nothing_in_shadow_per_vertex_mode_is_per_pixel_mode() {
    let Some(mut r) = renderer() else { return };
    let mut s = Scene::new();
    s.states.cull_mode = engine::CullMode::None;
    s.states.specular_enable = true;
    s.world.spawn((camera(),));
    s.world.spawn((sun(20.0),));
    s.world.spawn((spot(),));
    floor(&mut s, 10.0, 2);
    for m in s.world.query_mut::<&mut Material>() {
        m.specular = Vec4::new(0.4, 0.4, 0.4, 1.0);
        m.power = 12.0;
    }
    s.states.lighting_mode = LightingMode::PerVertex;
    let mixed = r.render(&s, W, H).unwrap();
    assert_eq!(r.stats().shadow_maps, 2);
    for l in s.world.query_mut::<&mut Light>() {
        l.casts_shadows = false;
    }
    s.states.lighting_mode = LightingMode::PerPixel;
    let per_pixel = r.render(&s, W, H).unwrap();
    assert_eq!(r.stats().shadow_maps, 0);
    assert!(scene_tests::max_lsb_diff(&mixed, &per_pixel, 4) <= 1);
    s.states.lighting_mode = LightingMode::PerVertex;
    let per_vertex = r.render(&s, W, H).unwrap();
    // and per-vertex lighting itself is a different picture (the spot's cone)
    assert!(scene_tests::max_lsb_diff(&per_vertex, &per_pixel, 4) > 1);
}

/// In per-vertex mode a receiver that no light with a map reaches keeps D3D9's per-vertex
/// lighting exactly (its own pipeline, not the mixed one): a sphere far from the casting
/// spot, lit by a sun without a map, draws the same with and without the spot's map.
#[test]
fn a_receiver_no_shadowed_light_reaches_stays_per_vertex() {
    let Some(mut r) = renderer() else { return };
    let build = |casts: bool| {
        let mut s = Scene::new();
        s.world.spawn((Camera::look_at_perspective(
            Vec3::new(0.0, 6.0, -30.0),
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::Y,
            70f32.to_radians(),
            0.5,
            100.0,
        ),));
        let mut near_spot = spot();
        near_spot.position = Vec3::new(-14.0, 8.0, 0.0);
        near_spot.direction = Vec3::NEG_Y;
        near_spot.range = 8.0;
        near_spot.casts_shadows = casts;
        s.world.spawn((near_spot,));
        s.world
            .spawn((Light::directional(Vec3::new(0.4, -0.7, 0.5), Vec4::ONE),));
        let t = |x: f32| engine::Transform::from_translation(Vec3::new(x, 1.0, 0.0));
        let sphere = engine::Mesh::new(engine::primitives::uv_sphere(4.0, 8, 12));
        s.world.spawn((sphere.clone(), white(), t(-14.0)));
        s.world.spawn((sphere, white(), t(12.0)));
        s
    };
    let shadowed = r.render(&build(true), W, H).unwrap();
    assert_eq!(r.stats().shadow_maps, 1);
    let plain = r.render(&build(false), W, H).unwrap();
    let mut compared = 0;
    for y in 0..H {
        for x in W / 2..W {
            assert_eq!(
                shadowed.get_pixel(x, y),
                plain.get_pixel(x, y),
                "({x}, {y})"
            );
            compared += usize::from(plain.get_pixel(x, y).0[0] > 10);
        }
    }
    assert!(compared > 200, "{compared}");
}

/// A casting light that reaches no receiver is culled with its pass and its map; a scene
/// without casting lights draws no shadow pass; both draw what no shadows draw.
#[test]
fn culled_passes_and_scenes_without_casting_lights_cost_no_pass() {
    let Some(mut r) = renderer() else { return };
    let mut far_spot = spot();
    far_spot.position = Vec3::new(0.0, 6.0, 200.0);
    let s = scene(far_spot, ShadowSettings::default());
    r.keep_graph_dump(true);
    let img = r.render(&s, W, H).unwrap();
    assert_eq!(r.stats().shadow_maps, 0);
    assert!(!r.stats().passes.contains(&"shadow map"));
    let mut plain = scene(far_spot, ShadowSettings::default());
    for l in plain.world.query_mut::<&mut Light>() {
        l.casts_shadows = false;
    }
    let want = r.render(&plain, W, H).unwrap();
    assert_eq!(scene_tests::max_lsb_diff(&img, &want, 4), 0);
    assert!(!r.last_graph_dump().unwrap().contains("shadow map"));
    // a spot over the floor pointing up: receivers in range, no caster in its frustum
    let mut up = spot();
    up.position.y = 20.0;
    up.direction = Vec3::Y;
    let s = scene(up, ShadowSettings::default());
    r.render(&s, W, H).unwrap();
    assert_eq!(r.stats().shadow_maps, 0);
    assert!(!r.stats().passes.contains(&"shadow map"));
}

/// A pan of the main camera by whole pixels of an orthographic top view over a tiled
/// floor (the visible tiles change, so the fit moves): the shadow factor at each world
/// point is identical in both frames.
#[test]
fn a_camera_pan_leaves_the_directional_shadow_in_place() {
    let Some(mut r) = renderer() else { return };
    let mut s = Scene::new();
    s.states.cull_mode = engine::CullMode::None;
    s.states.lighting_mode = LightingMode::PerPixel;
    s.world.spawn((sun(30.0),));
    floor(&mut s, 16.0, 16);
    boxed(&mut s, 0.0, 0.0);
    boxed(&mut s, 2.0, 1.0);
    let pixel = 6.0 / H as f32;
    let top = |x: f32| {
        Camera::look_at(
            Vec3::new(x, 10.0, 0.0),
            Vec3::new(x, 0.0, 0.0),
            Vec3::Z,
            engine::Projection::Orthographic {
                height: 6.0,
                near: 1.0,
                far: 20.0,
            },
        )
    };
    let cam = s.world.spawn((top(0.0),));
    // a pan that moves the fit (the visible tiles change) and keeps its extent step
    let planned = |x: f32| {
        let p = engine::render::shadow::plan::plan(
            &s,
            &top(x),
            W as f32 / H as f32,
            &ShadowSettings::default(),
        );
        (p[0].camera.origin, p[0].camera.projection)
    };
    let start = planned(0.0);
    let shift = (1..100)
        .find(|&k| {
            let (origin, projection) = planned(k as f32 * pixel);
            origin != start.0 && projection == start.1
        })
        .expect("a pan that moves the fit within one extent step");
    let mut frames = Vec::new();
    for x in [0.0, shift as f32 * pixel] {
        s.world.insert_one(cam, top(x)).unwrap();
        let shadowed = r.render(&s, W, H).unwrap();
        assert_eq!(r.stats().shadow_maps, 1);
        for l in s.world.query_mut::<&mut Light>() {
            l.casts_shadows = false;
        }
        let lit = r.render(&s, W, H).unwrap();
        for l in s.world.query_mut::<&mut Light>() {
            l.casts_shadows = true;
        }
        frames.push((shadowed, lit));
    }
    let ((a, a_lit), (b, b_lit)) = (&frames[0], &frames[1]);
    // where both frames show the same lit surface (the pan's own rasterisation, f32
    // rounding of the moved camera, aside), the shadow is the same
    let (mut compared, mut shadowed, mut differ) = (0, 0, 0);
    for y in 0..H {
        for x in shift..W {
            if a_lit.get_pixel(x, y) != b_lit.get_pixel(x - shift, y) {
                continue;
            }
            compared += 1;
            shadowed += usize::from(a.get_pixel(x, y) != a_lit.get_pixel(x, y));
            differ += usize::from(a.get_pixel(x, y) != b.get_pixel(x - shift, y));
        }
    }
    println!("pan of {shift} px: {compared} compared, {shadowed} shadowed, {differ} differ");
    assert!(compared > 10_000 && shadowed > 500, "{compared} {shadowed}");
    assert_eq!(differ, 0, "{differ} pixels' shadow moved with the camera");
}

#[test]
fn shadow_settings_out_of_range_are_errors_naming_the_field() {
    let src = "(camera: LookAt(eye: (0.0, 2.0, -4.0), target: (0.0, 0.0, 0.0), fov_y_deg: 50.0), \
               states: (shadows: (map_size: 9000)), objects: [])";
    let e = engine::load_scene_str(src, "s.ron")
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("s.ron:1:") && e.contains("states.shadows.map_size"),
        "{e}"
    );
    let warned = engine::load_scene_str(
        "(camera: LookAt(eye: (0.0, 2.0, -4.0), target: (0.0, 0.0, 0.0), fov_y_deg: 50.0), \
         lights: [(kind: Point, range: 5.0, casts_shadows: true)], objects: [])",
        "p.ron",
    )
    .unwrap();
    assert!(warned
        .warnings
        .iter()
        .any(|w| w.field == "lights[0].casts_shadows"));
}

/// The f64 ray cast's triangle test by hand (no GPU): the triangle (0,1,0), (2,1,0),
/// (0,1,2) above rays going up from (x, 0, z) gives u = x/2, v = z/2, t = 1 and a
/// determinant of 4 (not 1, so a dropped `1 / det` shows). The triangle is closed (its
/// edges count) and the segment open (a hit exactly at either end does not), all in
/// dyadic values, exact in f64.
#[test]
fn the_reference_ray_cast_counts_a_triangle_s_edges_but_not_the_segment_s_ends() {
    use engine::glam::DVec3;
    use engine::reference::shadow::hit;
    let tri = [
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(2.0, 1.0, 0.0),
        DVec3::new(0.0, 1.0, 2.0),
    ];
    let up = |x: f64, z: f64, ends: (f64, f64)| hit(DVec3::new(x, 0.0, z), DVec3::Y, ends, &tri);
    let open = (0.0, 2.0);
    for (x, z, want) in [
        (0.5, 0.5, Some(1.0)), // inside
        (1.0, 0.0, Some(1.0)), // on the edge v = 0
        (0.0, 1.0, Some(1.0)), // on the edge u = 0
        (1.0, 1.0, Some(1.0)), // on the edge u + v = 1
        (0.5, 1.4, Some(1.0)), // u + v = 0.95: inside only with v = (s x e1) . dir / det
        (1.5, 1.0, None),      // u + v = 1.25
        (-0.5, 0.5, None),     // u < 0
    ] {
        assert_eq!(up(x, z, open), want, "ray from ({x}, 0, {z})");
    }
    assert_eq!(up(0.5, 0.5, (1.0, 2.0)), None, "a hit at t_min");
    assert_eq!(up(0.5, 0.5, (0.0, 1.0)), None, "a hit at t_max");
}

/// Casters are the meshes whose `ShadowFlags` cast, less pre-transformed and point
/// meshes (by hand: four one-triangle meshes, only the first counts).
#[test]
fn the_reference_casters_are_the_casting_transformed_triangle_meshes() {
    use engine::{Mesh, MeshData, Vertex};
    let triangle = || {
        let v = |x: f32| Vertex::new(Vec3::new(x, 0.0, 1.0), Vec3::Z);
        MeshData::new(vec![v(0.0), v(1.0), v(2.0)], vec![0, 1, 2], false, false)
    };
    let no_cast = ShadowFlags {
        casts_shadow: false,
        receives_shadow: true,
    };
    let mut scene = Scene::new();
    scene.world.spawn((Mesh::new(triangle()),));
    scene.world.spawn((Mesh::new(triangle()), no_cast));
    for pretransformed in [true, false] {
        let mut data = triangle();
        data.pretransformed = pretransformed;
        data.points = !pretransformed;
        scene.world.spawn((Mesh::new(data), ShadowFlags::default()));
    }
    let casters = engine::reference::shadow::caster_triangles(&scene);
    assert_eq!(casters.len(), 1, "{casters:?}");
}

/// A spot light's segment runs from the point to the light and no further: with the light
/// 2 above the point, a caster 1 above shadows it and one 3 above (beyond the light) does
/// not (by hand, no GPU).
#[test]
fn the_reference_spot_segment_ends_at_the_light() {
    use engine::glam::DVec3;
    use engine::reference::shadow::shadow_factor;
    let at = |y: f64| {
        [
            DVec3::new(-1.0, y, -1.0),
            DVec3::new(1.0, y, -1.0),
            DVec3::new(0.0, y, 1.0),
        ]
    };
    let light = Light::spot(
        Vec3::new(0.0, 2.0, 0.0),
        Vec3::NEG_Y,
        Vec4::ONE,
        10.0,
        [1.0, 0.0, 0.0],
        0.5,
        1.0,
        1.0,
    );
    assert_eq!(shadow_factor(DVec3::ZERO, &light, &[at(1.0)], 1e-6), 0.0);
    assert_eq!(shadow_factor(DVec3::ZERO, &light, &[at(3.0)], 1e-6), 1.0);
}

/// Shadow maps are checked against the device's limits before anything is allocated: on
/// a device lowered to 256 texels per side and 2 array layers, two maps of 256 render
/// (exactly at both limits), a third spot light (4 layers, the array grows by powers of
/// two) and a map of 512 are errors that name the maps and the limits.
#[test]
fn shadow_maps_past_the_device_limits_are_errors_before_allocating() {
    let Some(gpu) = renderer().map(|r| r.gpu) else {
        return;
    };
    let mut limits = gpu.adapter.limits();
    limits.max_texture_dimension_2d = 256;
    limits.max_texture_array_layers = 2;
    let gpu = engine::GpuContext::from_adapter_with_limits(gpu.adapter.clone(), limits).unwrap();
    let mut r = engine::Renderer::new(gpu);
    let scene_with = |lights: usize, map_size: u32| {
        let settings = ShadowSettings {
            map_size,
            ..ShadowSettings::default()
        };
        let mut s = scene(spot(), settings);
        for _ in 1..lights {
            s.world.spawn((spot(),));
        }
        s
    };
    r.render(&scene_with(2, 256), 64, 64).unwrap();
    let e = r
        .render(&scene_with(3, 256), 64, 64)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("4 shadow maps of 256 x 256") && e.contains("2 layers"),
        "{e}"
    );
    let e = r
        .render(&scene_with(1, 512), 64, 64)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("of 512 x 512") && e.contains("max 256 texels"),
        "{e}"
    );
}
