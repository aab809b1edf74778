//! DDS texel conversion: one stored texel layout to the texels the GPU samples (8-bit
//! UNORM and SNORM RGBA, 32-bit float RGBA), for `dds.rs`'s `convert`.

use half::f16;

/// Applies `f` to each `in_bytes`-byte texel.
pub(super) fn map_texels<const N: usize>(
    texels: &[u8],
    in_bytes: usize,
    f: impl Fn(&[u8]) -> [u8; N],
) -> Vec<u8> {
    let mut out = Vec::with_capacity(texels.len() / in_bytes * N);
    for t in texels.chunks_exact(in_bytes) {
        out.extend_from_slice(&f(t));
    }
    out
}

/// An n-bit UNORM channel at `mask` widened (or kept) to 8 bits: `round(x * 255 / max)`.
pub(super) fn unorm_channel(texel: u32, mask: u32) -> Option<u8> {
    if mask == 0 {
        return None;
    }
    let shift = mask.trailing_zeros();
    let max = u64::from(mask >> shift);
    let x = u64::from((texel & mask) >> shift);
    // x * 255 / max is never exactly a half (510 x is even, max (2k + 1) odd).
    Some(((x * 510 + max) / (2 * max)) as u8)
}

pub(super) fn unorm_to_rgba8(
    texels: &[u8],
    bytes: usize,
    masks: [u32; 4],
    luminance: bool,
) -> Vec<u8> {
    map_texels(texels, bytes, |t| {
        let v = t
            .iter()
            .rev()
            .fold(0u32, |acc, &b| (acc << 8) | u32::from(b));
        let [r, g, b, a] = masks.map(|m| unorm_channel(v, m));
        let a = a.unwrap_or(255);
        if luminance {
            let l = r.unwrap_or(0);
            [l, l, l, a]
        } else {
            [r.unwrap_or(0), g.unwrap_or(0), b.unwrap_or(0), a]
        }
    })
}

/// `round(x * 127 / d)`, half away from zero (ties cannot occur for odd `d`), as an SNORM byte.
pub(super) fn rescale_snorm(x: i32, d: i32) -> u8 {
    let scaled = if x >= 0 {
        (x * 254 + d) / (2 * d)
    } else {
        -((-x * 254 + d) / (2 * d))
    };
    scaled as i8 as u8
}

/// L6V5U5 (U bits 0..5 and V bits 5..10 signed, L bits 10..16 unsigned) as SNORM (u, v, l, 1).
pub(super) fn l6v5u5(texel: u16) -> [u8; 4] {
    let signed5 = |bits: u16| i32::from((((bits & 0x1f) as u8) << 3) as i8 >> 3);
    let (u, v) = (signed5(texel).max(-15), signed5(texel >> 5).max(-15));
    let l = i32::from(texel >> 10);
    [
        rescale_snorm(u, 15),
        rescale_snorm(v, 15),
        rescale_snorm(l, 63),
        127,
    ]
}

pub(super) fn floats_to_rgba32f(texels: &[u8], channels: usize, half: bool) -> Vec<u8> {
    let size = if half { 2 } else { 4 };
    map_texels(texels, channels * size, |t| {
        let mut out = [0u8; 16];
        for (c, o) in out.chunks_exact_mut(4).enumerate() {
            // `t` holds `channels` values: the others read as 1.
            let value = match t.get(c * size..(c + 1) * size) {
                None => 1.0,
                Some(b) if half => f16::from_bits(u16::from_le_bytes([b[0], b[1]])).to_f32(),
                Some(b) => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
            };
            o.copy_from_slice(&value.to_le_bytes());
        }
        out
    })
}
