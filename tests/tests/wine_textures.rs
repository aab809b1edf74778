//! Wine's d3d9 `visual.c` texture tests that part 1 of texturing covers, rebuilt with
//! Wine's setups, pixel positions and (exact) tolerances: `maxmip_test`,
//! `test_mipmap_upload`, `test_mipmap_autogen`, `test_generate_mipmap` and
//! `test_managed_generate_mipmap`. Setups: 640x480, identity matrices, LIGHTING off, no
//! vertex colour (so D3D9's white diffuse and stage 0's MODULATE give the texel), quads
//! as `D3DFVF_XYZ | D3DFVF_TEX1` strips with v = 0 at the bottom vertex.
//!
//! Not covered: the AUTOGEN render-target and cube-map variants of test_mipmap_autogen
//! (render-to-texture and cube maps are part 2). maxmip_test's third pass sets the texture
//! LOD (`IDirect3DBaseTexture9::SetLOD`) between draws: here each quad's handle carries its
//! LOD (`Texture::with_lod`), the same data and upload.

use engine::glam::{Vec2, Vec3};
use engine::texture::{MipLevel, TexelFormat, Texture};
use engine::{
    load_scene_str, Mesh, MeshData, SamplerStates, Scene, TextureData, TextureFilter, Textures,
    Vertex,
};
use scene_tests::{pixel, renderer};

/// An empty Wine-like scene: identity matrices, LIGHTING off, depth test off, no culling.
fn wine_scene() -> Scene {
    load_scene_str(
        "(size: (640, 480), clear_color: (1.0, 1.0, 1.0, 1.0), \
         states: (lighting: false, z_enable: false, cull_mode: None))",
        "wine_textures.ron",
    )
    .unwrap()
    .scene
}

/// A D3DFVF_XYZ | TEX1 quad from (x0, y0) to (x1, y1) at depth z, (u, v) = (0, 0) at the
/// bottom-left vertex and (1, 1) at the top-right one, as Wine's strips.
fn quad(x0: f32, y0: f32, x1: f32, y1: f32, z: f32) -> Mesh {
    Mesh::new(quad_data(x0, y0, x1, y1, z))
}

/// [`quad`]'s mesh data.
fn quad_data(x0: f32, y0: f32, x1: f32, y1: f32, z: f32) -> MeshData {
    let v = |x: f32, y: f32, u: f32, tv: f32| Vertex {
        texcoord: Vec2::new(u, tv),
        ..Vertex::new(Vec3::new(x, y, z), Vec3::ZERO)
    };
    let vertices = vec![
        v(x0, y0, 0.0, 0.0),
        v(x0, y1, 0.0, 1.0),
        v(x1, y0, 1.0, 0.0),
        v(x1, y1, 1.0, 1.0),
    ];
    MeshData::new(vertices, engine::mesh::strip_to_list(4), false, false)
}

/// Mip levels of one ARGB colour each (`0xAARRGGBB`), level 0 `size` square.
fn flat_levels(size: u32, colours: &[u32]) -> Texture {
    let levels = colours
        .iter()
        .enumerate()
        .map(|(i, &c)| {
            let s = (size >> i).max(1);
            let rgba = [(c >> 16) as u8, (c >> 8) as u8, c as u8, (c >> 24) as u8];
            MipLevel {
                width: s,
                height: s,
                data: rgba.repeat((s * s) as usize),
            }
        })
        .collect();
    Texture::new(
        TextureData::from_levels(TexelFormat::Rgba8Unorm, levels, "pixels", "a8r8g8b8").unwrap(),
    )
}

fn point_mips(max_mip_level: u32, mip_filter: TextureFilter) -> SamplerStates {
    SamplerStates {
        mip_filter,
        max_mip_level,
        ..SamplerStates::default()
    }
}

fn expect(img: &image::RgbaImage, case: &str, points: &[(u32, u32, u32)]) {
    for &(x, y, want) in points {
        let got = pixel(img, x, y);
        assert_eq!(
            got, want,
            "{case}: pixel ({x}, {y}) is 0x{got:06x}, Wine expects 0x{want:06x}"
        );
    }
}

/// Every pixel of `img` is `want` (Wine's check_rt_color).
fn expect_all(img: &image::RgbaImage, case: &str, want: u32) {
    for (x, y, _) in img.enumerate_pixels() {
        let got = pixel(img, x, y);
        assert_eq!(
            got, want,
            "{case}: pixel ({x}, {y}) is 0x{got:06x}, Wine expects 0x{want:06x}"
        );
    }
}

/// The four quadrant quads of maxmip_test with MAXMIPLEVEL 0, 1, 2, 3.
fn maxmip_quads(scene: &mut Scene, texture: &Texture, mip_filter: TextureFilter) {
    let quads = [
        (-1.0, -1.0, 0.0, 0.0),
        (0.0, -1.0, 1.0, 0.0),
        (0.0, 0.0, 1.0, 1.0),
        (-1.0, 0.0, 0.0, 1.0),
    ];
    for (level, (x0, y0, x1, y1)) in quads.into_iter().enumerate() {
        scene.world.spawn((
            quad(x0, y0, x1, y1, 0.0),
            Textures::single(texture.clone(), point_mips(level as u32, mip_filter)),
        ));
    }
}

#[test]
fn maxmip_test_without_and_with_mipmapping() {
    let Some(mut r) = renderer() else { return };
    let texture = flat_levels(128, &[0xffff0000, 0xff00ff00, 0xff0000ff]);
    let points = |c: [u32; 4]| {
        [
            (160, 360, c[0]),
            (480, 360, c[1]),
            (480, 120, c[2]),
            (160, 120, c[3]),
        ]
    };
    let mut scene = wine_scene();
    maxmip_quads(&mut scene, &texture, TextureFilter::None);
    let img = r.render(&scene, 640, 480).unwrap();
    expect(
        &img,
        "MIPFILTER NONE: MAXMIPLEVEL ignored",
        &points([0xff0000; 4]),
    );
    let mut scene = wine_scene();
    maxmip_quads(&mut scene, &texture, TextureFilter::Point);
    let img = r.render(&scene, 640, 480).unwrap();
    expect(
        &img,
        "MIPFILTER POINT: MAXMIPLEVEL 0, 1, 2, 3 (3 clamps to the last level)",
        &points([0xff0000, 0x00ff00, 0x0000ff, 0x0000ff]),
    );
}

/// maxmip_test's third pass: MAXMIPLEVEL with the texture LOD. With MIPFILTER NONE the
/// LOD alone picks the level; with POINT the most detailed level is max(LOD, MAXMIPLEVEL).
#[test]
fn maxmip_test_with_the_texture_lod() {
    let Some(mut r) = renderer() else { return };
    let texture = flat_levels(128, &[0xffff0000, 0xff00ff00, 0xff0000ff]);
    let quads = [
        // (x0, y0, x1, y1), MIPFILTER, MAXMIPLEVEL, SetLOD, pixel, Wine's colour
        (
            (-1.0, -1.0, 0.0, 0.0),
            TextureFilter::None,
            0,
            1,
            (160, 360),
            0x00ff00,
        ),
        (
            (0.0, -1.0, 1.0, 0.0),
            TextureFilter::Point,
            1,
            2,
            (480, 360),
            0x0000ff,
        ),
        (
            (0.0, 0.0, 1.0, 1.0),
            TextureFilter::Point,
            2,
            1,
            (480, 120),
            0x0000ff,
        ),
        (
            (-1.0, 0.0, 0.0, 1.0),
            TextureFilter::None,
            2,
            1,
            (160, 120),
            0x00ff00,
        ),
    ];
    let mut scene = wine_scene();
    for ((x0, y0, x1, y1), mip, max_level, lod, _, _) in quads {
        assert_eq!(texture.with_lod(lod).lod(), lod);
        scene.world.spawn((
            quad(x0, y0, x1, y1, 0.0),
            Textures::single(texture.with_lod(lod), point_mips(max_level, mip)),
        ));
    }
    let img = r.render(&scene, 640, 480).unwrap();
    let points: Vec<_> = quads.iter().map(|q| (q.4 .0, q.4 .1, q.5)).collect();
    expect(&img, "maxmip_test, MAXMIPLEVEL with SetLOD", &points);
    assert_eq!(r.texture_uploads(), 1, "one upload for every LOD");
}

#[test]
fn test_mipmap_upload_every_level_is_sampled() {
    let Some(mut r) = renderer() else { return };
    let colours: Vec<u32> = (0..6).map(|j| 0x11111111 * (j + 1)).collect();
    let texture = flat_levels(32, &colours);
    assert_eq!(texture.level_count(), 6);
    for j in 0..6u32 {
        let mut scene = wine_scene();
        scene.world.spawn((
            quad(-1.0, -1.0, 1.0, 1.0, 0.0),
            Textures::single(texture.clone(), point_mips(j, TextureFilter::Point)),
        ));
        let img = r.render(&scene, 640, 480).unwrap();
        expect_all(&img, &format!("level {j}"), 0x111111 * (j + 1));
    }
}

/// The 1024x1024 pattern of test_mipmap_autogen (rectangles right/bottom-exclusive, in
/// texel rows from the top: D3D9's locked-rect order).
fn autogen_pattern() -> Vec<u8> {
    let mut data = Vec::with_capacity(1024 * 1024 * 4);
    for y in 0..1024u32 {
        for x in 0..1024u32 {
            let inside = |l, t, r, b| x >= l && x < r && y >= t && y < b;
            let c: u32 = if inside(256, 256, 512, 512) {
                0xffff0000
            } else if inside(512, 256, 768, 512) {
                0xff00ff00
            } else if inside(256, 512, 512, 768) {
                0xff0000ff
            } else if inside(512, 512, 768, 768) {
                0xff000000
            } else {
                0xffffffff
            };
            data.extend_from_slice(&[(c >> 16) as u8, (c >> 8) as u8, c as u8, (c >> 24) as u8]);
        }
    }
    data
}

/// Wine's eight check points of the autogen tests.
const AUTOGEN_POINTS: [(u32, u32); 8] = [
    (200, 200),
    (280, 200),
    (360, 200),
    (440, 200),
    (200, 270),
    (280, 270),
    (360, 270),
    (440, 270),
];

fn autogen_render(texture: Texture) -> image::RgbaImage {
    let mut r = renderer().unwrap();
    let mut scene = load_scene_str(
        "(size: (640, 480), clear_color: (1.0, 1.0, 0.0, 1.0), states: (lighting: false))",
        "wine_autogen.ron",
    )
    .unwrap()
    .scene;
    scene.world.spawn((
        quad(-0.5, -0.5, 0.5, 0.5, 0.1),
        Textures::single(texture, point_mips(0, TextureFilter::Point)),
    ));
    r.render(&scene, 640, 480).unwrap()
}

#[test]
fn test_mipmap_autogen_generated_levels_hold_the_pattern() {
    let texture = Texture::new(TextureData::from_rgba8(1024, 1024, autogen_pattern()).unwrap());
    assert_eq!(texture.level_count(), 11);
    let img = autogen_render(texture);
    let want = [
        0xffffff, 0x0000ff, 0x000000, 0xffffff, 0xffffff, 0xff0000, 0x00ff00, 0xffffff,
    ];
    let points: Vec<_> = AUTOGEN_POINTS
        .iter()
        .zip(want)
        .map(|(&(x, y), c)| (x, y, c))
        .collect();
    expect(&img, "test_mipmap_autogen (X8R8G8B8, managed)", &points);
}

#[test]
fn test_generate_mipmap_unwritten_levels_read_black() {
    // Only level 0 holds the pattern: GenerateMipSubLevels on a texture without
    // AUTOGENMIPMAP does nothing, and the minified quad samples about level 2.
    let mut levels = vec![MipLevel {
        width: 1024,
        height: 1024,
        data: autogen_pattern(),
    }];
    let mut s = 512;
    while s >= 1 {
        levels.push(MipLevel {
            width: s,
            height: s,
            data: vec![0; (s * s * 4) as usize],
        });
        s /= 2;
    }
    let texture = Texture::new(
        TextureData::from_levels(TexelFormat::Rgba8Unorm, levels, "pixels", "x8r8g8b8").unwrap(),
    );
    let img = autogen_render(texture);
    let points: Vec<_> = AUTOGEN_POINTS.iter().map(|&(x, y)| (x, y, 0)).collect();
    expect(&img, "test_generate_mipmap", &points);
}

#[test]
fn test_managed_generate_mipmap_level_one_is_green() {
    let Some(mut r) = renderer() else { return };
    let green_alpha0 = [0u8, 255, 0, 0].repeat(16 * 16);
    let texture = Texture::new(TextureData::from_rgba8(16, 16, green_alpha0).unwrap());
    let mut scene = wine_scene();
    scene.world.spawn((
        quad(-1.0, -1.0, 1.0, 1.0, 0.0),
        Textures::single(texture, point_mips(1, TextureFilter::Point)),
    ));
    let img = r.render(&scene, 640, 480).unwrap();
    expect_all(&img, "test_managed_generate_mipmap", 0x00ff00);
}

/// test_mipmap_autogen's cube part: the pattern on all six faces of a 1024 cube (full
/// chain), the same quad, whose 2D coordinates (s, t) read the cube along (s, t, 0) (the
/// third coordinate of a two-component set is 0 without a transform): the probes land on
/// faces +y and +x, which pins the faces' orientation.
#[test]
fn test_mipmap_autogen_cube() {
    let face = || TextureData::from_rgba8(1024, 1024, autogen_pattern()).unwrap();
    let cube = TextureData::cube(std::array::from_fn(|_| face()), "pixels").unwrap();
    assert_eq!(
        (cube.level_count(), cube.shape),
        (11, engine::texture::TextureShape::Cube)
    );
    let img = autogen_render(Texture::new(cube));
    let want = [
        0x000000, 0xffffff, 0xffffff, 0xffffff, 0x000000, 0xffffff, 0xffffff, 0x00ff00,
    ];
    let points: Vec<_> = AUTOGEN_POINTS
        .iter()
        .zip(want)
        .map(|(&(x, y), c)| (x, y, c))
        .collect();
    expect(
        &img,
        "test_mipmap_autogen (cube, X8R8G8B8, managed)",
        &points,
    );
}

/// test_cube_wrap: a 128 cube whose face +x is blue left of column 64 and red from it,
/// faces -x..-z the other way round, read along (1, 1, 1) (a corner: whichever face the
/// GPU picks, the corner texel is blue) with LINEAR filtering under every address mode:
/// cube maps always clamp, so the sample is blue (Wine: 0x0000ff, tolerance 1).
#[test]
fn test_cube_wrap() {
    let Some(mut r) = renderer() else { return };
    let face = |first_blue: bool| {
        let mut data = Vec::with_capacity(128 * 128 * 4);
        for _y in 0..128 {
            for x in 0..128 {
                let blue = (x < 64) == first_blue;
                data.extend(if blue {
                    [0, 0, 255, 255]
                } else {
                    [255, 0, 0, 255]
                });
            }
        }
        TextureData::from_rgba8_levels(128, 128, data, 1).unwrap()
    };
    let cube = TextureData::cube(std::array::from_fn(|i| face(i == 0)), "pixels").unwrap();
    let texture = Texture::new(cube);
    for mode in engine::TextureAddress::ALL {
        let mut scene = wine_scene();
        let mut q = quad_data(-1.0, -1.0, 1.0, 1.0, 0.0);
        let n = q.vertices.len();
        q = q
            .with_texcoord_set(engine::TexcoordSet {
                components: 3,
                values: vec![engine::glam::Vec4::new(1.0, 1.0, 1.0, 0.0); n],
            })
            .unwrap();
        let states = SamplerStates {
            mag_filter: TextureFilter::Linear,
            min_filter: TextureFilter::Linear,
            border_color: engine::glam::Vec4::new(0.0, 1.0, 0.0, 1.0),
            ..SamplerStates::default().with_address(mode)
        };
        let mut textures = Textures::single(texture.clone(), states);
        textures.stages[0].as_mut().unwrap().texcoord_index = 1;
        scene.world.spawn((Mesh::new(q), textures));
        let img = r.render(&scene, 64, 48).unwrap();
        let got = pixel(&img, 32, 24);
        assert!(
            scene_tests::color_match(got, 0x0000ff, 1),
            "test_cube_wrap {mode:?}: 0x{got:06x}, Wine expects 0x0000ff"
        );
    }
}
