//! Tests of the DDS loader on small files written here byte by byte.

use super::*;
use crate::texture::dds_texels::unorm_channel;

/// The pixel format words: flags, FourCC, bit count, masks r, g, b, a.
type Pf = [u32; 7];

fn fourcc(code: &[u8; 4]) -> Pf {
    [DDPF_FOURCC, u32::from_le_bytes(*code), 0, 0, 0, 0, 0]
}

fn numeric(code: u32) -> Pf {
    [DDPF_FOURCC, code, 0, 0, 0, 0, 0]
}

fn masks(flags: u32, bits: u32, [r, g, b, a]: [u32; 4]) -> Pf {
    let alpha = if a != 0 { DDPF_ALPHAPIXELS } else { 0 };
    [flags | alpha, 0, bits, r, g, b, a]
}

/// A DDS file: the 128-byte header written by hand, then `data`. `mips` > 0 sets
/// DDSD_MIPMAPCOUNT.
fn dds(width: u32, height: u32, mips: u32, pf: Pf, data: &[u8]) -> Vec<u8> {
    let mut words = [0u32; 31];
    words[0] = 124;
    words[1] = 0x1007 | if mips > 0 { 0x2_0000 } else { 0 }; // CAPS HEIGHT WIDTH PIXELFORMAT
    words[2] = height;
    words[3] = width;
    words[6] = mips;
    words[18] = 32;
    words[19..26].copy_from_slice(&pf);
    words[26] = 0x1000 | if mips > 1 { 0x40_0008 } else { 0 }; // TEXTURE (COMPLEX MIPMAP)
    let mut file = MAGIC.to_vec();
    file.extend(words.iter().flat_map(|w| w.to_le_bytes()));
    file.extend_from_slice(data);
    file
}

fn set_word(file: &mut [u8], at: usize, value: u32) {
    file[at..at + 4].copy_from_slice(&value.to_le_bytes());
}

fn load(file: &[u8], mip_levels: u32) -> TextureData {
    load_dds(file, "t.dds", mip_levels).unwrap()
}

fn error(file: &[u8]) -> String {
    let e = load_dds(file, "t.dds", 0).unwrap_err();
    assert_eq!(e.source_name, "t.dds");
    e.message
}

/// Level 0 of a one-level file of `w x h` texels.
fn texels(pf: Pf, w: u32, h: u32, data: &[u8]) -> Vec<u8> {
    load(&dds(w, h, 0, pf, data), 1).levels[0].data.clone()
}

fn floats(data: &[u8]) -> Vec<f32> {
    data.chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect()
}

const RED_BLUE_DXT1: [u8; 8] = [0x00, 0xf8, 0x1f, 0x00, 0x00, 0x55, 0xaa, 0xff];
const ARGB: [u32; 4] = [0xff_0000, 0xff00, 0xff, 0xff00_0000];

#[test]
fn a_dxt1_block_is_kept() {
    let t = load(&dds(4, 4, 0, fourcc(b"DXT1"), &RED_BLUE_DXT1), 0);
    assert_eq!(
        (t.format, t.level_count(), t.source_format.as_str()),
        (TexelFormat::Bc1, 1, "DDS DXT1")
    );
    assert_eq!(t.levels[0].data, RED_BLUE_DXT1);
    assert_eq!(t.source, "t.dds");
}

#[test]
fn bc_chains_are_kept_and_capped() {
    // 8x8 DXT5: 4 + 1 + 1 + 1 blocks of 16 bytes.
    let data: Vec<u8> = (0..112).collect();
    let file = dds(8, 8, 4, fourcc(b"DXT5"), &data);
    let t = load(&file, 0);
    assert_eq!((t.format, t.level_count()), (TexelFormat::Bc3, 4));
    assert_eq!(t.levels[3].data, &data[96..]);
    assert_eq!(load(&file, 2).level_count(), 2);
    let t = load(&dds(4, 4, 0, fourcc(b"DXT2"), &[0; 16]), 0);
    assert_eq!(
        (t.format, t.source_format.as_str()),
        (TexelFormat::Bc2, "DDS DXT2")
    );
    assert_eq!(
        load(&dds(4, 4, 0, fourcc(b"DXT3"), &[0; 16]), 0).format,
        TexelFormat::Bc2
    );
    assert_eq!(
        load(&dds(1, 1, 0, fourcc(b"DXT4"), &[0; 16]), 0).format,
        TexelFormat::Bc3
    );
}

#[test]
fn a8r8g8b8_keeps_its_two_stored_levels() {
    // Texels as B, G, R, A bytes: 2x2 then 1x1.
    let data = [
        1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 30, 20, 10, 0,
    ];
    let file = dds(2, 2, 2, masks(DDPF_RGB, 32, ARGB), &data);
    let t = load(&file, 0);
    assert_eq!(
        (t.format, t.level_count(), t.source_format.as_str()),
        (TexelFormat::Rgba8Unorm, 2, "DDS A8R8G8B8")
    );
    assert_eq!(
        t.levels[0].data,
        [3, 2, 1, 4, 7, 6, 5, 8, 11, 10, 9, 12, 15, 14, 13, 16]
    );
    // The stored level 1, not a filtered one.
    assert_eq!(t.levels[1].data, [10, 20, 30, 0]);
    assert_eq!(load(&file, 1).level_count(), 1);
    // The same by numeric FourCC 21.
    assert_eq!(load(&dds(2, 2, 2, numeric(21), &data), 0).levels, t.levels);
}

#[test]
fn one_uncompressed_level_gets_a_generated_chain() {
    let data = [0, 0, 0, 0, 4, 4, 4, 4, 8, 8, 8, 8, 12, 12, 12, 12].repeat(2);
    let file = dds(4, 2, 1, masks(DDPF_RGB, 32, ARGB), &data);
    let t = load(&file, 0);
    let sizes: Vec<_> = t.levels.iter().map(|l| (l.width, l.height)).collect();
    assert_eq!(sizes, [(4, 2), (2, 1), (1, 1)]);
    // (0 + 4 + 0 + 4 + 2) >> 2 = 2, (8 + 12 + 8 + 12 + 2) >> 2 = 10.
    assert_eq!(t.levels[1].data, [2, 2, 2, 2, 10, 10, 10, 10]);
    assert_eq!(load(&file, 2).level_count(), 2);
    // No DDSD_MIPMAPCOUNT: one stored level, whatever the count word says.
    let mut file = dds(4, 2, 0, masks(DDPF_RGB, 32, ARGB), &data);
    set_word(&mut file, 28, 3);
    assert_eq!(load(&file, 0).level_count(), 3);
}

#[test]
fn sixteen_bit_formats_expand_to_the_nearest_byte() {
    let words = |w: &[u16]| w.iter().flat_map(|v| v.to_le_bytes()).collect::<Vec<u8>>();
    let r5g6b5 = masks(DDPF_RGB, 16, [0xf800, 0x07e0, 0x001f, 0]);
    // r 16/31 -> 131.6 -> 132, g 32/63 -> 129.5 -> 130.
    let got = texels(r5g6b5, 4, 1, &words(&[0xf800, 0x07e0, 0x001f, 0x8410]));
    assert_eq!(
        got,
        [255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 132, 130, 132, 255]
    );
    let a1 = masks(DDPF_RGB, 16, [0x7c00, 0x03e0, 0x001f, 0x8000]);
    assert_eq!(
        texels(a1, 2, 1, &words(&[0x7c00, 0x83e0])),
        [255, 0, 0, 0, 0, 255, 0, 255]
    );
    let x1 = masks(DDPF_RGB, 16, [0x7c00, 0x03e0, 0x001f, 0]);
    assert_eq!(texels(x1, 1, 1, &words(&[0x801f])), [0, 0, 255, 255]);
    let a4 = masks(DDPF_RGB, 16, [0x0f00, 0x00f0, 0x000f, 0xf000]);
    assert_eq!(
        texels(a4, 1, 1, &words(&[0x1234])),
        [0x22, 0x33, 0x44, 0x11]
    );
    let x4 = masks(DDPF_RGB, 16, [0x0f00, 0x00f0, 0x000f, 0]);
    assert_eq!(texels(x4, 1, 1, &words(&[0x1234])), [0x22, 0x33, 0x44, 255]);
}

#[test]
fn channel_expansion_is_exact_rounding() {
    for bits in 1..=8u32 {
        let max = (1u32 << bits) - 1;
        for x in 0..=max {
            let want = (f64::from(x) * 255.0 / f64::from(max)).round() as u8;
            assert_eq!(
                unorm_channel(x << 3, max << 3),
                Some(want),
                "{bits} bits, {x}"
            );
        }
    }
    assert_eq!(unorm_channel(0xffff, 0), None);
}

#[test]
fn byte_formats() {
    let rgb = |bits, m| masks(DDPF_RGB, bits, m);
    let r8g8b8 = texels(
        rgb(24, [0xff_0000, 0xff00, 0xff, 0]),
        3,
        1,
        &[1, 2, 3, 4, 5, 6, 7, 8, 9],
    );
    assert_eq!(r8g8b8, [3, 2, 1, 255, 6, 5, 4, 255, 9, 8, 7, 255]);
    let x8 = texels(rgb(32, [0xff_0000, 0xff00, 0xff, 0]), 1, 1, &[1, 2, 3, 4]);
    assert_eq!(x8, [3, 2, 1, 255]);
    let a8b8g8r8 = texels(
        rgb(32, [0xff, 0xff00, 0xff_0000, 0xff00_0000]),
        1,
        1,
        &[1, 2, 3, 4],
    );
    assert_eq!(a8b8g8r8, [1, 2, 3, 4]);
    assert_eq!(
        texels(rgb(32, [0xff, 0xff00, 0xff_0000, 0]), 1, 1, &[1, 2, 3, 4]),
        [1, 2, 3, 255]
    );
    assert_eq!(
        texels(masks(DDPF_LUMINANCE, 8, [0xff, 0, 0, 0]), 2, 1, &[7, 200]),
        [7, 7, 7, 255, 200, 200, 200, 255]
    );
    assert_eq!(
        texels(
            masks(DDPF_LUMINANCE, 16, [0xff, 0, 0, 0xff00]),
            1,
            1,
            &[7, 9]
        ),
        [7, 7, 7, 9]
    );
    assert_eq!(
        texels([DDPF_ALPHA, 0, 8, 0, 0, 0, 0xff], 1, 1, &[99]),
        [0, 0, 0, 99]
    );
    let t = load(&dds(1, 1, 0, numeric(50), &[5]), 0);
    assert_eq!(
        (t.levels[0].data.as_slice(), t.source_format.as_str()),
        (&[5, 5, 5, 255][..], "DDS L8")
    );
}

#[test]
fn bump_formats_load_as_snorm() {
    let dudv = masks(DDPF_BUMPDUDV, 16, [0xff, 0xff00, 0, 0]);
    let t = load(&dds(2, 1, 0, dudv, &[0x81, 0x7f, 0x00, 0x80]), 1);
    assert_eq!(
        (t.format, t.source_format.as_str()),
        (TexelFormat::Rgba8Snorm, "DDS V8U8")
    );
    assert_eq!(
        t.levels[0].data,
        [0x81, 0x7f, 127, 127, 0x00, 0x80, 127, 127]
    );
    assert_eq!(
        load(&dds(2, 1, 0, numeric(60), &[0x81, 0x7f, 0, 0x80]), 1).levels,
        t.levels
    );
    let q8 = masks(DDPF_BUMPDUDV, 32, [0xff, 0xff00, 0xff_0000, 0xff00_0000]);
    assert_eq!(texels(q8, 1, 1, &[1, 0xfe, 3, 0x80]), [1, 0xfe, 3, 0x80]);
    assert_eq!(
        texels(numeric(63), 1, 1, &[1, 0xfe, 3, 0x80]),
        [1, 0xfe, 3, 0x80]
    );
    // Generated levels average the signed bytes: (-127 - 127 + 0 + 0) / 4 = -63.5 -> -64.
    let t = load(&dds(2, 2, 0, dudv, &[0x81, 0, 0x81, 0, 0, 0, 0, 0]), 0);
    assert_eq!(t.levels[1].data, [(-64i8) as u8, 0, 127, 127]);
}

#[test]
fn l6v5u5_requantises_to_snorm8() {
    let texel =
        |l: u16, v: i16, u: i16| (l << 10) | (((v as u16) & 0x1f) << 5) | ((u as u16) & 0x1f);
    let data: Vec<u8> = [texel(63, -1, -16), texel(32, 15, 1), texel(0, 0, -15)]
        .iter()
        .flat_map(|t| t.to_le_bytes())
        .collect();
    let form = masks(DDPF_BUMPLUMINANCE, 16, [0x001f, 0x03e0, 0xfc00, 0]);
    let t = load(&dds(3, 1, 0, form, &data), 1);
    let s = |v: i8| v as u8;
    // u -16 -> -1 -> -127; v -1 -> -8.47 -> -8; l 63 -> 127; l 32 -> 64.5 -> 65; 1 -> 8.47 -> 8.
    let want = [
        s(-127),
        s(-8),
        127,
        127,
        8,
        127,
        65,
        127,
        s(-127),
        0,
        0,
        127,
    ];
    assert_eq!(
        (t.format, t.levels[0].data.as_slice()),
        (TexelFormat::Rgba8Snorm, &want[..])
    );
    assert_eq!(texels(numeric(61), 3, 1, &data), want);
}

#[test]
fn float_formats() {
    let f32s = |v: &[f32]| v.iter().flat_map(|f| f.to_le_bytes()).collect::<Vec<u8>>();
    let t = load(
        &dds(
            1,
            1,
            0,
            numeric(116),
            &f32s(&[0.5, -2.0, 1e30, f32::INFINITY]),
        ),
        1,
    );
    assert_eq!(
        (t.format, t.source_format.as_str()),
        (TexelFormat::Rgba32Float, "DDS A32B32G32R32F")
    );
    assert_eq!(floats(&t.levels[0].data), [0.5, -2.0, 1e30, f32::INFINITY]);
    assert_eq!(
        floats(&texels(numeric(114), 1, 1, &f32s(&[0.25]))),
        [0.25, 1.0, 1.0, 1.0]
    );
    assert_eq!(
        floats(&texels(numeric(115), 1, 1, &f32s(&[0.25, 3.0]))),
        [0.25, 3.0, 1.0, 1.0]
    );
    let halves: Vec<u8> = [0x3c00u16, 0x3800, 0xc000, 0x7bff]
        .iter()
        .flat_map(|h| h.to_le_bytes())
        .collect();
    assert_eq!(
        floats(&texels(numeric(113), 1, 1, &halves)),
        [1.0, 0.5, -2.0, 65504.0]
    );
    assert_eq!(
        floats(&texels(numeric(112), 1, 1, &halves[..4])),
        [1.0, 0.5, 1.0, 1.0]
    );
    assert_eq!(
        floats(&texels(numeric(111), 1, 1, &halves[4..6])),
        [-2.0, 1.0, 1.0, 1.0]
    );
    let unorm16: Vec<u8> = [65535u16, 0, 32768, 1]
        .iter()
        .flat_map(|h| h.to_le_bytes())
        .collect();
    assert_eq!(
        floats(&texels(numeric(36), 1, 1, &unorm16)),
        [1.0, 0.0, 32768.0 / 65535.0, 1.0 / 65535.0]
    );
    // A float chain is generated by the exact mean.
    let t = load(&dds(2, 1, 0, numeric(114), &f32s(&[1.0, 2.0])), 0);
    assert_eq!(floats(&t.levels[1].data), [1.5, 1.0, 1.0, 1.0]);
}

#[test]
fn bad_headers_are_named() {
    assert!(error(b"PNG\x89 and more").contains("not a DDS file"));
    assert!(error(b"DD").contains("truncated header"));
    assert!(
        error(&dds(4, 4, 0, fourcc(b"DXT1"), &[])[..100]).contains("128 bytes, the file has 100")
    );
    let mut file = dds(4, 4, 0, fourcc(b"DXT1"), &RED_BLUE_DXT1);
    set_word(&mut file, 4, 100);
    assert!(error(&file).contains("invalid DDS header"));
    assert!(error(&dds(4, 4, 0, fourcc(b"ATI2"), &[0; 16])).contains("FourCC 'ATI2'"));
    assert!(error(&dds(4, 4, 0, numeric(117), &[0; 16])).contains("FourCC 117"));
    assert!(error(&dds(4, 4, 0, fourcc(b"DX10"), &[0; 16])).contains("DX10"));
    let a2r10 = masks(
        DDPF_RGB,
        32,
        [0x3ff0_0000, 0x000f_fc00, 0x0000_03ff, 0xc000_0000],
    );
    let m = error(&dds(1, 1, 0, a2r10, &[0; 4]));
    assert!(
        m.contains("RGB") && m.contains("32 bits") && m.contains("r 0x3ff00000"),
        "{m}"
    );
    let mut cube = dds(4, 4, 0, fourcc(b"DXT1"), &(0..48).collect::<Vec<u8>>());
    set_word(&mut cube, 112, 0xfe00); // CUBEMAP and all six faces: face f is bytes 8f..8f+8
    let t = load(&cube, 0);
    assert_eq!(
        (t.shape, t.levels[0].data[8..16].to_vec()),
        (crate::texture::TextureShape::Cube, (8..16).collect())
    );
    assert!(error(&cube[..cube.len() - 1]).contains("cube face 5: truncated"));
    set_word(&mut cube, 112, 0x1e00); // -z missing
    assert!(error(&cube).contains("without all six faces"));
    let mut volume = dds(4, 4, 0, fourcc(b"DXT1"), &[0; 16]);
    set_word(&mut volume, 112, 0x20_0000);
    assert!(error(&volume).contains("volume texture"));
}

#[test]
fn sizes_are_checked_before_reading() {
    assert!(error(&dds(20000, 20000, 0, fourcc(b"DXT1"), &[])).contains("MAX_TEXTURE_SIDE"));
    assert!(error(&dds(0, 4, 0, fourcc(b"DXT1"), &[])).contains("empty"));
    let m = error(&dds(16384, 16384, 0, numeric(116), &[]));
    assert!(m.contains("MAX_TEXTURE_BYTES"), "{m}");
    let m = error(&dds(4, 4, 4, fourcc(b"DXT1"), &[0; 32]));
    assert!(
        m.contains("mip_map_count is 4, but a 4x4 chain has only 3 levels"),
        "{m}"
    );
}

#[test]
fn every_truncation_is_an_error() {
    let data: Vec<u8> = (0..20).collect();
    let file = dds(2, 2, 2, masks(DDPF_RGB, 32, ARGB), &data);
    for len in 0..file.len() {
        assert!(load_dds(&file[..len], "t.dds", 0).is_err(), "length {len}");
    }
    let m = error(&file[..file.len() - 1]);
    assert!(
        m.contains(
            "truncated: mip level 1 (1x1) needs 4 bytes at offset 144, the file has 3 there"
        ),
        "{m}"
    );
    let m = error(&dds(8, 8, 0, fourcc(b"DXT1"), &[0; 31]));
    assert!(m.contains("mip level 0 (8x8) needs 32 bytes"), "{m}");
}

#[test]
fn random_byte_flips_never_panic() {
    let f32s: Vec<u8> = (0..64).collect();
    let files = [
        dds(8, 8, 4, fourcc(b"DXT5"), &[0x5a; 112]),
        dds(2, 2, 2, masks(DDPF_RGB, 32, ARGB), &[7; 20]),
        dds(
            4,
            2,
            0,
            masks(DDPF_BUMPLUMINANCE, 16, [0x001f, 0x03e0, 0xfc00, 0]),
            &[0xa5; 16],
        ),
        dds(2, 2, 0, numeric(116), &f32s),
    ];
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = |n: usize| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % n as u64) as usize
    };
    let (mut loaded, mut refused) = (0, 0);
    for round in 0..4000 {
        let mut file = files[round % files.len()].clone();
        for _ in 0..1 + next(3) {
            // Mostly the header, where a flip changes how the rest is read.
            let at = if next(4) == 0 {
                next(file.len())
            } else {
                next(DATA_START)
            };
            file[at] ^= 1 << next(8);
        }
        let cut = if next(8) == 0 {
            next(file.len())
        } else {
            file.len()
        };
        match load_dds(&file[..cut], "t.dds", next(3) as u32) {
            Ok(t) => {
                let want = t
                    .levels
                    .iter()
                    .map(|l| t.format.level_bytes(l.width, l.height))
                    .sum::<u64>();
                assert_eq!(t.byte_size(), want);
                loaded += 1;
            }
            Err(_) => refused += 1,
        }
    }
    // Both paths are exercised (the counts are fixed by the seed).
    assert!(
        loaded > 200 && refused > 200,
        "{loaded} loaded, {refused} refused"
    );
}

#[test]
fn files_written_by_ddsfile_load() {
    use ddsfile::{D3DFormat as F, Dds, NewD3dParams};
    let formats = [
        (F::A8R8G8B8, "A8R8G8B8"),
        (F::X8R8G8B8, "X8R8G8B8"),
        (F::A8B8G8R8, "A8B8G8R8"),
        (F::X8B8G8R8, "X8B8G8R8"),
        (F::R8G8B8, "R8G8B8"),
        (F::R5G6B5, "R5G6B5"),
        (F::X1R5G5B5, "X1R5G5B5"),
        (F::A1R5G5B5, "A1R5G5B5"),
        (F::A4R4G4B4, "A4R4G4B4"),
        (F::X4R4G4B4, "X4R4G4B4"),
        (F::L8, "L8"),
        (F::A8L8, "A8L8"),
        (F::A8, "A8"),
        (F::DXT1, "DXT1"),
        (F::DXT2, "DXT2"),
        (F::DXT3, "DXT3"),
        (F::DXT4, "DXT4"),
        (F::DXT5, "DXT5"),
    ];
    for (format, name) in formats {
        let params = NewD3dParams {
            height: 8,
            width: 12,
            depth: None,
            format,
            mipmap_levels: Some(3),
            caps2: None,
        };
        let mut file = Vec::new();
        Dds::new_d3d(params).unwrap().write(&mut file).unwrap();
        let t = load_dds(&file, "ddsfile.dds", 0).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(t.source_format, format!("DDS {name}"));
        assert_eq!(t.level_count(), 3, "{name}");
    }
}
