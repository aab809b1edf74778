//! Shared helpers for the scene tests: a GPU that must exist, pixel access, tolerances.

pub mod bench_scenes;
pub mod plot;
pub mod raster;
pub mod raster_blend;
pub mod raster_fog;
pub mod raster_texture;
pub mod stress;

use engine::glam::{DVec4, Vec4};
use engine::Renderer;

/// A headless renderer. No adapter is a test failure (CI installs lavapipe); set
/// `ENGINE_ALLOW_NO_GPU=1` to turn it into a loud skip on a machine without one.
pub fn renderer() -> Option<Renderer> {
    match Renderer::headless() {
        Ok(r) => Some(r),
        Err(e)
            if std::env::var("ENGINE_ALLOW_NO_GPU").as_deref() == Ok("1")
                && std::env::var("CI").as_deref() != Ok("true") =>
        {
            eprintln!("SKIPPED (ENGINE_ALLOW_NO_GPU=1): {e}");
            None
        }
        Err(e) => panic!("no GPU adapter: {e}. Install mesa-vulkan-drivers (see README)."),
    }
}

/// The workspace root.
pub fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// The `.ron` scene files in `dir` (relative to the workspace root), sorted.
pub fn scene_files(dir: &str) -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(root().join(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    files
}

/// A benchmark's printed report: each line goes to stdout and is kept for the file.
#[derive(Default)]
pub struct BenchReport {
    text: String,
}

impl BenchReport {
    /// Prints `s` and keeps it.
    pub fn line(&mut self, s: String) {
        println!("{s}");
        self.text.push_str(&s);
        self.text.push('\n');
    }

    /// Where benchmarks write their outputs: `target/bench/` (created).
    pub fn dir() -> std::path::PathBuf {
        let dir = root().join("target/bench");
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        dir
    }

    /// Writes the kept lines to `target/bench/NAME`.
    pub fn save(&self, name: &str) {
        let path = Self::dir().join(name);
        std::fs::write(&path, &self.text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

/// GPU frame time of `scene` at `w x h`, ms: the median of 30 frames, each timed until
/// `device.poll` reports the GPU finished, after 3 warm-up frames.
pub fn gpu_frame_ms(r: &mut Renderer, scene: &engine::Scene, w: u32, h: u32) -> f64 {
    for _ in 0..3 {
        r.render_and_wait(scene, w, h).unwrap();
    }
    median(
        (0..30)
            .map(|_| {
                let t = std::time::Instant::now();
                r.render_and_wait(scene, w, h).unwrap();
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect(),
    )
}

/// A quad covering the whole target at depth 0.5 (identity matrices), texture coordinates
/// `uv0` at its top-left corner and `uv1` at its bottom-right, moved `shift` pixels right
/// and down on a square target `size` pixels wide (-0.5: D3D9's texel-to-pixel mapping).
pub fn screen_quad(
    uv0: engine::glam::Vec2,
    uv1: engine::glam::Vec2,
    shift: f32,
    size: u32,
) -> engine::MeshData {
    use engine::glam::{Vec2, Vec3};
    let s = 2.0 * shift / size as f32;
    let v = |x: f32, y: f32, u: f32, tv: f32| engine::Vertex {
        texcoord: Vec2::new(u, tv),
        ..engine::Vertex::new(Vec3::new(x + s, y - s, 0.5), Vec3::ZERO)
    };
    let vertices = vec![
        v(-1.0, -1.0, uv0.x, uv1.y),
        v(-1.0, 1.0, uv0.x, uv0.y),
        v(1.0, -1.0, uv1.x, uv1.y),
        v(1.0, 1.0, uv1.x, uv0.y),
    ];
    engine::MeshData::new(vertices, engine::mesh::strip_to_list(4), false, false)
}

/// Median of a sample (benchmarks report medians).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Largest per-channel difference (LSB) between two images of the same size, over `channels`
/// (3: rgb, 4: rgba).
pub fn max_lsb_diff(a: &image::RgbaImage, b: &image::RgbaImage, channels: usize) -> u8 {
    a.pixels()
        .zip(b.pixels())
        .map(|(p, q)| {
            (0..channels)
                .map(|c| p.0[c].abs_diff(q.0[c]))
                .max()
                .unwrap_or(0)
        })
        .max()
        .unwrap_or(0)
}

/// A D3DCOLOR (0xAARRGGBB) as an RGBA float colour.
pub fn d3dcolor(argb: u32) -> Vec4 {
    let c = |shift: u32| ((argb >> shift) & 0xff) as f32 / 255.0;
    Vec4::new(c(16), c(8), c(0), c(24))
}

/// The pixel at (x, y) as 0x00RRGGBB, as Wine's `getPixelColor` returns it.
pub fn pixel(img: &image::RgbaImage, x: u32, y: u32) -> u32 {
    let p = img.get_pixel(x, y).0;
    ((p[0] as u32) << 16) | ((p[1] as u32) << 8) | p[2] as u32
}

/// Wine's `color_match`: every channel within `max_diff` LSB.
pub fn color_match(a: u32, b: u32, max_diff: u32) -> bool {
    (0..4).all(|i| {
        let (x, y) = ((a >> (i * 8)) & 0xff, (b >> (i * 8)) & 0xff);
        x.abs_diff(y) <= max_diff
    })
}

/// Largest per-channel absolute difference between f32 GPU output and the f64 reference.
pub fn max_abs_diff(gpu: Vec4, reference: DVec4) -> f64 {
    (gpu.as_dvec4() - reference).abs().max_element()
}

/// `texels` pseudo-random RGBA8 texels (4 bytes each) from `seed` (xorshift32): the random
/// textures of the sampling tests.
pub fn random_rgba8(texels: u32, seed: u32) -> Vec<u8> {
    let mut x = seed.wrapping_mul(2654435761).wrapping_add(12345);
    (0..texels * 4)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            (x >> 24) as u8
        })
        .collect()
}
