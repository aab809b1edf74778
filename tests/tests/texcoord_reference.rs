//! Texture-coordinate generation and transforms against the f64 reference
//! (`engine::reference::texcoord`), per vertex and without interpolation: the
//! texture-coordinate probe reads stage 0's and 1's coordinates exactly as the vertex stage
//! computed them, for every generation mode x COUNT x PROJECTED, LOCALVIEWER and
//! NORMALIZENORMALS on and off, sets of 1 to 4 components, random texture matrices and
//! world transforms (non-uniform scale), under a perspective camera.
//!
//! Bound. The GPU's camera-space position and normal carry f32 rounding of the matrix
//! products (a few ulps of their magnitudes); the reflection adds two products, the texture
//! matrix (entries in [-2, 2]) sums four terms. So |gpu - f64| <= 2^-20 (1 + |c|) (1 + 4 m) (about 8 ulps)
//! with |c| the largest reference component and m the largest matrix entry. The sphere map
//! divides by m = 2 |R - (0, 0, 1)|, which amplifies the error by 1/m^2 near R = (0, 0, 1):
//! vertices with m < 0.25 get that factor in their bound.

use engine::glam::{Mat4, Quat, Vec3, Vec4};
use engine::reference::texcoord::texcoord_entity;
use engine::texture::Texture;
use engine::{
    Camera, Mesh, SamplerStates, Scene, StageCoords, TexCoordGen, TexcoordSet, TextureTransform,
    Textures, Transform, TransformCount,
};
use scene_tests::renderer;

/// A small xorshift generator (deterministic cases).
struct Rng(u32);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 17;
        self.0 ^= self.0 << 5;
        (self.0 >> 8) as f32 / (1u32 << 24) as f32
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next()
    }
    fn matrix(&mut self) -> Mat4 {
        Mat4::from_cols_array(&std::array::from_fn(|_| self.range(-2.0, 2.0)))
    }
}

const COUNTS: [TransformCount; 5] = [
    TransformCount::Disable,
    TransformCount::Count1,
    TransformCount::Count2,
    TransformCount::Count3,
    TransformCount::Count4,
];

/// A sphere with extra sets 1..=3 of 1, 3 and 4 components (random values).
fn sphere(rng: &mut Rng) -> Mesh {
    let mut data = engine::primitives::uv_sphere(1.0, 6, 10);
    let n = data.vertices.len();
    for components in [1u8, 3, 4] {
        let values = (0..n)
            .map(|_| {
                Vec4::new(
                    rng.range(-2.0, 2.0),
                    rng.range(-2.0, 2.0),
                    rng.range(-2.0, 2.0),
                    rng.range(-2.0, 2.0),
                )
            })
            .collect();
        data = data
            .with_texcoord_set(TexcoordSet { components, values })
            .unwrap();
    }
    Mesh::new(data)
}

fn scene(
    rng: &mut Rng,
    stages: [(StageCoords, u32); 2],
    states: (bool, bool),
) -> (Scene, hecs::Entity) {
    let mut scene = Scene::new();
    scene.states.lighting = false;
    scene.states.local_viewer = states.0;
    scene.states.normalize_normals = states.1;
    scene.world.spawn((Camera::look_at_perspective(
        Vec3::new(rng.range(-1.0, 1.0), rng.range(0.0, 2.0), -4.0),
        Vec3::ZERO,
        Vec3::Y,
        50f32.to_radians(),
        0.1,
        100.0,
    ),));
    let texture = Texture::from_rgba8(1, 1, vec![255; 4]).unwrap();
    let mut textures = Textures::default();
    for (s, (coords, index)) in stages.into_iter().enumerate() {
        textures.set(s, texture.clone(), SamplerStates::default());
        let st = textures.stages[s].as_mut().unwrap();
        st.coords = coords;
        st.texcoord_index = index;
    }
    let transform = Transform::from_scale_rotation_translation(
        Vec3::new(
            rng.range(0.5, 2.0),
            rng.range(0.5, 2.0),
            rng.range(0.5, 2.0),
        ),
        Quat::from_euler(
            engine::glam::EulerRot::XYZ,
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
            0.0,
        ),
        Vec3::new(
            rng.range(-0.5, 0.5),
            rng.range(-0.5, 0.5),
            rng.range(0.0, 1.0),
        ),
    );
    let e = scene.world.spawn((sphere(rng), transform, textures));
    (scene, e)
}

#[test]
fn generated_and_transformed_coordinates_match_f64_per_vertex() {
    let Some(mut r) = renderer() else { return };
    let mut rng = Rng(0x1234_5678);
    let mut worst_ratio = 0.0f64;
    let mut compared = 0usize;
    let mut case = 0usize;
    for generate in TexCoordGen::ALL {
        for count in COUNTS {
            for projected in [false, true] {
                case += 1;
                let states = (case.is_multiple_of(2), case.is_multiple_of(3));
                let transform = TextureTransform {
                    matrix: rng.matrix(),
                    count,
                    projected,
                };
                let first = StageCoords {
                    generate,
                    transform,
                };
                // stage 1: a pass-through of another set under the same flags
                let second = StageCoords {
                    generate: TexCoordGen::PassThru,
                    transform: TextureTransform {
                        matrix: rng.matrix(),
                        ..transform
                    },
                };
                let sets = [0, 1, 2, 3, 5];
                let (scene, e) = scene(
                    &mut rng,
                    [(first, sets[case % 5]), (second, sets[(case + 2) % 5])],
                    states,
                );
                let gpu = r.probe_texcoords(&scene, e).unwrap();
                let reference = texcoord_entity(&scene, e).unwrap();
                assert_eq!(gpu.len(), reference.len());
                for (stage, (coords, m)) in [
                    (first, &transform.matrix),
                    (second, &second.transform.matrix),
                ]
                .iter()
                .enumerate()
                {
                    let mmax =
                        f64::from(m.abs().to_cols_array().iter().copied().fold(0.0, f32::max));
                    for (v, (g, f)) in gpu.iter().zip(&reference).enumerate() {
                        let g = if stage == 0 { g.color0 } else { g.color1 };
                        let f = f[stage];
                        assert!(g.is_finite(), "{coords:?}: vertex {v} non-finite {g:?}");
                        let mut bound =
                            (-20f64).exp2() * (1.0 + f.abs().max_element()) * (1.0 + 4.0 * mmax);
                        if coords.generate == TexCoordGen::SphereMap {
                            // the sphere-map divisor of this vertex (1 if far from 0)
                            bound /= sphere_divisor(&scene, e, v).clamp(1e-3, 0.25).powi(2) * 16.0;
                        }
                        let err = (g.as_dvec4() - f).abs().max_element();
                        assert!(
                            err <= bound,
                            "{coords:?} LOCALVIEWER {} NORMALIZENORMALS {}: vertex {v} gpu {g:?}, \
                             f64 {f:?}, error {err:e} > {bound:e}",
                            states.0,
                            states.1
                        );
                        worst_ratio = worst_ratio.max(err / bound);
                        compared += 1;
                    }
                }
            }
        }
    }
    println!("{compared} coordinates compared, worst error / bound = {worst_ratio:.3}");
}

/// A stage without a texture below a bound one (stage 0 of a set binding stage 1 alone,
/// inside the layout) probes zeros, as the f64 reference has it; stage 1 its coordinates.
#[test]
fn a_stage_without_a_texture_probes_zeros() {
    let Some(mut r) = renderer() else { return };
    let mut rng = Rng(7);
    let coords = StageCoords {
        generate: TexCoordGen::CameraSpacePosition,
        ..StageCoords::default()
    };
    let (scene, e) = scene(&mut rng, [(coords, 0), (coords, 1)], (false, false));
    scene.world.get::<&mut Textures>(e).unwrap().stages[0] = None;
    let gpu = r.probe_texcoords(&scene, e).unwrap();
    let reference = texcoord_entity(&scene, e).unwrap();
    assert!(!gpu.is_empty());
    assert_eq!(gpu.len(), reference.len());
    for (v, (g, f)) in gpu.iter().zip(&reference).enumerate() {
        assert_eq!(g.color0, Vec4::ZERO, "vertex {v}: stage 0 has no texture");
        assert_eq!(
            f[0],
            engine::glam::DVec4::ZERO,
            "vertex {v}: the reference agrees"
        );
        let err = (g.color1.as_dvec4() - f[1]).abs().max_element();
        assert!(
            f[1] != engine::glam::DVec4::ZERO && err <= 1e-5,
            "vertex {v}: {g:?} {f:?}"
        );
    }
}

/// m = 2 |R - (0, 0, 1)| of vertex `v` (the sphere map's divisor), in f64.
fn sphere_divisor(scene: &Scene, e: hecs::Entity, v: usize) -> f64 {
    use engine::reference::texcoord::reflection_vector;
    let inputs = engine::reference::entity_inputs(scene, e).unwrap();
    let vert = &inputs.vertices[v];
    let mut n = vert.normal;
    if scene.states.normalize_normals {
        n = n.normalize_or_zero();
    }
    let r = reflection_vector(vert.position, n, scene.states.local_viewer);
    2.0 * (r - engine::glam::DVec3::Z).length()
}

/// Interpolated coordinates through the G-buffer: for CAMERASPACEPOSITION and
/// CAMERASPACENORMAL under a matrix the coordinate is affine in the interpolated input, so
/// each pixel's interpolated coordinate equals the f64 coordinate of the pixel's own
/// interpolated camera-space position or normal (the G-buffer's first targets); the
/// nonlinear modes (reflection, sphere map) are checked per vertex above. Bound as there,
/// with the inputs' magnitudes.
#[test]
fn interpolated_linear_coordinates_match_f64_per_pixel() {
    use engine::reference::texcoord::{vertex_coords, GenStates};
    let Some(mut r) = renderer() else { return };
    let mut rng = Rng(0xdead_beef);
    let mut worst = 0.0f64;
    let mut compared = 0usize;
    for generate in [
        TexCoordGen::CameraSpacePosition,
        TexCoordGen::CameraSpaceNormal,
    ] {
        for count in [
            TransformCount::Count2,
            TransformCount::Count3,
            TransformCount::Count4,
        ] {
            let coords = StageCoords {
                generate,
                transform: TextureTransform {
                    matrix: rng.matrix(),
                    count,
                    projected: false,
                },
            };
            let (scene, _) = scene(
                &mut rng,
                [(coords, 0), (StageCoords::default(), 0)],
                (true, false),
            );
            let g = r.gbuffer(&scene, 48, 48).unwrap();
            let mmax = f64::from(
                coords
                    .transform
                    .matrix
                    .abs()
                    .to_cols_array()
                    .iter()
                    .copied()
                    .fold(0.0, f32::max),
            );
            for i in 0..48 * 48 {
                if g.entity[i].is_none() {
                    continue;
                }
                let eye = g.view_position[i].as_dvec3();
                let n = g.view_normal[i].truncate().as_dvec3();
                let want = vertex_coords(
                    &coords,
                    engine::glam::DVec4::ZERO,
                    0,
                    eye,
                    n,
                    GenStates::default(),
                );
                let got = g.texcoord[0][i].as_dvec4();
                let bound = (-20f64).exp2() * (1.0 + want.abs().max_element()) * (1.0 + 4.0 * mmax);
                let err = (got - want).abs().max_element();
                assert!(
                    err <= bound,
                    "{coords:?} pixel {i}: gpu {got:?}, f64 {want:?}"
                );
                worst = worst.max(err / bound);
                compared += 1;
            }
        }
    }
    println!("{compared} pixels compared, worst error / bound = {worst:.3}");
    assert!(compared > 3000);
}

/// The f64 reflection vector `R = I - 2 (N.I) N` against values worked by hand: the
/// non-local eye direction (0, 0, 1), LOCALVIEWER's unit direction to the vertex, a vertex
/// at the eye (I = 0, so R = 0, as the shader's `normalize_or_zero`), an unnormalised
/// normal, and a normal so long that 2 (N.I) and R clamp to f32's range.
#[test]
fn the_reference_reflection_vector_matches_hand_worked_values() {
    use engine::glam::DVec3;
    use engine::reference::texcoord::reflection_vector;
    let max = f64::from(f32::MAX);
    for (eye, normal, local, want) in [
        (
            DVec3::new(0.3, -2.0, 5.0),
            DVec3::NEG_Z,
            false,
            DVec3::NEG_Z,
        ),
        // I = (0.6, 0, 0.8), N.I = -0.8: I + 1.6 N
        (
            DVec3::new(3.0, 0.0, 4.0),
            DVec3::NEG_Z,
            true,
            DVec3::new(0.6, 0.0, -0.8),
        ),
        (DVec3::ZERO, DVec3::new(0.0, 0.6, -0.8), true, DVec3::ZERO),
        (
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(0.0, 2.0, 0.0),
            false,
            DVec3::Z,
        ),
        // 2 N.I = -6e38 clamps to -FLT_MAX; 1 - FLT_MAX * 3e38 clamps to -FLT_MAX
        (
            DVec3::ONE,
            DVec3::new(0.0, 0.0, -3e38),
            false,
            DVec3::new(0.0, 0.0, -max),
        ),
    ] {
        let r = reflection_vector(eye, normal, local);
        assert!(
            (r - want).abs().max_element() <= 1e-15 * want.abs().max_element().max(1.0),
            "eye {eye:?} normal {normal:?} LOCALVIEWER {local}: {r:?}, want {want:?}"
        );
    }
}

/// The f64 per-pixel projective divide against values worked by hand: off leaves the
/// coordinate as it is; on divides x, y, z by w and sets w = 1; w = 0 sends each non-zero
/// component to the largest finite f32 of its sign and keeps a zero one 0; quotients past
/// f32's range clamp to it.
#[test]
fn the_reference_projective_divide_matches_hand_worked_values() {
    use engine::glam::DVec4;
    use engine::reference::texcoord::projected;
    let max = f64::from(f32::MAX);
    for (c, on, want) in [
        (
            DVec4::new(2.0, 4.0, 6.0, 2.0),
            false,
            DVec4::new(2.0, 4.0, 6.0, 2.0),
        ),
        (
            DVec4::new(2.0, 4.0, 6.0, 2.0),
            true,
            DVec4::new(1.0, 2.0, 3.0, 1.0),
        ),
        (
            DVec4::new(-1.0, 0.5, 0.0, -0.25),
            true,
            DVec4::new(4.0, -2.0, 0.0, 1.0),
        ),
        (
            DVec4::new(3.0, -2.0, 0.0, 0.0),
            true,
            DVec4::new(max, -max, 0.0, 1.0),
        ),
        (
            DVec4::new(3e38, -3e38, 1.0, 1e-3),
            true,
            DVec4::new(max, -max, 1e3, 1.0),
        ),
    ] {
        let got = projected(c, on);
        assert!(
            (got - want).abs().max_element() <= 1e-12 * want.abs().max_element(),
            "{c:?} PROJECTED {on}: {got:?}, want {want:?}"
        );
    }
}
