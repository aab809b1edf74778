//! Shared helpers for the scene tests: a GPU that must exist, pixel access, tolerances.

pub mod bench_scenes;
pub mod plot;
pub mod progress;
pub mod raster;
mod raster_asm;
pub mod raster_blend;
pub mod raster_fog;
mod raster_image;
mod raster_pixel;
mod raster_points;
pub mod raster_ps;
mod raster_screen;
pub mod raster_texture;
pub mod shadow_scenes;
pub mod stress;
pub mod wine_ps;
pub mod wine_transform_flags;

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

/// One row of a time-and-error bench table: `scene` rendered at `size` against the f64
/// raster, `ms` its GPU frame time and `base` its baseline's: the Markdown row
/// `| name | ms | ratio | max LSB | rms LSB |`, and the plot series (the `colour`-th of
/// [`plot::PALETTE`], filled or hollow) with its point (ms, rms LSB floored at 0.001).
pub fn error_row(
    r: &mut Renderer,
    (name, scene): (&str, &engine::Scene),
    size: (u32, u32),
    (ms, base): (f64, f64),
    (colour, filled): (usize, bool),
) -> (String, plot::Series) {
    let img = r.render(scene, size.0, size.1).unwrap();
    let diff = raster::rasterize(scene, size.0 as usize, size.1 as usize).compare(&img);
    let row = format!(
        "| {name} | {ms:.3} | {:.2}x | {} | {:.3} |",
        ms / base,
        diff.max_lsb,
        diff.rms_lsb
    );
    let series = plot::Series {
        label: name.to_string(),
        colour: plot::PALETTE[colour % plot::PALETTE.len()],
        filled,
        points: vec![(ms, diff.rms_lsb.max(0.001))],
    };
    (row, series)
}

/// Saves a time-and-error plot per scene of a bench (`target/bench/FILE`): each entry is
/// (file name, what the scene is, its series), titled `"{bench}, {what} at {w}x{h}"` with
/// the adapter; the axes are GPU frame time and RMS error against the f64 raster.
pub fn save_error_plots(
    bench: &str,
    (w, h): (u32, u32),
    adapter: &str,
    plots: Vec<(&str, &str, Vec<plot::Series>)>,
) {
    for (file, what, series) in plots {
        let path = BenchReport::dir().join(file);
        let title = format!("{bench}, {what} at {w}x{h}: error against GPU frame time\n{adapter}");
        let labels = plot::Labels {
            title: &title,
            x: "GPU frame time (ms)",
            y: "RMS error vs f64 raster (8-bit LSB, floor 0.001)",
        };
        plot::save_pareto_plot(&labels, &series, &path).unwrap();
        println!("plot: {}", path.display());
    }
}

/// Each of `scenes`' GPU frame time ([`gpu_frame_ms`]) timed round-robin over 3 rounds
/// (so lavapipe's drift hits every scene alike), the median round of each kept, ms.
pub fn interleaved_frame_ms(
    r: &mut Renderer,
    scenes: &[&engine::Scene],
    w: u32,
    h: u32,
) -> Vec<f64> {
    let mut times = vec![Vec::new(); scenes.len()];
    for _round in 0..3 {
        for (t, s) in times.iter_mut().zip(scenes) {
            t.push(gpu_frame_ms(r, s, w, h));
        }
    }
    times.into_iter().map(median).collect()
}

/// Whether a light of `s` casts shadows (the f64 raster and G-buffer references do not
/// model shadow maps; `tests/tests/shadows.rs` checks them against the ray cast).
pub fn casts_shadows(s: &engine::Scene) -> bool {
    s.world
        .query::<&engine::Light>()
        .iter()
        .any(|l| l.casts_shadows)
}

/// The drawn entities (those with a `Mesh`) of `s`, in entity order.
pub fn drawn_entities(s: &engine::Scene) -> Vec<engine::hecs::Entity> {
    let mut out: Vec<_> = s
        .world
        .query::<(engine::hecs::Entity, &engine::Mesh)>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    out.sort_by_key(|e| e.id());
    out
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

/// A bench of paired rows (each second row against the one above it): GPU frame times
/// interleaved over the rows, each image's error against the f64 raster, the table saved as
/// `files.0` (markdown) and the time/error plot as `files.1`, titled `titles.0`, with
/// `titles.1` under it.
pub fn paired_bench(
    r: &mut Renderer,
    rows: &[(String, engine::Scene)],
    (w, h): (u32, u32),
    files: (&str, &str),
    titles: (&str, &str),
) {
    let adapter = r.gpu.describe();
    let scenes: Vec<&engine::Scene> = rows.iter().map(|(_, s)| s).collect();
    let times = interleaved_frame_ms(r, &scenes, w, h);
    let mut report = BenchReport::default();
    report.line(format!("adapter: {adapter}\n"));
    report.line(format!(
        "{w}x{h}; each second row against the one above it\n"
    ));
    report.line(
        "| program | GPU frame ms | vs the row above | max LSB vs f64 raster | rms LSB |".into(),
    );
    report.line("|---|---|---|---|---|".into());
    let mut series = Vec::new();
    for (i, (name, s)) in rows.iter().enumerate() {
        let base = times[i - i % 2];
        let ms = times[i];
        let (row, point) = error_row(r, (name, s), (w, h), (ms, base), (i, i % 2 == 1));
        report.line(row);
        series.push(point);
    }
    report.save(files.0);
    let plots = vec![(files.1, titles.1, series)];
    save_error_plots(titles.0, (w, h), &adapter, plots);
}

/// D3D9's texture stage states with stage 0 SELECTARG1(TEXTURE) for colour and alpha (the
/// texel as sampled), the other stages at their defaults.
pub fn select_texture_ops() -> engine::stage_ops::StageStates {
    use engine::stage_ops::{ArgSource, StageStates, TextureArg, TextureOp};
    let select = TextureArg::new(ArgSource::Texture);
    let current = TextureArg::new(ArgSource::Current);
    let mut ops = StageStates::default();
    ops.0[0] = ops.0[0]
        .color(TextureOp::SelectArg1, select, current)
        .alpha(TextureOp::SelectArg1, select, current);
    ops
}
