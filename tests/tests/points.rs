//! Point lists (`MeshData::points`, `engine::points`): Wine's `test_pointsize` rebuilt with
//! its setup (640x480, `D3DFVF_XYZ` white points on a blue clear, a projection that maps
//! (x, y) to pixel (x, y), lighting off) and its checks (`point_match`: the pixels r from
//! the centre along both axes are white, those r + 1 away blue, tolerance 1): POINTSIZE 15,
//! 31, 30.75, 63, 62.75 and 1, POINTSIZE_MAX below POINTSIZE, POINTSIZE_MIN above it; the
//! point sprites of two stages (size 32, their 2x2 textures added). D3D9 sets the states
//! between draws; here each state change is a frame of its own. Then a vs_1_1 program's
//! oPts (written, and unwritten: POINTSIZE), and every frame against the f64 raster.

use engine::glam::Vec3;
use engine::vs_asm::wgsl::VsBindings;
use engine::{
    d3d_from_mat4, ArgSource, Camera, Mesh, MeshData, PointStates, RenderStates, SamplerStates,
    Scene, StageOps, Texture, TextureArg, TextureOp, Textures, Vertex,
};
use scene_tests::{color_match, d3dcolor, pixel, renderer};

/// Wine's `matrix`: (x, y) in pixels of a `w x h` target to clip space.
fn pixel_projection(w: f32, h: f32) -> [f32; 16] {
    [
        2.0 / w,
        0.0,
        0.0,
        0.0, //
        0.0,
        -2.0 / h,
        0.0,
        0.0, //
        0.0,
        0.0,
        1.0,
        0.0, //
        -1.0,
        1.0,
        0.0,
        1.0,
    ]
}

/// A scene cleared to `clear` with one white point at pixel `(x, y)` (z 0.1) of a
/// `w x h` target through Wine's pixel projection, lighting off, `points` states; and
/// the point's entity.
fn point_scene(
    clear: u32,
    (x, y): (f32, f32),
    (w, h): (f32, f32),
    points: PointStates,
) -> (Scene, engine::hecs::Entity) {
    let mut s = Scene::new();
    s.clear_color = d3dcolor(clear);
    s.states = RenderStates {
        lighting: false,
        points,
        ..RenderStates::default()
    };
    let id = d3d_from_mat4(&engine::glam::Mat4::IDENTITY);
    s.world
        .spawn((Camera::from_d3d(&id, &pixel_projection(w, h)),));
    let v = Vertex::new(Vec3::new(x, y, 0.1), Vec3::ZERO);
    let e = s
        .world
        .spawn((Mesh::new(MeshData::points(&[v], false, false).unwrap()),));
    (s, e)
}

/// Part 1's frame: one white point at pixel (x, 64) of 640x480 on blue, `points` states.
fn frame(x: f32, points: PointStates) -> (Scene, engine::hecs::Entity) {
    point_scene(0xff0000ff, (x, 64.0), (640.0, 480.0), points)
}

/// Wine's `point_match`.
fn point_match(img: &image::RgbaImage, (x, y): (u32, u32), r: u32) -> bool {
    let at = |px: u32, py: u32, want: u32| color_match(pixel(img, px, py), want, 1);
    [(x + r, y), (x - r, y), (x, y + r), (x, y - r)]
        .iter()
        .all(|&(px, py)| at(px, py, 0xffffff))
        && [
            (x + r + 1, y),
            (x - r - 1, y),
            (x, y + r + 1),
            (x, y - r - 1),
        ]
        .iter()
        .all(|&(px, py)| at(px, py, 0x0000ff))
}

fn raster_matches(s: &Scene, img: &image::RgbaImage, what: &str) {
    let diff = scene_tests::raster::rasterize(s, 640, 480).compare(img);
    assert!(
        diff.compared > 300_000 && diff.max_lsb <= 1,
        "{what}: {diff:?}"
    );
}

#[test]
fn test_pointsize_sizes_and_their_clamps() {
    let Some(mut r) = renderer() else { return };
    let d = PointStates::default();
    let sized = |size| PointStates { size, ..d };
    // (Wine's point x, states, point_match radius)
    let rows = [
        (64.0, sized(15.0), 7),
        (128.0, sized(31.0), 15),
        (192.0, sized(30.75), 15),
        (256.0, sized(63.0), 31),
        (384.0, sized(62.75), 31),
        (320.0, sized(1.0), 0),
        (
            448.0,
            PointStates {
                size: 15.0,
                size_max: 1.0,
                ..d
            },
            0,
        ),
        (
            512.0,
            PointStates {
                size: 1.0,
                size_min: 15.0,
                ..d
            },
            7,
        ),
    ];
    for (x, states, radius) in rows {
        let (s, _) = frame(x, states);
        let img = r.render(&s, 640, 480).unwrap();
        assert!(
            point_match(&img, (x as u32, 64), radius),
            "point at {x} with {states:?}: expected radius {radius}"
        );
        raster_matches(&s, &img, &format!("point at {x}"));
    }
}

/// A 2x2 texture of `texels` (0x00RRGGBB, row by row; alpha 0 as Wine's).
fn texture(texels: [u32; 4]) -> Texture {
    let rgba: Vec<u8> = texels
        .iter()
        .flat_map(|&c| [(c >> 16) as u8, (c >> 8) as u8, c as u8, (c >> 24) as u8])
        .collect();
    Texture::from_rgba8(2, 2, rgba).unwrap()
}

#[test]
fn test_pointsize_sprites_give_each_stage_its_coordinates() {
    let Some(mut r) = renderer() else { return };
    let (mut s, point) = frame(
        64.0,
        PointStates {
            size: 32.0,
            sprite_enable: true,
            ..PointStates::default()
        },
    );
    s.world.insert_one(point, sprite_textures()).unwrap();
    let img = r.render(&s, 640, 480).unwrap();
    for ((x, y), want) in [
        ((60, 60), 0xff0000),
        ((60, 68), 0x000000),
        ((68, 68), 0x00ff00),
        ((68, 60), 0xffff00),
    ] {
        assert_eq!(pixel(&img, x, y), want, "sprite texel at ({x}, {y})");
    }
    raster_matches(&s, &img, "sprites");
}

#[test]
fn a_vertex_shaders_opts_sizes_its_points() {
    let Some(mut r) = renderer() else { return };
    let text = "vs_1_1\ndcl_position v0\nm4x4 oPos, v0, c0\nmov oD0, c5\nmov oPts, c4.x\n";
    let unwritten = "vs_1_1\ndcl_position v0\nm4x4 oPos, v0, c0\nmov oD0, c5\n";
    let bindings = VsBindings {
        world_view_projection: Some(0),
        ..VsBindings::default()
    };
    // (program, oPts, POINTSIZE, point_match radius)
    for (program, pts, state, radius) in [
        (text, 31.0, 5.0, 15),
        // clamped to POINTSIZE_MAX, 64 (even: checked below)
        (text, 200.0, 5.0, 0),
        (unwritten, 0.0, 15.0, 7),
    ] {
        let (mut s, point) = frame(
            320.0,
            PointStates {
                size: state,
                ..PointStates::default()
            },
        );
        let mut c = [[0.0f32; 4]; 96];
        c[4] = [pts, 0.0, 0.0, 0.0];
        c[5] = [1.0; 4];
        let p = s
            .programs
            .register_vertex_assembly("pts.vsh", program, &c, bindings)
            .unwrap();
        s.world.insert_one(point, p).unwrap();
        let img = r.render(&s, 640, 480).unwrap();
        if pts <= 64.0 {
            assert!(
                point_match(&img, (320, 64), radius),
                "oPts {pts}, POINTSIZE {state}: expected radius {radius}"
            );
        } else {
            // 64 pixels: the centre pixel's column spans 288..=351 (a half-open
            // [288, 352) square by the top-left rule)
            let white = |x| pixel(&img, x, 64) == 0xffffff;
            assert!(white(288) && white(351) && !white(287) && !white(352));
        }
        raster_matches(&s, &img, &format!("oPts {pts}"));
    }
}

/// `assets/scenes/point_sprites.ron`: glow sprites scaled with the eye distance, blended
/// additively, against the raster (through the reference sampler and blending).
#[test]
fn the_point_sprite_example_matches_the_raster() {
    let Some(mut r) = renderer() else { return };
    let path = scene_tests::root().join("assets/scenes/point_sprites.ron");
    let s = engine::load_scene_file(&path).unwrap().scene;
    let img = r.render(&s, 320, 240).unwrap();
    let diff = scene_tests::raster::rasterize(&s, 320, 240).compare(&img);
    assert!(diff.compared > 60_000 && diff.max_lsb <= 1, "{diff:?}");
}

/// The unlit program draws point lists too (POINTSIZE, the material's diffuse colour: the
/// mesh has no colour1).
#[test]
fn unlit_points_draw_their_squares() {
    let Some(mut r) = renderer() else { return };
    let (mut s, point) = frame(
        128.0,
        PointStates {
            size: 15.0,
            ..PointStates::default()
        },
    );
    let white = engine::Material {
        diffuse: engine::glam::Vec4::ONE,
        ..Default::default()
    };
    s.world
        .insert(point, (engine::ShaderProgram::UNLIT, white))
        .unwrap();
    let img = r.render(&s, 640, 480).unwrap();
    assert!(point_match(&img, (128, 64), 7));
    raster_matches(&s, &img, "unlit point");
}

/// Wine's `test_pointsize` part 3, the setups without a pixel shader (fixed function, and
/// vs_1_1 writing no oPts): a 128x128 target, the pixel projection, point sprites of the
/// two stages, POINTSCALE A = B = C = 1. POINTSIZE 32 draws 32 pixels; scaled, 45 for the
/// fixed function (128 * 32 * sqrt(1 / (1 + De + De^2)), De = |(64, 64, 0.1)|) and 32
/// after a vertex shader (no scale); POINTSIZE_MIN 63 clamps both to 63; size 0 draws
/// nothing. Checked as Wine does: every pixel but the square's edges and centre lines, by
/// sprite quadrant, and the corners just inside and outside (tolerance 0).
#[test]
fn test_pointsize_scaled_sprites_with_and_without_a_vertex_shader() {
    let Some(mut r) = renderer() else { return };
    let vs1 = "vs_1_1\ndcl_position v0\nmul r0, v0.x, c0\nmad r0, v0.y, c1, r0\n\
               mad r0, v0.z, c2, r0\nmad oPos, v0.w, c3, r0\nmov oT0, v0\nmov oT1, v0\n";
    let projection = pixel_projection(128.0, 128.0);
    // (vertex shader, scaled size)
    for (shader, scaled) in [(None, 45), (Some(vs1), 32)] {
        // (zero size, scale, MIN 63)
        for (zero, scale, min63) in [
            (false, false, false),
            (false, true, false),
            (false, false, true),
            (true, false, false),
        ] {
            let size: u32 = if min63 {
                63
            } else if zero {
                0
            } else if scale {
                scaled
            } else {
                32
            };
            let states = PointStates {
                size: if zero { 0.0 } else { 32.0 },
                size_min: if min63 {
                    63.0
                } else if zero {
                    0.0
                } else {
                    1.0
                },
                sprite_enable: true,
                scale_enable: scale,
                scale_a: 1.0,
                scale_b: 1.0,
                scale_c: 1.0,
                ..PointStates::default()
            };
            let (mut s, e) = point_scene(0xff00ffff, (64.0, 64.0), (128.0, 128.0), states);
            s.world.insert_one(e, sprite_textures()).unwrap();
            if let Some(text) = shader {
                let mut c = [[0.0f32; 4]; 96];
                for (row, k) in c.iter_mut().zip(0..4) {
                    row.copy_from_slice(&projection[4 * k..4 * k + 4]);
                }
                let p = s
                    .programs
                    .register_vertex_assembly("vs1.vsh", text, &c, VsBindings::default())
                    .unwrap();
                s.world.insert_one(e, p).unwrap();
            }
            let img = r.render(&s, 128, 128).unwrap();
            let case = format!("vs {}, size {size}", shader.is_some());
            let argb = |x: u32, y: u32| {
                let p = img.get_pixel(x, y).0;
                u32::from_be_bytes([p[3], p[0], p[1], p[2]])
            };
            if size == 0 {
                for (x, y) in [(64, 64), (63, 64), (65, 64), (64, 63), (64, 65)] {
                    assert_eq!(argb(x, y), 0xff00ffff, "{case}: ({x}, {y}) drawn");
                }
                continue;
            }
            let (lo, hi) = (64 - size / 2, 64 + size / 2);
            for y in (0..128).filter(|&y| y != lo && y != hi && y != 64) {
                for x in (0..128).filter(|&x| x != lo && x != hi && x != 64) {
                    let inside = x > lo && x < hi && y > lo && y < hi;
                    let want = match (inside, y < 64, x < 64) {
                        (false, _, _) => 0xff00ffff,
                        (true, true, true) => 0x00ff0000,
                        (true, false, true) => 0x00000000,
                        (true, true, false) => 0x00ffff00,
                        (true, false, false) => 0x0000ff00,
                    };
                    assert_eq!(argb(x, y), want, "{case}: ({x}, {y})");
                }
            }
            for (x, y, want) in [
                (lo + 1, lo + 1, 0x00ff0000),
                (hi - 1, lo + 1, 0x00ffff00),
                (lo + 1, hi - 1, 0x00000000),
                (hi - 1, hi - 1, 0x0000ff00),
                (lo - 1, lo - 1, 0xff00ffff),
                (hi + 1, lo - 1, 0xff00ffff),
                (lo - 1, hi + 1, 0xff00ffff),
                (hi + 1, hi + 1, 0xff00ffff),
            ] {
                assert_eq!(argb(x, y), want, "{case}: corner ({x}, {y})");
            }
            let diff = scene_tests::raster::rasterize(&s, 128, 128).compare(&img);
            assert!(
                diff.compared > 10_000 && diff.max_lsb <= 1,
                "{case}: {diff:?}"
            );
        }
    }
}

/// Part 2's textures on stages 0 (SELECTARG1 TEXTURE: red top row) and 1 (ADD: green
/// right column).
fn sprite_textures() -> Textures {
    let mut textures = Textures::single(
        texture([0x00ff0000, 0x00ff0000, 0x00000000, 0x00000000]),
        SamplerStates::default(),
    );
    textures.set(
        1,
        texture([0x00000000, 0x0000ff00, 0x00000000, 0x0000ff00]),
        SamplerStates::default(),
    );
    let arg = TextureArg::new;
    textures.set_ops(
        0,
        StageOps::default_for(0).color(
            TextureOp::SelectArg1,
            arg(ArgSource::Texture),
            arg(ArgSource::Current),
        ),
    );
    textures.set_ops(
        1,
        StageOps::default_for(1).color(
            TextureOp::Add,
            arg(ArgSource::Texture),
            arg(ArgSource::Current),
        ),
    );
    textures
}

/// A point list is 4 vertices a point: one point past a quarter of the vertex budget is
/// refused before its 4 vertices a point are built (the scene loader reports it at the
/// positions).
#[test]
fn a_point_list_past_the_mesh_budget_is_refused() {
    let n = (engine::mesh::MAX_MESH_VERTICES / 4 + 1) as usize;
    let v = engine::Vertex::new(Vec3::ZERO, Vec3::ZERO);
    assert!(engine::MeshData::points(&vec![v; n], false, false).is_none());
    let p = engine::PretransformedVertex {
        position: engine::glam::Vec4::new(0.0, 0.0, 0.5, 1.0),
        color1: engine::glam::Vec4::ONE,
        color2: engine::glam::Vec4::ZERO,
        texcoord: engine::glam::Vec2::ZERO,
    };
    assert!(engine::MeshData::pretransformed_points(&vec![p; n], false, false).is_none());
}
