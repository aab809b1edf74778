//! The f64 raster's image and its comparison with an 8-bit GPU image (what is compared,
//! what is excluded: silhouettes, texel edges, uncertain alpha tests).

use engine::glam::DVec4;
use engine::Scene;

/// Result of comparing a GPU image with the CPU raster.
#[derive(Debug, Default)]
pub struct RasterDiff {
    /// Pixels compared away from silhouettes.
    pub compared: usize,
    /// Of those, pixels off by more than 1 LSB in some channel.
    pub over_one_lsb: usize,
    /// Largest channel difference (LSB) away from silhouettes.
    pub max_lsb: u32,
    /// Root mean square of the per-channel (rgb) difference in LSB, away from silhouettes.
    pub rms_lsb: f64,
    /// Pixels within one pixel of a silhouette edge (not compared).
    pub silhouette: usize,
    /// Textured pixels at a POINT texel edge or a mip switch (not compared).
    pub excluded: usize,
}

/// The f64 reference image of a scene.
#[derive(Clone, Debug)]
pub struct RefImage {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Colour per pixel in [0, 1], row-major.
    pub colour: Vec<DVec4>,
    /// Pixels within one pixel of a silhouette edge.
    pub near_silhouette: Vec<bool>,
    /// Per pixel, the lowest and highest colour the GPU may produce (equal to `colour`
    /// except where a texture's wgpu LINEAR sample has an implementation tolerance).
    pub range: Vec<(DVec4, DVec4)>,
    /// Textured pixels at a POINT texel edge or a mip switch (see `raster_texture`).
    pub excluded: Vec<bool>,
}

impl RefImage {
    /// Compares an 8-bit GPU image (rgb) with this reference.
    pub fn compare(&self, image: &image::RgbaImage) -> RasterDiff {
        let mut diff = RasterDiff::default();
        let mut sum_sq = 0.0;
        for idx in 0..self.colour.len() {
            if self.near_silhouette[idx] {
                diff.silhouette += 1;
                continue;
            }
            if self.excluded[idx] {
                diff.excluded += 1;
                continue;
            }
            let px = image
                .get_pixel((idx % self.width) as u32, (idx / self.width) as u32)
                .0;
            let (lo, hi) = self.range[idx];
            let (lo, hi) = ((lo * 255.0).round(), (hi * 255.0).round());
            let mut lsb = 0;
            for ch in 0..3 {
                let v = px[ch] as f64;
                let d = (lo[ch] - v).max(v - hi[ch]).max(0.0);
                sum_sq += d * d;
                lsb = lsb.max(d as u32);
            }
            diff.compared += 1;
            diff.max_lsb = diff.max_lsb.max(lsb);
            if lsb > 1 {
                diff.over_one_lsb += 1;
            }
        }
        diff.rms_lsb = (sum_sq / (3 * diff.compared.max(1)) as f64).sqrt();
        diff
    }

    /// The largest alpha difference (LSB) from `image` over the pixels [`RefImage::compare`]
    /// compares (the target's alpha: what DESTALPHA reads and separate alpha blending
    /// writes).
    pub fn alpha_lsb(&self, image: &image::RgbaImage) -> u32 {
        let mut worst = 0;
        for idx in 0..self.colour.len() {
            if self.near_silhouette[idx] || self.excluded[idx] {
                continue;
            }
            let a = f64::from(
                image
                    .get_pixel((idx % self.width) as u32, (idx / self.width) as u32)
                    .0[3],
            );
            let (lo, hi) = self.range[idx];
            let (lo, hi) = ((lo.w * 255.0).round(), (hi.w * 255.0).round());
            worst = worst.max((lo - a).max(a - hi).max(0.0) as u32);
        }
        worst
    }

    /// Largest and RMS per-channel (rgb) difference to `other` in [0, 1] units, away from
    /// both images' silhouettes.
    pub fn difference(&self, other: &RefImage) -> (f64, f64) {
        let (mut max, mut sum_sq, mut n) = (0.0f64, 0.0, 0usize);
        for i in 0..self.colour.len() {
            if self.near_silhouette[i] || other.near_silhouette[i] {
                continue;
            }
            let d = (self.colour[i] - other.colour[i]).truncate().abs();
            max = max.max(d.max_element());
            sum_sq += d.length_squared();
            n += 3;
        }
        (max, (sum_sq / n.max(1) as f64).sqrt())
    }
}

/// Rasterises the fixed-function and unlit entities of `scene` on the CPU and compares with
/// `image` pixel by pixel.
pub fn compare_with_reference(scene: &Scene, image: &image::RgbaImage) -> RasterDiff {
    crate::raster::rasterize(scene, image.width() as usize, image.height() as usize).compare(image)
}
