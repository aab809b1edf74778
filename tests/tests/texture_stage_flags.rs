//! A texture reads the same at stage 1 as at stage 0: the per-stage facts a texture set
//! hands the shader (the stage is bound, needs the manual sampler, holds a cube map) hold
//! for every stage, not only the first. Each scene renders with its texture at stage 0
//! (SELECTARG1 TEXTURE) and again at stage 1 behind a stage 0 that selects DIFFUSE (the
//! same coordinates: set 0, or the same generation); the two images are equal byte for
//! byte.

use engine::glam::Mat4;
use engine::glam::{Vec2, Vec3};
use engine::stage_ops::{ArgSource, StageStates, TextureArg, TextureOp};
use engine::texture::Texture;
use engine::{
    Camera, Mesh, SamplerStates, Scene, StageCoords, TexCoordGen, TextureAddress, TextureData,
    TextureTransform, Textures, TransformCount,
};
use scene_tests::{random_rgba8, renderer, screen_quad};

const SIZE: u32 = 48;

fn select(source: ArgSource) -> engine::stage_ops::StageOps {
    let a = TextureArg::new(source);
    let c = TextureArg::new(ArgSource::Current);
    StageStates::default().0[0]
        .color(TextureOp::SelectArg1, a, c)
        .alpha(TextureOp::SelectArg1, a, c)
}

/// `texture` with `states` (and `coords`) at `stage` (0 or 1); stage 0 selects DIFFUSE
/// when the texture is at stage 1.
fn textures_at(
    stage: usize,
    texture: &Texture,
    states: SamplerStates,
    coords: StageCoords,
) -> Textures {
    let mut ops = StageStates::default();
    ops.0[0] = select(ArgSource::Diffuse);
    ops.0[stage] = select(ArgSource::Texture);
    let mut t = Textures {
        ops,
        ..Textures::default()
    };
    t.set(stage, texture.clone(), states);
    t.stages[stage].as_mut().unwrap().texcoord_index = 0;
    t.set_coords(stage, coords);
    t
}

/// Renders `scene` with `mesh` textured at stage 0 and at stage 1; asserts the images are
/// equal and that the texture shows (the stage-0 image is not the untextured one).
fn assert_same_at_both_stages(
    scene: impl Fn() -> Scene,
    mesh: &Mesh,
    texture: &Texture,
    states: SamplerStates,
    coords: StageCoords,
) {
    let Some(mut r) = renderer() else { return };
    let images: Vec<_> = [0, 1]
        .into_iter()
        .map(|stage| {
            let mut s = scene();
            s.world
                .spawn((mesh.clone(), textures_at(stage, texture, states, coords)));
            r.render(&s, SIZE, SIZE).unwrap()
        })
        .collect();
    let mut plain = scene();
    plain.world.spawn((mesh.clone(),));
    let untextured = r.render(&plain, SIZE, SIZE).unwrap();
    assert_ne!(images[0].as_raw(), untextured.as_raw(), "the texture shows");
    let lsb = scene_tests::max_lsb_diff(&images[1], &images[0], 4);
    assert_eq!(lsb, 0, "stage 1 against stage 0: {lsb} LSB ({states:?})");
}

/// Unlit, unculled, identity matrices (the screen quad's clip space).
fn flat_scene() -> Scene {
    engine::load_scene_str(
        "(states: (lighting: false, cull_mode: None))",
        "texture_stage_flags.ron",
    )
    .unwrap()
    .scene
}

/// WRAP (the hardware sampler) and MIRRORONCE (the manual one) over uv -1.5..2.5.
#[test]
fn a_2d_texture_reads_the_same_at_stage_1() {
    let texture = Texture::new(TextureData::from_rgba8(8, 8, random_rgba8(64, 5)).unwrap());
    let mesh = Mesh::new(screen_quad(Vec2::splat(-1.5), Vec2::splat(2.5), 0.0, SIZE));
    for mode in [TextureAddress::Wrap, TextureAddress::MirrorOnce] {
        let states = SamplerStates::default().with_address(mode);
        assert_same_at_both_stages(flat_scene, &mesh, &texture, states, StageCoords::default());
    }
}

/// A cube map read by the camera-space reflection vector of a sphere.
#[test]
fn a_cube_map_reads_the_same_at_stage_1() {
    let faces = std::array::from_fn(|f| {
        TextureData::from_rgba8_levels(8, 8, random_rgba8(64, 20 + f as u32), 1).unwrap()
    });
    let texture = Texture::new(TextureData::cube(faces, "pixels").unwrap());
    let scene = || {
        let mut s = Scene::new();
        s.states.lighting = false;
        s.world.spawn((Camera::look_at_perspective(
            Vec3::new(0.3, 0.4, -2.6),
            Vec3::ZERO,
            Vec3::Y,
            50f32.to_radians(),
            0.1,
            100.0,
        ),));
        s
    };
    let mesh = Mesh::new(engine::primitives::uv_sphere(1.0, 16, 32));
    let coords = StageCoords {
        generate: TexCoordGen::CameraSpaceReflectionVector,
        ..StageCoords::default()
    };
    assert_same_at_both_stages(scene, &mesh, &texture, SamplerStates::default(), coords);
}

/// Two entities with one texture and sampler but different coordinate processing (an
/// identity and a 2x texture transform) or different stage ops (SELECTARG1 TEXTURE and
/// MODULATE TEXTURE, DIFFUSE with a grey diffuse) keep their own: each frame equals one
/// where the second entity's texture is a separate copy, which no texture set can share.
#[test]
fn entities_that_differ_only_in_their_coordinates_or_ops_keep_their_own() {
    let Some(mut r) = renderer() else { return };
    let data = || TextureData::from_rgba8(8, 8, random_rgba8(64, 9)).unwrap();
    let (texture, copy) = (Texture::new(data()), Texture::new(data()));
    let half = |x0: f32| {
        let mut m = screen_quad(Vec2::ZERO, Vec2::ONE, 0.0, SIZE);
        for v in &mut m.vertices {
            v.position.x = x0 + 0.5 * (v.position.x + 1.0);
            v.color1 = engine::glam::Vec4::new(0.5, 0.5, 0.5, 1.0);
        }
        Mesh::new(m)
    };
    let scaled = StageCoords {
        transform: TextureTransform::new(
            Mat4::from_scale(Vec3::new(2.0, 2.0, 1.0)),
            TransformCount::Count2,
        ),
        ..StageCoords::default()
    };
    let states = SamplerStates::default();
    let modulate = |t: &Texture| {
        let mut x = textures_at(0, t, states, StageCoords::default());
        x.ops.0[0] = x.ops.0[0].color(
            TextureOp::Modulate,
            TextureArg::new(ArgSource::Texture),
            TextureArg::new(ArgSource::Diffuse),
        );
        x
    };
    let seconds: [&dyn Fn(&Texture) -> Textures; 2] =
        [&|t| textures_at(0, t, states, scaled), &modulate];
    for second in seconds {
        let mut frame = |t: &Texture| {
            let mut s = flat_scene();
            let first = textures_at(0, &texture, states, StageCoords::default());
            s.world.spawn((half(-1.0), first));
            s.world.spawn((half(0.0), second(t)));
            r.render(&s, SIZE, SIZE).unwrap()
        };
        let (shared, apart) = (frame(&texture), frame(&copy));
        assert_eq!(scene_tests::max_lsb_diff(&shared, &apart, 4), 0);
        // the halves differ: the transform or the op shows
        let half_of =
            |x0: u32| image::imageops::crop_imm(&shared, x0, 0, SIZE / 2, SIZE).to_image();
        assert_ne!(half_of(0).as_raw(), half_of(SIZE / 2).as_raw());
    }
}

/// A pixel shader that reads stage 1 on an entity without `Textures`: its layout still
/// holds stages 0 and 1 (each reads (0, 0, 0, 1), a stage without a texture), so `mad r0,
/// t1, c0, c1` draws c1 + (0, 0, 0, c0.a) = (0.25, 0.5, 0.75, 1).
#[test]
fn a_pixel_shader_s_stages_exist_without_textures() {
    let Some(mut r) = renderer() else { return };
    let mut s = flat_scene();
    let c = [[0.0f32; 4]; 8];
    let program = s
        .programs
        .register_assembly(
            "stages.psh",
            None,
            Some(engine::PsSource {
                text: "ps_1_1\ndef c0, 0.5, 0.5, 0.5, 1\ndef c1, 0.25, 0.5, 0.75, 0\n\
                       tex t0\ntex t1\nmad r0, t1, c0, c1",
                constants: &c,
            }),
        )
        .unwrap();
    let quad = Mesh::new(screen_quad(Vec2::ZERO, Vec2::ONE, 0.0, SIZE));
    s.world.spawn((quad, program));
    let img = r.render(&s, SIZE, SIZE).unwrap();
    let want = [64, 128, 191, 255];
    for p in img.pixels() {
        assert!(
            p.0.iter().zip(want).all(|(g, w)| g.abs_diff(w) <= 1),
            "{:?}, want {want:?}",
            p.0
        );
    }
}
