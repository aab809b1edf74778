//! Fog against its f64 mirror (`engine::reference::fog`) through float readback: the
//! G-buffer's sixth pass holds the fogged colour and the fog factor the pixel applied, its
//! first pass the camera-space position it came from. A floor receding from 1 to 60 units
//! under a perspective camera (table fog from w) and an orthographic one (table fog from the
//! depth z), every table mode; vertex LINEAR fog (linear in |z|, so its interpolated factor
//! is the factor of the interpolated z away from the clamp).
//!
//! Bound 1e-4 on the factor and the colour: the fog coordinate carries the f32
//! interpolation's relative error (about 2^-20 of the coordinate: 6e-5 of 60 units, 1e-6 of
//! a depth) times the factor's slope (density 0.05 and 1/40 per unit from w; density 3 and
//! 2 per depth unit from z): below 1e-5.

use engine::glam::{Vec3, Vec4};
use engine::reference::fog::{apply_fog, fog_factor};
use engine::{Camera, FogMode, Mesh, MeshData, Projection, RenderStates, Scene, Vertex};
use scene_tests::renderer;

const W: u32 = 160;
const H: u32 = 120;
const BOUND: f64 = 1e-4;

fn floor_scene(states: RenderStates, projection: Projection) -> Scene {
    let mut s = Scene::new();
    s.clear_color = Vec4::new(0.0, 0.0, 0.0, 1.0);
    s.states = states;
    s.world.spawn((Camera::look_at(
        Vec3::new(0.0, 2.0, 0.0),
        Vec3::new(0.0, 0.5, 10.0),
        Vec3::Y,
        projection,
    ),));
    let v = |x: f32, z: f32, c: Vec4| Vertex {
        color1: c,
        ..Vertex::new(Vec3::new(x, 0.0, z), Vec3::ZERO)
    };
    let red = Vec4::new(0.9, 0.3, 0.1, 1.0);
    let blue = Vec4::new(0.1, 0.4, 0.8, 0.5);
    let vertices = vec![
        v(-30.0, 1.0, red),
        v(-30.0, 60.0, blue),
        v(30.0, 1.0, red),
        v(30.0, 60.0, blue),
    ];
    let mesh = MeshData::new(vertices, engine::mesh::strip_to_list(4), true, false);
    s.world.spawn((Mesh::new(mesh),));
    s
}

fn check(states: RenderStates, projection: Projection, table: bool, case: &str) -> usize {
    let Some(mut r) = renderer() else { return 0 };
    let scene = floor_scene(states, projection);
    let g = r.gbuffer(&scene, W, H).unwrap();
    let camera = Camera::active(&scene.world).unwrap();
    let clip_from_view = camera.clip_from_view(W as f32 / H as f32).as_dmat4();
    let (mut n, mut worst) = (0, 0.0f64);
    let mode = if table {
        states.fog_table_mode
    } else {
        states.fog_vertex_mode
    };
    let from_w = matches!(projection, Projection::Perspective { .. });
    for p in 0..(W * H) as usize {
        if g.entity[p].is_none() {
            continue;
        }
        let eye = g.view_position[p].as_dvec3();
        let clip = clip_from_view * eye.extend(1.0);
        let d = match (table, from_w) {
            (true, true) => clip.w,
            (true, false) => clip.z / clip.w,
            (false, _) => eye.z.abs(),
        };
        let f = fog_factor(&states, mode, d, table);
        let pre = g.lit0[p]
            .as_dvec4()
            .clamp(engine::glam::DVec4::ZERO, engine::glam::DVec4::ONE);
        let want = apply_fog(&states, pre, f);
        let err_f = (f64::from(g.fog[p]) - f).abs();
        let err_c = (g.output[p].as_dvec4() - want).abs().max_element();
        worst = worst.max(err_f).max(err_c);
        assert!(
            err_f <= BOUND && err_c <= BOUND,
            "{case}: pixel {p}: fog {} vs f64 {f}, colour {:?} vs {want:?}",
            g.fog[p],
            g.output[p]
        );
        n += 1;
    }
    println!("{case}: {n} pixels, worst {worst:.2e}");
    assert!(n > (W * H / 3) as usize, "{case}: {n} pixels");
    n
}

fn states(vertex: FogMode, table: FogMode) -> RenderStates {
    RenderStates {
        lighting: false,
        cull_mode: engine::CullMode::None,
        fog_enable: true,
        fog_color: Vec4::new(0.3, 0.35, 0.5, 1.0),
        fog_vertex_mode: vertex,
        fog_table_mode: table,
        fog_start: 5.0,
        fog_end: 45.0,
        fog_density: 0.05,
        ..RenderStates::default()
    }
}

#[test]
fn table_fog_from_w_and_z_matches_f64_in_every_mode() {
    let perspective = Projection::Perspective {
        fov_y: 1.0,
        near: 0.5,
        far: 100.0,
    };
    let ortho = Projection::Orthographic {
        height: 8.0,
        near: 0.5,
        far: 100.0,
    };
    for mode in [FogMode::Exp, FogMode::Exp2, FogMode::Linear] {
        check(
            states(FogMode::None, mode),
            perspective,
            true,
            &format!("table {mode:?} from w"),
        );
        // from z: depth units, start and end in 0..1
        let mut s = states(FogMode::None, mode);
        (s.fog_start, s.fog_end, s.fog_density) = (0.1, 0.6, 3.0);
        check(s, ortho, true, &format!("table {mode:?} from z"));
    }
}

#[test]
fn vertex_linear_fog_matches_f64() {
    let perspective = Projection::Perspective {
        fov_y: 1.0,
        near: 0.5,
        far: 100.0,
    };
    let mut s = states(FogMode::Linear, FogMode::None);
    (s.fog_start, s.fog_end) = (-20.0, 80.0);
    check(s, perspective, false, "vertex LINEAR");
}

/// FOGENABLE with both modes NONE under LIGHTING: the factor is the vertex's own specular
/// alpha (Wine: the specular attribute; DXVK: `in_Color1.w`), not the lit specular colour,
/// per vertex and per pixel alike; 8-bit images against the f64 raster within 1 LSB.
#[test]
fn specular_alpha_fog_with_lighting_on_reads_the_vertex_specular() {
    let Some(mut r) = renderer() else { return };
    for mode in [
        engine::LightingMode::PerVertex,
        engine::LightingMode::PerPixel,
    ] {
        let mut s = Scene::new();
        s.states.fog_enable = true;
        s.states.fog_color = Vec4::new(0.0, 1.0, 0.0, 1.0);
        s.states.ambient = Vec4::new(0.5, 0.5, 0.5, 1.0);
        s.states.lighting_mode = mode;
        s.states.cull_mode = engine::CullMode::None;
        s.world.spawn((Camera::look_at(
            Vec3::new(0.0, 0.0, -3.0),
            Vec3::ZERO,
            Vec3::Y,
            Projection::Perspective {
                fov_y: 1.0,
                near: 0.5,
                far: 100.0,
            },
        ),));
        let v = |x: f32, y: f32, a: f32| Vertex {
            color1: Vec4::new(1.0, 0.2, 0.1, 1.0),
            color2: Vec4::new(0.0, 0.0, 0.0, a),
            ..Vertex::new(Vec3::new(x, y, 0.0), Vec3::new(0.0, 0.0, -1.0))
        };
        let vertices = vec![
            v(-1.0, -1.0, 1.0),
            v(-1.0, 1.0, 1.0),
            v(1.0, -1.0, 0.0),
            v(1.0, 1.0, 0.0),
        ];
        let mesh = MeshData::new(vertices, engine::mesh::strip_to_list(4), true, true);
        s.world.spawn((Mesh::new(mesh),));
        let img = r.render(&s, W, H).unwrap();
        let diff = scene_tests::raster::rasterize(&s, W as usize, H as usize).compare(&img);
        assert!(
            diff.compared > 4000 && diff.max_lsb <= 1,
            "{mode:?}: {diff:?}"
        );
        // the left edge unfogged (the unlit black: no light, no material ambient), the
        // right edge fully fogged green
        let left = img.get_pixel(45, 60).0;
        let right = img.get_pixel(114, 60).0;
        assert!(left[1] < 40, "{mode:?}: {left:?}");
        assert!(right[1] > 200 && right[0] < 30, "{mode:?}: {right:?}");
    }
}

/// Pre-transformed (XYZRHW) vertices: table fog from the vertex z as given, interpolated
/// perspective-correct with weight rhw (z 0.1 at rhw 1 on the left, 0.9 at rhw 0.25 on
/// the right), and vertex fog from the specular alpha (1 to 0). The factor against the
/// analytic interpolation at each pixel's D3D9 centre (the same 1e-4 bound: f32
/// interpolation, slope 1), the 8-bit image against the f64 raster within 1 LSB.
#[test]
fn pretransformed_fog_reads_the_interpolated_vertex_z_or_specular_alpha() {
    let Some(mut r) = renderer() else { return };
    let (z0, r0, z1, r1) = (0.1f64, 1.0f64, 0.9f64, 0.25f64);
    let corner = |x: f32, y: f32| {
        let right = x > 0.0;
        engine::PretransformedVertex {
            position: Vec4::new(
                x,
                y,
                [z0, z1][right as usize] as f32,
                [r0, r1][right as usize] as f32,
            ),
            color1: Vec4::new(0.9, 0.3, 0.1, 1.0),
            color2: Vec4::new(0.0, 0.0, 0.0, if right { 0.0 } else { 1.0 }),
            ..Default::default()
        }
    };
    let (w, h) = (W as f32, H as f32);
    let quad = [
        corner(0.0, 0.0),
        corner(w, 0.0),
        corner(w, h),
        corner(0.0, h),
    ];
    for (vertex, table) in [
        (FogMode::None, FogMode::Linear),
        (FogMode::Linear, FogMode::None),
    ] {
        let mut s = Scene::new();
        s.states = RenderStates {
            fog_start: 0.0,
            fog_end: 1.0,
            ..states(vertex, table)
        };
        s.world.spawn((Camera::default(),));
        let mesh = MeshData::pretransformed(&quad, vec![0, 1, 2, 2, 3, 0], true, true);
        s.world.spawn((Mesh::new(mesh),));
        let g = r.gbuffer(&s, W, H).unwrap();
        let mut n = 0;
        let mut worst = 0.0f64;
        for p in 0..(W * H) as usize {
            if g.entity[p].is_none() {
                continue;
            }
            let (x, y) = (p as u32 % W, p as u32 / W);
            let t = f64::from(x) / f64::from(W);
            let persp =
                |a: f64, b: f64| ((1.0 - t) * a * r0 + t * b * r1) / ((1.0 - t) * r0 + t * r1);
            let want = if table == FogMode::Linear {
                1.0 - persp(z0, z1)
            } else {
                persp(1.0, 0.0)
            };
            let err = (f64::from(g.fog[p]) - want).abs();
            let bound = if y * W == x * H { 2e-4 } else { 1e-6 };
            assert!(
                err <= bound,
                "table {table:?}: ({x}, {y}): fog {} vs {want}",
                g.fog[p]
            );
            worst = worst.max(err);
            n += 1;
        }
        println!("table {table:?}: {n} pixels, worst {worst:.2e}");
        assert!(n > (W * H * 9 / 10) as usize, "{n} pixels");
        let img = r.render(&s, W, H).unwrap();
        let diff = scene_tests::raster::rasterize(&s, W as usize, H as usize).compare(&img);
        assert!(
            diff.compared > (W * H * 9 / 10) as usize && diff.max_lsb <= 1,
            "table {table:?}: {diff:?}"
        );
    }
}

/// LINEAR table fog with FOGSTART == FOGEND is a step (fog_special_test): unfogged before
/// the start, fogged from it on. At the step itself (a pre-transformed quad at z = 0.5
/// exactly, start = end = 0.5) the pixel is fogged; just before it (z = 0.4999) it is not.
#[test]
fn table_fog_with_start_equal_to_end_fogs_from_the_start_on() {
    let Some(mut r) = renderer() else { return };
    for (z, want_fog) in [(0.5f32, 0.0f32), (0.4999, 1.0)] {
        let corner = |x: f32, y: f32| engine::PretransformedVertex {
            position: Vec4::new(x, y, z, 1.0),
            color1: Vec4::new(0.9, 0.3, 0.1, 1.0),
            ..Default::default()
        };
        let (w, h) = (W as f32, H as f32);
        let quad = [
            corner(0.0, 0.0),
            corner(w, 0.0),
            corner(w, h),
            corner(0.0, h),
        ];
        let mut s = Scene::new();
        s.states = RenderStates {
            fog_start: 0.5,
            fog_end: 0.5,
            ..states(FogMode::None, FogMode::Linear)
        };
        s.world.spawn((Camera::default(),));
        let mesh = MeshData::pretransformed(&quad, vec![0, 1, 2, 2, 3, 0], true, false);
        s.world.spawn((Mesh::new(mesh),));
        let g = r.gbuffer(&s, W, H).unwrap();
        let covered: Vec<f32> = (0..(W * H) as usize)
            .filter(|&p| g.entity[p].is_some())
            .map(|p| g.fog[p])
            .collect();
        assert!(covered.len() > (W * H * 9 / 10) as usize);
        assert!(
            covered.iter().all(|&f| f == want_fog),
            "z = {z}: fog factors {:?}",
            &covered[..4]
        );
    }
}

/// The f64 reference's LINEAR factor with FOGSTART == FOGEND, against D3D9's step (Wine's
/// fog_special_test): table fog is 1 before the start and 0 from it on; vertex fog is 0
/// everywhere (the CPU's scale is 0, so the vertex factor is its clamped 0).
#[test]
fn the_reference_steps_table_fog_at_start_equal_to_end_and_zeroes_vertex_fog() {
    let states = RenderStates {
        fog_start: 0.5,
        fog_end: 0.5,
        ..states(FogMode::None, FogMode::Linear)
    };
    for (d, table, want) in [
        (0.25, true, 1.0),
        (0.4999, true, 1.0),
        (0.5, true, 0.0),
        (0.75, true, 0.0),
        (0.25, false, 0.0),
        (0.5, false, 0.0),
        (0.75, false, 0.0),
    ] {
        let f = fog_factor(&states, FogMode::Linear, d, table);
        assert_eq!(f, want, "d = {d}, table = {table}");
    }
}
