//! Wine's d3d9 `texbem_test` (plain, projected, and the ps_1_3 double texbem) and
//! `texdepth_test` (ps_1_4, all seven depths), rebuilt with Wine's programs, textures,
//! states, pixel positions and tolerances (the setups: `scene_tests::wine_ps`).

use engine::glam::{Vec2, Vec4};
use engine::texture::{MipLevel, TexelFormat, Texture};
use engine::{Mesh, SamplerStates, StageOps, TexcoordSet, TextureAddress, TextureData, Textures};
use scene_tests::wine_ps::{check, program, quad, unit_uv, wine_scene};
use scene_tests::{pixel, renderer};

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
