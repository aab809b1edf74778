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

/// A cube whose six faces are the same chain of uniform levels: 8x8 red, 4x4 green, 2x2
/// blue, 1x1 white (so any sample on a level is that level's colour exactly).
fn level_coloured_cube() -> [TextureData; 6] {
    use engine::texture::{MipLevel, TexelFormat};
    let colours = [
        [255, 0, 0, 255],
        [0, 255, 0, 255],
        [0, 0, 255, 255],
        [255; 4],
    ];
    std::array::from_fn(|_| {
        let levels: Vec<MipLevel> = (0..4)
            .map(|k| {
                let side = 8u32 >> k;
                MipLevel {
                    width: side,
                    height: side,
                    data: colours[k].repeat((side * side) as usize),
                }
            })
            .collect();
        TextureData::from_levels(TexelFormat::Rgba8Unorm, levels, "pixels", "rgba8").unwrap()
    })
}

/// The cube footprint and the ignored address modes against values worked by hand on the
/// +z face (s = (x/z + 1)/2, t = (-y/z + 1)/2, 8 texels at level 0, MIPFILTER POINT: the
/// nearest level to log2 of the footprint in texels).
#[test]
fn the_cube_footprint_is_measured_on_the_selected_face() {
    let faces = level_coloured_cube();
    let states = SamplerStates {
        mip_filter: TextureFilter::Point,
        ..SamplerStates::default()
    };
    let (red, green, blue, white) = (
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::ONE,
    );
    let z = DVec3::ZERO;
    // (direction, ddx, ddy, the level's colour)
    for (dir, ddx, ddy, want) in [
        // s 0.75 -> (0.5/1.5 + 1)/2 = 2/3: 2/3 of a texel, LOD -0.58: level 0
        (DVec3::new(0.5, 0.0, 1.0), DVec3::new(0.0, 0.0, 0.5), z, red),
        // s 0.75 -> 1.25: 4 texels, LOD 2
        (
            DVec3::new(0.5, 0.0, 1.0),
            DVec3::new(1.0, 0.0, 0.0),
            z,
            blue,
        ),
        // s 0.75 -> 1.0: 2 texels, LOD 1
        (
            DVec3::new(0.5, 0.0, 1.0),
            DVec3::new(0.5, 0.0, 0.0),
            z,
            green,
        ),
        // t 0.25 -> (-0.5/1.5 + 1)/2 = 1/3 along ddy: 2/3 of a texel, level 0
        (DVec3::new(0.0, 0.5, 1.0), z, DVec3::new(0.0, 0.0, 0.5), red),
        // t 0.25 -> 0 along ddy: 2 texels, LOD 1
        (
            DVec3::new(0.0, 0.5, 1.0),
            z,
            DVec3::new(0.0, 0.5, 0.0),
            green,
        ),
        // s 0.5 -> 3.5 along ddx: 24 texels, LOD 4.6, the last level
        (
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(6.0, 0.0, 0.0),
            z,
            white,
        ),
    ] {
        let got = sample_cube(&faces, &states, dir, ddx, ddy).unwrap();
        assert_eq!(got.face, CubeFace::PositiveZ);
        let rgb = got.sample.value.truncate();
        assert!(
            (rgb - want).abs().max_element() < 1e-12,
            "{dir:?} ddx {ddx:?} ddy {ddy:?}: {rgb:?}, want {want:?} (LOD {})",
            got.sample.lod
        );
    }
}

/// Address modes do not apply to cube maps (Wine's `test_cube_wrap`): with BORDER asked for
/// in u and v and LINEAR filtering, a sample half a texel from a face edge still reads only
/// the face (CLAMP), never the border colour.
#[test]
fn the_cube_sampler_clamps_whatever_the_address_modes() {
    use engine::TextureAddress;
    let faces = level_coloured_cube();
    let states = SamplerStates {
        address_u: TextureAddress::Border,
        address_v: TextureAddress::Border,
        address_w: TextureAddress::Border,
        border_color: engine::glam::Vec4::new(0.0, 0.0, 0.0, 0.0),
        mag_filter: TextureFilter::Linear,
        min_filter: TextureFilter::Linear,
        ..SamplerStates::default()
    };
    // s or t = 0.995 (texel coordinate 7.96: LINEAR weighs texel 7 and the one past the edge)
    for dir in [DVec3::new(0.99, 0.0, 1.0), DVec3::new(0.0, -0.99, 1.0)] {
        let got = sample_cube(&faces, &states, dir, DVec3::ZERO, DVec3::ZERO).unwrap();
        assert!(
            (got.sample.value - engine::glam::DVec4::new(1.0, 0.0, 0.0, 1.0))
                .abs()
                .max_element()
                < 1e-12,
            "{dir:?} at {:?}: {:?}",
            got.st,
            got.sample.value
        );
    }
}

/// No API defines the sample of a zero or non-finite direction: the f64 cube sampler gives
/// none (and the GPU comparison skips those pixels); a finite non-zero one selects a face.
#[test]
fn a_zero_or_non_finite_direction_selects_no_face() {
    use engine::reference::texcoord::cube_face;
    for d in [
        DVec3::ZERO,
        DVec3::new(f64::INFINITY, 0.0, 0.0),
        DVec3::new(0.0, f64::NAN, 1.0),
    ] {
        assert!(cube_face(d).is_none(), "{d:?}");
    }
    let faces = level_coloured_cube();
    let z = DVec3::ZERO;
    assert!(sample_cube(&faces, &SamplerStates::default(), z, z, z).is_none());
    assert_eq!(
        cube_face(DVec3::new(0.0, -1e-300, 0.0)).unwrap().0,
        CubeFace::NegativeY
    );
}
