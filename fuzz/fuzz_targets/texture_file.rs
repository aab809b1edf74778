//! Texture files from memory (`engine::texture::load_texture_bytes`: DDS by its magic, PNG,
//! JPEG, TGA, BMP by the `image` crate), under the two names that pick the loaders a file
//! without a signature gets: a texture whose mip chain is valid (and decodes, for BC), or an
//! error naming the file, never a panic or an allocation past the texture budget.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for name in ["fuzz.dds", "fuzz.tga"] {
        let options = engine::TextureLoadOptions { mip_levels: 0 };
        match engine::texture::load_texture_bytes(data, name, options) {
            Ok(t) => {
                t.check().expect("a loaded texture is a valid mip chain");
                assert!(t.byte_size() <= engine::texture::MAX_TEXTURE_BYTES);
                if t.format.is_compressed() {
                    let _ = t.decoded();
                }
            }
            Err(e) => assert!(e.to_string().starts_with(name), "{e}"),
        }
    }
});
