//! Wine's d3d9 `visual.c` tests of D3DTTFF_PROJECTED with shaders, rebuilt with Wine's
//! setups, pixels and tolerances:
//! - `projected_textures_test` (Wine up to 10.12, called by `texture_transform_flags_test`;
//!   its three sets of four runs): a 4x4 texture whose one white texel is (1, 1), quads of
//!   coordinate (0..4, 0..4, 4, 6) drawn by the fixed-function vertex stage or a vs_1_1
//!   `mov oT0, v1`, then by the fixed-function pixel stage or a ps_1_3 `tex t0`. The white
//!   rectangle shows the divisor: w = 6, z = 4, or none. Exact colours at Wine's 16 points a
//!   rectangle (one pixel in and out of each edge);
//! - the vertex-shader rows of `test_texture_transform_flags` (Wine 10.13+; its
//!   fixed-function rows are in `wine_texcoords.rs`): every flag value, 1-4 components, the
//!   fixed-function pixel stage and a ps_1_1 `tex t0`. Every PROJECTED flag divides a vertex
//!   shader's coordinate by its w, COUNT3 | PROJECTED included: the one row Wine itself
//!   marks `todo_wine` (wined3d divides by z there).
//!
//! Changes: Wine's L8 texture is an RGBA8 one of the same texels (L8 samples as (L, L, L,
//! 1)); the coordinates are texture set 1 (this engine's set 0 has two components), read
//! by TEXCOORDINDEX 1 or `dcl_texcoord1`; Wine's float target is this engine's UNORM8 one,
//! so test_texture_transform_flags' 0.006 grows by half a step; the flag values outside
//! D3D9's enumeration are [`TextureTransform::from_d3d9_flags`]'s.

use engine::glam::{Mat4, Vec2, Vec4};
use engine::texture::Texture;
use engine::{
    Mesh, PsSource, SamplerStates, Scene, StageCoords, TexcoordSet, TextureAddress, TextureData,
    TextureTransform, Textures, TransformCount, VsSource,
};
use scene_tests::wine_ps::{quad, wine_scene};
use scene_tests::wine_transform_flags::{coordinate_texture, swapped_identity, FLAGS, PROJECTED};
use scene_tests::{pixel, renderer};

const VS: &str = "vs_1_1\ndcl_position v0\ndcl_texcoord1 v1\nmov oPos, v0\nmov oT0, v1";
const PS_1_3: &str = "ps_1_3\ntex t0\nmov r0, t0";
const PS_1_1: &str = "ps_1_1\ntex t0\nmov r0, t0";

/// Stage 0 SELECTARG1(TEXTURE) for colour and alpha over `texture` with `sampler`, the
/// texture matrix `matrix` and TEXTURETRANSFORMFLAGS `flags`; the fixed-function vertex
/// stage (`vs` false) reads set 1 by TEXCOORDINDEX 1, a vertex shader's oT0 is read at
/// D3D9's default TEXCOORDINDEX (its `dcl_texcoord1` reads set 1).
fn stage0(
    texture: &Texture,
    sampler: SamplerStates,
    (matrix, flags): (Mat4, u32),
    vs: bool,
) -> Textures {
    let mut textures = Textures::single(texture.clone(), sampler);
    textures.ops = scene_tests::select_texture_ops();
    let stage = textures.stages[0].as_mut().unwrap();
    stage.texcoord_index = if vs { 0 } else { 1 };
    stage.coords = StageCoords {
        transform: TextureTransform::from_d3d9_flags(matrix, flags),
        ..StageCoords::default()
    };
    textures
}

/// `scene`'s program for the run: Wine's vs_1_1 with `vs`, `ps` when given; `None` when
/// both stages are fixed-function.
fn program(scene: &mut Scene, vs: bool, ps: Option<&str>) -> Option<engine::ShaderProgram> {
    if !vs && ps.is_none() {
        return None;
    }
    let vs = vs.then_some(VsSource {
        text: VS,
        declaration: &[],
        constants: &[[0.0; 4]; 96],
        bindings: Default::default(),
    });
    let ps = ps.map(|text| PsSource {
        text,
        constants: &[[0.0; 4]; 8],
    });
    let p = scene.programs.register_assembly("projected.vsh", vs, ps);
    Some(p.unwrap_or_else(|e| panic!("{e}")))
}

/// One `projected_textures_test` run: its message, TEXTURETRANSFORMFLAGS, the
/// declaration's coordinate components, vs, ps, and the white rectangle (left, top,
/// right, bottom).
type Run = (&'static str, u32, u8, bool, bool, [u32; 4]);

const COUNT3: u32 = 3;
const COUNT4: u32 = 4;

/// `projected_tests_1` .. `_3`: quad i of each set is run i (bottom left, bottom right, top
/// left, top right). Set 3's first message names COUNT3, but its flags are PROJECTED alone
/// (as in Wine).
// one run a line, as Wine's table reads (rustfmt would spread each over eight lines)
#[rustfmt::skip]
const SETS: [[Run; 4]; 3] = [
    [
        ("COUNT4 | PROJECTED - bottom left", COUNT4 | PROJECTED, 4, false, true, [120, 300, 240, 390]),
        ("COUNT3 | PROJECTED - bottom right", COUNT3 | PROJECTED, 4, false, true, [400, 360, 480, 420]),
        ("0xffffffff (draws like COUNT4 | PROJECTED) - top left", 0xffff_ffff, 4, false, true, [120, 60, 240, 150]),
        ("COUNT3 | PROJECTED (draws non-projected) - top right", COUNT3 | PROJECTED, 2, false, true, [340, 210, 360, 225]),
    ],
    [
        ("PROJECTED (like COUNT4 | PROJECTED, texcoord has 4 components) - bottom left", PROJECTED, 4, false, true, [120, 300, 240, 390]),
        ("PROJECTED (like COUNT3 | PROJECTED, texcoord has only 3 components) - bottom right", PROJECTED, 3, false, true, [400, 360, 480, 420]),
        ("0xffffffff (like COUNT3 | PROJECTED, texcoord has only 3 components) - top left", 0xffff_ffff, 3, false, true, [80, 120, 160, 180]),
        ("COUNT1 (draws non-projected) - top right", 1, 2, false, true, [340, 210, 360, 225]),
    ],
    [
        ("COUNT3 | PROJECTED (like COUNT4 | PROJECTED) - bottom left", PROJECTED, 4, true, false, [120, 300, 240, 390]),
        ("COUNT3 | PROJECTED (like COUNT4 | PROJECTED) - bottom right", COUNT3 | PROJECTED, 4, true, true, [440, 300, 560, 390]),
        ("0xffffffff (like COUNT4 | PROJECTED) - top left", 0xffff_ffff, 4, true, true, [120, 60, 240, 150]),
        ("PROJECTED (like COUNT4 | PROJECTED) - top right", PROJECTED, 4, false, false, [440, 60, 560, 150]),
    ],
];

/// Quad `i`'s rectangle in NDC (Wine's `proj_quads`: bottom left, bottom right, top left,
/// top right).
fn quadrant(i: usize) -> [f32; 4] {
    let (x0, y0) = ((i % 2) as f32 - 1.0, (i / 2) as f32 - 1.0);
    [x0, y0, x0 + 1.0, y0 + 1.0]
}

/// Wine's `proj_quads` quad `i` with its coordinate in set 1: the first `components` of
/// (s, t, 4, 6), s and t 0..4 from left to right and bottom to top.
fn projected_quad(i: usize, components: u8) -> Mesh {
    let uv = [(0.0, 0.0), (0.0, 4.0), (4.0, 0.0), (4.0, 4.0)];
    let values = uv
        .iter()
        .map(|&(s, t)| {
            let full = [s, t, 4.0, 6.0];
            let mut v = [0.0f32; 4];
            v[..components as usize].copy_from_slice(&full[..components as usize]);
            Vec4::from_array(v)
        })
        .collect();
    let set = TexcoordSet { components, values };
    let data = quad(quadrant(i), [0.1; 4], |_| Vec2::ZERO);
    Mesh::new(data.with_texcoord_set(set).unwrap())
}

/// Wine's `check_rect`: one pixel inside each edge white, one outside black (alpha
/// included), exactly.
fn check_rect(img: &image::RgbaImage, rect: [u32; 4], message: &str) -> usize {
    let [l, t, r, b] = rect;
    let mut checked = 0;
    for (x, x_in) in [(l - 1, false), (l + 1, true), (r + 1, false), (r - 1, true)] {
        for (y, y_in) in [(t - 1, false), (t + 1, true), (b + 1, false), (b - 1, true)] {
            let want = if x_in && y_in { 0xffffffff } else { 0xff000000 };
            let got = pixel(img, x, y) | u32::from(img.get_pixel(x, y).0[3]) << 24;
            assert_eq!(got, want, "{message}: pixel ({x}, {y}) has 0x{got:08x}");
            checked += 1;
        }
    }
    checked
}

#[test]
fn wine_projected_textures_test() {
    let Some(mut r) = renderer() else { return };
    let mut texels = [[0u8, 0, 0, 255]; 16];
    texels[4 + 1] = [255; 4];
    let texture = Texture::new(TextureData::from_rgba8(4, 4, texels.concat()).unwrap());
    let sampler = SamplerStates {
        address_u: TextureAddress::Clamp,
        address_v: TextureAddress::Clamp,
        address_w: TextureAddress::Clamp,
        ..SamplerStates::default()
    };
    let mut checked = 0;
    for set in SETS {
        let mut scene = wine_scene(0xff203040, "lighting: false");
        for (i, &(_, flags, components, vs, ps, _)) in set.iter().enumerate() {
            let textures = stage0(&texture, sampler, (Mat4::IDENTITY, flags), vs);
            let entity = scene.world.spawn((projected_quad(i, components), textures));
            if let Some(p) = program(&mut scene, vs, ps.then_some(PS_1_3)) {
                scene.world.insert_one(entity, p).unwrap();
            }
        }
        let img = r.render(&scene, 640, 480).unwrap();
        for (message, .., rect) in set {
            checked += check_rect(&img, rect, message);
        }
    }
    assert_eq!(checked, 3 * 4 * 16);
}

/// Wine's expected sample after a vertex shader: the coordinate is the first
/// `attrib_count` of (0.8, 0.2, 0.4, 0.5) filled as D3D9 fills a declaration's missing
/// components, (x, 0, 0, 1); under any PROJECTED flag x and y are divided by its w (0 for
/// a zero w); the texel is (frac(x), frac(y), 0, 0).
fn vs_expectation(attrib_count: usize, flags: u32) -> Vec2 {
    let mut c = [0.0f32, 0.0, 0.0, 1.0];
    c[..attrib_count].copy_from_slice(&[0.8, 0.2, 0.4, 0.5][..attrib_count]);
    let frac = |x: f32| x - x.floor();
    if flags & PROJECTED == 0 {
        Vec2::new(frac(c[0]), frac(c[1]))
    } else if c[3] == 0.0 {
        Vec2::ZERO
    } else {
        Vec2::new(frac(c[0] / c[3]), frac(c[1] / c[3]))
    }
}

#[test]
fn wine_texture_transform_flags_after_a_vertex_shader() {
    let Some(mut r) = renderer() else { return };
    let texture = coordinate_texture();
    // a vertex shader's coordinate ignores the texture matrix
    let swapped = swapped_identity();
    // Wine's 0.006 on x and y, plus half a step of this UNORM8 target: 2 LSB; z, w exact
    let tolerance = (0.006f32 * 255.0 + 0.5).floor() as i32;
    let mut failures = Vec::new();
    let mut checked = 0;
    for attrib_count in 1..=4usize {
        let full = [0.8f32, 0.2, 0.4, 0.5];
        let mut stored = [0.0f32; 4];
        stored[..attrib_count].copy_from_slice(&full[..attrib_count]);
        let set = TexcoordSet {
            components: attrib_count as u8,
            values: vec![Vec4::from_array(stored); 4],
        };
        let mesh = quad([-1.0, -1.0, 1.0, 1.0], [0.5; 4], |_| Vec2::ZERO);
        let mesh = Mesh::new(mesh.with_texcoord_set(set).unwrap());
        for flags in FLAGS {
            for ps in [None, Some(PS_1_1)] {
                let mut scene = wine_scene(0, "lighting: false");
                let textures = stage0(&texture, SamplerStates::default(), (swapped, flags), true);
                let p = program(&mut scene, true, ps).unwrap();
                scene.world.spawn((mesh.clone(), textures, p));
                let img = r.render(&scene, 8, 8).unwrap();
                let got = img.get_pixel(0, 0).0;
                let want = vs_expectation(attrib_count, flags) * 255.0;
                let near = |g: u8, w: f32| (i32::from(g) - w.round() as i32).abs() <= tolerance;
                checked += 1;
                if !(near(got[0], want.x) && near(got[1], want.y) && got[2] == 0 && got[3] == 0) {
                    let mode = if ps.is_some() { "ps_1_1" } else { "FFP" };
                    failures.push(format!(
                        "attrib_count {attrib_count}, flags 0x{flags:x}, {mode}: {got:?}, \
                         Wine expects ({:.1}, {:.1}, 0, 0) / 255",
                        want.x, want.y
                    ));
                }
            }
        }
    }
    assert_eq!(checked, 4 * 13 * 2);
    assert!(
        failures.is_empty(),
        "{} of {checked} fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn d3d9_flag_values_map_to_count_and_projected() {
    let cases = [
        (0, TransformCount::Disable, false),
        (3, TransformCount::Count3, false),
        (4 | PROJECTED, TransformCount::Count4, true),
        (PROJECTED, TransformCount::Disable, true),
        (0xffff_ffff, TransformCount::Disable, true),
        (0xffff_ff03, TransformCount::Disable, true),
        (0xffff_feff, TransformCount::Disable, false),
        (5, TransformCount::Disable, false),
    ];
    for (flags, count, projected) in cases {
        let t = TextureTransform::from_d3d9_flags(Mat4::IDENTITY, flags);
        assert_eq!((t.count, t.projected), (count, projected), "0x{flags:x}");
    }
}
