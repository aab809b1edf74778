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
        // the diffuse colour is in the stream (else it reads as white, and MODULATE
        // TEXTURE, DIFFUSE would draw what SELECTARG1 TEXTURE draws)
        m.has_color1 = true;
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
    // the left half SELECTARG1 TEXTURE, the right half `second`
    let mut frame = |second: Textures| {
        let mut s = flat_scene();
        let first = textures_at(0, &texture, states, StageCoords::default());
        s.world.spawn((half(-1.0), first));
        s.world.spawn((half(0.0), second));
        r.render(&s, SIZE, SIZE).unwrap()
    };
    for second in seconds {
        let (shared, apart) = (frame(second(&texture)), frame(second(&copy)));
        assert_eq!(scene_tests::max_lsb_diff(&shared, &apart, 4), 0);
        // the halves differ: the transform or the op shows
        let half_of =
            |x0: u32| image::imageops::crop_imm(&shared, x0, 0, SIZE / 2, SIZE).to_image();
        assert_ne!(half_of(0).as_raw(), half_of(SIZE / 2).as_raw());
    }
    // MODULATE by the grey diffuse halves each texel SELECTARG1 draws there (within 1 LSB)
    let selected = frame(textures_at(0, &texture, states, StageCoords::default()));
    let modulated = frame(modulate(&texture));
    for (x, y) in (SIZE / 2..SIZE).flat_map(|x| (0..SIZE).map(move |y| (x, y))) {
        let (full, halved) = (selected.get_pixel(x, y).0, modulated.get_pixel(x, y).0);
        for c in 0..3 {
            let want = f32::from(full[c]) * 0.5;
            assert!(
                (f32::from(halved[c]) - want).abs() <= 1.0,
                "({x}, {y}) channel {c}: {} against {full:?} / 2",
                halved[c]
            );
        }
    }
}

/// Set 0 (0.875, 0.125) and set 1 (0.25, 0.5, 0.75) on a screen quad's left or right half.
fn two_set_half(x0: f32) -> Mesh {
    let mut m = screen_quad(Vec2::new(0.875, 0.125), Vec2::new(0.875, 0.125), 0.0, SIZE);
    for v in &mut m.vertices {
        v.position.x = x0 + 0.5 * (v.position.x + 1.0);
    }
    let values = vec![engine::glam::Vec4::new(0.25, 0.5, 0.75, 1.0); m.vertices.len()];
    let set = engine::TexcoordSet {
        components: 3,
        values,
    };
    Mesh::new(m.with_texcoord_set(set).unwrap())
}

/// `texcoord t1; mov r0, t1`: stage 1's coordinate, set 1 by its default TEXCOORDINDEX.
fn texcoord_t1(s: &mut Scene) -> engine::ShaderProgram {
    let c = [[0.0f32; 4]; 8];
    let ps = "ps_1_1\ntexcoord t1\nmov r0, t1";
    s.programs
        .register_assembly(
            "t1.psh",
            None,
            Some(engine::PsSource {
                text: ps,
                constants: &c,
            }),
        )
        .unwrap()
}

/// Asserts every pixel of columns `x0..x0 + SIZE / 2` is set 1's (0.25, 0.5, 0.75) in 8 bits.
fn assert_set_1(img: &image::RgbaImage, x0: u32) {
    let want = [64, 128, 191];
    for (x, y) in (x0..x0 + SIZE / 2).flat_map(|x| (0..SIZE).map(move |y| (x, y))) {
        let p = img.get_pixel(x, y).0;
        assert!(
            p.iter().zip(want).all(|(g, w)| g.abs_diff(w) <= 1),
            "({x}, {y}): {p:?}, want {want:?} (set 1, not set 0's (223, 32, 0))"
        );
    }
}

/// A pixel shader's `texcoord t1` on an entity without `Textures` reads set 1: its stage 1
/// exists, block and all (TEXCOORDINDEX 1), though nothing is bound.
#[test]
fn a_pixel_shader_s_stage_1_coordinate_exists_without_textures() {
    let Some(mut r) = renderer() else { return };
    let mut s = flat_scene();
    let program = texcoord_t1(&mut s);
    s.world.spawn((two_set_half(-1.0), program));
    s.world.spawn((two_set_half(0.0), program));
    let img = r.render(&s, SIZE, SIZE).unwrap();
    assert_set_1(&img, 0);
    assert_set_1(&img, SIZE / 2);
}

/// An entity drawn by the fixed-function stages and one drawn by a pixel shader that reads
/// stage 1 share a `Textures` with stage 0 alone: the first is drawn first, and the second
/// still has its own stage 1 (a set of two stages, not the first's of one).
#[test]
fn a_pixel_shader_s_stages_are_its_own_when_it_shares_textures() {
    let Some(mut r) = renderer() else { return };
    let texture = Texture::new(TextureData::from_rgba8(8, 8, random_rgba8(64, 11)).unwrap());
    let textures = textures_at(
        0,
        &texture,
        SamplerStates::default(),
        StageCoords::default(),
    );
    let mut s = flat_scene();
    let program = texcoord_t1(&mut s);
    s.world.spawn((two_set_half(-1.0), textures.clone()));
    s.world.spawn((two_set_half(0.0), textures, program));
    let img = r.render(&s, SIZE, SIZE).unwrap();
    assert_set_1(&img, SIZE / 2);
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

/// The G-buffer's texture probes: a texture at stage 1 alone reads at stage 1 (its
/// coordinates and a texel), and stage 0, in the layout without a texture, probes its
/// coordinates and a zero sample (not its white dummy's texel).
#[test]
fn the_gbuffer_probes_an_unbound_stage_as_zero() {
    let Some(mut r) = renderer() else { return };
    let texture = Texture::new(TextureData::from_rgba8(8, 8, random_rgba8(64, 13)).unwrap());
    let mut s = flat_scene();
    let mesh = Mesh::new(screen_quad(Vec2::ZERO, Vec2::ONE, 0.0, SIZE));
    let coords = StageCoords::default();
    s.world.spawn((
        mesh,
        textures_at(1, &texture, SamplerStates::default(), coords),
    ));
    let g = r.gbuffer(&s, SIZE, SIZE).unwrap();
    assert!(
        g.entity.iter().all(Option::is_some),
        "the quad covers the target"
    );
    assert!(g.sample[0].iter().all(|v| *v == engine::glam::Vec4::ZERO));
    assert!(
        g.sample[1].iter().any(|v| *v != engine::glam::Vec4::ZERO),
        "stage 1's texels"
    );
    assert_eq!(g.texcoord[0], g.texcoord[1], "both stages read set 0");
    assert!(
        g.texcoord[0].iter().any(|t| t.x > 0.5 && t.y > 0.5),
        "and it is not zero"
    );
}
