//! Wine's d3d9 `visual.c` pixel shader tests with ps_1_x programs, rebuilt with Wine's
//! programs, constants, geometry, pixel positions and tolerances: `cnd_test` (plain and
//! both co-issued forms, ps_1_1 to ps_1_4), `constant_clamp_ps_test` (ps_1_1, 1_2, 1_4),
//! `texkill_test` (ps_1_1), `texbem_test` (plain, projected, and the ps_1_3 double
//! texbem), `texdepth_test` (ps_1_4, all seven depths), `test_color_clamping` (the ps_1_1
//! rows) and the ps_1_1 rows of `test_uninitialized_varyings`. Setups: 640x480, identity
//! matrices, quads at z = 0.1 (strip order) unless the test says otherwise.
//!
//! One change: `texkill_test` reads a 4-component set 0, which this engine's vertex set 0
//! (2 components) cannot hold, so a vs_1_1 `mov oT0, v1` hands the pixel shader the same
//! coordinates from set 1.

use engine::glam::{Vec2, Vec3, Vec4};
use engine::texture::{MipLevel, TexelFormat, Texture};
use engine::{
    load_scene_str, Mesh, MeshData, PsSource, SamplerStates, Scene, ShaderProgram, StageOps,
    TexcoordSet, TextureAddress, TextureData, Textures, Vertex, VsSource,
};
use scene_tests::{color_match, d3dcolor, pixel, renderer};

/// A Wine-like scene: 640x480, identity matrices, `states` (a scene file's states block).
fn wine_scene(clear: u32, states: &str) -> Scene {
    let c = d3dcolor(clear);
    load_scene_str(
        &format!(
            "(size: (640, 480), clear_color: ({}, {}, {}, {}), states: ({states}))",
            c.x, c.y, c.z, c.w
        ),
        "wine_ps.ron",
    )
    .unwrap()
    .scene
}

/// A quad from (x0, y0) to (x1, y1) at depth `z` (strip order (x0,y0) (x0,y1) (x1,y0)
/// (x1,y1)), texture coordinates `uv(corner)`, corner 0..4 in strip order.
fn quad(rect: [f32; 4], z: [f32; 4], uv: impl Fn(usize) -> Vec2) -> MeshData {
    let [x0, y0, x1, y1] = rect;
    let corners = [(x0, y0), (x0, y1), (x1, y0), (x1, y1)];
    let vertices = corners
        .iter()
        .enumerate()
        .map(|(k, &(x, y))| Vertex {
            texcoord: uv(k),
            ..Vertex::new(Vec3::new(x, y, z[k]), Vec3::ZERO)
        })
        .collect();
    MeshData::new(vertices, engine::mesh::strip_to_list(4), false, false)
}

/// The strip's (0,0) (0,1) (1,0) (1,1) corners: u left to right, v bottom to top.
fn unit_uv(k: usize) -> Vec2 {
    Vec2::new((k / 2) as f32, (k % 2) as f32)
}

/// Registers a pixel shader (and optionally a vertex shader) in `scene`.
fn program(scene: &mut Scene, vs: Option<&str>, ps: &str, c: &[[f32; 4]; 8]) -> ShaderProgram {
    let vs = vs.map(|text| VsSource {
        text,
        declaration: &[],
        constants: &[[0.0; 4]; 96],
        bindings: Default::default(),
    });
    let ps = PsSource {
        text: ps,
        constants: c,
    };
    scene
        .programs
        .register_assembly("wine.psh", vs, Some(ps))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn check(got: u32, want: u32, tolerance: u32, case: &str) {
    assert!(
        color_match(got, want, tolerance),
        "{case}: 0x{got:08x}, Wine expects 0x{want:08x} (tolerance {tolerance})"
    );
}

const CND_11: &str = "def c0, 1, 0, 0, 0\ntexcoord t0\nmov r0, t0\ndp3 r1, r0, c0\nmov r0.a, r1.a\ncnd r0, r0.a, c1, c2";
const CND_14: &str =
    "ps_1_4\ndef c0, 0, 0, 0, 1\ntexcrd r0.xyz, t0\nmov r0.a, c0.a\ncnd r0, r0, c1, c2";
const CND_11_COISSUE: &str = "def c0, 1, 0, 0, 0\ndef c3, 0.5, 0.5, 0.5, 0\ntexcoord t0\nmov r0, t0\nsub r0, r0, c3\nadd r1, c0, c0\ndp3 r1, r0, r1\nmov r0.a, r1.a\n+cnd r0.xyz, r0.a, c1, c2";
const CND_11_COISSUE_2: &str = "def c0, 1, 0, 0, 0\ndef c3, 0.5, 0.5, 0.5, 0\ntexcoord t0\nmov r0, t0\nsub r0, r0, c3\nadd r1, c0, c0\ndp3 r1, r0, r1\nmov r0, r1\nmov r0.xyz, r1.a\n+cnd r0.a, r0.a, c1, c2\nmov r0.xyz, r0.a";
const CND_14_COISSUE: &str =
    "ps_1_4\ndef c0, 0, 0, 0, 1\ntexcrd r0.xyz, t0\nmov r0.a, c0.a\n+cnd r0.xyz, r0, c1, c2";
const CND_14_COISSUE_2: &str = "ps_1_4\ndef c0, 0, 0, 0, 1\ntexcrd r0.xyz, t0\nmov r0.a, r0.x\nmov r1.xyz, c0.a\n+cnd r1.a, r0.a, c1, c2\nmov r0.xyz, r1.a\nmov r0.a, c0.a";

/// One `cnd_test` pass: quad 1 (bottom left) ps_1_1, 2 (bottom right) ps_1_2, 3 (top
/// right) ps_1_3 with `legacy`, quad 4 (top left) ps_1_4 with `v14`.
fn cnd_pass(legacy: &str, v14: &str, c1: [f32; 4], c2: [f32; 4]) -> Scene {
    let mut s = wine_scene(0xff00ffff, "");
    let mut c = [[0.0; 4]; 8];
    c[1] = c1;
    c[2] = c2;
    let quads = [
        ([-1.0, -1.0, 0.0, 0.0], format!("ps_1_1\n{legacy}")),
        ([0.0, -1.0, 1.0, 0.0], format!("ps_1_2\n{legacy}")),
        ([0.0, 0.0, 1.0, 1.0], format!("ps_1_3\n{legacy}")),
        ([-1.0, 0.0, 0.0, 1.0], v14.to_string()),
    ];
    for (rect, text) in quads {
        let p = program(&mut s, None, &text, &c);
        s.world.spawn((Mesh::new(quad(rect, [0.1; 4], unit_uv)), p));
    }
    s
}

#[test]
fn cnd_test_plain_and_coissued() {
    let Some(mut r) = renderer() else { return };
    let legacy_points = |x0: u32, y0: u32| [(x0, y0), (x0 + 4, y0), (x0, y0 + 4), (x0 + 4, y0 + 4)];
    // pass 1: c1 = 0, c2 = 1
    let img = r
        .render(&cnd_pass(CND_11, CND_14, [0.0; 4], [1.0; 4]), 640, 480)
        .unwrap();
    for (x, y, want) in [
        (158, 118, 0x00ff00ff),
        (162, 118, 0x000000ff),
        (158, 122, 0x00ffffff),
        (162, 122, 0x0000ffff),
    ] {
        check(
            pixel(&img, x, y),
            want,
            0,
            &format!("ps_1_4 cnd at ({x}, {y})"),
        );
    }
    for (x0, y0) in [(158, 358), (478, 358), (478, 118)] {
        for (k, (x, y)) in legacy_points(x0, y0).into_iter().enumerate() {
            let (want, tol) = if k % 2 == 0 { (0x00ffffff, 0) } else { (0, 1) };
            check(
                pixel(&img, x, y),
                want,
                tol,
                &format!("ps_1_x cnd at ({x}, {y})"),
            );
        }
    }
    // pass 2: the .rgb cnd co-issued: 1_1-1_3 read r0.a from before the pair (1) and pick
    // c1, green; 1_4 compares per component
    let (c1, c2) = ([0.0, 1.0, 0.0, 0.0], [1.0, 0.0, 1.0, 1.0]);
    let img = r
        .render(&cnd_pass(CND_11_COISSUE, CND_14_COISSUE, c1, c2), 640, 480)
        .unwrap();
    for (x, y, want) in [
        (158, 118, 0x00ffffff),
        (162, 118, 0x0000ffff),
        (158, 122, 0x00ff00ff),
        (162, 122, 0x000000ff),
    ] {
        check(
            pixel(&img, x, y),
            want,
            0,
            &format!("co-issued ps_1_4 cnd at ({x}, {y})"),
        );
    }
    for (x0, y0) in [(158, 358), (478, 358), (478, 118)] {
        for (x, y) in legacy_points(x0, y0) {
            check(
                pixel(&img, x, y),
                0x0000ff00,
                1,
                &format!("co-issued cnd at ({x}, {y})"),
            );
        }
    }
    // pass 3: the alpha cnd co-issued: it compares 2 (u - 0.5), switching at u = 0.75
    let img = r
        .render(
            &cnd_pass(CND_11_COISSUE_2, CND_14_COISSUE_2, c1, c2),
            640,
            480,
        )
        .unwrap();
    for (x, y, want, tol) in [
        (158, 118, 0x00ffffff, 0),
        (162, 118, 0, 0),
        (158, 122, 0x00ffffff, 0),
        (162, 122, 0, 0),
    ] {
        check(
            pixel(&img, x, y),
            want,
            tol,
            &format!("alpha co-issue ps_1_4 at ({x}, {y})"),
        );
    }
    for (x0, y0) in [(238, 358), (558, 358), (558, 118)] {
        for (k, (x, y)) in legacy_points(x0, y0).into_iter().enumerate() {
            let want = if k % 2 == 0 { 0x00ffffff } else { 0 };
            check(
                pixel(&img, x, y),
                want,
                1,
                &format!("alpha co-issue at ({x}, {y})"),
            );
        }
    }
}

#[test]
fn constant_clamp_ps_test() {
    let Some(mut r) = renderer() else { return };
    let mut s = wine_scene(0xff00ffff, "");
    let mut c = [[0.0; 4]; 8];
    c[1] = [1.25, -0.50, -1.50, 1.0];
    c[2] = [-0.50, 1.25, 2.00, 1.0];
    let quads = [
        (
            [-1.0, -1.0, 0.0, 0.0],
            "ps_1_1\nmov r1, c1\nadd r0, r1, c2",
            (160, 360),
        ),
        (
            [0.0, -1.0, 1.0, 0.0],
            "ps_1_2\nmov r1, c1\nadd r0, r1, c2",
            (480, 360),
        ),
        (
            [0.0, 0.0, 1.0, 1.0],
            "ps_1_4\ndef c2, -0.5, 1.25, 2.0, 1.0\nmov r1, c1\nadd r0, r1, c2",
            (480, 120),
        ),
    ];
    for (rect, text, _) in quads {
        let p = program(&mut s, None, text, &c);
        s.world.spawn((Mesh::new(quad(rect, [0.1; 4], unit_uv)), p));
    }
    let img = r.render(&s, 640, 480).unwrap();
    for (_, text, (x, y)) in quads {
        check(pixel(&img, x, y), 0x00808000, 1, text);
    }
}

#[test]
fn texkill_test_ps_1_1() {
    let Some(mut r) = renderer() else { return };
    let mut s = wine_scene(0xff00ff00, "");
    let p = program(
        &mut s,
        Some("vs_1_1\ndcl_position v0\ndcl_texcoord1 v1\nmov oPos, v0\nmov oT0, v1"),
        "ps_1_1\ndef c0, 1.0, 0.0, 0.0, 1.0\ntexkill t0\nmov r0, c0",
        &[[0.0; 4]; 8],
    );
    let tc = [
        [-0.1, 0.9, 0.9, -0.1],
        [-0.1, 0.9, -0.1, 0.9],
        [0.9, -0.1, 0.9, -0.1],
        [0.9, -0.1, -0.1, 0.9],
    ];
    let set = TexcoordSet {
        components: 4,
        values: tc.iter().map(|t| Vec4::from_array(*t)).collect(),
    };
    let mesh = quad([-1.0, -1.0, 1.0, 1.0], [1.0, 1.0, 0.0, 0.0], |_| Vec2::ZERO)
        .with_texcoord_set(set)
        .unwrap();
    s.world.spawn((Mesh::new(mesh), p));
    let img = r.render(&s, 640, 480).unwrap();
    let (g, red) = (0x0000ff00, 0x00ff0000);
    for (x, y, want) in [
        (63, 46, g),
        (66, 46, g),
        (63, 49, g),
        (66, 49, red),
        (63, 430, g),
        (63, 433, g),
        (66, 433, red),
        (66, 430, red),
        (578, 46, g),
        (575, 46, g),
        (578, 49, g),
        (575, 49, red),
        (578, 430, g),
        (578, 433, g),
        (575, 433, red),
        (575, 430, red),
    ] {
        check(
            pixel(&img, x, y),
            want,
            0,
            &format!("texkill at ({x}, {y})"),
        );
    }
}

/// A signed texture as the engine stores V8U8: SNORM (u, v, 1, 1).
fn v8u8(width: u32, height: u32, texels: &[(i8, i8)]) -> Texture {
    let data = texels
        .iter()
        .flat_map(|&(u, v)| [u as u8, v as u8, 127, 127])
        .collect();
    let level = MipLevel {
        width,
        height,
        data,
    };
    Texture::new(
        TextureData::from_levels(TexelFormat::Rgba8Snorm, vec![level], "wine", "v8u8").unwrap(),
    )
}

/// Stage `stage`'s operations with its BUMPENVMAT (the stage's other states as D3D9's
/// defaults; a pixel shader ignores the operations).
fn bump_ops(stage: usize, matrix: [f32; 4]) -> StageOps {
    let mut ops = StageOps::default_for(stage);
    ops.bump_env.matrix = matrix;
    ops
}

#[test]
fn texbem_test_plain_projected_and_double() {
    let Some(mut r) = renderer() else { return };
    let clamp = SamplerStates::default().with_address(TextureAddress::Clamp);
    let bump: Vec<(i8, i8)> = (0..128 * 128)
        .map(|i: i32| {
            let (x, y) = (i % 128, i / 128);
            if (x - 64).abs() > (y - 64).abs() {
                (0, if x < 64 { -64 } else { 64 })
            } else {
                (if y < 64 { 64 } else { -64 }, 0)
            }
        })
        .collect();
    let colour: Vec<u8> = (0..128 * 128)
        .flat_map(|i: u32| [((i % 128) * 2) as u8, ((i / 128) * 2) as u8, 0, 0xff])
        .collect();
    let colour = Texture::from_rgba8(128, 128, colour).unwrap();
    for projected in [false, true] {
        let mut s = wine_scene(0xff0000ff, "");
        let p = program(
            &mut s,
            None,
            "ps_1_1\ntex t0\ntexbem t1, t0\nmov r0, t1",
            &[[0.0; 4]; 8],
        );
        let mut t = Textures::default();
        t.set(0, v8u8(128, 128, &bump), clamp)
            .set(1, colour.clone(), clamp);
        t.set_ops(1, bump_ops(1, [0.0, 0.5, -0.5, 0.0]));
        let set1 = if projected {
            let c = [[0.0, 0.0], [0.0, 128.0], [128.0, 0.0], [128.0, 128.0]];
            TexcoordSet {
                components: 4,
                values: c
                    .iter()
                    .map(|&[x, y]| Vec4::new(x, y, 0.0, 128.0))
                    .collect(),
            }
        } else {
            TexcoordSet {
                components: 2,
                values: (0..4).map(|k| unit_uv(k).extend(0.0).extend(1.0)).collect(),
            }
        };
        if projected {
            let coords = engine::StageCoords {
                transform: engine::TextureTransform {
                    count: engine::TransformCount::Count4,
                    projected: true,
                    ..Default::default()
                },
                ..Default::default()
            };
            t.set_coords(1, coords);
        }
        let mesh = quad([-1.0, -1.0, 1.0, 1.0], [0.1; 4], unit_uv)
            .with_texcoord_set(set1)
            .unwrap();
        s.world.spawn((Mesh::new(mesh), p, t));
        let img = r.render(&s, 640, 480).unwrap();
        for (x, y) in [(160, 240), (480, 240), (320, 120), (320, 360)] {
            let case = format!("texbem (projected {projected}) at ({x}, {y})");
            check(pixel(&img, x, y), 0x007e8000, 4, &case);
        }
    }
    // the ps_1_3 double texbem: two bump stages, each moving its own colour stage
    let mut s = wine_scene(0x00000000, "");
    let p = program(
        &mut s,
        None,
        "ps_1_3\ntex t0\ntexbem t1, t0\ntex t2\ntexbem t3, t2\nadd r0, t1, t3",
        &[[0.0; 4]; 8],
    );
    let mut texels = vec![0xff0000ffu32; 64];
    texels[2 * 8 + 1] = 0x0000ff00;
    texels[4 * 8 + 6] = 0x00ff0000;
    let argb: Vec<u8> = texels
        .iter()
        .flat_map(|&c| [(c >> 16) as u8, (c >> 8) as u8, c as u8, 0])
        .collect();
    let grid = Texture::from_rgba8(8, 8, argb).unwrap();
    let mut t = Textures::default();
    t.set(0, v8u8(1, 1, &[(-15, 15)]), clamp)
        .set(1, grid.clone(), clamp)
        .set(2, v8u8(1, 1, &[(-31, -63)]), clamp)
        .set(3, grid, clamp);
    t.set_ops(1, bump_ops(1, [-1.0, 0.0, 2.0, 0.0]));
    t.set_ops(3, bump_ops(3, [1.5, 0.0, 0.0, 0.5]));
    let mut mesh = quad([-1.0, -1.0, 1.0, 1.0], [0.0; 4], |_| Vec2::ZERO);
    for (k, uv) in [(0.5, 0.5), (0.0, 0.0), (0.5, 0.5)].into_iter().enumerate() {
        let set = TexcoordSet {
            components: 2,
            values: vec![Vec4::new(uv.0, uv.1, 0.0, 1.0); 4],
        };
        mesh = mesh
            .with_texcoord_set(set)
            .unwrap_or_else(|e| panic!("set {k}: {e}"));
    }
    s.world.spawn((Mesh::new(mesh), p, t));
    let img = r.render(&s, 640, 480).unwrap();
    check(pixel(&img, 320, 240), 0x00ffff00, 1, "double texbem");
}

#[test]
fn texdepth_test_ps_1_4() {
    let Some(mut r) = renderer() else { return };
    let text = "ps_1_4\ndef c1, 0, 0, 1, 1\nmov r5, c0\nphase\ntexdepth r5\nmov r0, c1";
    // (the colour the target is cleared to, keeping the depth (None: the white depth
    // fill stays), c0.rg, the checks (x, y, RGB))
    type Row = (Option<u32>, [f32; 2], &'static [(u32, u32, u32)]);
    let rows: [Row; 7] = [
        (
            None,
            [0.25, 2.0],
            &[(158, 240, 0x0000ff), (162, 240, 0xffffff)],
        ),
        (
            Some(0xffffff00),
            [0.25, 0.5],
            &[(318, 240, 0x0000ff), (322, 240, 0xffff00)],
        ),
        (Some(0xffff0000), [-1.0, 0.1], &[(1, 240, 0xff0000)]),
        (
            Some(0xff00ff00),
            [-0.25, -0.5],
            &[(318, 240, 0x0000ff), (322, 240, 0x00ff00)],
        ),
        (Some(0xffffff00), [1.0, -0.1], &[(1, 240, 0xffff00)]),
        (Some(0xff00ff00), [1.0, 0.5], &[(638, 240, 0x0000ff)]),
        (Some(0xffff0000), [0.5, 0.0], &[(638, 240, 0x0000ff)]),
    ];
    for (k, (clear, c0, checks)) in rows.into_iter().enumerate() {
        // the depth gradient z = x / 640 (ZFUNC ALWAYS, no shader), then the shader's
        // quad with ZFUNC GREATER and no depth write over it, in one frame: the gradient
        // quad's colour (white) is cleared away by drawing a full-screen clear-coloured quad
        // after it except in the first row
        let mut s = wine_scene(0xffffff00, "lighting: false");
        let gradient = Mesh::new(quad([-1.0, -1.0, 1.0, 1.0], [0.0, 0.0, 1.0, 1.0], unit_uv));
        let always = engine::DrawStates {
            z_func: Some(engine::CompareFunc::Always),
            ..Default::default()
        };
        s.world.spawn((gradient.clone(), always));
        if let Some(clear) = clear {
            // the target cleared to `clear` while the depth stays: a quad of that colour
            // that writes no depth and always passes
            let ps = format!(
                "ps_1_1\ndef c0, {}, {}, {}, {}\nmov r0, c0",
                ((clear >> 16) & 0xff) as f32 / 255.0,
                ((clear >> 8) & 0xff) as f32 / 255.0,
                (clear & 0xff) as f32 / 255.0,
                1.0
            );
            let p = program(&mut s, None, &ps, &[[0.0; 4]; 8]);
            let paint = engine::DrawStates {
                z_func: Some(engine::CompareFunc::Always),
                z_write_enable: Some(false),
                ..Default::default()
            };
            s.world.spawn((gradient.clone(), p, paint));
        }
        let mut c = [[0.0; 4]; 8];
        c[0] = [c0[0], c0[1], 0.0, 0.0];
        let p = program(&mut s, None, text, &c);
        let greater = engine::DrawStates {
            z_func: Some(engine::CompareFunc::Greater),
            z_write_enable: Some(false),
            ..Default::default()
        };
        s.world.spawn((gradient, p, greater));
        let img = r.render(&s, 640, 480).unwrap();
        for &(x, y, want) in checks {
            check(
                pixel(&img, x, y),
                want,
                0,
                &format!("texdepth row {} at ({x}, {y})", k + 1),
            );
        }
    }
}

/// `test_color_clamping`'s full-screen quad (no vertex colour: diffuse white, specular
/// black), lighting off.
fn clamping_scene() -> Scene {
    wine_scene(
        0xff00ff00,
        "lighting: false, cull_mode: None, z_enable: false",
    )
}

#[test]
fn test_color_clamping_ps_1_1_rows() {
    let Some(mut r) = renderer() else { return };
    let ps = "ps_1_1\ndef c0, 0.25, 0.25, 0.25, 0.25\nadd r0, v0, v1\nmul r0, r0, c0";
    let vs = "vs_1_1\ndcl_position v0\ndef c0, 1, 1, 1, 1\nmov oPos, v0\nadd oD0, c0, c0\nadd oD1, c0, c0";
    for (row, vs, want) in [(1, None, 0x00404040), (3, Some(vs), 0x007f7f7f)] {
        let mut s = clamping_scene();
        let p = program(&mut s, vs, ps, &[[0.0; 4]; 8]);
        s.world.spawn((
            Mesh::new(quad([-1.0, -1.0, 1.0, 1.0], [0.1; 4], unit_uv)),
            p,
        ));
        let img = r.render(&s, 640, 480).unwrap();
        check(
            pixel(&img, 320, 240),
            want,
            1,
            &format!("color clamping row {row}"),
        );
    }
}

#[test]
fn test_uninitialized_varyings_ps_1_1_rows() {
    let Some(mut r) = renderer() else { return };
    let vs1 = "vs_1_1\ndcl_position v0\nmov oPos, v0";
    let partial = "vs_1_1\ndcl_position v0\ndef c0, 0.5, 0.5, 0.5, 0.5\nmov oPos, v0\nmov oD0.x, c0\nmov oD1.x, c0\nmov oT0.x, c0";
    let diffuse = "ps_1_1\nmov r0, v0";
    let specular = "ps_1_1\nmov r0, v1";
    let texcoord = "ps_1_1\ntexcoord t0\nmov r0, t0";
    // (Wine's row, vs, ps, ARGB, a zero alpha allowed); the quad has no texture
    // coordinates (XYZ), which read (0, 0)
    let rows = [
        (1, None, texcoord, 0xff000000u32, true),
        (3, Some(vs1), diffuse, 0xffffffff, false),
        (4, Some(vs1), specular, 0xff000000, true),
        (5, Some(vs1), texcoord, 0xff000000, true),
        (12, Some(partial), diffuse, 0xff7fffff, false),
        (13, Some(partial), specular, 0xff7f0000, true),
        (14, Some(partial), texcoord, 0xff7f0000, true),
    ];
    for (row, vs, ps, want, zero_alpha) in rows {
        let mut s = wine_scene(0xff00ff00, "cull_mode: None, z_enable: false");
        let p = program(&mut s, vs, ps, &[[0.0; 4]; 8]);
        s.world.spawn((
            Mesh::new(quad([-1.0, -1.0, 1.0, 1.0], [0.1; 4], |_| Vec2::ZERO)),
            p,
        ));
        let img = r.render(&s, 640, 480).unwrap();
        let px = img.get_pixel(320, 240).0;
        let got = u32::from(px[3]) << 24 | pixel(&img, 320, 240);
        let ok = color_match(got, want, 1) || zero_alpha && color_match(got, want & 0xffffff, 1);
        assert!(
            ok,
            "row {row}: 0x{got:08x}, Wine expects 0x{want:08x} (tolerance 1)"
        );
    }
}
