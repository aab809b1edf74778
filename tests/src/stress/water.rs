//! The water stage of the stress suite: times 0 to 1e9 s, random wave sources, grids up to
//! 1e7 units from the world origin.
//!
//! - Lit water (range-reduced and native sin/cos) against the exact f64 surface: height and
//!   object-space normal, each within a bound derived per vertex from the f32 path (the
//!   argument `k d + phase` rounded in f32, the mode's own sin/cos error, the envelope's
//!   `exp`, the sums). The phase is wrapped in f64 on the CPU, so the bound does not grow
//!   with time.
//! - Ripple.vsh (the seed's wrapped Taylor series, time as an f32) against an f32 model of
//!   the listing (`reference::sincos::sincos_f32` on the GPU's own theta, theta against
//!   `d * t` in f32): asserted. Against the f64 seed reference its phase error is about
//!   `t d 2^-24` by the seed's design: reported, not asserted.

use engine::glam::{DVec3, Vec2, Vec3, Vec4};
use engine::reference::enclosure::{enclose_vertex, vertex_error};
use engine::reference::interval::{Interval, U};
use engine::reference::sincos::sincos_f32;
use engine::reference::water::{ripple_vertex, water_inputs, water_surface};
use engine::{
    primitives, Camera, Light, LightKind, Material, Mesh, Renderer, Scene, ShaderProgram, SinCos,
    Transform, WaterWaves, WaveSource,
};

use super::draw::Draw;
use super::Stats;

/// A scene time: 0, or 10^[-3, 9] s.
fn time(d: &mut Draw) -> f64 {
    if d.chance(0.1) {
        0.0
    } else {
        d.decades(-3.0, 9.0)
    }
}

fn waves(d: &mut Draw, t: f64, size: f64) -> WaterWaves {
    let mut w = WaterWaves::default();
    for _ in 0..1 + d.below(4) {
        w.add(WaveSource {
            position: Vec2::new(
                d.uniform(-size, size) as f32 * 0.5,
                d.uniform(-size, size) as f32 * 0.5,
            ),
            amplitude: d.decades(-3.0, 0.0) as f32,
            wavenumber: d.decades(-1.0, 1.3) as f32,
            angular_frequency: d.decades(-1.0, 1.0) as f32,
            phase: d.uniform(-std::f64::consts::PI, std::f64::consts::PI) as f32,
            spatial_damping: if d.chance(0.5) {
                0.0
            } else {
                d.uniform(0.0, 1.0) as f32
            },
            temporal_damping: if d.chance(0.7) { 0.0 } else { 1e-9 },
            start_time: d.uniform(0.0, t),
        });
    }
    w
}

/// The f32 path's bound on one vertex's (height, normal) for `mode`.
fn surface_bound(waves: &WaterWaves, t: f64, p: DVec3, mode: SinCos) -> (f64, f64) {
    let (mut eh, mut en) = (4.0 * U, 4.0 * U);
    for s in &waves.sources {
        let (sx, sz) = (s.position.x as f64, s.position.y as f64);
        let d = ((p.x - sx).powi(2) + (p.z - sz).powi(2)).sqrt();
        let k = s.wavenumber as f64;
        let alpha = s.spatial_damping as f64;
        let env = (s.amplitude_at(t) * (-alpha * d).exp()).abs();
        let e_d = 4.0 * U * (p.x.abs() + p.z.abs() + sx.abs() + sz.abs() + d);
        let arg = k * d + std::f64::consts::PI;
        let e_arg = k * e_d + 4.0 * U * arg;
        let e_mode = match mode {
            SinCos::RangeReduced => 4e-6,
            _ => 1.0 / 2048.0,
        } + 4.0 * U * arg;
        let e_env = 4.0 * U * (2.0 + alpha * d) + alpha * e_d;
        eh += env * (e_arg + e_mode + e_env + 4.0 * U);
        en += env * (k + alpha) * (e_arg + e_mode + e_env + 8.0 * U) * 2.0;
    }
    (eh, en)
}

/// A lit-water scene: a point light over a grid `far` units out, its camera 5 units away.
fn lit_scene(d: &mut Draw, t: f64, mode: SinCos, waves: &WaterWaves, size: f64) -> Scene {
    let far = d.decades(0.0, 7.0);
    let offset =
        (DVec3::new(d.uniform(-1.0, 1.0), 0.0, d.uniform(-1.0, 1.0)).normalize() * far).as_vec3();
    let mut scene = Scene::new();
    scene.time.seconds = t;
    scene.states.specular_enable = true;
    scene.states.ambient = Vec4::splat(0.1);
    scene.world.spawn((Camera::look_at_perspective(
        offset + Vec3::new(0.0, 3.0, -5.0),
        offset,
        Vec3::Y,
        1.0,
        0.1,
        100.0,
    ),));
    scene.world.spawn((Light {
        kind: LightKind::Point,
        diffuse: Vec4::ONE,
        specular: Vec4::ONE,
        position: offset
            + (d.unit() * d.uniform(0.5, 4.0)).abs().as_vec3() * Vec3::new(1.0, 1.0, 1.0),
        range: 50.0,
        attenuation0: 1.0,
        attenuation1: d.uniform(0.0, 0.5) as f32,
        ..Default::default()
    },));
    scene.world.spawn((
        Mesh::new(primitives::water_grid(16, size as f32)),
        ShaderProgram::WATER,
        mode,
        waves.clone(),
        Material {
            diffuse: Vec4::new(0.2, 0.4, 0.7, 1.0),
            ambient: Vec4::ONE,
            specular: Vec4::ONE,
            power: d.uniform(1.0, 60.0) as f32,
            ..Default::default()
        },
        Transform::from_translation(offset),
    ));
    scene
}

/// One lit-water scene (seed) through the probe: height and normal against the exact f64
/// surface (`surface`), and the lit colours, in camera space relative to the render
/// origin, against the enclosure of the f64 lighting of that surface widened by the
/// surface's bound (`lit`).
pub fn run_lit(r: &mut Renderer, seed: u64, surface: &mut Stats, lit: &mut Stats) {
    let mut d = Draw::new(seed);
    let mode = [SinCos::RangeReduced, SinCos::Native][d.below(2)];
    let t = time(&mut d);
    let size = d.uniform(2.0, 8.0);
    let waves = waves(&mut d, t, size);
    let scene = lit_scene(&mut d, t, mode, &waves, size);
    let e = scene
        .world
        .query::<(hecs::Entity, &Mesh)>()
        .iter()
        .map(|(e, _)| e)
        .next()
        .unwrap();
    let out = r.probe_vertices(&scene, e).expect("water probe");
    let mesh = scene.world.get::<&Mesh>(e).unwrap().clone();
    let inputs = water_inputs(&scene, e, true).expect("water inputs");
    let matrices = engine::reference::gpu_matrices(&scene, e).expect("camera");
    for (i, (g, v)) in out.iter().zip(&mesh.vertices).enumerate() {
        let p = v.position.as_dvec3();
        let (displaced, normal) = water_surface(&waves, t, p, true);
        let (eh, en) = surface_bound(&waves, t, p, mode);
        let gpu = [g.color1.x, g.color1.y, g.color1.z, g.color1.w].map(|x| x as f64);
        let reference = [displaced.y - p.y, normal.x, normal.y, normal.z];
        let values: Vec<_> = (0..4)
            .map(|k| {
                let b = if k == 0 { eh } else { en };
                (gpu[k], reference[k], Interval::around(reference[k], b))
            })
            .collect();
        let what = |k: usize| format!("water seed {seed} {mode:?} t {t:e} vertex {i} [{k}]");
        surface.record(&values, &[], what);
        // The lit colours: the surface's own bound enters as input error (height along the
        // object's y axis, each normal component), then the lighting enclosure as usual.
        let vertex = &inputs.vertices[i];
        let mut error = vertex_error(&matrices, displaced, normal, vertex.normal);
        let y_axis = (matrices.view * matrices.world).y_axis.truncate().abs();
        error.position += y_axis * eh;
        // each camera-space normal component sums three object-space ones (a rotation here)
        error.normal += DVec3::splat(3.0 * en);
        let (states, lights) = (&scene.states, &inputs.lights);
        let enc = enclose_vertex(vertex, &error, &inputs.material, states, lights);
        let (c0, _) = engine::reference::light_vertex(vertex, &inputs.material, states, lights);
        // the probe's colour0 is the lit diffuse colour (its colour1 holds the surface)
        let values: Vec<_> = (0..4)
            .map(|k| (g.color0[k] as f64, c0[k], enc.color0[k]))
            .collect();
        let what =
            |k: usize| format!("lit water seed {seed} {mode:?} t {t:e} vertex {i} color0[{k}]");
        lit.record(&values, &enc.edges, what);
    }
}

/// One Ripple.vsh scene (seed): GPU theta, sin, cos and height against the f32 model of
/// the listing (asserted, in `model`), and sin against the f64 seed reference
/// (`design`: error only, the seed's phase error is by design).
pub fn run_ripple(r: &mut Renderer, seed: u64, model: &mut Stats, design: &mut Stats) {
    let mut d = Draw::new(seed);
    let t = time(&mut d);
    let mut scene = Scene::new();
    scene.time.seconds = t;
    scene.world.spawn((Camera::look_at_perspective(
        Vec3::new(0.0, 2.0, -2.5),
        Vec3::ZERO,
        Vec3::Y,
        1.0,
        0.1,
        100.0,
    ),));
    let e = scene.world.spawn((
        Mesh::new(primitives::ripple_grid(24, 2.0)),
        ShaderProgram::RIPPLE,
        SinCos::SeedTaylor,
        Transform::default(),
    ));
    let out = r.probe_vertices(&scene, e).expect("ripple probe");
    let mesh = scene.world.get::<&Mesh>(e).unwrap().clone();
    let t32 = t as f32;
    for (i, (g, v)) in out.iter().zip(&mesh.vertices).enumerate() {
        let (x, z) = (v.position.x, v.position.y);
        let d32 = (x * x + z * z).sqrt();
        let theta_model = (d32 * t32) as f64;
        let theta = g.color1.w as f64;
        let (s, c) = sincos_f32(SinCos::SeedTaylor, g.color1.w);
        // inverseSqrt (2 ULP), its reciprocal (2.5 ULP), the product: theta to 8 ULP
        let e_theta = 8.0 * U * theta_model.abs() + 1e-30;
        // the wrap's rounding grows with |theta|; the Taylor polynomial's slope is < 1.1
        let e_sc = 1.1 * 8.0 * U * (theta.abs() + 4.0) + 32.0 * U;
        let values = [
            (theta, theta_model, Interval::around(theta_model, e_theta)),
            (
                g.color1.y as f64,
                s as f64,
                Interval::around(s as f64, e_sc),
            ),
            (
                g.color1.z as f64,
                c as f64,
                Interval::around(c as f64, e_sc),
            ),
            (
                g.color1.x as f64,
                s as f64 * 0.05,
                Interval::around(s as f64 * 0.05, 0.05 * e_sc + U),
            ),
        ];
        let what = |k: usize| format!("ripple seed {seed} t {t:e} vertex {i} [{k}]");
        model.record(&values, &[], what);
        let (_, _, exact_theta) = ripple_vertex(x as f64, z as f64, t, false);
        let (seed_sin, _) = engine::reference::sincos::seed_sincos_f64(exact_theta);
        design.cases += 1;
        design.errors.push((g.color1.y as f64 - seed_sin).abs());
        // the seed's phase error (t and d rounded to f32, their product) and f32 sin's own
        design.bounds.push(4.0 * U * exact_theta.abs() + 32.0 * U);
    }
}

/// The water stage's four rows: the lit programs' surface and lit colour, Ripple.vsh
/// against its f32 model (asserted) and against f64 (reported).
#[derive(Default)]
pub struct WaterStats {
    /// Lit water's height and normal.
    pub surface: Stats,
    /// Lit water's lit colour0.
    pub lit: Stats,
    /// Ripple.vsh against the f32 model of the listing.
    pub model: Stats,
    /// Ripple.vsh against the f64 seed reference (by design, not asserted).
    pub design: Stats,
}

impl WaterStats {
    /// Runs the lit scenes `lit` ([`run_lit`]) and the Ripple scenes `ripple`
    /// ([`run_ripple`]), interleaved.
    pub fn run_scenes(
        r: &mut Renderer,
        lit: std::ops::Range<u64>,
        ripple: std::ops::Range<u64>,
    ) -> Self {
        let mut s = Self::default();
        let total = lit.end.saturating_sub(lit.start);
        let mut progress = crate::progress::Progress::new("stress: water and ripple", total);
        for (a, b) in lit.zip(ripple) {
            run_lit(r, a, &mut s.surface, &mut s.lit);
            run_ripple(r, b, &mut s.model, &mut s.design);
            progress.inc(1);
        }
        s
    }

    /// The table rows ([`Stats::row`]).
    pub fn rows(&self) -> [String; 4] {
        [
            self.surface.row("water surface (lit programs)"),
            self.lit.row("water lit colour0"),
            self.model.row("ripple vs f32 listing"),
            self.design.row("ripple vs f64 (by design)"),
        ]
    }

    /// Panics if an asserted stage left its bound or was not finite.
    pub fn assert_clean(&self) {
        self.surface.assert_clean("water surface");
        self.lit.assert_clean("lit water");
        self.model.assert_clean("ripple");
    }
}
