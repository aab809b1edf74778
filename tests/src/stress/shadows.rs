//! The shadow stage of the stress suite: seeded random shadow-casting lights (spot cones up
//! to pi, ranges from 1e-3 to 1e5, directions down to exactly vertical, directional lights
//! at grazing angles), degenerate casters (zero-scale, flattened to a plane or a line,
//! huge, far beyond the range) and main cameras with near planes from 1e-4 and far planes
//! to 1e6, drawn through the G-buffer with and without shadows. Every lit colour must be
//! finite and in [0, 1], and a shadow only takes light away: the shadowed colour is at
//! most the unshadowed one (the same fragment: the shadow factor multiplies the diffuse
//! and specular terms, whose sums are non-negative), to 1e-6.

use engine::glam::{Quat, Vec3, Vec4};
use engine::reference::interval::Interval;
use engine::{Camera, Light, LightKind, Material, Mesh, Projection, Scene, Transform};

use super::{Rng, Stats};

const SIZE: u32 = 48;

impl Rng {
    fn shadow_unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn shadow_pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[(self.next() % items.len() as u64) as usize]
    }
    fn shadow_dir(&mut self) -> Vec3 {
        match self.next() % 4 {
            0 => Vec3::NEG_Y,
            1 => Vec3::new(1.0, -1e-4, 0.0),
            _ => Vec3::new(
                self.shadow_unit() - 0.5,
                -self.shadow_unit() - 1e-3,
                self.shadow_unit() - 0.5,
            ),
        }
    }
}

fn random_light(rng: &mut Rng) -> Light {
    let spot = rng.next().is_multiple_of(2);
    let phi = rng.shadow_pick(&[1e-3f32, 0.5, 2.0, std::f32::consts::PI]);
    Light {
        kind: if spot {
            LightKind::Spot
        } else {
            LightKind::Directional
        },
        diffuse: Vec4::new(1.0, 0.8, 0.6, 1.0),
        specular: Vec4::splat(0.5),
        ambient: Vec4::splat(0.1),
        position: Vec3::new(0.0, rng.shadow_pick(&[1e-3f32, 3.0, 50.0, 1e4]), 0.0),
        direction: rng.shadow_dir(),
        range: rng.shadow_pick(&[1e-3f32, 10.0, 100.0, 1e5]),
        attenuation0: 1.0,
        theta: phi * rng.shadow_unit(),
        phi,
        falloff: 1.0,
        casts_shadows: true,
        ..Light::default()
    }
}

/// A caster's scale: ordinary, zero, flat, a line, huge.
fn random_scale(rng: &mut Rng) -> Vec3 {
    match rng.next() % 6 {
        0 => Vec3::ZERO,
        1 => Vec3::new(1.0, 0.0, 1.0),
        2 => Vec3::new(0.0, 0.0, 2.0),
        3 => Vec3::splat(1e4),
        _ => Vec3::splat(0.3 + rng.shadow_unit()),
    }
}

fn build(rng: &mut Rng) -> Scene {
    let mut s = Scene::new();
    s.states.cull_mode = engine::CullMode::None;
    s.states.specular_enable = true;
    let near = rng.shadow_pick(&[1e-4f32, 0.1, 1.0]);
    let far = rng.shadow_pick(&[20.0f32, 1e3, 1e6]);
    s.world.spawn((Camera::look_at(
        Vec3::new(0.0, 4.0, -6.0),
        Vec3::ZERO,
        Vec3::Y,
        Projection::Perspective {
            fov_y: 1.0,
            near,
            far,
        },
    ),));
    for _ in 0..1 + rng.next() % 2 {
        s.world.spawn((random_light(rng),));
    }
    let white = Material {
        diffuse: Vec4::ONE,
        specular: Vec4::splat(0.5),
        power: 10.0,
        ..Material::default()
    };
    let floor = Transform::from_scale_rotation_translation(
        Vec3::ONE,
        Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
        Vec3::ZERO,
    );
    s.world.spawn((
        Mesh::new(engine::primitives::grid(4, 4, 12.0, 12.0)),
        white,
        floor,
    ));
    let cube = Mesh::new(engine::primitives::cube(1.0));
    for k in 0..3 {
        let at = Vec3::new(
            (rng.shadow_unit() - 0.5) * 6.0,
            rng.shadow_unit() * 2.0,
            (rng.shadow_unit() - 0.5) * 6.0 + if k == 2 { 1e5 } else { 0.0 },
        );
        let t = Transform::from_scale_rotation_translation(random_scale(rng), Quat::IDENTITY, at);
        s.world.spawn((cube.clone(), white, t));
    }
    s
}

/// One seed: one random scene through the G-buffer with and without its shadows; returns
/// how many pixels the shadows darkened (so a run can show it was not vacuous).
pub fn run(r: &mut engine::Renderer, seed: u64, stats: &mut Stats) -> usize {
    let mut darkened = 0;
    let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let mut s = build(&mut rng);
    let shadowed = r.gbuffer(&s, SIZE, SIZE).unwrap();
    for l in s.world.query_mut::<&mut Light>() {
        l.casts_shadows = false;
    }
    let plain = r.gbuffer(&s, SIZE, SIZE).unwrap();
    for p in 0..(SIZE * SIZE) as usize {
        if shadowed.entity[p].is_none() || shadowed.entity[p] != plain.entity[p] {
            continue;
        }
        // per channel of both lit colours: the light the shadow added (0 expected)
        let mut values = Vec::with_capacity(6);
        for (a, b) in [
            (shadowed.lit0[p], plain.lit0[p]),
            (shadowed.lit1[p], plain.lit1[p]),
        ] {
            for c in 0..3 {
                let (got, most) = (f64::from(a[c]), f64::from(b[c]));
                if got.is_finite() && !(0.0..=1.0).contains(&got) {
                    stats.fail(format!(
                        "seed {seed} pixel {p}: lit colour {got} outside [0, 1]"
                    ));
                }
                darkened += usize::from(c == 0 && got < most - 1e-3);
                let added = if got.is_finite() {
                    (got - most).max(0.0)
                } else {
                    f64::NAN
                };
                values.push((added, 0.0, Interval::new(0.0, 1e-6)));
            }
        }
        stats.record(&values, &[], |k| {
            format!("seed {seed} pixel {p} value {k}: the shadow added light")
        });
    }
    darkened
}
