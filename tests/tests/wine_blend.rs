//! Wine's d3d9 `visual.c` alpha-test, blending, stencil and depth-bias tests, rebuilt with
//! Wine's setups, pixel positions and tolerances (640x480, identity matrices; research
//! notes: every state each draw sets). D3D9 sets states between draws; here each draw is an
//! entity with its own `DrawStates`, drawn in entity order.
//!
//! - `alphatest_test`: the fixed-function loop, all 8 functions at ALPHAREF 0x90, 0x80,
//!   0x70 and 0xff70 (masked to 0x70).
//! - `test_blend`: both halves (SRCALPHA / INVSRCALPHA, and DESTALPHA / INVDESTALPHA
//!   against the back buffer's alpha 0x80 and on an X8R8G8B8 render target, where
//!   DESTALPHA is ONE).
//! - `stencil_cull_test`: all three parts (one-sided and two-sided stencil under each
//!   CULLMODE, the reference's low byte).
//! - `test_depthbias`: the bias row on the engine's depth format.
//!
//! Pending: `alphatest_test`'s ps_1_1 loop (the ps_1_x assembler issue).

use engine::glam::Vec3;
use engine::{
    ArgSource, BlendFactor, CompareFunc, CullMode, DrawStates, Mesh, MeshData, RenderStates, Scene,
    StageOps, StencilFace, StencilOp, TextureArg, TextureOp, Textures, Vertex,
};
use scene_tests::{color_match, d3dcolor, pixel, renderer};

fn check(img: &image::RgbaImage, (x, y): (u32, u32), want: u32, tol: u32, case: &str) {
    let got = pixel(img, x, y);
    assert!(
        color_match(got, want, tol),
        "{case}: ({x}, {y}) is 0x{got:06x}, Wine expects 0x{want:06x} (tolerance {tol})"
    );
}

/// A D3D9 scene: identity camera, LIGHTING off, cleared to `clear`.
fn scene(clear: u32, states: RenderStates) -> Scene {
    let mut s = Scene::new();
    s.clear_color = d3dcolor(clear);
    s.states = RenderStates {
        lighting: false,
        ..states
    };
    let id = engine::d3d_from_mat4(&engine::glam::Mat4::IDENTITY);
    s.world.spawn((engine::Camera::from_d3d(&id, &id),));
    s
}

/// Vertices (x, y, z) with one diffuse colour (`None`: no diffuse stream) and indices.
fn mesh(points: &[[f32; 3]], diffuse: Option<u32>, indices: Vec<u32>) -> Mesh {
    let v = points
        .iter()
        .map(|&p| Vertex {
            color1: d3dcolor(diffuse.unwrap_or(0xffffffff)),
            ..Vertex::new(Vec3::from_array(p), Vec3::ZERO)
        })
        .collect();
    Mesh::new(MeshData::new(v, indices, diffuse.is_some(), false))
}

/// A triangle strip of 4 points.
fn strip(points: [[f32; 3]; 4], diffuse: Option<u32>) -> Mesh {
    mesh(&points, diffuse, engine::mesh::strip_to_list(4))
}

const FULL: [[f32; 3]; 4] = [
    [-1.0, -1.0, 0.1],
    [-1.0, 1.0, 0.1],
    [1.0, -1.0, 0.1],
    [1.0, 1.0, 0.1],
];

#[test]
fn alphatest_test_fixed_function_loop() {
    let Some(mut r) = renderer() else { return };
    const P: u32 = 0x00ff00;
    const F: u32 = 0xff0000;
    use CompareFunc::*;
    let rows = [
        (Never, [F, F, F]),
        (Less, [P, F, F]),
        (Equal, [F, P, F]),
        (LessEqual, [P, P, F]),
        (Greater, [F, F, P]),
        (NotEqual, [P, F, P]),
        (GreaterEqual, [F, P, P]),
        (Always, [P, P, P]),
    ];
    for (func, want) in rows {
        for (reference, expect) in [
            (0x90, want[0]),
            (0x80, want[1]),
            (0x70, want[2]),
            (0xff70, want[2]),
        ] {
            let mut s = scene(0x00ff0000, RenderStates::default());
            let draw = DrawStates {
                alpha_test_enable: true,
                alpha_func: func,
                alpha_ref: reference,
                ..DrawStates::default()
            };
            s.world.spawn((strip(FULL, Some(0x8000ff00)), draw));
            let img = r.render(&s, 640, 480).unwrap();
            let case = format!("ALPHAFUNC {func:?}, ALPHAREF {reference:#x}, alpha 0x80");
            check(&img, (320, 240), expect, 1, &case);
        }
    }
}

#[test]
fn the_alpha_test_rounds_alpha_to_eight_bits() {
    // Not Wine's: hand-derived. ALPHAFUNC compares roundEven(alpha * 255) with ALPHAREF, so
    // alpha = 127.8 / 255 counts as 128 (truncation would make it 127) and 127.3 / 255 as
    // 127: GREATEREQUAL 128 keeps the first quad and drops the second.
    let Some(mut r) = renderer() else { return };
    const P: u32 = 0x00ff00;
    const F: u32 = 0xff0000;
    for (alpha, expect) in [(127.8f32, P), (127.3, F)] {
        let mut s = scene(0x00ff0000, RenderStates::default());
        let v: Vec<Vertex> = FULL
            .iter()
            .map(|&p| Vertex {
                color1: engine::glam::Vec4::new(0.0, 1.0, 0.0, alpha / 255.0),
                ..Vertex::new(Vec3::from_array(p), Vec3::ZERO)
            })
            .collect();
        let quad = Mesh::new(MeshData::new(
            v,
            engine::mesh::strip_to_list(4),
            true,
            false,
        ));
        let draw = DrawStates {
            alpha_test_enable: true,
            alpha_func: CompareFunc::GreaterEqual,
            alpha_ref: 0x80,
            ..DrawStates::default()
        };
        s.world.spawn((quad, draw));
        let img = r.render(&s, 64, 48).unwrap();
        let case = format!("alpha {alpha} / 255, GREATEREQUAL 0x80");
        check(&img, (32, 24), expect, 0, &case);
    }
}

#[test]
fn test_blend_both_halves() {
    let Some(mut r) = renderer() else { return };
    // The back buffer cleared with alpha 0x80 (DESTALPHA reads it), a 128x128 X8R8G8B8
    // target cleared the same (its alpha reads 1), both drawing the two blended quads;
    // then the target composited over the right half. Every draw is at z 0.1 under
    // LESSEQUAL, so each passes: ZENABLE off gives the same picture in Wine's draw order
    // (the composite after the quads, not in a transparent phase after it).
    let mut s = scene(
        0x80ff0000,
        RenderStates {
            z_enable: false,
            ..RenderStates::default()
        },
    );
    let mut target = engine::RenderTarget::without_alpha(128, 128).unwrap();
    target.clear_color = d3dcolor(0x80ff0000);
    let id = engine::d3d_from_mat4(&engine::glam::Mat4::IDENTITY);
    s.world
        .spawn((engine::Camera::from_d3d(&id, &id), target.clone()));
    let lower = [
        [-1.0, -1.0, 0.1],
        [-1.0, 0.0, 0.1],
        [1.0, -1.0, 0.1],
        [1.0, 0.0, 0.1],
    ];
    let upper = [
        [-1.0, 0.0, 0.1],
        [-1.0, 1.0, 0.1],
        [1.0, 0.0, 0.1],
        [1.0, 1.0, 0.1],
    ];
    // TSS0 SELECTARG1(TEXTURE) with no texture: the diffuse colour
    let mut t = Textures::default();
    let tex = TextureArg::new(ArgSource::Texture);
    let select = StageOps::default_for(0).color(TextureOp::SelectArg1, tex, tex);
    t.set_ops(0, select);
    let blend = |src, dst| DrawStates {
        alpha_blend_enable: true,
        src_blend: src,
        dest_blend: dst,
        ..DrawStates::default()
    };
    s.world.spawn((
        strip(lower, Some(0x4000ff00)),
        blend(BlendFactor::SrcAlpha, BlendFactor::InvSrcAlpha),
        t.clone(),
    ));
    s.world.spawn((
        strip(upper, Some(0xc00000ff)),
        blend(BlendFactor::DestAlpha, BlendFactor::InvDestAlpha),
        t,
    ));
    // the composite: the right half, XYZ | TEX1, POINT, blending off
    let corners = [
        ([0.0, -1.0, 0.1], [0.0, 1.0]),
        ([0.0, 1.0, 0.1], [0.0, 0.0]),
        ([1.0, -1.0, 0.1], [1.0, 1.0]),
        ([1.0, 1.0, 0.1], [1.0, 0.0]),
    ];
    let v = corners
        .iter()
        .map(|&(p, uv)| Vertex {
            texcoord: engine::glam::Vec2::from(uv),
            ..Vertex::new(Vec3::from_array(p), Vec3::ZERO)
        })
        .collect();
    let composite = Mesh::new(MeshData::new(
        v,
        engine::mesh::strip_to_list(4),
        false,
        false,
    ));
    let mut ct = Textures::single(target.texture().clone(), engine::SamplerStates::default());
    ct.set_ops(0, select);
    s.world.spawn((composite, ct));
    let img = r.render(&s, 640, 480).unwrap();
    check(
        &img,
        (160, 360),
        0xbf4000,
        1,
        "SRCALPHA on the frame buffer",
    );
    check(
        &img,
        (160, 120),
        0x7f0080,
        2,
        "DESTALPHA on the frame buffer",
    );
    check(&img, (480, 360), 0xbf4000, 1, "SRCALPHA on the X8 target");
    check(
        &img,
        (480, 120),
        0x0000ff,
        1,
        "DESTALPHA on the X8 target: ONE, INVDESTALPHA ZERO",
    );
}

/// `stencil_cull_test`'s quadrant `q` (0 lower-left, 1 lower-right, 2 upper-right,
/// 3 upper-left) as both its triangles: {0, 1, 3} (counter-clockwise on screen) then
/// {0, 2, 3} (clockwise), FVF XYZ at z 0.1.
fn stencil_quad(q: usize) -> Mesh {
    let (x, y) = [(-1.0, -1.0), (0.0, -1.0), (0.0, 0.0), (-1.0, 0.0)][q];
    let p = [
        [x, y, 0.1],
        [x + 1.0, y, 0.1],
        [x, y + 1.0, 0.1],
        [x + 1.0, y + 1.0, 0.1],
    ];
    mesh(&p, None, vec![0, 1, 3, 0, 2, 3])
}

fn painter(blue: u32) -> Mesh {
    let p = [
        [-1.0, -1.0, 0.0],
        [1.0, -1.0, 0.0],
        [-1.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
    ];
    strip(p, Some(blue))
}

#[test]
fn stencil_cull_test_all_parts() {
    let Some(mut r) = renderer() else { return };
    let no_z = RenderStates {
        z_enable: false,
        ..RenderStates::default()
    };
    // parts 1 and 2: fill the stencil per winding and cull mode, then paint it visible
    let mut s = scene(0x00ff0000, no_z);
    s.clear_stencil = 0x8;
    let fill = DrawStates {
        stencil_enable: true,
        stencil_ref: 0x3,
        stencil: StencilFace {
            fail: StencilOp::Incr,
            z_fail: StencilOp::Decr,
            pass: StencilOp::Replace,
            ..StencilFace::default()
        },
        ccw_stencil: StencilFace {
            fail: StencilOp::Replace,
            z_fail: StencilOp::Decr,
            pass: StencilOp::Incr,
            ..StencilFace::default()
        },
        ..DrawStates::default()
    };
    for (q, cull, two_sided) in [
        (0, CullMode::Cw, false),
        (1, CullMode::None, true),
        (2, CullMode::Cw, true),
        (3, CullMode::Ccw, true),
    ] {
        let d = DrawStates {
            cull_mode: Some(cull),
            two_sided_stencil_mode: two_sided,
            ..fill
        };
        s.world.spawn((stencil_quad(q), d));
    }
    for i in 0..16u32 {
        let d = DrawStates {
            stencil_enable: true,
            stencil_ref: 0xff00 | i,
            stencil_mask: 0xff,
            stencil: StencilFace {
                func: CompareFunc::Equal,
                ..StencilFace::default()
            },
            cull_mode: Some(CullMode::None),
            ..DrawStates::default()
        };
        s.world.spawn((painter(i * 16), d));
    }
    let img = r.render(&s, 640, 480).unwrap();
    for (p, want, case) in [
        ((160, 420), 0x30, "CCW, one-sided, cull CW: REPLACE"),
        ((160, 300), 0x80, "CW, one-sided, cull CW: culled"),
        ((480, 420), 0x90, "CCW, two-sided, cull off: INCR"),
        ((480, 300), 0x30, "CW, two-sided, cull off: REPLACE"),
        ((160, 180), 0x80, "CCW, two-sided, cull CCW: culled"),
        ((160, 60), 0x30, "CW, two-sided, cull CCW: REPLACE"),
        ((480, 180), 0x90, "CCW, two-sided, cull CW: INCR"),
        ((480, 60), 0x80, "CW, two-sided, cull CW: culled"),
    ] {
        check(&img, p, want, 0, case);
    }
    // part 3: STENCILREF 0x1cc writes 0xcc; LESS with ref 0xdb, mask 0x0f passes there
    let mut s = scene(0x00ff0000, no_z);
    let replace = StencilFace {
        fail: StencilOp::Replace,
        z_fail: StencilOp::Replace,
        pass: StencilOp::Replace,
        ..StencilFace::default()
    };
    let write = DrawStates {
        stencil_enable: true,
        stencil_ref: 0x1cc,
        stencil_mask: 0,
        stencil: replace,
        cull_mode: Some(CullMode::Cw),
        // D3D9 clears the target after this draw: it leaves no colour
        color_write_enable: 0,
        ..DrawStates::default()
    };
    let quad1 = stencil_quad(0);
    let ccw_half = MeshData::new(quad1.vertices.clone(), vec![0, 1, 3], false, false);
    s.world.spawn((Mesh::new(ccw_half), write));
    let test = DrawStates {
        stencil_ref: 0xdb,
        stencil_mask: 0x0f,
        stencil: StencilFace {
            func: CompareFunc::Less,
            ..replace
        },
        color_write_enable: 0xf,
        ..write
    };
    s.world.spawn((painter(0xf0), test));
    let img = r.render(&s, 640, 480).unwrap();
    check(&img, (280, 360), 0xf0, 0, "(0xdb & 0xf) LESS (0xcc & 0xf)");
}

#[test]
fn test_depthbias_row() {
    let Some(mut r) = renderer() else { return };
    let states = RenderStates {
        z_write: false,
        ..RenderStates::default()
    };
    let mut s = scene(0x00000000, states);
    s.clear_depth = 0.5;
    let quad = [
        [-1.0, -1.0, 0.0],
        [-1.0, 1.0, 0.0],
        [1.0, -1.0, 1.0],
        [1.0, 1.0, 1.0],
    ];
    let k = TextureArg::new(ArgSource::Constant);
    for (color, bias) in [
        (0x00ff0000, -0.2f32),
        (0x0000ff00, 0.0),
        (0x000000ff, 0.2),
        (0x00ffffff, 0.4),
    ] {
        // TEXTUREFACTOR is a scene state here: each quad selects its colour as
        // SELECTARG1(TFACTOR) would, through its stage 0 CONSTANT
        let mut ops = StageOps::default_for(0).color(TextureOp::SelectArg1, k, k);
        ops.constant = d3dcolor(color | 0xff000000);
        let mut t = Textures::default();
        t.set_ops(0, ops);
        let d = DrawStates {
            depth_bias: bias,
            ..DrawStates::default()
        };
        s.world.spawn((strip(quad, None), t, d));
    }
    let img = r.render(&s, 640, 480).unwrap();
    for (x, want) in [
        (61, 0xffffff),
        (65, 0x0000ff),
        (190, 0x0000ff),
        (194, 0x00ff00),
        (318, 0x00ff00),
        (322, 0xff0000),
        (446, 0xff0000),
        (450, 0x000000),
    ] {
        check(
            &img,
            (x, 240),
            want,
            1,
            "DEPTHBIAS -0.2 / 0 / 0.2 / 0.4 over depth 0.5",
        );
    }
}
