//! Loading textures from files ([`load_texture`]) or their bytes ([`load_texture_bytes`]):
//! DDS by its `DDS ` magic through [`super::dds`]; PNG, JPEG, BMP by their signatures and
//! TGA (which has none) by a `.tga` name, through the `image` crate. A file with no known
//! signature is judged by its extension (a `.dds` one gets the DDS loader's error).
//!
//! Images are decoded to 8-bit UNORM RGBA ([`TexelFormat::Rgba8Unorm`]; 16-bit PNGs are
//! rounded, greyscale is replicated, a missing alpha is 255) with the top row of the image
//! first, the `image` crate's order: texture coordinate `v = 0` is the top row, as in D3D9.
//! The mip chain is then box-filtered ([`super::mips`]). The size in the image's header is
//! checked against [`super::MAX_TEXTURE_SIDE`] and [`super::MAX_TEXTURE_BYTES`] before
//! any texel is decoded, so a header claiming a huge image allocates nothing.

use std::io::{Cursor, Read};
use std::path::Path;

use image::{ImageFormat, ImageReader, Limits};

use super::data::{
    check_size, MipLevel, TexelFormat, TextureData, TextureError, MAX_TEXTURE_BYTES,
    MAX_TEXTURE_SIDE,
};
use super::dds::load_dds;
use super::mips::{capped_levels, generate_chain};

/// Largest file [`load_texture`] reads: 2 GiB (a DDS may store more levels than it keeps).
const MAX_FILE_BYTES: u64 = 2 * MAX_TEXTURE_BYTES;

/// How to load a texture.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TextureLoadOptions {
    /// Mip levels to keep or build: 0 = the full chain down to 1x1 (the default), 1 = level
    /// 0 only (no mips), n = at most n. A DDS keeps the levels it stores, at most this many
    /// (a one-level uncompressed DDS gets the rest generated; a one-level BC DDS stays one
    /// level).
    pub mip_levels: u32,
}

/// Loads the texture file at `path` (PNG, JPEG, TGA, BMP or DDS; module doc). Errors name
/// the path: the file cannot be read (with the I/O error) or is over 2 GiB, or as
/// [`load_texture_bytes`].
pub fn load_texture(path: &Path, options: TextureLoadOptions) -> Result<TextureData, TextureError> {
    let source = path.display().to_string();
    let err = |message: String| TextureError::new(&source, message);
    let file = std::fs::File::open(path).map_err(|e| err(format!("cannot open: {e}")))?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| err(format!("cannot read: {e}")))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(err(format!("the file is over {MAX_FILE_BYTES} bytes")));
    }
    load_texture_bytes(&bytes, &source, options)
}

/// Loads a texture from a file's bytes; `source` is the file's name, used in errors and,
/// for TGA (which has no signature) and DDS, to tell the format by its extension.
///
/// Errors (naming `source`): not a PNG, JPEG, TGA, BMP or DDS; a size that is empty or
/// over the limits; a file the decoder rejects (with its message); and the DDS loader's.
/// The result's `source_format` is `PNG`, `JPEG`, `TGA`, `BMP` or `DDS <format>`.
pub fn load_texture_bytes(
    bytes: &[u8],
    source: &str,
    options: TextureLoadOptions,
) -> Result<TextureData, TextureError> {
    if bytes.starts_with(b"DDS ") {
        return load_dds(bytes, source, options.mip_levels);
    }
    let by_name = ImageFormat::from_path(source).ok();
    match image_format(bytes, by_name) {
        Ok(format) => decode_image(bytes, source, format, options.mip_levels),
        // A `.dds` name without the magic: the DDS loader says what is wrong.
        Err(_) if by_name == Some(ImageFormat::Dds) => load_dds(bytes, source, options.mip_levels),
        Err(message) => Err(TextureError::new(source, message)),
    }
}

/// The format by signature, else by name; only PNG, JPEG, TGA and BMP are accepted.
fn image_format(bytes: &[u8], by_name: Option<ImageFormat>) -> Result<ImageFormat, String> {
    let supported = |f: &ImageFormat| {
        matches!(
            f,
            ImageFormat::Png | ImageFormat::Jpeg | ImageFormat::Tga | ImageFormat::Bmp
        )
    };
    let by_signature = ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .ok()
        .and_then(|reader| reader.format());
    match (by_signature, by_name) {
        (Some(f), _) if supported(&f) => Ok(f),
        (_, Some(f)) if supported(&f) => Ok(f),
        (Some(f), _) | (None, Some(f)) => Err(format!(
            "{} images are not supported (PNG, JPEG, TGA, BMP and DDS are)",
            format_name(f)
        )),
        (None, None) => {
            Err("not a PNG, JPEG, TGA, BMP or DDS file (no known signature or extension)".into())
        }
    }
}

/// The name used in `source_format` and errors.
fn format_name(format: ImageFormat) -> String {
    match format {
        ImageFormat::Png => "PNG".into(),
        ImageFormat::Jpeg => "JPEG".into(),
        ImageFormat::Tga => "TGA".into(),
        ImageFormat::Bmp => "BMP".into(),
        other => format!("{other:?}").to_uppercase(),
    }
}

/// Reads the header's size, checks it, then decodes to RGBA8 and builds the chain.
fn decode_image(
    bytes: &[u8],
    source: &str,
    format: ImageFormat,
    mip_levels: u32,
) -> Result<TextureData, TextureError> {
    let name = format_name(format);
    let err =
        |what: &str, e: image::ImageError| TextureError::new(source, format!("{name} {what}: {e}"));
    let reader = |limits: Limits| {
        let mut reader = ImageReader::with_format(Cursor::new(bytes), format);
        reader.limits(limits);
        reader
    };
    let mut limits = Limits::default();
    limits.max_alloc = Some(MAX_TEXTURE_BYTES);
    let (width, height) = reader(limits.clone())
        .into_dimensions()
        .map_err(|e| err("header", e))?;
    let level_format = TexelFormat::Rgba8Unorm;
    check_size(
        source,
        width,
        height,
        level_format,
        capped_levels(width, height, mip_levels),
    )?;
    limits.max_image_width = Some(MAX_TEXTURE_SIDE);
    limits.max_image_height = Some(MAX_TEXTURE_SIDE);
    let rgba = reader(limits)
        .decode()
        .map_err(|e| err("decoding", e))?
        .into_rgba8();
    if rgba.dimensions() != (width, height) {
        return Err(TextureError::new(
            source,
            format!(
                "{name} header says {width}x{height}, the decoded image is {:?}",
                rgba.dimensions()
            ),
        ));
    }
    let level0 = MipLevel {
        width,
        height,
        data: rgba.into_raw(),
    };
    let levels = generate_chain(level_format, level0, mip_levels);
    TextureData::from_levels(level_format, levels, source, name)
}

#[cfg(test)]
mod tests {
    use super::*;

    const NO_MIPS: TextureLoadOptions = TextureLoadOptions { mip_levels: 1 };

    /// A 5x3 RGBA image: texel (x, y) = (40 x, 80 y, 7, 255 - 10 x).
    fn image5x3() -> image::RgbaImage {
        image::RgbaImage::from_fn(5, 3, |x, y| {
            image::Rgba([40 * x as u8, 80 * y as u8, 7, 255 - 10 * x as u8])
        })
    }

    fn encode(image: &image::RgbaImage, format: ImageFormat) -> Vec<u8> {
        let mut out = Cursor::new(Vec::new());
        image.write_to(&mut out, format).unwrap();
        out.into_inner()
    }

    #[test]
    fn png_round_trip_with_its_chain() {
        let image = image5x3();
        let t = load_texture_bytes(
            &encode(&image, ImageFormat::Png),
            "mem.png",
            TextureLoadOptions::default(),
        )
        .unwrap();
        assert_eq!((t.width(), t.height(), t.level_count()), (5, 3, 3));
        assert_eq!(
            (t.format, t.source.as_str(), t.source_format.as_str()),
            (TexelFormat::Rgba8Unorm, "mem.png", "PNG")
        );
        assert_eq!(t.levels[0].data, image.as_raw().as_slice());
        // Level 1 texel (1, 0) averages x 2..=3, y 0..=1: (80 + 120 + 80 + 120 + 2) >> 2 = 100,
        // (0 + 0 + 80 + 80 + 2) >> 2 = 40, 7, (235 + 225 + 235 + 225 + 2) >> 2 = 230.
        assert_eq!(&t.levels[1].data[4..8], &[100, 40, 7, 230]);
        let options = TextureLoadOptions { mip_levels: 2 };
        assert_eq!(
            load_texture_bytes(&encode(&image, ImageFormat::Png), "mem.png", options)
                .unwrap()
                .level_count(),
            2
        );
    }

    #[test]
    fn tga_by_extension_and_bmp_by_signature() {
        let image = image5x3();
        let tga = encode(&image, ImageFormat::Tga);
        let t = load_texture_bytes(&tga, "dir/Mem.TGA", NO_MIPS).unwrap();
        assert_eq!(
            (
                t.levels[0].data.as_slice(),
                t.source_format.as_str(),
                t.level_count()
            ),
            (image.as_raw().as_slice(), "TGA", 1)
        );
        let e = load_texture_bytes(&tga, "mem.bin", NO_MIPS).unwrap_err();
        assert!(e.to_string().starts_with("mem.bin: not a PNG"), "{e}");
        let t =
            load_texture_bytes(&encode(&image, ImageFormat::Bmp), "no extension", NO_MIPS).unwrap();
        assert_eq!(
            (t.levels[0].data.as_slice(), t.source_format.as_str()),
            (image.as_raw().as_slice(), "BMP")
        );
    }

    #[test]
    fn jpeg_loads_close_to_its_source() {
        let image = image::RgbImage::from_pixel(8, 8, image::Rgb([120, 60, 200]));
        let mut jpeg = Cursor::new(Vec::new());
        image.write_to(&mut jpeg, ImageFormat::Jpeg).unwrap();
        let t = load_texture_bytes(jpeg.get_ref(), "x.jpg", TextureLoadOptions::default()).unwrap();
        assert_eq!(
            (t.width(), t.level_count(), t.source_format.as_str()),
            (8, 4, "JPEG")
        );
        // A flat block keeps only its DC term, whose quantisation and the YCbCr round trip
        // move each channel by a few units: 4 is the bound.
        for texel in t.levels[0].data.chunks_exact(4) {
            let near = |a: u8, b: u8| a.abs_diff(b) <= 4;
            assert!(
                near(texel[0], 120) && near(texel[1], 60) && near(texel[2], 200) && texel[3] == 255,
                "{texel:?}"
            );
        }
    }

    #[test]
    fn unknown_and_broken_files_are_named() {
        let e =
            load_texture_bytes(b"garbage bytes, not an image", "junk.png", NO_MIPS).unwrap_err();
        assert_eq!(e.source_name, "junk.png");
        assert!(e.message.starts_with("PNG "), "{e}");
        let e = load_texture_bytes(b"garbage", "junk", NO_MIPS).unwrap_err();
        assert!(
            e.message.contains("not a PNG, JPEG, TGA, BMP or DDS"),
            "{e}"
        );
        let e = load_texture_bytes(b"GIF89a\x01\x00\x01\x00", "a.gif", NO_MIPS).unwrap_err();
        assert!(e.message.contains("GIF images are not supported"), "{e}");
        let e = load_texture_bytes(b"not dds", "x.dds", NO_MIPS).unwrap_err();
        assert!(e.message.contains("not a DDS file"), "{e}");
        // A misnamed PNG still loads by its signature.
        let png = encode(&image5x3(), ImageFormat::Png);
        assert_eq!(
            load_texture_bytes(&png, "x.dds", NO_MIPS)
                .unwrap()
                .source_format,
            "PNG"
        );
        let mut png = encode(&image5x3(), ImageFormat::Png);
        png.truncate(png.len() - 20);
        assert!(load_texture_bytes(&png, "cut.png", NO_MIPS)
            .unwrap_err()
            .message
            .starts_with("PNG decoding"));
    }

    /// CRC-32 (ISO-HDLC), as PNG chunks use.
    fn crc32(bytes: &[u8]) -> u32 {
        let mut crc = !0u32;
        for &b in bytes {
            crc ^= u32::from(b);
            for _ in 0..8 {
                crc = if crc & 1 != 0 {
                    (crc >> 1) ^ 0xedb8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }

    #[test]
    fn a_huge_png_header_is_refused_before_decoding() {
        // Signature, IHDR (100000x100000, 8-bit RGBA), the start of an IDAT (the decoder reads
        // up to it for the header) and IEND: 10^10 texels claimed in 70 bytes.
        let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
        let mut ihdr = 100_000u32.to_be_bytes().repeat(2);
        ihdr.extend([8, 6, 0, 0, 0]);
        for (kind, body) in [
            (b"IHDR", ihdr),
            (b"IDAT", vec![0x78, 0x9c, 0x63, 0, 0]),
            (b"IEND", Vec::new()),
        ] {
            let chunk = [&kind[..], &body].concat();
            png.extend((body.len() as u32).to_be_bytes());
            png.extend(&chunk);
            png.extend(crc32(&chunk).to_be_bytes());
        }
        let e = load_texture_bytes(&png, "huge.png", TextureLoadOptions::default()).unwrap_err();
        assert_eq!(e.source_name, "huge.png");
        assert!(e.message.contains("100000x100000 exceeds 16384"), "{e}");
    }

    #[test]
    fn dds_bytes_go_to_the_dds_loader() {
        let mut dds = b"DDS ".to_vec();
        let mut words = [0u32; 31];
        words[..4].copy_from_slice(&[124, 0x1007, 4, 4]);
        words[18..21].copy_from_slice(&[32, 0x4, u32::from_le_bytes(*b"DXT1")]);
        words[26] = 0x1000;
        dds.extend(words.iter().flat_map(|w| w.to_le_bytes()));
        dds.extend([0u8; 8]);
        let t = load_texture_bytes(&dds, "a.bin", TextureLoadOptions::default()).unwrap();
        assert_eq!(
            (t.format, t.source_format.as_str()),
            (TexelFormat::Bc1, "DDS DXT1")
        );
    }

    #[test]
    fn files_are_read_and_missing_files_named() {
        let path = std::env::temp_dir().join(format!("texload-{}.png", std::process::id()));
        std::fs::write(&path, encode(&image5x3(), ImageFormat::Png)).unwrap();
        let t = load_texture(&path, NO_MIPS);
        std::fs::remove_file(&path).unwrap();
        let t = t.unwrap();
        assert_eq!(
            (t.width(), t.level_count(), t.source),
            (5, 1, path.display().to_string())
        );
        let missing = Path::new("/nonexistent/dir/missing.png");
        let e = load_texture(missing, NO_MIPS).unwrap_err();
        assert_eq!(e.source_name, "/nonexistent/dir/missing.png");
        assert!(e.message.starts_with("cannot open: "), "{e}");
    }
}
