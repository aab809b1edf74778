//! Writing rendered images safely: encode fully in memory, write a temporary file beside
//! the target, then rename, so a failed run never leaves a partial PNG; and never replace
//! a file that is not a PNG.

use std::io::Write;
use std::path::Path;

use crate::error::ImageError;

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

/// Encodes `image` as PNG bytes.
pub fn encode_png(image: &image::RgbaImage) -> Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .map_err(|e| e.to_string())?;
    Ok(bytes)
}

/// Writes `image` to `path` atomically. An existing file is replaced only if it is a PNG.
pub fn save_png(image: &image::RgbaImage, path: &Path) -> Result<(), ImageError> {
    let fail = |message: String| ImageError::Write {
        path: path.to_path_buf(),
        message,
    };
    if let Ok(existing) = std::fs::read(path) {
        if !existing.starts_with(&PNG_SIGNATURE) {
            return Err(fail(
                "refusing to overwrite an existing file that is not a PNG".into(),
            ));
        }
    }
    let bytes = encode_png(image).map_err(fail)?;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| fail(e.to_string()))?;
    let name = path
        .file_name()
        .ok_or_else(|| fail("no file name".into()))?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(&bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail(e.to_string()));
    }
    Ok(())
}
