//! Wine's d3d9 `visual.c` pixel shader tests with ps_1_x programs, rebuilt with Wine's
//! programs, constants, geometry, pixel positions and tolerances: `cnd_test` (plain and
//! both co-issued forms, ps_1_1 to ps_1_4), `constant_clamp_ps_test` (ps_1_1, 1_2, 1_4),
//! `texkill_test` (ps_1_1), `texbem_test` (plain, projected, and the ps_1_3 double
//! texbem) and `texdepth_test` (ps_1_4, all seven depths) in wine_ps_textures.rs,
//! `test_color_clamping` (the ps_1_1 rows) and the ps_1_1 rows of
//! `test_uninitialized_varyings`. Setups: 640x480, identity
//! matrices, quads at z = 0.1 (strip order) unless the test says otherwise.
//!
//! One change: `texkill_test` reads a 4-component set 0, which this engine's vertex set 0
//! (2 components) cannot hold, so a vs_1_1 `mov oT0, v1` hands the pixel shader the same
//! coordinates from set 1.

use engine::glam::{Vec2, Vec4};
use engine::{Mesh, Scene, TexcoordSet};
use scene_tests::wine_ps::{check, program, quad, unit_uv, wine_scene};
use scene_tests::{color_match, pixel, renderer};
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
