//! What Wine's d3d9 `test_texture_transform_flags` setups share
//! (`tests/tests/wine_texcoords.rs`, `tests/tests/wine_projected.rs`): its flag values, its
//! texture and its texture matrix.

use engine::glam::{Mat4, Vec4};
use engine::texture::Texture;
use engine::TextureData;

/// `D3DTTFF_PROJECTED`.
pub const PROJECTED: u32 = 0x100;

/// The test's flag values: DISABLE, COUNT1..4, each with PROJECTED, and three outside
/// D3D9's enumeration, which draw like DISABLE with their PROJECTED bit.
pub const FLAGS: [u32; 13] = [
    0,
    1,
    2,
    3,
    4,
    PROJECTED,
    1 | PROJECTED,
    2 | PROJECTED,
    3 | PROJECTED,
    4 | PROJECTED,
    0xffff_feff,
    0xffff_ffff,
    0xffff_ff03,
];

/// The swapped identity: (x, y, z, w) -> (w, z, y, x).
pub fn swapped_identity() -> Mat4 {
    Mat4::from_cols(Vec4::W, Vec4::Z, Vec4::Y, Vec4::X)
}

/// The 200x200 A32B32G32R32F texture whose texel (x, y) is (x / 200, y / 200, 0, 0).
pub fn coordinate_texture() -> Texture {
    let mut data = Vec::with_capacity(200 * 200 * 4);
    for y in 0..200 {
        for x in 0..200 {
            data.extend([x as f32 / 200.0, y as f32 / 200.0, 0.0, 0.0]);
        }
    }
    Texture::new(TextureData::from_rgba32f_levels(200, 200, data, 1).unwrap())
}
