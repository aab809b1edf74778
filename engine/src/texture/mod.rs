//! `Texture`: a shared handle to a 2D texture and its mip chain (D3D9's IDirect3DTexture9),
//! uploaded once, deduplicated by identity, freed on the GPU when the last handle goes.
//! Built from pixels in Rust ([`TextureData::from_rgba8`], [`TextureData::from_rgba32f`]) or
//! from files ([`load_texture`]: PNG, JPEG, TGA, BMP through `image`; DDS with DXT1/3/5,
//! uncompressed and the signed bump formats).
//!
//! Storage formats ([`TexelFormat`]) are what the GPU samples: 8-bit UNORM RGBA, 8-bit SNORM
//! RGBA (the bump formats), 32-bit float RGBA, and BC1/2/3 blocks kept compressed where the
//! adapter has TEXTURE_COMPRESSION_BC (decoded to RGBA8 on the CPU otherwise:
//! [`TextureData::decoded`]).

mod data;
mod dds;
mod decode;
mod file;
mod mips;

use std::sync::Arc;

pub use data::{
    texel_value, MipLevel, TexelFormat, TextureData, TextureError, MAX_TEXTURE_BYTES,
    MAX_TEXTURE_SIDE,
};
pub use file::{load_texture, load_texture_bytes, TextureLoadOptions};
pub use mips::{box_downsample_rgba32f, box_downsample_rgba8, full_chain_length};

/// The texture component value: a cheap, shared handle to [`TextureData`]. Many entities and
/// stages may use one texture; it is uploaded to the GPU once.
#[derive(Clone, Debug)]
pub struct Texture(pub Arc<TextureData>);

impl Texture {
    /// Wraps texture data in a shared handle.
    pub fn new(data: TextureData) -> Self {
        Self(Arc::new(data))
    }
}

impl std::ops::Deref for Texture {
    type Target = TextureData;
    fn deref(&self) -> &TextureData {
        &self.0
    }
}
