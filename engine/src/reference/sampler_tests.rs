//! Tests of the f64 sampler (`reference/sampler.rs`) and a naga check of its WGSL twin.

use super::*;
use crate::texture::{MipLevel, TexelFormat};
use glam::Vec4;

/// Bound for values computed from a few f64 products and sums of numbers in [0, 1]: a few
/// ulps (2.2e-16 each) with a wide margin.
const EPS: f64 = 1e-12;

const NO_FOOTPRINT: DVec2 = DVec2::ZERO;

fn level(w: u32, h: u32, texel: impl Fn(u32, u32) -> [u8; 4]) -> MipLevel {
    let texel = &texel;
    let data = (0..h).flat_map(|y| (0..w).flat_map(move |x| texel(x, y)));
    MipLevel {
        width: w,
        height: h,
        data: data.collect(),
    }
}

fn texture(levels: Vec<MipLevel>) -> TextureData {
    TextureData::from_levels(TexelFormat::Rgba8Unorm, levels, "test", "rgba8").expect("valid chain")
}

/// 4x4 black and white checker, white at (0, 0).
fn checker() -> TextureData {
    texture(vec![level(4, 4, |x, y| {
        let v = if (x + y) % 2 == 0 { 255 } else { 0 };
        [v, v, v, 255]
    })])
}

/// 2x2 of four distinct colours.
fn pattern() -> TextureData {
    const C: [[u8; 4]; 4] = [
        [255, 0, 0, 255],
        [0, 255, 0, 128],
        [0, 0, 255, 64],
        [51, 102, 153, 0],
    ];
    texture(vec![level(2, 2, |x, y| C[(y * 2 + x) as usize])])
}

/// 3x1 whose red channel names the texel: 0, 100, 200.
fn row3() -> TextureData {
    texture(vec![level(3, 1, |x, _| [(x * 100) as u8, 0, 0, 255])])
}

/// Red of each level of [`mips`].
const MIP_RED: [u8; 4] = [10, 80, 150, 220];

/// 8x8 with four levels, each one flat colour (red = `MIP_RED[level]`).
fn mips() -> TextureData {
    let levels = (0..4).map(|d| level(8 >> d, 8 >> d, |_, _| [MIP_RED[d as usize], 0, 0, 255]));
    texture(levels.collect())
}

fn red(d: usize) -> f64 {
    f64::from(MIP_RED[d]) / 255.0
}

fn texel(t: &TextureData, x: u32, y: u32) -> DVec4 {
    texel_value(t.format, &t.levels[0], x, y)
}

/// Every texel's centre in uv, with the texel.
fn centres(t: &TextureData) -> Vec<(DVec2, DVec4)> {
    let (w, h) = (t.width(), t.height());
    let uv = |x: u32, y: u32| {
        DVec2::new(x as f64 + 0.5, y as f64 + 0.5) / DVec2::new(w as f64, h as f64)
    };
    (0..w)
        .flat_map(|x| (0..h).map(move |y| (x, y)))
        .map(|(x, y)| (uv(x, y), texel(t, x, y)))
        .collect()
}

fn filtered(filter: TextureFilter) -> SamplerStates {
    SamplerStates {
        mag_filter: filter,
        min_filter: filter,
        ..SamplerStates::default()
    }
}

fn mip_states(mip: TextureFilter) -> SamplerStates {
    SamplerStates {
        mip_filter: mip,
        ..SamplerStates::default()
    }
}

/// Samples with a zero footprint (magnified).
fn at(t: &TextureData, states: &SamplerStates, u: f64, v: f64) -> RefSample {
    sample(t, states, DVec2::new(u, v), NO_FOOTPRINT, NO_FOOTPRINT)
}

/// Samples [`mips`] at (0.3, 0.3) with a footprint of `k` level-0 texels along u.
fn mip_at(states: &SamplerStates, k: f64) -> RefSample {
    sample(
        &mips(),
        states,
        DVec2::splat(0.3),
        DVec2::new(k / 8.0, 0.0),
        NO_FOOTPRINT,
    )
}

fn close(a: DVec4, b: DVec4, bound: f64) -> bool {
    (a - b).abs().max_element() <= bound
}

#[test]
fn point_at_texel_centres_returns_texels() {
    for t in [checker(), pattern()] {
        for (uv, want) in centres(&t) {
            let s = at(&t, &filtered(TextureFilter::Point), uv.x, uv.y);
            assert_eq!(s.value, want, "{uv}: POINT copies the texel, exactly");
            assert!((s.point_edge - 0.5).abs() <= EPS);
        }
    }
}

#[test]
fn linear_at_texel_centres_returns_texels() {
    for t in [checker(), pattern()] {
        for (uv, want) in centres(&t) {
            let s = at(&t, &filtered(TextureFilter::Linear), uv.x, uv.y);
            assert!(close(s.value, want, EPS), "{uv}: {:?}", s.value);
            assert_eq!(s.point_edge, f64::INFINITY);
        }
    }
}

#[test]
fn linear_between_two_texels_returns_their_mean() {
    let states = filtered(TextureFilter::Linear);
    for t in [checker(), pattern()] {
        let (w, h) = (f64::from(t.width()), f64::from(t.height()));
        // Horizontal neighbours (x, 0) and (x + 1, 0), the last pair across the WRAP seam.
        for x in 0..t.width() {
            let got = at(&t, &states, f64::from(x + 1) / w, 0.5 / h).value;
            let want = (texel(&t, x, 0) + texel(&t, (x + 1) % t.width(), 0)) * 0.5;
            assert!(close(got, want, EPS), "x {x}: {got:?} vs {want:?}");
        }
        // Vertical neighbours (0, 0) and (0, 1).
        let got = at(&t, &states, 0.5 / w, 1.0 / h).value;
        let want = (texel(&t, 0, 0) + texel(&t, 0, 1)) * 0.5;
        assert!(close(got, want, EPS), "{got:?} vs {want:?}");
    }
}

/// Expected index for i = -5..=9 on n = 3 (`None`: the border colour).
fn address_table(mode: TextureAddress) -> [Option<u32>; 15] {
    const B: Option<u32> = None;
    let s = |v: [u32; 15]| v.map(Some);
    match mode {
        TextureAddress::Wrap => s([1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0]),
        TextureAddress::Mirror => s([1, 2, 2, 1, 0, 0, 1, 2, 2, 1, 0, 0, 1, 2, 2]),
        TextureAddress::Clamp => s([0, 0, 0, 0, 0, 0, 1, 2, 2, 2, 2, 2, 2, 2, 2]),
        TextureAddress::Border => [
            B,
            B,
            B,
            B,
            B,
            Some(0),
            Some(1),
            Some(2),
            B,
            B,
            B,
            B,
            B,
            B,
            B,
        ],
        TextureAddress::MirrorOnce => s([2, 2, 2, 1, 0, 0, 1, 2, 2, 2, 2, 2, 2, 2, 2]),
    }
}

#[test]
fn address_index_matches_the_table() {
    for mode in TextureAddress::ALL {
        let got: Vec<Option<u32>> = (-5..=9).map(|i| address_index(i, 3, mode)).collect();
        assert_eq!(got, address_table(mode), "{mode:?}");
    }
}

#[test]
fn point_sampling_follows_the_address_table() {
    let t = row3();
    let border = Vec4::new(0.25, 0.5, 0.75, 1.0);
    for mode in TextureAddress::ALL {
        let states = SamplerStates {
            border_color: border,
            ..SamplerStates::default().with_address(mode)
        };
        for (i, want) in (-5..=9).zip(address_table(mode)) {
            let got = at(&t, &states, (f64::from(i) + 0.5) / 3.0, 0.5).value;
            let want = want.map_or(border.as_dvec4(), |x| texel(&t, x, 0));
            assert_eq!(got, want, "{mode:?} at index {i}: copies, exactly");
        }
    }
}

#[test]
fn border_outside_returns_the_border_colour() {
    let t = pattern();
    let border = Vec4::new(0.1, 0.2, 0.3, 0.4);
    let states = |filter| SamplerStates {
        border_color: border,
        ..filtered(filter).with_address(TextureAddress::Border)
    };
    for filter in [TextureFilter::Point, TextureFilter::Linear] {
        for (u, v) in [
            (-0.6, 0.5),
            (1.6, 0.5),
            (0.5, -3.0),
            (0.5, 7.0),
            (-1e30, 1e30),
        ] {
            let got = at(&t, &states(filter), u, v).value;
            assert!(
                close(got, border.as_dvec4(), EPS),
                "{filter:?} at ({u}, {v}): {got:?}"
            );
        }
    }
    // LINEAR on the edge: half border, half edge texel.
    let got = at(&t, &states(TextureFilter::Linear), 0.0, 0.25).value;
    let want = (border.as_dvec4() + texel(&t, 0, 0)) * 0.5;
    assert!(close(got, want, EPS), "{got:?} vs {want:?}");
}

#[test]
fn mip_point_picks_log2_of_the_footprint() {
    let t = mips();
    let states = mip_states(TextureFilter::Point);
    for (d, k) in [1.0, 2.0, 4.0, 8.0, 64.0].into_iter().enumerate() {
        let want = d.min(3);
        let along_u = mip_at(&states, k);
        let along_v = sample(
            &t,
            &states,
            DVec2::splat(0.3),
            NO_FOOTPRINT,
            DVec2::new(0.0, k / 8.0),
        );
        for s in [along_u, along_v] {
            assert_eq!(s.level, (want as u32, want as u32, 0.0), "k {k}");
            assert!((s.value.x - red(want)).abs() <= EPS, "k {k}: {:?}", s.value);
        }
    }
}

#[test]
fn max_mip_level_clamps() {
    for (max, want) in [(2, 2), (10, 3)] {
        let states = SamplerStates {
            max_mip_level: max,
            ..mip_states(TextureFilter::Point)
        };
        let s = mip_at(&states, 1.0);
        assert_eq!(s.level.0, want);
        assert!((s.lod - f64::from(want)).abs() <= EPS, "{s:?}");
        assert!((s.value.x - red(want as usize)).abs() <= EPS);
    }
}

#[test]
fn lod_bias_shifts_the_level() {
    for (bias, k, want) in [(1.0, 1.0, 1), (-1.0, 4.0, 1), (2.0, 2.0, 3)] {
        let states = SamplerStates {
            mip_lod_bias: bias,
            ..mip_states(TextureFilter::Point)
        };
        assert_eq!(mip_at(&states, k).level.0, want, "bias {bias}, k {k}");
    }
}

#[test]
fn mip_none_ignores_bias_and_max_level() {
    let states = SamplerStates {
        mip_lod_bias: 2.0,
        max_mip_level: 2,
        ..mip_states(TextureFilter::None)
    };
    let s = mip_at(&states, 4.0);
    assert_eq!(s.level, (0, 0, 0.0));
    assert!(
        (s.lod - 2.0).abs() <= EPS,
        "λ unclamped and unbiased: {s:?}"
    );
    assert!((s.value.x - red(0)).abs() <= EPS);
}

#[test]
fn mip_linear_blends_half_way_at_d_plus_half() {
    let half = SamplerStates {
        mip_lod_bias: 0.5,
        ..mip_states(TextureFilter::Linear)
    };
    for d in 0..3 {
        let s = mip_at(&half, f64::from(1u32 << d));
        assert_eq!((s.level.0, s.level.1), (d as u32, d as u32 + 1));
        assert!((s.level.2 - 0.5).abs() <= EPS);
        assert!(
            (s.value.x - (red(d) + red(d + 1)) * 0.5).abs() <= EPS,
            "{s:?}"
        );
    }
    // MIPFILTER POINT at the same λ = d + 0.5 rounds down, on the switch.
    let point = SamplerStates {
        mip_filter: TextureFilter::Point,
        ..half
    };
    let s = mip_at(&point, 2.0);
    assert_eq!(s.level, (1, 1, 0.0));
    assert!(s.mip_edge <= EPS, "{s:?}");
}

#[test]
fn mag_and_min_filters_switch_at_lod_zero() {
    let t = checker();
    let states = SamplerStates {
        mag_filter: TextureFilter::Linear,
        min_filter: TextureFilter::Point,
        ..SamplerStates::default()
    };
    // Between texels (0, 0) and (1, 0): LINEAR (the mean) magnified, POINT minified.
    let uv = DVec2::new(0.25, 0.125);
    let mag = sample(&t, &states, uv, DVec2::new(0.5 / 4.0, 0.0), NO_FOOTPRINT);
    assert!(
        close(mag.value, DVec4::new(0.5, 0.5, 0.5, 1.0), EPS),
        "{mag:?}"
    );
    assert!((mag.mip_edge - 1.0).abs() <= EPS, "|λ| = 1: {mag:?}");
    let min = sample(&t, &states, uv, DVec2::new(2.0 / 4.0, 0.0), NO_FOOTPRINT);
    assert_eq!(min.value, texel(&t, 1, 0));
    // MAXMIPLEVEL 1: λ = 0 gives λ' = 1, minified, POINT in level 1; the nearest switch is
    // the level one at 1.5 (the mag/min one at 0 would be nearer, were it possible).
    let clamped = SamplerStates {
        mip_filter: TextureFilter::Point,
        max_mip_level: 1,
        ..states
    };
    let s = mip_at(&clamped, 1.0);
    assert_eq!(s.level, (1, 1, 0.0));
    assert!(s.point_edge.is_finite(), "POINT (minified): {s:?}");
    assert!((s.mip_edge - 1.5).abs() <= EPS, "{s:?}");
    // One level and mip POINT: λ = 1 minifies (as the hardware path, whose lod clamp ends at
    // 32), though λ' = 0.
    let one = SamplerStates {
        mip_filter: TextureFilter::Point,
        ..states
    };
    let s = sample(&t, &one, uv, DVec2::new(2.0 / 4.0, 0.0), NO_FOOTPRINT);
    assert_eq!((s.lod, s.value), (0.0, texel(&t, 1, 0)), "POINT: {s:?}");
    assert!((s.mip_edge - 1.0).abs() <= EPS, "{s:?}");
}

#[test]
fn edge_distances() {
    let t = checker();
    let point = filtered(TextureFilter::Point);
    // x = 1.25, y = 2.4: 0.25 from the edge at x = 1, 0.4 from y = 2.
    let s = at(&t, &point, 1.25 / 4.0, 2.4 / 4.0);
    assert!((s.point_edge - 0.25).abs() <= EPS, "{s:?}");
    // x = 1.875, y = 2.5: 0.125 below the edge at x = 2 (the nearer edge is above)
    let s = at(&t, &point, 1.875 / 4.0, 2.5 / 4.0);
    assert!((s.point_edge - 0.125).abs() <= EPS, "{s:?}");
    assert_eq!(
        s.mip_edge,
        f64::INFINITY,
        "POINT/POINT, mip NONE cannot switch"
    );
    // CLAMP far outside (x = 20): the nearest edge that changes the texel is x = 4, 16 away.
    let clamp = point.with_address(TextureAddress::Clamp);
    let s = at(&t, &clamp, 5.0, 0.6);
    assert!((s.point_edge - 0.4).abs() <= EPS, "the v edge at 2: {s:?}");
    let s = at(&t, &clamp, 5.0, 0.625);
    assert!((s.point_edge - 0.5).abs() <= EPS, "{s:?}");
    // mip POINT at λ = 1.2: 0.3 from the switch at 1.5.
    let s = mip_at(&mip_states(TextureFilter::Point), 2f64.powf(1.2));
    assert!((s.mip_edge - 0.3).abs() <= EPS, "{s:?}");
    // mip LINEAR at λ = 1 exactly reads level 1 alone (level 2 at weight 0): only its
    // POINT edge counts, 0.5 at x = 4 x 0.375 = 1.5, not level 2's 0.25 at x = 0.75.
    let uv = DVec2::splat(0.375);
    let s = sample(
        &mips(),
        &mip_states(TextureFilter::Linear),
        uv,
        DVec2::new(0.25, 0.0),
        NO_FOOTPRINT,
    );
    assert_eq!(s.level, (1, 2, 0.0), "{s:?}");
    assert!((s.point_edge - 0.5).abs() <= EPS, "{s:?}");
    assert!((s.value.x - red(1)).abs() <= EPS, "{s:?}");
    // Trilinear (equal filters, mip LINEAR) never switches and has no POINT edge.
    let s = mip_at(&SamplerStates::trilinear(), 3.0);
    assert_eq!((s.mip_edge, s.point_edge), (f64::INFINITY, f64::INFINITY));
}

/// Asserts that samples at huge, infinite and NaN coordinates and derivatives are finite
/// and in the texel range ([0, 1]: RGBA8 and a border of 0.5).
fn assert_tame(t: &TextureData, states: &SamplerStates) {
    let coords = [0.3, 1e30, -1e30, f64::INFINITY, f64::NEG_INFINITY, f64::NAN];
    let derivs = [0.0, 0.1, 1e30, f64::INFINITY, f64::NAN];
    for u in coords {
        for v in coords {
            for d in derivs {
                let r = sample(
                    t,
                    states,
                    DVec2::new(u, v),
                    DVec2::new(d, 0.0),
                    DVec2::new(0.0, d),
                );
                let in_range = r.value.min_element() >= -EPS && r.value.max_element() <= 1.0 + EPS;
                let finite = r.value.is_finite() && r.lod.is_finite();
                let edges = !r.point_edge.is_nan() && !r.mip_edge.is_nan();
                assert!(
                    in_range && finite && edges,
                    "{states:?} ({u}, {v}) d {d}: {r:?}"
                );
            }
        }
    }
}

#[test]
fn huge_infinite_and_nan_inputs_give_finite_values_in_range() {
    let t = pattern();
    for mode in TextureAddress::ALL {
        for filter in [TextureFilter::Point, TextureFilter::Linear] {
            for mip in [
                TextureFilter::None,
                TextureFilter::Point,
                TextureFilter::Linear,
            ] {
                let states = SamplerStates {
                    mip_filter: mip,
                    border_color: Vec4::splat(0.5),
                    ..filtered(filter).with_address(mode)
                };
                assert_tame(&t, &states);
            }
        }
    }
}

#[test]
fn guards_keep_coordinates_in_range() {
    for mode in TextureAddress::ALL {
        for x in [
            -1e300,
            -1e30,
            -7.5,
            -0.0,
            2.999_999_999_999_999_6,
            1e30,
            1e300,
        ] {
            let g = guard_coord(x, 3.0, mode);
            assert!(
                g.is_finite() && (-8.0..=8.0).contains(&g),
                "{mode:?} {x}: {g}"
            );
        }
    }
    let cases = [
        (-0.5, TextureAddress::Wrap, 2.5),
        // the reduction rounds onto the period (-1e-20 + 3 = 3) or below 0 (x - 5666463924446333
        // x 3 = -2 in f64): both back to 0
        (-1e-20, TextureAddress::Wrap, 0.0),
        (1.699_939_177_333_899_8e16, TextureAddress::Wrap, 0.0),
        (-0.5, TextureAddress::Mirror, 5.5),
        (7.25, TextureAddress::Mirror, 1.25),
        (f64::NAN, TextureAddress::Clamp, 0.0),
        (f64::NAN, TextureAddress::Wrap, 0.0),
        (f64::INFINITY, TextureAddress::Wrap, 0.0),
        (f64::NEG_INFINITY, TextureAddress::Border, -8.0),
        (-9.0, TextureAddress::MirrorOnce, -8.0),
    ];
    for (x, mode, want) in cases {
        let g = guard_coord(x, 3.0, mode);
        assert!((g - want).abs() <= EPS, "{mode:?} {x}: {g}");
    }
    let zero = texture_lod(NO_FOOTPRINT, NO_FOOTPRINT, DVec2::ONE, 0.5);
    assert!((zero - (LOD_ZERO_FOOTPRINT + 0.5)).abs() <= EPS);
    let (nan, inf) = (DVec2::new(f64::NAN, 0.0), DVec2::new(0.0, f64::INFINITY));
    for (ddx, ddy) in [(nan, NO_FOOTPRINT), (NO_FOOTPRINT, nan), (inf, DVec2::ONE)] {
        // the bias still applies (LODBIAS past an infinite footprint: 1000 + 0.5)
        let lod = texture_lod(ddx, ddy, DVec2::ONE, 0.5);
        assert!(
            (lod - (LOD_INFINITE_FOOTPRINT + 0.5)).abs() <= EPS,
            "{ddx} {ddy}: {lod}"
        );
    }
}
