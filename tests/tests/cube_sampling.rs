//! Cube-map samples against the f64 cube sampler (`engine::reference::cube`) at the GPU's
//! own coordinates: a sphere reflecting a cube of random texels along the reflection
//! vector, read back through the G-buffer's texture probe (the stage's interpolated
//! direction and its f32 sample), every covered pixel compared.
//!
//! Excluded (and counted): pixels within a texel of a face edge (Vulkan filters across
//! faces, D3D9-era GPUs did not: either is D3D9-conformant) and, with POINT, within 1e-3
//! texel of a texel edge. Bounds as for 2D textures (tests/texture_sampling.rs): POINT reads
//! a texel exactly (1e-6), LINEAR weights carry lavapipe's sub-texel precision (2^-7.5).

use engine::glam::{DVec3, Vec3};
use engine::reference::cube::sample_cube;
use engine::texture::{CubeFace, Texture};
use engine::{
    Camera, Mesh, SamplerStates, Scene, StageCoords, TexCoordGen, TextureData, TextureFilter,
    Textures,
};
use scene_tests::renderer;

fn random_face(seed: u32, size: u32) -> TextureData {
    let data = scene_tests::random_rgba8(size * size, seed);
    TextureData::from_rgba8_levels(size, size, data, 1).unwrap()
}

#[test]
fn cube_samples_match_the_f64_cube_sampler() {
    let Some(mut r) = renderer() else { return };
    let cube = TextureData::cube(
        std::array::from_fn(|f| random_face(f as u32 + 7, 8)),
        "pixels",
    )
    .unwrap();
    let faces: [TextureData; 6] = CubeFace::ALL.map(|f| cube.face(f).unwrap());
    let texture = Texture::new(cube);
    let mut compared = 0;
    let mut excluded = 0;
    for filter in [TextureFilter::Point, TextureFilter::Linear] {
        let states = SamplerStates {
            mag_filter: filter,
            min_filter: filter,
            ..SamplerStates::default()
        };
        let mut scene = Scene::new();
        scene.states.lighting = false;
        scene.world.spawn((Camera::look_at_perspective(
            Vec3::new(0.3, 0.4, -2.6),
            Vec3::ZERO,
            Vec3::Y,
            50f32.to_radians(),
            0.1,
            100.0,
        ),));
        let mut textures = Textures::single(texture.clone(), states);
        textures.set_coords(
            0,
            StageCoords {
                generate: TexCoordGen::CameraSpaceReflectionVector,
                ..StageCoords::default()
            },
        );
        scene.world.spawn((
            Mesh::new(engine::primitives::uv_sphere(1.0, 32, 64)),
            textures,
        ));
        let size = 96;
        let g = r.gbuffer(&scene, size, size).unwrap();
        let bound = if filter == TextureFilter::Point {
            1e-6
        } else {
            (-7.5f64).exp2()
        };
        for i in 0..(size * size) as usize {
            if g.entity[i].is_none() {
                continue;
            }
            let t = g.texcoord[0][i].as_dvec4();
            let dir = DVec3::new(t.x, t.y, t.z);
            let Some(want) = sample_cube(&faces, &states, dir, DVec3::ZERO, DVec3::ZERO) else {
                excluded += 1;
                continue;
            };
            if want.edge_texels < 1.0 || want.sample.point_edge < 1e-3 {
                excluded += 1;
                continue;
            }
            let got = g.sample[0][i].as_dvec4();
            let err = (got - want.sample.value).abs().max_element();
            assert!(
                err <= bound,
                "{filter:?} pixel {i}: direction {dir:?} on {:?} at {:?}: gpu {got:?}, f64 {:?}",
                want.face,
                want.st,
                want.sample.value
            );
            compared += 1;
        }
    }
    println!("{compared} cube samples compared, {excluded} at face or texel edges excluded");
    assert!(compared > 5000, "{compared} compared");
}
