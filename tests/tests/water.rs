//! The water programs on the GPU: each sin/cos mode's error bound (measured on the GPU's
//! own outputs), Ripple.vsh against its f64 reference, the d = 0 vertex, stability at
//! t = 1e6 s and 1e6 units from the origin, and culling bounds that include the waves.

use engine::glam::{DVec3, Mat4, Vec2, Vec3, Vec4};
use engine::reference::water::{ripple_vertex, water_surface};
use engine::{
    primitives, Camera, Light, LightKind, Material, Mesh, RenderOptions, Scene, ShaderProgram,
    SinCos, Transform, WaterWaves, WaveSource,
};
use scene_tests::renderer;

fn camera(eye: Vec3, target: Vec3) -> Camera {
    Camera::look_at_perspective(eye, target, Vec3::Y, 50f32.to_radians(), 0.1, 100.0)
}

fn ripple_scene(time: f64, mode: SinCos) -> (Scene, hecs::Entity) {
    let mut scene = Scene::new();
    scene.time.seconds = time;
    scene
        .world
        .spawn((camera(Vec3::new(0.0, 2.0, -2.5), Vec3::ZERO),));
    let e = scene.world.spawn((
        Mesh::new(primitives::ripple_grid(64, 2.0)),
        ShaderProgram::RIPPLE,
        mode,
        Transform::default(),
    ));
    (scene, e)
}

/// (sin, cos) error bounds for the largest |theta| a probe saw.
type SinCosBound = fn(f64) -> (f64, f64);

#[test]
fn every_sincos_mode_meets_its_bound_on_the_gpu() {
    let Some(mut r) = renderer() else { return };
    // d reaches sqrt(2): theta = d * 9 sweeps 0 .. 12.7 (the wrap is exercised twice).
    // Bounds, measured on lavapipe then given a stated margin:
    // - SeedTaylor: the series' own error on [-pi, pi) (0.0752 sin, 0.211 cos), exact.
    // - RangeReduced: measured 3.4e-7 at every time; 1e-6 (3x). A wrong reduction
    //   constant costs 8e-8 at small theta and 2.4e-5 at |theta| ~ 990.
    // - Native: the GPU's sin/cos on the wrapped angle (measured 1.1e-6) plus the f32 wrap,
    //   whose error grows with |theta| (one rounding of theta, ~|theta| * 2^-24, scaled
    //   through (theta + pi) / 2pi and back; measured 0.6 |theta| eps at t = 700):
    //   2e-6 + 1.5 |theta|max eps.
    let bounds: [(SinCos, SinCosBound); 3] = [
        (SinCos::SeedTaylor, |_| (0.0753, 0.2116)),
        (SinCos::RangeReduced, |_| (1e-6, 1e-6)),
        (SinCos::Native, |t| {
            let b = 2e-6 + 1.5 * t * f32::EPSILON as f64;
            (b, b)
        }),
    ];
    // t = 100 and 700 sweep theta to 141 and 990: a wrong reduction constant that costs
    // 8e-8 at small theta grows with q and shows there.
    for ((mode, bound), time) in bounds
        .into_iter()
        .flat_map(|b| [(b, 9.0), (b, 100.0), (b, 700.0)])
    {
        let (scene, e) = ripple_scene(time, mode);
        let out = r.probe_vertices(&scene, e).unwrap();
        let (mut es, mut ec) = (0.0f64, 0.0f64);
        for v in &out {
            let theta = v.color1.w as f64;
            es = es.max((v.color1.y as f64 - theta.sin()).abs());
            ec = ec.max((v.color1.z as f64 - theta.cos()).abs());
            assert!(
                v.color0.is_finite() && v.color1.is_finite(),
                "{mode:?}: NaN/inf"
            );
        }
        let max_theta = out.iter().map(|v| v.color1.w.abs()).fold(0.0, f32::max);
        println!(
            "{mode:?} t = {time}: max sin error {es:.3e}, cos {ec:.3e} over {} vertices \
             (|theta| up to {max_theta:.0})",
            out.len()
        );
        let (sin_bound, cos_bound) = bound(max_theta as f64);
        assert!(
            es <= sin_bound && ec <= cos_bound,
            "{mode:?} t = {time}: {es:e} {ec:e} (bounds {sin_bound:e} {cos_bound:e})"
        );
    }
}

#[test]
fn ripple_matches_its_f64_reference_and_d0_is_finite() {
    let Some(mut r) = renderer() else { return };
    let (scene, e) = ripple_scene(12.0, SinCos::SeedTaylor);
    let out = r.probe_vertices(&scene, e).unwrap();
    let mesh = scene.world.get::<&Mesh>(e).unwrap().clone();
    let (mut eh, mut ec) = (0.0f64, 0.0f64);
    let mut saw_centre = false;
    for (v, vtx) in out.iter().zip(&mesh.vertices) {
        let (x, z) = (vtx.position.x as f64, vtx.position.y as f64);
        let (height, colour, _) = ripple_vertex(x, z, 12.0, false);
        eh = eh.max((v.color1.x as f64 - height).abs());
        ec = ec.max((v.color0.x as f64 - colour.clamp(0.0, 1.0)).abs());
        if x == 0.0 && z == 0.0 {
            saw_centre = true;
            // d = 0: rsq(0) = FLT_MAX, so theta = 0, sin 0, cos 1, colour 0
            assert_eq!(v.color1.w, 0.0);
            assert_eq!(v.color0.x, 0.0);
        }
    }
    println!("Ripple.vsh vs f64 seed reference: height {eh:.2e}, colour {ec:.2e}");
    assert!(saw_centre, "the grid has its d = 0 vertex");
    // f32 theta = d * t carries ~1e-6 relative error; the series' slope is <= ~3 near pi.
    assert!(eh <= 1e-5 && ec <= 1e-4, "{eh:e} {ec:e}");
}

fn water_scene(time: f64, mode: SinCos, offset: Vec3) -> (Scene, hecs::Entity) {
    let mut scene = Scene::new();
    scene.time.seconds = time;
    scene.states.ambient = Vec4::splat(0.1);
    scene.states.specular_enable = true;
    scene
        .world
        .spawn((camera(offset + Vec3::new(0.0, 3.0, -5.0), offset),));
    scene.world.spawn((Light {
        kind: LightKind::Point,
        diffuse: Vec4::ONE,
        specular: Vec4::ONE,
        position: offset + Vec3::new(1.0, 2.0, 0.0),
        range: 20.0,
        attenuation0: 1.0,
        ..Default::default()
    },));
    let mut waves = WaterWaves::default();
    waves.add(WaveSource {
        position: Vec2::new(0.0, 0.0),
        amplitude: 0.15,
        wavenumber: 5.0,
        angular_frequency: 3.7,
        temporal_damping: 0.0, // keeps its amplitude at t = 1e6
        ..Default::default()
    });
    waves.add(WaveSource {
        position: Vec2::new(0.0, 0.0), // on a vertex: the d = 0 case
        amplitude: 0.05,
        wavenumber: 9.0,
        angular_frequency: 6.1,
        phase: 0.4,
        temporal_damping: 0.0,
        ..Default::default()
    });
    let e = scene.world.spawn((
        Mesh::new(primitives::water_grid(32, 6.0)),
        ShaderProgram::WATER,
        mode,
        waves,
        Material {
            diffuse: Vec4::new(0.2, 0.4, 0.7, 1.0),
            ambient: Vec4::ONE,
            specular: Vec4::ONE,
            power: 30.0,
            ..Default::default()
        },
        Transform::from_translation(offset),
    ));
    (scene, e)
}

/// Max height and normal error of the GPU's displaced vertices against the exact surface.
fn surface_error(r: &mut engine::Renderer, scene: &Scene, e: hecs::Entity) -> (f64, f64) {
    let out = r.probe_vertices(scene, e).unwrap();
    let mesh = scene.world.get::<&Mesh>(e).unwrap().clone();
    let waves = scene.world.get::<&WaterWaves>(e).unwrap().clone();
    let (mut eh, mut en) = (0.0f64, 0.0f64);
    for (v, vtx) in out.iter().zip(&mesh.vertices) {
        assert!(
            v.color0.is_finite() && v.color1.is_finite(),
            "NaN/inf output"
        );
        let (p, n) = water_surface(&waves, scene.time.seconds, vtx.position.as_dvec3(), true);
        eh = eh.max((v.color1.x as f64 - p.y).abs());
        let gpu_n = DVec3::new(v.color1.y as f64, v.color1.z as f64, v.color1.w as f64);
        en = en.max((gpu_n - n).abs().max_element());
    }
    (eh, en)
}

#[test]
fn water_is_as_accurate_at_a_million_seconds_as_at_one() {
    let Some(mut r) = renderer() else { return };
    for mode in [SinCos::RangeReduced, SinCos::Native] {
        let (s1, e1) = water_scene(1.0, mode, Vec3::ZERO);
        let (h1, n1) = surface_error(&mut r, &s1, e1);
        let (s6, e6) = water_scene(1e6, mode, Vec3::ZERO);
        let (h6, n6) = surface_error(&mut r, &s6, e6);
        println!("{mode:?}: t = 1 s: height {h1:.2e}, normal {n1:.2e}; t = 1e6 s: height {h6:.2e}, normal {n6:.2e}");
        // The bound at t = 1 for this mode (amplitude 0.2 x sin/cos error, slope x k):
        let (hb, nb) = if mode == SinCos::RangeReduced {
            (2e-6, 2e-5)
        } else {
            (2e-4, 2e-3)
        };
        assert!(h1 <= hb && n1 <= nb, "{mode:?} t=1: {h1:e} {n1:e}");
        assert!(h6 <= hb && n6 <= nb, "{mode:?} t=1e6: {h6:e} {n6:e}");
    }
}

#[test]
fn water_a_million_units_from_the_origin_does_not_jitter() {
    let Some(mut r) = renderer() else { return };
    let (near, _) = water_scene(2.0, SinCos::RangeReduced, Vec3::ZERO);
    let (far, _) = water_scene(2.0, SinCos::RangeReduced, Vec3::new(1e6, 0.0, -1e6));
    let a = r.render(&near, 160, 120).unwrap();
    let b = r.render(&far, 160, 120).unwrap();
    let worst = scene_tests::max_lsb_diff(&a, &b, 3);
    let lit = a.pixels().filter(|p| p.0[2] > 40).count();
    println!("1e6 units out: max diff {worst} LSB over {lit} water pixels");
    assert!(lit > 2000);
    assert!(worst <= 1, "{worst} LSB");
}

#[test]
fn culling_bounds_include_the_wave_amplitude() {
    let Some(mut r) = renderer() else { return };
    // Camera looks along +z; the flat grid lies just below the frustum's bottom plane.
    let build = |amplitude: f32| {
        let mut scene = Scene::new();
        scene
            .world
            .spawn((camera(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0)),));
        let mut waves = WaterWaves::default();
        waves.add(WaveSource {
            amplitude,
            temporal_damping: 0.0,
            ..Default::default()
        });
        scene.world.spawn((
            Mesh::new(primitives::water_grid(8, 2.0)),
            ShaderProgram::WATER,
            waves,
            Material::default(),
            Transform {
                world_from_object: Mat4::from_translation(Vec3::new(0.0, -7.0, 10.0)),
            },
        ));
        scene
    };
    r.options = RenderOptions::OPTIMISED;
    r.render(&build(0.0), 64, 64).unwrap();
    assert_eq!(r.stats().frustum_culled, 1, "flat: outside");
    r.render(&build(1.5), 64, 64).unwrap();
    assert_eq!(
        r.stats().frustum_culled,
        0,
        "waves may reach into view: drawn"
    );
}

/// Regression: the wave array did not grow (its "grew" flag was never set), so a water
/// entity with `WaterWaves::MAX_SOURCES` sources (1024 bytes into a 512-byte buffer) failed
/// to render. Now every storage array grows through one type; check the full array is
/// uploaded by comparing the displaced surface with the exact one, on one renderer that
/// first drew a scene with two sources.
#[test]
fn water_with_the_most_sources_renders_exactly() {
    let Some(mut r) = renderer() else { return };
    let (small, _) = water_scene(1.0, SinCos::RangeReduced, Vec3::ZERO);
    r.render(&small, 160, 120).unwrap();
    let (mut scene, e) = water_scene(1.0, SinCos::RangeReduced, Vec3::ZERO);
    {
        let mut waves = scene.world.get::<&mut WaterWaves>(e).unwrap();
        for i in 0..WaterWaves::MAX_SOURCES {
            let t = i as f32 / WaterWaves::MAX_SOURCES as f32;
            waves.add(WaveSource {
                position: Vec2::new(3.0 * (6.3 * t).cos(), 3.0 * (6.3 * t).sin()),
                amplitude: 0.01,
                wavenumber: 2.0 + 6.0 * t,
                angular_frequency: 1.0 + 4.0 * t,
                phase: t,
                temporal_damping: 0.0,
                ..Default::default()
            });
        }
        assert_eq!(waves.sources.len(), WaterWaves::MAX_SOURCES);
    }
    // a second water entity: 64 sources in the frame's array
    let waves: WaterWaves = (*scene.world.get::<&WaterWaves>(e).unwrap()).clone();
    let second = {
        (
            Mesh::new(primitives::water_grid(8, 2.0)),
            ShaderProgram::WATER,
            SinCos::RangeReduced,
            waves,
            Transform::from_translation(Vec3::new(4.0, 0.0, 0.0)),
        )
    };
    scene.world.spawn(second);
    let img = r.render(&scene, 160, 120).unwrap();
    assert!(img.pixels().any(|p| p.0[2] > 40), "the water is drawn");
    let (h, n) = surface_error(&mut r, &scene, e);
    println!(
        "{} sources: height {h:.2e}, normal {n:.2e}",
        WaterWaves::MAX_SOURCES
    );
    // The range-reduced bound of the two-source scene (2e-6 height for amplitudes summing
    // to 0.2, 2e-5 normal for amplitude x wavenumber summing to 1.2) scaled to these sums:
    // heights add 32 x 0.01, slopes 32 x 0.01 x (2..8).
    let (sum_a, sum_ak) = (0.32, 0.01 * (2.0 + 8.0) / 2.0 * 32.0);
    assert!(h <= 2e-6 * sum_a / 0.2, "height {h:e}");
    assert!(n <= 2e-5 * sum_ak / 1.2, "normal {n:e}");
    // a list a game filled past the limit (8 older, 20x taller sources in front): the GPU
    // and the reference both draw the newest 32 (`WaterWaves::drawn`), so the same bound
    {
        let mut waves = scene.world.get::<&mut WaterWaves>(e).unwrap();
        let old = WaveSource {
            amplitude: 0.2,
            temporal_damping: 0.0,
            ..Default::default()
        };
        waves.sources.splice(0..0, [old; 8]);
        assert_eq!(waves.sources.len(), WaterWaves::MAX_SOURCES + 8);
    }
    let (h, n) = surface_error(&mut r, &scene, e);
    assert!(h <= 2e-6 * sum_a / 0.2, "over-full list: height {h:e}");
    assert!(n <= 2e-5 * sum_ak / 1.2, "over-full list: normal {n:e}");
}

#[test]
fn a_damped_late_wave_has_the_closed_form_height() {
    // One source with both dampings, started at t = 2 and seen at t = 3.5, against the
    // formula written out here (not the reference's code):
    // h = A exp(-sd d - td age) sin(k d - w age + phase), age = t - start.
    let Some(mut r) = renderer() else { return };
    let (scene, e) = water_scene(3.5, SinCos::RangeReduced, Vec3::ZERO);
    let (a, k, w, phase, sd, td, start) = (0.15, 5.0, 3.7, 0.3, 0.4, 0.5, 2.0);
    let mut waves = WaterWaves::default();
    waves.add(WaveSource {
        position: Vec2::new(0.5, -0.25),
        amplitude: a as f32,
        wavenumber: k as f32,
        angular_frequency: w as f32,
        phase: phase as f32,
        spatial_damping: sd as f32,
        temporal_damping: td as f32,
        start_time: start,
    });
    *scene.world.get::<&mut WaterWaves>(e).unwrap() = waves;
    let out = r.probe_vertices(&scene, e).unwrap();
    let mesh = scene.world.get::<&Mesh>(e).unwrap().clone();
    assert_eq!(out.len(), mesh.vertices.len());
    let age: f64 = 3.5 - start;
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for (v, vtx) in out.iter().zip(&mesh.vertices) {
        let (x, z) = (vtx.position.x as f64 - 0.5, vtx.position.z as f64 + 0.25);
        let d = (x * x + z * z).sqrt();
        let h = a * (-sd * d - td * age).exp() * (k * d - w * age + phase).sin();
        worst = worst.max((v.color1.x as f64 - h).abs());
        peak = peak.max(h.abs());
    }
    println!(
        "damped wave: max |gpu - closed form| {worst:.2e} over {} vertices (peak {peak:.3})",
        out.len()
    );
    // the damping is visible: the peak is below exp(-td age) = 0.47 of the amplitude
    assert!(peak < a * (-td * age).exp() + 1e-6 && peak > 0.02, "{peak}");
    // measured 3.5e-8 (f32 evaluation of A e^x sin(y) with the 3.4e-7 sin error scaled by
    // A e^x <= 0.07); 2e-7 leaves 6x
    assert!(worst <= 2e-7, "{worst:e}");
}

/// At a source's centre (d = 0) the cone of k d has no gradient: the f64 surface leaves
/// that source out of the normal (straight up with one source) and keeps its height,
/// A sin(phase) at age 0, rather than dividing by d = 0.
#[test]
fn the_reference_surface_at_a_source_centre_is_finite() {
    let mut waves = WaterWaves::default();
    waves.add(WaveSource {
        position: Vec2::new(0.5, -0.25),
        amplitude: 0.25,
        phase: 0.5,
        start_time: 1.0,
        ..Default::default()
    });
    let (p, n) = water_surface(&waves, 1.0, DVec3::new(0.5, 0.0, -0.25), true);
    assert_eq!(n, DVec3::Y);
    assert!((p.y - 0.25 * 0.5f64.sin()).abs() < 1e-12, "{p:?}");
}

/// The f64 reference's surface (`water_surface`, no GPU) for one source with both
/// dampings, started at t = 2 and seen at t = 3.5, against the same formula written out:
/// h = A exp(-sd d - td age) sin(k d - w age + phase), age = t - start. Both in f64 from
/// the source's f32 parameters, so rounding only (~1e-17 here); 1e-12 is that with room.
#[test]
fn the_reference_surface_of_a_damped_late_wave_has_the_closed_form_height() {
    let source = WaveSource {
        position: Vec2::new(0.5, -0.25),
        amplitude: 0.15,
        wavenumber: 5.0,
        angular_frequency: 3.7,
        phase: 0.3,
        spatial_damping: 0.4,
        temporal_damping: 0.5,
        start_time: 2.0,
    };
    let mut waves = WaterWaves::default();
    waves.add(source);
    let f = |x: f32| x as f64;
    let age = 3.5 - source.start_time;
    let mut compared = 0;
    for i in 0..=20 {
        let p = DVec3::new(-1.0 + 0.1 * i as f64, 0.0, 0.3 - 0.05 * i as f64);
        let (x, z) = (p.x - 0.5, p.z + 0.25);
        let d = (x * x + z * z).sqrt();
        let h = f(source.amplitude)
            * (-f(source.spatial_damping) * d - f(source.temporal_damping) * age).exp()
            * (f(source.wavenumber) * d - f(source.angular_frequency) * age + f(source.phase))
                .sin();
        let (surface, _) = water_surface(&waves, 3.5, p, true);
        assert!(
            (surface.y - h).abs() <= 1e-12,
            "at {p:?}: {} vs {h}",
            surface.y
        );
        compared += usize::from(h.abs() > 1e-3);
    }
    assert!(
        compared > 10,
        "only {compared} points off the zero crossings"
    );
}
