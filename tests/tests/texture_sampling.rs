//! Every sampled value against the f64 sampler (`engine::reference::sampler`): a quad
//! covering the target with an affine texture mapping, read back through the G-buffer's
//! texture probe (the stage's own interpolated coordinates and its f32 sample), compared
//! pixel by pixel with the reference at the same coordinates and the analytic screen
//! derivatives. Pixels within 1e-3 texel of a POINT texel edge, or within the LOD
//! tolerance of a mip or mag/min switch, may go either way and are excluded (and counted).
//!
//! Bounds. The manual sampler (BORDER with any colour, MIRRORONCE) runs the reference's
//! own steps in f32: |error| <= 1e-5, LOD tolerance 0.02 levels. wgpu's sampler: POINT
//! reads a texel exactly (|error| <= 1e-6); LINEAR weights are quantised to the
//! implementation's sub-texel precision, so |error| <= 2^-b times the texel contrast (1 for
//! these random textures). Vulkan guarantees b >= 4 (`subTexelPrecisionBits`, the
//! documented bound elsewhere); lavapipe's measured b is printed (7.7) and
//! [`LAVAPIPE_SUBTEXEL_BITS`] asserted. The LOD itself is the implementation's: lavapipe
//! takes log2 of the footprint with a piecewise-linear approximation (up to 0.086 levels
//! off), so with wgpu's sampler a MIPFILTER LINEAR sample is checked against the range the
//! reference spans over λ ± [`LAVAPIPE_LOD_TOLERANCE`] (widened by 2^-b), and POINT mips
//! exclude pixels that close to a switch.

use engine::glam::{DVec2, DVec4, Vec2};
use engine::reference::sampler::sample;
use engine::texture::Texture;
use engine::{
    load_scene_str, Mesh, SamplerStates, Scene, TextureAddress, TextureData, TextureFilter,
    Textures,
};
use scene_tests::raster_texture::lod_range;
use scene_tests::{renderer, screen_quad};

/// Sub-texel bits lavapipe's LINEAR filter keeps (measured 7.7: see the printed table).
const LAVAPIPE_SUBTEXEL_BITS: f64 = 7.5;
/// How far lavapipe's LOD may be from the exact log2 of the footprint, in levels.
const LAVAPIPE_LOD_TOLERANCE: f64 = 0.09;
/// Target side in pixels.
const SIZE: u32 = 48;

/// A `w x h` texture of pseudo-random RGBA8 texels with a box-filtered mip chain.
pub fn random_texture(w: u32, h: u32, seed: u32) -> Texture {
    let data = scene_tests::random_rgba8(w * h, seed);
    Texture::new(TextureData::from_rgba8(w, h, data).unwrap())
}

fn scene_with(texture: &Texture, states: SamplerStates, uv0: Vec2, uv1: Vec2) -> Scene {
    let mut scene = load_scene_str(
        "(states: (lighting: false, cull_mode: None))",
        "texture_sampling.ron",
    )
    .unwrap()
    .scene;
    scene.world.spawn((
        Mesh::new(screen_quad(uv0, uv1, 0.0, SIZE)),
        Textures::single(texture.clone(), states),
    ));
    scene
}

/// What one comparison found.
#[derive(Debug, Default)]
struct Comparison {
    compared: usize,
    excluded: usize,
    max_error: f64,
}

/// Whether `states` sample through the manual path on this device (lavapipe: BORDER with
/// a colour wgpu lacks, MIRRORONCE).
fn manual(states: &SamplerStates) -> bool {
    engine::render::bench::needs_manual(states, true)
}

/// Whether wgpu's sampler filters `states` LINEAR somewhere (within a level or between
/// levels): its weights then carry the sub-texel bound.
fn linear_on_wgpu(states: &SamplerStates) -> bool {
    let linear = [states.mag_filter, states.min_filter, states.mip_filter]
        .iter()
        .any(|f| matches!(f, TextureFilter::Linear | TextureFilter::Anisotropic));
    !manual(states) && linear
}

/// The bound a GPU sample under `states` is held to (module docs): 1e-5 through the manual
/// sampler, 2^-b of the texel contrast for wgpu's LINEAR weights, 1e-6 for wgpu's POINT.
fn bound(states: &SamplerStates) -> f64 {
    if manual(states) {
        1e-5
    } else if linear_on_wgpu(states) {
        (-LAVAPIPE_SUBTEXEL_BITS).exp2()
    } else {
        1e-6
    }
}

fn compare(
    r: &mut engine::Renderer,
    texture: &Texture,
    states: SamplerStates,
    (uv0, uv1): (Vec2, Vec2),
) -> Comparison {
    let scene = scene_with(texture, states, uv0, uv1);
    let g = r.gbuffer(&scene, SIZE, SIZE).unwrap();
    let ddx = DVec2::new(f64::from(uv1.x - uv0.x) / f64::from(SIZE), 0.0);
    let ddy = DVec2::new(0.0, f64::from(uv1.y - uv0.y) / f64::from(SIZE));
    let hardware = !manual(&states);
    let tol = if hardware {
        LAVAPIPE_LOD_TOLERANCE
    } else {
        0.02
    };
    let blended = hardware && states.mip_filter == TextureFilter::Linear;
    // what the stage sees: the levels from the texture LOD on, MAXMIPLEVEL counted from it
    let lod = texture.lod();
    let seen = texture.from_lod(lod);
    let texture = &seen;
    let states = SamplerStates {
        max_mip_level: states.max_mip_level.saturating_sub(lod),
        ..states
    };
    let mut c = Comparison::default();
    for i in 0..(SIZE * SIZE) as usize {
        let tc = g.texcoord[0][i];
        let uv = DVec2::new(f64::from(tc.x), f64::from(tc.y));
        let want = sample(texture, &states, uv, ddx, ddy);
        if want.point_edge < 1e-3 || want.mip_edge < tol {
            c.excluded += 1;
            continue;
        }
        let got = g.sample[0][i].as_dvec4();
        let error = if blended {
            let (lo, hi) = lod_range(texture, &states, uv, (ddx, ddy), tol);
            (lo - got).max(got - hi).max(DVec4::ZERO).max_element()
        } else {
            (got - want.value).abs().max_element()
        };
        c.max_error = c.max_error.max(error);
        c.compared += 1;
    }
    c
}

/// Footprints: magnified (0.7 texture repeats over the target: ~0.47 texels a pixel) and
/// minified (3.3 repeats: ~2.2 texels a pixel, λ ~ 1.1), both starting off the texture.
const MAPPINGS: [(&str, [f32; 4]); 2] = [
    ("magnified", [-0.23, 0.61, 0.47, 1.31]),
    ("minified", [-1.37, -0.91, 1.93, 2.39]),
];

#[test]
fn every_address_mode_and_filter_matches_the_f64_sampler() {
    let Some(mut r) = renderer() else { return };
    let texture = random_texture(32, 32, 7);
    let filters = [
        (TextureFilter::Point, TextureFilter::None),
        (TextureFilter::Linear, TextureFilter::None),
        (TextureFilter::Point, TextureFilter::Point),
        (TextureFilter::Linear, TextureFilter::Point),
        (TextureFilter::Linear, TextureFilter::Linear),
    ];
    let mut worst_linear_hw = 0.0f64;
    println!("| address | filter | mip | mapping | compared | excluded | max error |");
    println!("|---|---|---|---|---|---|---|");
    for mode in TextureAddress::ALL {
        for (filter, mip) in filters {
            for (name, m) in MAPPINGS {
                let states = SamplerStates {
                    mag_filter: filter,
                    min_filter: filter,
                    mip_filter: mip,
                    border_color: engine::glam::Vec4::new(0.25, 0.5, 0.75, 1.0),
                    ..SamplerStates::default().with_address(mode)
                };
                let uv = (Vec2::new(m[0], m[1]), Vec2::new(m[2], m[3]));
                let c = compare(&mut r, &texture, states, uv);
                println!(
                    "| {mode:?} | {filter:?} | {mip:?} | {name} | {} | {} | {:.2e} |",
                    c.compared, c.excluded, c.max_error
                );
                assert!(
                    c.compared > (SIZE * SIZE / 2) as usize,
                    "{mode:?} {filter:?} {mip:?} {name}: {c:?}"
                );
                if linear_on_wgpu(&states) {
                    worst_linear_hw = worst_linear_hw.max(c.max_error);
                }
                let bound = bound(&states);
                assert!(
                    c.max_error <= bound,
                    "{mode:?} {filter:?} {mip:?} {name}: max error {} > {bound}",
                    c.max_error
                );
            }
        }
    }
    println!(
        "wgpu LINEAR: max error {worst_linear_hw:.3e} = 2^-{:.2} of the texel contrast",
        -worst_linear_hw.log2()
    );
}

/// BORDER with the three colours wgpu's ClampToBorder has (transparent black, opaque
/// black, opaque white), the border read where both mappings leave the texture: wgpu's
/// sampler on a device with ADDRESS_MODE_CLAMP_TO_BORDER (lavapipe; the test's `manual`
/// asks the engine's rule, not the renderer), the manual one elsewhere, both against the
/// f64 sampler.
#[test]
fn native_border_colours_match_the_f64_sampler() {
    let Some(mut r) = renderer() else { return };
    let texture = random_texture(32, 32, 8);
    let black = engine::glam::Vec4::new(0.0, 0.0, 0.0, 1.0);
    for border_color in [engine::glam::Vec4::ZERO, black, engine::glam::Vec4::ONE] {
        for (filter, mip) in [
            (TextureFilter::Point, TextureFilter::None),
            (TextureFilter::Linear, TextureFilter::None),
            (TextureFilter::Linear, TextureFilter::Linear),
        ] {
            for (name, m) in MAPPINGS {
                let states = SamplerStates {
                    mag_filter: filter,
                    min_filter: filter,
                    mip_filter: mip,
                    border_color,
                    ..SamplerStates::default().with_address(TextureAddress::Border)
                };
                assert!(!manual(&states), "{border_color}: wgpu's sampler");
                let uv = (Vec2::new(m[0], m[1]), Vec2::new(m[2], m[3]));
                let c = compare(&mut r, &texture, states, uv);
                let label = format!("{border_color} {filter:?} {mip:?} {name}");
                assert!(c.compared > (SIZE * SIZE / 2) as usize, "{label}: {c:?}");
                let bound = bound(&states);
                assert!(
                    c.max_error <= bound,
                    "{label}: max error {} > {bound}",
                    c.max_error
                );
            }
        }
    }
}

#[test]
fn lod_bias_and_max_mip_level_match_the_f64_sampler() {
    let Some(mut r) = renderer() else { return };
    let texture = random_texture(32, 32, 11);
    let (_, m) = MAPPINGS[1];
    let uv = (Vec2::new(m[0], m[1]), Vec2::new(m[2], m[3]));
    for (bias, max_level) in [(1.0, 0), (-0.6, 0), (0.0, 2), (2.5, 1), (-16.0, 3)] {
        for mode in [TextureAddress::Wrap, TextureAddress::MirrorOnce] {
            let states = SamplerStates {
                mip_lod_bias: bias,
                max_mip_level: max_level,
                ..SamplerStates::trilinear().with_address(mode)
            };
            let c = compare(&mut r, &texture, states, uv);
            let bound = bound(&states);
            assert!(
                c.compared > 0 && c.max_error <= bound,
                "bias {bias} max {max_level} {mode:?}: {c:?}"
            );
        }
    }
}

/// A texture LOD (`Texture::with_lod`) shifts what the stage sees: its level 0 is the
/// texture's level `lod`, the LOD is computed from that level's size, MAXMIPLEVEL applies
/// on top; both samplers against the f64 sampler on the levels from `lod` on.
#[test]
fn texture_lod_matches_the_f64_sampler_on_the_levels_it_shows() {
    let Some(mut r) = renderer() else { return };
    let texture = random_texture(32, 32, 17);
    let (_, m) = MAPPINGS[1];
    let uv = (Vec2::new(m[0], m[1]), Vec2::new(m[2], m[3]));
    for (lod, max_level) in [(1, 0), (2, 1), (1, 3), (5, 0)] {
        for mode in [TextureAddress::Wrap, TextureAddress::MirrorOnce] {
            for mip in [
                TextureFilter::Point,
                TextureFilter::Linear,
                TextureFilter::None,
            ] {
                let states = SamplerStates {
                    mag_filter: TextureFilter::Linear,
                    min_filter: TextureFilter::Linear,
                    mip_filter: mip,
                    max_mip_level: max_level,
                    ..SamplerStates::default().with_address(mode)
                };
                let c = compare(&mut r, &texture.with_lod(lod), states, uv);
                let bound = bound(&states);
                assert!(
                    c.compared > 0 && c.max_error <= bound,
                    "LOD {lod} MAXMIPLEVEL {max_level} {mode:?} {mip:?}: {c:?}"
                );
            }
        }
    }
}

/// MAXMIPLEVEL is the minimum LOD clamp: with MAGFILTER != MINFILTER a magnified footprint
/// is minified once MAXMIPLEVEL > 0 (both paths, as the f64 sampler says).
#[test]
fn max_mip_level_with_different_mag_and_min_filters() {
    let Some(mut r) = renderer() else { return };
    let texture = random_texture(32, 32, 13);
    let (_, m) = MAPPINGS[0]; // magnified
    let uv = (Vec2::new(m[0], m[1]), Vec2::new(m[2], m[3]));
    for max_level in [0, 1, 2] {
        for mode in [TextureAddress::Clamp, TextureAddress::MirrorOnce] {
            let states = SamplerStates {
                mag_filter: TextureFilter::Point,
                min_filter: TextureFilter::Linear,
                mip_filter: TextureFilter::Point,
                max_mip_level: max_level,
                ..SamplerStates::default().with_address(mode)
            };
            let c = compare(&mut r, &texture, states, uv);
            let bound = bound(&states);
            assert!(
                c.compared > 0 && c.max_error <= bound,
                "MAXMIPLEVEL {max_level} {mode:?}: {c:?}"
            );
        }
    }
}

/// D3D9's ANISOTROPIC maps to wgpu's anisotropic filter, which is implementation-defined.
/// The issue asks it to equal trilinear for isotropic footprints; lavapipe's (Mesa 22.3's
/// elliptical weighted average) does not: it averages a wider, weighted footprint, so the
/// test asserts what holds (finite values in the texture's range, no worse on average than
/// trilinear half a level coarser) and prints the difference to trilinear.
#[test]
fn anisotropic_against_trilinear_for_isotropic_footprints() {
    let Some(mut r) = renderer() else { return };
    let texture = random_texture(32, 32, 5);
    // an isotropic minified footprint: the same texels a pixel along x and y
    let uv = (Vec2::new(-0.4, -0.4), Vec2::new(2.9, 2.9));
    let scene = |states| scene_with(&texture, states, uv.0, uv.1);
    let aniso = SamplerStates {
        mag_filter: TextureFilter::Anisotropic,
        min_filter: TextureFilter::Anisotropic,
        max_anisotropy: 16,
        ..SamplerStates::trilinear()
    };
    let an = r.gbuffer(&scene(aniso), SIZE, SIZE).unwrap();
    let n = an.sample[0].len() as f32;
    let mut means = Vec::new();
    for bias in [0.0, 0.5, 1.0] {
        let states = SamplerStates {
            mip_lod_bias: bias,
            ..SamplerStates::trilinear()
        };
        let tri = r.gbuffer(&scene(states), SIZE, SIZE).unwrap();
        let diffs: Vec<f32> = tri.sample[0]
            .iter()
            .zip(&an.sample[0])
            .map(|(a, b)| (*a - *b).abs().max_element())
            .collect();
        let max = diffs.iter().copied().fold(0.0f32, f32::max);
        let mean = diffs.iter().sum::<f32>() / n;
        println!(
            "lavapipe anisotropic x16 against trilinear (bias {bias}), isotropic footprint: \
             mean {mean:.4}, max {max:.4}"
        );
        means.push(mean);
    }
    assert!(an.sample[0]
        .iter()
        .all(|v| v.is_finite() && v.min_element() >= 0.0 && v.max_element() <= 1.0));
    assert!(means[1] <= means[0], "{means:?}");
}

/// D3D9's "Directly Mapping Texels to Pixels": pixel centres are integers, texel centres
/// at i + 0.5, so a screen-sized quad maps texels to pixels only when shifted by -0.5
/// pixel; unshifted, LINEAR blends each 2x2 neighbourhood 50/50.
#[test]
fn texels_map_to_pixels_only_with_the_half_pixel_shift() {
    let Some(mut r) = renderer() else { return };
    const N: u32 = 64;
    let texture = random_texture(N, N, 3);
    let level = &texture.levels[0];
    let render = |r: &mut engine::Renderer, filter, shift| {
        let mut scene = load_scene_str(
            "(states: (lighting: false, cull_mode: None))",
            "texel_to_pixel.ron",
        )
        .unwrap()
        .scene;
        let states = SamplerStates {
            mag_filter: filter,
            min_filter: filter,
            ..SamplerStates::default()
        };
        scene.world.spawn((
            Mesh::new(screen_quad(Vec2::ZERO, Vec2::ONE, shift, N)),
            Textures::single(texture.clone(), states),
        ));
        r.render(&scene, N, N).unwrap()
    };
    for filter in [TextureFilter::Point, TextureFilter::Linear] {
        let img = render(&mut r, filter, -0.5);
        for (x, y, p) in img.enumerate_pixels() {
            let i = ((y * N + x) * 4) as usize;
            assert_eq!(
                p.0[..3],
                level.data[i..i + 3],
                "{filter:?} shifted: pixel ({x}, {y}) is not texel ({x}, {y})"
            );
        }
    }
    let img = render(&mut r, TextureFilter::Linear, 0.0);
    let mut worst = 0.0f64;
    for (x, y, p) in img.enumerate_pixels() {
        // the pixel centre (x, y) reads uv = (x, y) / N: the corner of four texels
        let mean = [(0, 0), (1, 0), (0, 1), (1, 1)]
            .iter()
            .map(|(dx, dy)| {
                let (tx, ty) = ((x + N - 1 + dx) % N, (y + N - 1 + dy) % N);
                engine::texture::texel_value(texture.format, level, tx, ty)
            })
            .sum::<DVec4>()
            / 4.0;
        for c in 0..3 {
            worst = worst.max((f64::from(p.0[c]) - mean[c] * 255.0).abs());
        }
    }
    println!("unshifted LINEAR against the 50/50 mean of each 2x2: max {worst:.3} LSB");
    assert!(worst <= 1.0 + 1e-9, "{worst} LSB");
}
