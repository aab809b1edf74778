//! A vertex shader's oT0 at the fixed-function texture stages: of TEXTURETRANSFORMFLAGS
//! only PROJECTED still applies (neither the matrix nor COUNT: the shader computes the
//! coordinate), and it divides by w whatever COUNT says (COUNT3 | PROJECTED included, as
//! Windows draws it and Wine's `test_texture_transform_flags` expects; wined3d divides
//! COUNT3 by z there, the test's `todo_wine`). The shader writes oT0 = (0.625, 1.375, 2, 4)
//! everywhere, and the stage reads a 4x4 texture with POINT (WRAP): texel (0, 1) divided by
//! w (uv (0.15625, 0.34375)), texel (2, 1) not divided (uv (0.625, 0.375) after WRAP); by z
//! it would be texel (1, 2) (uv (0.3125, 0.6875)): each inside its texel. A ps_1_4 ignores
//! PROJECTED: its `texld r0, t0` under COUNT4 | PROJECTED reads texel (2, 1), and its
//! `texcrd r0.rgb, t0_dw.xyw` divides by the shader's own w.

use engine::glam::{Mat4, Vec2};
use engine::texture::Texture;
use engine::{
    Mesh, SamplerStates, StageCoords, TextureData, TextureTransform, Textures, TransformCount,
};
use scene_tests::{random_rgba8, renderer, screen_quad};

const SIZE: u32 = 16;

const VS: &str = "vs_1_1\ndcl_position v0\ndef c0, 0.625, 1.375, 2, 4\nmov oPos, v0\nmov oT0, c0";

/// A scene drawing a target-filling quad by [`VS`] (and `ps`), with `textures`.
fn scene(textures: Textures, ps: Option<&str>) -> engine::Scene {
    let mut s = engine::load_scene_str(
        "(states: (lighting: false, cull_mode: None))",
        "vs_texture_flags.ron",
    )
    .unwrap()
    .scene;
    let (vc, pc) = ([[0.0f32; 4]; 96], [[0.0f32; 4]; 8]);
    let program = s
        .programs
        .register_assembly(
            "flags.vsh",
            Some(engine::VsSource {
                text: VS,
                declaration: &[],
                constants: &vc,
                bindings: Default::default(),
            }),
            ps.map(|text| engine::PsSource {
                text,
                constants: &pc,
            }),
        )
        .unwrap();
    let quad = Mesh::new(screen_quad(Vec2::ZERO, Vec2::ONE, 0.0, SIZE));
    s.world.spawn((quad, textures, program));
    s
}

/// `texture` at stage 0 (SELECTARG1 TEXTURE) with COUNT `count`, PROJECTED `projected` and
/// a matrix that a vertex shader's coordinate ignores (a scale that would move every texel).
fn stage0(texture: &Texture, count: TransformCount, projected: bool) -> Textures {
    let mut textures = Textures::single(texture.clone(), SamplerStates::default());
    textures.ops = scene_tests::select_texture_ops();
    let transform = TextureTransform {
        matrix: Mat4::from_scale(engine::glam::Vec3::splat(3.0)),
        count,
        projected,
    };
    let coords = StageCoords {
        transform,
        ..StageCoords::default()
    };
    textures.set_coords(0, coords);
    textures
}

#[test]
fn count_and_projected_divide_a_vertex_shader_s_coordinate() {
    let Some(mut r) = renderer() else { return };
    let texels = random_rgba8(16, 3);
    let texture = Texture::new(TextureData::from_rgba8(4, 4, texels.clone()).unwrap());
    let texel = |i: usize, j: usize| &texels[(j * 4 + i) * 4..(j * 4 + i) * 4 + 3];
    let (by_w, undivided) = (texel(0, 1), texel(2, 1));
    assert!(
        by_w != undivided && texel(1, 2) != by_w,
        "the texels tell the divisors apart"
    );
    let cases = [
        (TransformCount::Disable, true, by_w),
        (TransformCount::Count2, true, by_w),
        (TransformCount::Count3, true, by_w),
        (TransformCount::Count4, true, by_w),
        (TransformCount::Count3, false, undivided),
        (TransformCount::Count4, false, undivided),
    ];
    for (count, projected, want) in cases {
        let img = r.render(&scene(stage0(&texture, count, projected), None), SIZE, SIZE);
        for p in img.unwrap().pixels() {
            assert_eq!(&p.0[..3], want, "{count:?} projected {projected}");
        }
    }
    // ps_1_4 samples its own coordinate, PROJECTED or not
    let textures = stage0(&texture, TransformCount::Count4, true);
    let ps = "ps_1_4\ntexld r0, t0";
    let img = r.render(&scene(textures, Some(ps)), SIZE, SIZE).unwrap();
    for p in img.pixels() {
        assert_eq!(
            &p.0[..3],
            undivided,
            "ps_1_4 texld under COUNT4 | PROJECTED"
        );
    }
    // ps_1_4 divides by the shader's own w: (0.625, 1.375) / 4 = (0.15625, 0.34375), b 1
    let ps = "ps_1_4\ntexcrd r0.rgb, t0_dw.xyw\nmov r0.a, c0.a";
    let textures = stage0(&texture, TransformCount::Count3, false);
    let img = r.render(&scene(textures, Some(ps)), SIZE, SIZE).unwrap();
    for p in img.pixels() {
        let want = [40, 88, 255];
        assert!(
            p.0.iter().zip(want).all(|(g, w)| g.abs_diff(w) <= 1),
            "{:?}, want {want:?}",
            p.0
        );
    }
}
