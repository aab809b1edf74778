//! The texture-coordinate stage of the stress suite: seeded random vertex soups (normals
//! zero, tiny, unit and huge; vertices at the eye; world scales from 1e-3 to 1e3), random
//! texture matrices (entries from 1e-3 to 1e3, zero rows, singular), every generation mode
//! x COUNT x PROJECTED, LOCALVIEWER and NORMALIZENORMALS both ways. Each vertex coordinate
//! of stages 0 and 1 is read through the texture-coordinate probe and compared with the
//! f64 reference (`reference::texcoord`); then the pixel stage's projective divide is driven
//! through w = 0, denormal and tiny w on a screen-filling quad (the G-buffer's texture
//! probe), whose coordinate and sample must stay finite and match the f64 divide.
//!
//! Bound per vertex coordinate: 2^-20 (1 + |c| + k) (1 + 4 max|M|), k the size of the terms
//! the reflection cancels (2 |N|^2 + 1 for the reflection and sphere map, 0 otherwise), and
//! for the sphere map over (m / 4)^2 where its divisor m = 2 |R - (0, 0, 1)| is below 4
//! (the divide's conditioning). Where the source coordinate times the matrix leaves f32's
//! range (1e20 normals) the GPU's sums overflow and any finite value is accepted
//! (`Edge::Overflow`). Every output must be finite.

use engine::glam::{DVec3, DVec4, Mat4, Quat, Vec2, Vec3, Vec4};
use engine::reference::enclosure::Edge;
use engine::reference::interval::Interval;
use engine::reference::texcoord::{projected, reflection_vector, texcoord_entity};
use engine::texture::Texture;
use engine::{
    Camera, Mesh, MeshData, Renderer, SamplerStates, Scene, StageCoords, TexCoordGen, TexcoordSet,
    TextureTransform, Textures, Transform, TransformCount, Vertex,
};

use super::{Rng, Stats};

impl Rng {
    fn unit_f32(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn range_f32(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit_f32()
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[(self.next() % items.len() as u64) as usize]
    }
    fn vec3(&mut self, r: f32) -> Vec3 {
        Vec3::new(
            self.range_f32(-r, r),
            self.range_f32(-r, r),
            self.range_f32(-r, r),
        )
    }
    /// A matrix of one magnitude, some rows zeroed (singular) now and then.
    fn matrix(&mut self) -> Mat4 {
        let scale = self.pick(&[1e-3f32, 1.0, 1.0, 30.0, 1e3]);
        let mut m: [f32; 16] = std::array::from_fn(|_| self.range_f32(-1.0, 1.0) * scale);
        if self.next().is_multiple_of(4) {
            let row = (self.next() % 4) as usize;
            for c in 0..4 {
                m[c * 4 + row] = 0.0;
            }
        }
        Mat4::from_cols_array(&m)
    }
}

const COUNTS: [TransformCount; 5] = [
    TransformCount::Disable,
    TransformCount::Count1,
    TransformCount::Count2,
    TransformCount::Count3,
    TransformCount::Count4,
];

fn random_coords(rng: &mut Rng) -> StageCoords {
    StageCoords {
        generate: rng.pick(&TexCoordGen::ALL),
        transform: TextureTransform {
            matrix: rng.matrix(),
            count: rng.pick(&COUNTS),
            projected: rng.next().is_multiple_of(2),
        },
    }
}

/// A soup of 32 vertices (as points: the probe draws each) with degenerate normals and
/// two extra sets of 3 and 4 components.
fn soup(rng: &mut Rng) -> MeshData {
    let vertices: Vec<Vertex> = (0..32)
        .map(|_| {
            let n = rng.vec3(1.0);
            let normal = n * rng.pick(&[0.0f32, 1e-20, 1.0, 1.0, 1e4, 1e20]);
            let position = if rng.next().is_multiple_of(8) {
                Vec3::new(0.0, 0.0, -4.0) // at the eye (the camera below)
            } else {
                rng.vec3(2.0)
            };
            Vertex {
                texcoord: Vec2::new(rng.range_f32(-3.0, 3.0), rng.range_f32(-3.0, 3.0)),
                ..Vertex::new(position, normal)
            }
        })
        .collect();
    let n = vertices.len();
    let indices = (0..n as u32).collect();
    let mut data = MeshData::new(vertices, indices, false, false);
    for components in [3u8, 4] {
        let values = (0..n)
            .map(|_| rng.vec3(3.0).extend(rng.range_f32(-3.0, 3.0)))
            .collect();
        data = data
            .with_texcoord_set(TexcoordSet { components, values })
            .unwrap();
    }
    data
}

/// One seed: the per-vertex comparison, then the projective divide at w near 0.
pub fn run(r: &mut Renderer, seed: u64, stats: &mut Stats) {
    let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    vertex_stage(r, &mut rng, stats);
    projective_divide(r, &mut rng, stats);
}

fn vertex_stage(r: &mut Renderer, rng: &mut Rng, stats: &mut Stats) {
    let mut scene = Scene::new();
    scene.states.lighting = false;
    scene.states.local_viewer = rng.next().is_multiple_of(2);
    scene.states.normalize_normals = rng.next().is_multiple_of(2);
    scene.world.spawn((Camera::look_at_perspective(
        Vec3::new(0.0, 0.0, -4.0),
        Vec3::ZERO,
        Vec3::Y,
        1.0,
        0.1,
        100.0,
    ),));
    let texture = Texture::from_rgba8(1, 1, vec![255; 4]).unwrap();
    let mut textures = Textures::default();
    let stages = [random_coords(rng), random_coords(rng)];
    for (s, coords) in stages.iter().enumerate() {
        textures.set(s, texture.clone(), SamplerStates::default());
        let st = textures.stages[s].as_mut().unwrap();
        st.coords = *coords;
        st.texcoord_index = rng.pick(&[0, 1, 2, 4]);
    }
    let scale = rng.pick(&[1e-3f32, 1.0, 1.0, 1e3]);
    let world = Transform::from_scale_rotation_translation(
        Vec3::splat(scale) * Vec3::new(1.0, rng.range_f32(0.5, 2.0), 1.0),
        Quat::from_rotation_y(rng.range_f32(-3.0, 3.0)),
        Vec3::ZERO,
    );
    let e = scene.world.spawn((Mesh::new(soup(rng)), world, textures));
    let gpu = r.probe_texcoords(&scene, e).unwrap();
    let reference = texcoord_entity(&scene, e).unwrap();
    let inputs = engine::reference::entity_inputs(&scene, e).unwrap();
    for (v, (g, f)) in gpu.iter().zip(&reference).enumerate() {
        let vert = &inputs.vertices[v];
        let mut values = Vec::with_capacity(8);
        let mut edges = Vec::new();
        for (s, coords) in stages.iter().enumerate() {
            let got = if s == 0 { g.color0 } else { g.color1 };
            let bound = vertex_bound(coords, &scene, vert.position, vert.normal, f[s]);
            if bound.is_none() {
                edges.push(Edge::Overflow);
            }
            for k in 0..4 {
                let want = f[s][k];
                // past f32's range any finite value is accepted (the sums overflow)
                let within =
                    bound.map_or(Interval::new(-FMAX, FMAX), |b| Interval::around(want, b));
                values.push((f64::from(got[k]), want, within));
            }
        }
        stats.record(&values, &edges, |k| {
            format!("{:?} vertex {v} component {}", stages[k / 4], k % 4)
        });
    }
}

/// The largest finite f32.
const FMAX: f64 = f32::MAX as f64;

/// The bound of one vertex coordinate (module docs); `None` where the source coordinate
/// times the matrix leaves f32's range (the GPU's sums overflow: [`Edge::Overflow`]).
fn vertex_bound(
    c: &StageCoords,
    scene: &Scene,
    eye: DVec3,
    normal: DVec3,
    want: DVec4,
) -> Option<f64> {
    let m = f64::from(
        c.transform
            .matrix
            .abs()
            .to_cols_array()
            .iter()
            .copied()
            .fold(0.0, f32::max),
    );
    let n = if scene.states.normalize_normals {
        normal.normalize_or_zero()
    } else {
        normal
    };
    let reflects = matches!(
        c.generate,
        TexCoordGen::CameraSpaceReflectionVector | TexCoordGen::SphereMap
    );
    let k = if reflects {
        2.0 * n.length_squared() + 1.0
    } else {
        0.0
    };
    let source = eye.length().max(n.length()) + k;
    if (1.0 + source) * (1.0 + 4.0 * m) > FMAX / 16.0 {
        return None;
    }
    let mut bound = (-20f64).exp2() * (1.0 + want.abs().max_element() + k) * (1.0 + 4.0 * m);
    if c.generate == TexCoordGen::SphereMap {
        let r = reflection_vector(eye, n, scene.states.local_viewer);
        let divisor = 2.0 * (r - DVec3::Z).length();
        bound /= (divisor / 4.0).clamp(1e-4, 1.0).powi(2);
    }
    Some(bound)
}

/// A screen-filling quad whose 4-component set has w = `w` at every vertex (0, denormal,
/// tiny, negative), COUNT4 | PROJECTED: the pixel stage divides by it.
fn projective_divide(r: &mut Renderer, rng: &mut Rng, stats: &mut Stats) {
    let w = rng.pick(&[0.0f32, 1e-40, -1e-40, 1e-30, 1e-20, -1e-7, 1e-3]);
    let value = Vec4::new(rng.range_f32(-2.0, 2.0), rng.range_f32(-2.0, 2.0), 0.0, w);
    let mut quad = crate::screen_quad(Vec2::ZERO, Vec2::ONE, 0.0, 8);
    let n = quad.vertices.len();
    quad = quad
        .with_texcoord_set(TexcoordSet {
            components: 4,
            values: vec![value; n],
        })
        .unwrap();
    let mut scene = engine::load_scene_str("(states: (lighting: false))", "divide.ron")
        .unwrap()
        .scene;
    let texture = Texture::from_rgba8(2, 2, [64u8, 128, 192, 255].repeat(4)).unwrap();
    let mut textures = Textures::single(texture, SamplerStates::default());
    let st = textures.stages[0].as_mut().unwrap();
    st.texcoord_index = 1;
    st.coords.transform = TextureTransform::new(Mat4::IDENTITY, TransformCount::Count4).projected();
    scene.world.spawn((Mesh::new(quad), textures));
    let g = r.gbuffer(&scene, 8, 8).unwrap();
    let want = projected(value.as_dvec4(), true);
    // a denormal w may be flushed to zero on the way (interpolation, the divide)
    let denormal = w != 0.0 && w.abs() < f32::MIN_POSITIVE;
    let flushed = projected(value.truncate().extend(0.0).as_dvec4(), true);
    let edges = if denormal {
        vec![Edge::DenormalFlush]
    } else {
        Vec::new()
    };
    for i in 0..64 {
        let t = g.texcoord[0][i];
        let sample = g.sample[0][i];
        let got = projected(t.as_dvec4(), true);
        let mut values = Vec::new();
        for k in 0..2 {
            // what the GPU divided: its own interpolated w (f32 interpolation of a constant)
            let mut within = Interval::around(want[k], want[k].abs() * 1e-6);
            if denormal {
                within = within.hull(Interval::point(flushed[k]));
            }
            values.push((got[k], want[k], within));
        }
        for k in 0..4 {
            // the texel, whatever the coordinate (one colour)
            let texel = [64.0, 128.0, 192.0, 255.0][k] / 255.0;
            values.push((f64::from(sample[k]), texel, Interval::around(texel, 1e-6)));
        }
        stats.record(&values, &edges, |k| {
            format!("w = {w:e}, value {value:?}, channel {k}")
        });
    }
}
