//! Writing rendered images safely: encode fully in memory, write a temporary file beside
//! the target, then rename, so a failed run never leaves a partial PNG; and never replace
//! anything but a PNG (the destination rules are [`crate::file_output`]'s: folders, FIFOs,
//! devices, sockets and symbolic links are refused, missing parent folders are created).

use std::io::{Read, Write};
use std::path::Path;

use crate::error::ImageError;
use crate::file_output::{check_destination, write_atomic, Destination};

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

/// What a written PNG's alpha holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PngAlpha {
    /// 255 everywhere (default): a D3D9 back buffer is presented without its alpha.
    #[default]
    Opaque,
    /// The render target's alpha as written (what the texture stages computed and
    /// blending read; a Ripple.vsh render carries (1 - cos) / 2 there).
    Keep,
}

/// Encodes `image` as an opaque PNG: the render target's alpha (what the texture stages
/// computed, what blending reads) is not part of the picture, so every pixel is written
/// with alpha 255 (an image already opaque is written as it is).
pub fn encode_png(image: &image::RgbaImage) -> Result<Vec<u8>, String> {
    encode_png_with(image, PngAlpha::Opaque)
}

/// Encodes `image` as a PNG with the given alpha.
pub fn encode_png_with(image: &image::RgbaImage, alpha: PngAlpha) -> Result<Vec<u8>, String> {
    let opaque;
    let image = if alpha == PngAlpha::Keep || image.pixels().all(|p| p.0[3] == 255) {
        image
    } else {
        let mut copy = image.clone();
        copy.pixels_mut().for_each(|p| p.0[3] = 255);
        opaque = copy;
        &opaque
    };
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .map_err(|e| e.to_string())?;
    Ok(bytes)
}

/// Whether the existing regular file at `path` starts with the PNG signature (only its
/// first 8 bytes are read).
fn is_png(path: &Path) -> Result<bool, String> {
    let mut file = std::fs::File::open(path)
        .map_err(|e| format!("cannot open the existing file to check it is a PNG: {e}"))?;
    let mut head = [0u8; 8];
    match file.read_exact(&mut head) {
        Ok(()) => Ok(head == PNG_SIGNATURE),
        Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => Ok(false),
        Err(e) => Err(format!(
            "cannot read the existing file to check it is a PNG: {e}"
        )),
    }
}

/// Checks, without writing anything, that [`save_png`] may write `path`: nothing there
/// yet, or a regular file that is a PNG (see [`crate::file_output`] for the other rules).
pub fn check_png_destination(path: &Path) -> Result<(), ImageError> {
    let fail = |message: String| ImageError::Write {
        path: path.to_path_buf(),
        message,
    };
    if check_destination(path).map_err(fail)? == Destination::RegularFile
        && !is_png(path).map_err(fail)?
    {
        return Err(fail(
            "exists and is not a PNG: refusing to replace it".into(),
        ));
    }
    Ok(())
}

/// Writes `image` to `path` atomically. An existing file is replaced only if it is a
/// regular file holding a PNG; missing parent folders are created.
pub fn save_png(image: &image::RgbaImage, path: &Path) -> Result<(), ImageError> {
    save_png_with(image, path, PngAlpha::Opaque)
}

/// [`save_png`] with the given alpha.
pub fn save_png_with(
    image: &image::RgbaImage,
    path: &Path,
    alpha: PngAlpha,
) -> Result<(), ImageError> {
    let fail = |message: String| ImageError::Write {
        path: path.to_path_buf(),
        message,
    };
    check_png_destination(path)?;
    let bytes = encode_png_with(image, alpha).map_err(fail)?;
    write_atomic(path, &bytes).map_err(fail)
}

/// Whether `path` means standard output: `-`, or `/dev/stdout` (which is treated the same
/// way, so the link is never replaced).
pub fn is_stdout(path: &Path) -> bool {
    path == Path::new("-") || path == Path::new("/dev/stdout")
}

/// Writes `image` as an opaque PNG to `out` (standard output, say), flushing it.
pub fn write_png(image: &image::RgbaImage, out: impl Write) -> Result<(), ImageError> {
    write_png_with(image, out, PngAlpha::Opaque)
}

/// [`write_png`] with the given alpha.
pub fn write_png_with(
    image: &image::RgbaImage,
    mut out: impl Write,
    alpha: PngAlpha,
) -> Result<(), ImageError> {
    let fail = |message: String| ImageError::Write {
        path: "<stdout>".into(),
        message,
    };
    let bytes = encode_png_with(image, alpha).map_err(fail)?;
    out.write_all(&bytes)
        .and_then(|()| out.flush())
        .map_err(|e| fail(e.to_string()))
}

#[cfg(test)]
#[path = "image_io_tests.rs"]
mod tests;
