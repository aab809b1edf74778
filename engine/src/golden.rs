//! Golden-image tests for games built on the engine: render a scene, compare it with a
//! committed PNG within a stated tolerance, and on failure write `NAME-actual.png` and
//! `NAME-diff.png` beside the golden file.
//!
//! A missing golden image is a failure. Goldens are (re)written only when the environment
//! variable [`UPDATE_ENV`] is `1`, so a test run never silently blesses its own output.
//!
//! ```no_run
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let loaded = engine::load_scene_file("assets/scenes/spot.ron")?;
//! let mut renderer = engine::Renderer::headless()?;
//! let image = renderer.render(&loaded.scene, 320, 240)?;
//! let report = engine::golden::check(&image, "tests/golden/spot.png", engine::golden::Tolerance::default())?;
//! println!("{report}");
//! # Ok(())
//! # }
//! ```

use std::path::{Path, PathBuf};

use crate::image_io::save_png;

/// Set to `1` to write the rendered images as the new goldens where they no longer match
/// (a golden still within tolerance is kept).
pub const UPDATE_ENV: &str = "ENGINE_UPDATE_GOLDEN";

/// How far an image may be from its golden.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tolerance {
    /// Largest per-channel difference (LSB, 0..=255) allowed at every pixel but the outliers.
    pub max_lsb: u8,
    /// Pixels allowed to exceed `max_lsb` (edge pixels whose coverage rounds differently
    /// on another rasteriser), as a count.
    pub max_outliers: usize,
}

impl Default for Tolerance {
    /// 2 LSB per channel, and no outliers.
    fn default() -> Self {
        Self {
            max_lsb: 2,
            max_outliers: 0,
        }
    }
}

impl Tolerance {
    /// `max_lsb` per channel, with up to `fraction` (0..=1) of the image's pixels beyond it.
    pub fn with_outlier_fraction(max_lsb: u8, fraction: f64, width: u32, height: u32) -> Self {
        Self {
            max_lsb,
            max_outliers: (fraction.clamp(0.0, 1.0) * (width * height) as f64) as usize,
        }
    }
}

/// What a comparison found.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The golden file.
    pub golden: PathBuf,
    /// Largest per-channel difference (LSB) over all pixels.
    pub max_lsb: u8,
    /// Pixels beyond the tolerance's `max_lsb`.
    pub outliers: usize,
    /// True when the golden was (re)written instead of compared.
    pub updated: bool,
}

impl std::fmt::Display for Report {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.updated {
            return write!(f, "{}: written ({UPDATE_ENV}=1)", self.golden.display());
        }
        write!(
            f,
            "{}: max {} LSB, {} pixels over tolerance",
            self.golden.display(),
            self.max_lsb,
            self.outliers
        )
    }
}

/// Why a golden check failed.
#[derive(Debug, thiserror::Error)]
pub enum GoldenError {
    /// No golden file.
    #[error("{0}: golden image missing; render it and review it, then run with {UPDATE_ENV}=1 to write it")]
    Missing(PathBuf),
    /// The golden could not be read or decoded, or an output not written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// Sizes differ.
    #[error("{path}: golden is {golden:?}, image is {actual:?}")]
    Size {
        /// The golden file.
        path: PathBuf,
        /// Golden size.
        golden: (u32, u32),
        /// Rendered size.
        actual: (u32, u32),
    },
    /// Too many pixels differ; the actual and diff images were written.
    #[error("{report} (allowed {allowed_lsb} LSB, {allowed_outliers} outliers); wrote {actual} and {diff}", report = .report, actual = .actual.display(), diff = .diff.display())]
    Mismatch {
        /// What the comparison found.
        report: Report,
        /// Tolerance's `max_lsb`.
        allowed_lsb: u8,
        /// Tolerance's `max_outliers`.
        allowed_outliers: usize,
        /// The rendered image.
        actual: PathBuf,
        /// Per-pixel difference, amplified (x16, saturated), outliers in red.
        diff: PathBuf,
    },
}

/// `NAME-suffix.png` beside `golden`.
fn sibling(golden: &Path, suffix: &str) -> PathBuf {
    let stem = golden
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    golden.with_file_name(format!("{stem}-{suffix}.png"))
}

/// Whether [`UPDATE_ENV`] asks to rewrite goldens.
pub fn update_requested() -> bool {
    std::env::var(UPDATE_ENV).as_deref() == Ok("1")
}

/// Compares `image` with the PNG at `golden`, or rewrites it when [`update_requested`].
pub fn check(
    image: &image::RgbaImage,
    golden: impl AsRef<Path>,
    tolerance: Tolerance,
) -> Result<Report, GoldenError> {
    compare(image, golden.as_ref(), tolerance, update_requested())
}

/// [`check`] with the update decision given explicitly.
pub fn compare(
    image: &image::RgbaImage,
    golden: &Path,
    tolerance: Tolerance,
    update: bool,
) -> Result<Report, GoldenError> {
    let io = |message: String| GoldenError::Io {
        path: golden.to_path_buf(),
        message,
    };
    if update {
        // Keep a golden the image still matches, so regenerating does not churn files.
        if let Ok((report, _)) = measure(image, golden, tolerance) {
            if report.outliers <= tolerance.max_outliers {
                return Ok(report);
            }
        }
        save_png(image, golden).map_err(|e| io(e.to_string()))?;
        return Ok(Report {
            golden: golden.to_path_buf(),
            max_lsb: 0,
            outliers: 0,
            updated: true,
        });
    }
    let (report, diff) = measure(image, golden, tolerance)?;
    if report.outliers <= tolerance.max_outliers {
        return Ok(report);
    }
    let (actual_path, diff_path) = (sibling(golden, "actual"), sibling(golden, "diff"));
    save_png(image, &actual_path).map_err(|e| io(e.to_string()))?;
    save_png(&diff, &diff_path).map_err(|e| io(e.to_string()))?;
    Err(GoldenError::Mismatch {
        report,
        allowed_lsb: tolerance.max_lsb,
        allowed_outliers: tolerance.max_outliers,
        actual: actual_path,
        diff: diff_path,
    })
}

/// Compares without writing anything: the report and the amplified difference image.
fn measure(
    image: &image::RgbaImage,
    golden: &Path,
    tolerance: Tolerance,
) -> Result<(Report, image::RgbaImage), GoldenError> {
    if !golden.exists() {
        return Err(GoldenError::Missing(golden.to_path_buf()));
    }
    let io = |message: String| GoldenError::Io {
        path: golden.to_path_buf(),
        message,
    };
    let bytes = crate::file_input::read_input(golden, crate::file_input::IMAGE_LIMIT, "image")
        .map_err(|e| io(format!("cannot read: {e}")))?;
    let want = image::load_from_memory(&bytes)
        .map_err(|e| io(format!("cannot decode: {e}")))?
        .to_rgba8();
    if want.dimensions() != image.dimensions() {
        return Err(GoldenError::Size {
            path: golden.to_path_buf(),
            golden: want.dimensions(),
            actual: image.dimensions(),
        });
    }
    let mut diff = image::RgbaImage::new(image.width(), image.height());
    let (mut max_lsb, mut outliers) = (0u8, 0usize);
    for ((a, b), d) in image.pixels().zip(want.pixels()).zip(diff.pixels_mut()) {
        // colour only: PNGs are written opaque (`image_io::encode_png`)
        let px = (0..3).map(|c| a.0[c].abs_diff(b.0[c])).max().unwrap_or(0);
        max_lsb = max_lsb.max(px);
        let over = px > tolerance.max_lsb;
        outliers += over as usize;
        let amp = |c: usize| a.0[c].abs_diff(b.0[c]).saturating_mul(16);
        *d = if over {
            image::Rgba([255, 0, 0, 255])
        } else {
            image::Rgba([amp(0), amp(1), amp(2), 255])
        };
    }
    let report = Report {
        golden: golden.to_path_buf(),
        max_lsb,
        outliers,
        updated: false,
    };
    Ok((report, diff))
}

/// Renders `scene` at `width x height` with `renderer` and checks it against `golden`.
pub fn check_scene(
    renderer: &mut crate::Renderer,
    scene: &crate::Scene,
    width: u32,
    height: u32,
    golden: impl AsRef<Path>,
    tolerance: Tolerance,
) -> Result<Report, Box<dyn std::error::Error>> {
    let image = renderer.render(scene, width, height)?;
    Ok(check(&image, golden, tolerance)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(v: u8) -> image::RgbaImage {
        image::RgbaImage::from_pixel(4, 4, image::Rgba([v, v, v, 255]))
    }

    #[test]
    fn compares_within_tolerance_and_writes_actual_and_diff() {
        let dir = std::env::temp_dir().join(format!("engine-golden-{}", std::process::id()));
        // a process id comes round again (thousands of test runs under cargo-mutants): a
        // directory left by an earlier process would hold the golden this test expects missing
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let golden = dir.join("g.png");
        assert!(matches!(
            compare(&image(10), &golden, Tolerance::default(), false),
            Err(GoldenError::Missing(_))
        ));
        save_png(&image(10), &golden).unwrap();
        let ok = compare(&image(12), &golden, Tolerance::default(), false).unwrap();
        assert_eq!((ok.max_lsb, ok.outliers), (2, 0));
        let mut one_off = image(10);
        one_off.put_pixel(0, 0, image::Rgba([200, 10, 10, 255]));
        let tol = Tolerance {
            max_lsb: 2,
            max_outliers: 1,
        };
        assert_eq!(compare(&one_off, &golden, tol, false).unwrap().outliers, 1);
        let e = compare(&image(13), &golden, Tolerance::default(), false).unwrap_err();
        assert!(matches!(e, GoldenError::Mismatch { .. }), "{e}");
        assert!(dir.join("g-actual.png").exists() && dir.join("g-diff.png").exists());
        let small = image::RgbaImage::new(2, 2);
        assert!(matches!(
            compare(&small, &golden, Tolerance::default(), false),
            Err(GoldenError::Size { .. })
        ));
        assert_eq!(
            Tolerance::with_outlier_fraction(2, 0.001, 320, 240).max_outliers,
            76
        );
        // Updating keeps a golden that still matches and rewrites one that does not,
        // without leaving actual/diff files behind.
        std::fs::remove_file(dir.join("g-actual.png")).unwrap();
        std::fs::remove_file(dir.join("g-diff.png")).unwrap();
        let kept = compare(&image(11), &golden, Tolerance::default(), true).unwrap();
        assert!(!kept.updated);
        let rewritten = compare(&image(50), &golden, Tolerance::default(), true).unwrap();
        assert!(rewritten.updated);
        assert!(!dir.join("g-actual.png").exists() && !dir.join("g-diff.png").exists());
        assert_eq!(
            compare(&image(50), &golden, Tolerance::default(), false)
                .unwrap()
                .max_lsb,
            0
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
