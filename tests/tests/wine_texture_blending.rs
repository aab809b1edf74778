//! Wine's d3d9 `visual.c` `test_texture_blending`: 19 stage chains over a 1x1 red A8R8G8B8
//! texture (alpha 0) and a 1x1 V8U8 bump map (U 0, V -1), on a full-screen quad with
//! diffuse 0x80ffff02 and no texture coordinates, read back with alpha at (320, 240),
//! tolerance 1. Before each case every stage gets Wine's `default_stage_state` (COLOROP
//! and ALPHAOP DISABLE on every stage, stage 0 included; arguments TEXTURE / CURRENT /
//! CURRENT; RESULTARG CURRENT; bump states and CONSTANT 0), then the case's states.
//! These pin down TEMP's start value, ALPHAOP DISABLE keeping the destination's alpha,
//! and a BUMPENVMAP stage writing nothing (neither its ALPHAOP nor its RESULTARG).

use engine::glam::{Vec2, Vec3};
use engine::texture::{MipLevel, TexelFormat, Texture};
use engine::{
    load_scene_str, ArgSource, Mesh, MeshData, ResultArg, SamplerStates, StageOps, TextureArg,
    TextureData, TextureOp, Textures, Vertex,
};
use scene_tests::{color_match, d3dcolor, pixel, renderer};

use ArgSource as A;
use TextureOp as Op;

/// A stage's texture in a case.
#[derive(Clone, Copy)]
enum Tex {
    None,
    Red,
    Bump,
}

/// One stage of a case: its texture and what the case sets.
struct Stage {
    texture: Tex,
    set: fn(&mut StageOps),
}

fn arg(a: ArgSource) -> TextureArg {
    TextureArg::new(a)
}

/// BUMPENVMAP with the case's matrix {1, 1, 0, 0} (M00, M01, M10, M11).
fn bump(o: &mut StageOps) {
    o.color_op = Op::BumpEnvMap;
    o.bump_env.matrix = [1.0, 1.0, 0.0, 0.0];
}

fn select_both(o: &mut StageOps, a: ArgSource) {
    o.color_op = Op::SelectArg1;
    o.color_args[1] = arg(a);
    o.alpha_op = Op::SelectArg1;
    o.alpha_args[1] = arg(a);
}

/// RED: MODULATE(TEXTURE, CURRENT), ALPHAOP SELECTARG1(CURRENT).
fn red_modulate(o: &mut StageOps) {
    o.color_op = Op::Modulate;
    o.alpha_op = Op::SelectArg1;
    o.alpha_args[1] = arg(A::Current);
}

fn constant_to_temp(o: &mut StageOps) {
    select_both(o, A::Constant);
    o.result = ResultArg::Temp;
    o.constant = d3dcolor(0x01234567);
}

fn st(texture: Tex, set: fn(&mut StageOps)) -> Stage {
    Stage { texture, set }
}

/// Wine's 19 cases: expected ARGB, then the stages it sets (the rest keep the defaults).
fn cases() -> Vec<(u32, Vec<Stage>)> {
    vec![
        (0x80ffff02, vec![st(Tex::None, |_| {})]),
        (
            0x80ffff02,
            vec![st(Tex::None, |o| {
                o.color_op = Op::SelectArg1;
                o.color_args[1] = arg(A::Current);
            })],
        ),
        (
            0x80ffff02,
            vec![st(Tex::None, |o| select_both(o, A::Current))],
        ),
        (
            0x80ffff02,
            vec![st(Tex::None, |o| select_both(o, A::Diffuse))],
        ),
        (0x00000000, vec![st(Tex::None, |o| select_both(o, A::Temp))]),
        (
            0x80f0f000,
            vec![
                st(Tex::None, |o| {
                    o.color_op = Op::SelectArg1;
                    o.color_args[1] = arg(A::Current);
                }),
                st(Tex::None, |o| {
                    o.color_op = Op::Subtract;
                    o.color_args[1] = arg(A::Current);
                    o.color_args[2] = arg(A::Constant);
                    o.constant = d3dcolor(0x0f0f0f0f);
                }),
            ],
        ),
        (
            0x71f0f000,
            vec![
                st(Tex::None, |o| select_both(o, A::Current)),
                st(Tex::None, |o| {
                    *o = o
                        .color(Op::Subtract, arg(A::Current), arg(A::Constant))
                        .alpha(Op::Subtract, arg(A::Current), arg(A::Constant));
                    o.constant = d3dcolor(0x0f0f0f0f);
                }),
            ],
        ),
        (
            0x80ff0000,
            vec![
                st(Tex::Bump, |o| {
                    bump(o);
                    o.alpha_op = Op::SelectArg1;
                    o.alpha_args[1] = arg(A::Texture);
                }),
                st(Tex::Red, |o| o.color_op = Op::Modulate),
            ],
        ),
        (
            0x80ff0000,
            vec![
                st(Tex::Bump, |o| {
                    bump(o);
                    o.alpha_op = Op::SelectArg1;
                    o.alpha_args[1] = arg(A::Diffuse);
                }),
                st(Tex::Red, |o| o.color_op = Op::Modulate),
            ],
        ),
        (
            0x80ff0000,
            vec![
                st(Tex::Bump, |o| {
                    bump(o);
                    o.alpha_op = Op::SelectArg1;
                    o.alpha_args[1] = arg(A::Temp);
                }),
                st(Tex::Red, red_modulate),
            ],
        ),
        (
            0x00ff0000,
            vec![
                st(Tex::Bump, |o| {
                    bump(o);
                    o.alpha_op = Op::SelectArg1;
                    o.alpha_args[1] = arg(A::Temp);
                }),
                st(Tex::Red, |o| {
                    o.color_op = Op::Modulate;
                    o.alpha_op = Op::SelectArg1;
                    o.alpha_args[1] = arg(A::Temp);
                }),
            ],
        ),
        (
            0x80ff0000,
            vec![
                st(Tex::Bump, |o| {
                    bump(o);
                    o.alpha_op = Op::SelectArg1;
                    o.alpha_args[1] = arg(A::Current);
                }),
                st(Tex::Red, red_modulate),
            ],
        ),
        (
            0x80ff0000,
            vec![
                st(Tex::Bump, |o| {
                    bump(o);
                    *o = o.alpha(Op::Add, arg(A::Diffuse), arg(A::Constant));
                    o.constant = d3dcolor(0x0fffffff);
                }),
                st(Tex::Red, red_modulate),
            ],
        ),
        (
            0x80ff0000,
            vec![
                st(Tex::Bump, |o| {
                    bump(o);
                    *o = o.alpha(Op::Modulate2x, arg(A::Diffuse), arg(A::Constant));
                    o.constant = d3dcolor(0x01ffffff);
                }),
                st(Tex::Red, red_modulate),
            ],
        ),
        (
            0x80ffff00,
            vec![
                st(Tex::Bump, |o| {
                    bump(o);
                    *o = o.alpha(Op::Modulate2x, arg(A::Current), arg(A::Constant));
                    o.constant = d3dcolor(0x01ffffff);
                }),
                st(Tex::Red, |o| {
                    *o = o
                        .color(Op::Modulate, arg(A::Current), arg(A::Current))
                        .alpha(Op::SelectArg1, arg(A::Current), arg(A::Constant));
                    o.alpha_args[0] = arg(A::Constant);
                }),
            ],
        ),
        (0x01234567, case15()),
        (
            0x00234567,
            vec![
                st(Tex::None, constant_to_temp),
                st(Tex::Bump, |o| {
                    bump(o);
                    o.alpha_op = Op::SelectArg1;
                    o.alpha_args[1] = arg(A::Temp);
                }),
                st(Tex::Red, |o| select_both(o, A::Texture)),
                st(Tex::None, |o| {
                    o.color_op = Op::SelectArg1;
                    o.color_args[1] = arg(A::Temp);
                }),
            ],
        ),
        // Wine lists case 15 twice
        (0x01234567, case15()),
        (
            0x01234567,
            vec![
                st(Tex::None, |o| {
                    select_both(o, A::Constant);
                    o.constant = d3dcolor(0x01234567);
                }),
                st(Tex::Bump, |o| {
                    bump(o);
                    o.alpha_op = Op::SelectArg1;
                    o.alpha_args[1] = arg(A::Temp);
                    o.result = ResultArg::Temp;
                }),
                st(Tex::Red, |o| {
                    select_both(o, A::Texture);
                    o.result = ResultArg::Temp;
                }),
                st(Tex::None, |o| select_both(o, A::Current)),
            ],
        ),
    ]
}

fn case15() -> Vec<Stage> {
    vec![
        st(Tex::None, constant_to_temp),
        st(Tex::Bump, |o| {
            bump(o);
            o.alpha_op = Op::SelectArg1;
            o.alpha_args[1] = arg(A::Temp);
            o.result = ResultArg::Temp;
        }),
        st(Tex::Red, |o| select_both(o, A::Texture)),
        st(Tex::None, |o| select_both(o, A::Temp)),
    ]
}

/// Wine's `default_stage_state`: every stage disabled, D3D9's default arguments.
fn default_stage_state() -> StageOps {
    let mut o = StageOps::default_for(1);
    o.color_op = Op::Disable;
    o.alpha_op = Op::Disable;
    o
}

#[test]
fn test_texture_blending_all_cases() {
    let Some(mut r) = renderer() else { return };
    let red = Texture::from_rgba8(1, 1, vec![0xff, 0, 0, 0]).unwrap();
    let level = MipLevel {
        width: 1,
        height: 1,
        data: vec![0, 0xff, 127, 127], // V8U8 0xff00: U 0, V -1 (as SNORM (u, v, 1, 1))
    };
    let bump_map = Texture::new(
        TextureData::from_levels(TexelFormat::Rgba8Snorm, vec![level], "wine", "v8u8").unwrap(),
    );
    let v = |x: f32, y: f32| Vertex {
        texcoord: Vec2::ZERO,
        color1: d3dcolor(0x80ffff02),
        ..Vertex::new(Vec3::new(x, y, 0.1), Vec3::ZERO)
    };
    let mesh = Mesh::new(MeshData::new(
        vec![v(-1.0, -1.0), v(-1.0, 1.0), v(1.0, -1.0), v(1.0, 1.0)],
        engine::mesh::strip_to_list(4),
        true,
        false,
    ));
    for (i, (want, stages)) in cases().into_iter().enumerate() {
        let mut scene = load_scene_str(
            "(size: (640, 480), clear_color: (0.0, 1.0, 0.0, 1.0), states: (lighting: false))",
            "wine_texture_blending.ron",
        )
        .unwrap()
        .scene;
        let mut t = Textures::default();
        for s in 0..8 {
            t.set_ops(s, default_stage_state());
        }
        for (s, stage) in stages.iter().enumerate() {
            let mut ops = default_stage_state();
            (stage.set)(&mut ops);
            t.set_ops(s, ops);
            match stage.texture {
                Tex::None => {}
                Tex::Red => {
                    t.set(s, red.clone(), SamplerStates::default());
                }
                Tex::Bump => {
                    t.set(s, bump_map.clone(), SamplerStates::default());
                }
            }
        }
        scene.world.spawn((mesh.clone(), t));
        let img = r.render(&scene, 640, 480).unwrap();
        let got = (u32::from(img.get_pixel(320, 240).0[3]) << 24) | pixel(&img, 320, 240);
        assert!(
            color_match(got, want, 1),
            "test_texture_blending case {i}: 0x{got:08x}, Wine expects 0x{want:08x}"
        );
    }
}
