//! Run time against error for the lit water: sin/cos mode x grid resolution x lighting mode.
//!
//! Per point: GPU frame time (median of 15 frames, each timed until `device.poll` reports the
//! GPU finished, after 3 warm-up frames); the 8-bit image's error against the f64 reference
//! image (max and RMS per channel in LSB, away from silhouettes); and the vertex stage's max
//! height and normal error against the exact surface (vertex probe). The reference image is
//! the exact surface (true sin/cos, f64) on the finest grid (512 x 512 cells), lit per pixel
//! in f64 by the CPU raster. Writes a table (stdout and target/bench/water.md) and a log-log
//! plot of RMS error against frame time with the Pareto front (target/bench/water_pareto.png:
//! one legend entry per sin/cos mode and lighting mode; colour = sin/cos mode, black seed
//! Taylor, blue range-reduced, green native; filled = per-pixel, hollow = per-vertex; the red
//! line joins the Pareto front; the title names the adapter).
//!
//! `cargo bench -p scene-tests --bench water`

use std::path::PathBuf;
use std::time::Instant;

use engine::glam::DVec3;
use engine::reference::water::water_surface;
use engine::{primitives, LightingMode, Mesh, Renderer, Scene, SinCos, WaterWaves};
use scene_tests::plot::{pareto_front, save_pareto_plot, Labels, Series};
use scene_tests::raster::rasterize_with;

const W: u32 = 640;
const H: u32 = 360;
const SIZES: [u32; 6] = [16, 32, 64, 128, 256, 512];

use scene_tests::median;

fn scene(cells: u32, mode: SinCos, lighting: LightingMode) -> (Scene, hecs::Entity) {
    let path = scene_tests::root().join("assets/scenes/water.ron");
    let mut scene = engine::load_scene_file(path).unwrap().scene;
    scene.states.lighting_mode = lighting;
    let water = scene
        .world
        .query::<(hecs::Entity, &WaterWaves)>()
        .iter()
        .map(|(e, _)| e)
        .next()
        .unwrap();
    scene
        .world
        .insert(
            water,
            (Mesh::new(primitives::water_grid(cells, 10.0)), mode),
        )
        .unwrap();
    (scene, water)
}

/// One plot series per sin/cos mode and lighting mode, from the measured (modes, point) pairs.
fn plot_series(measured: &[(SinCos, LightingMode, (f64, f64))]) -> Vec<Series> {
    let mut series = Vec::new();
    for mode in SinCos::ALL {
        for lighting in [LightingMode::PerVertex, LightingMode::PerPixel] {
            let (name, colour) = match mode {
                SinCos::SeedTaylor => ("seed Taylor", [0, 0, 0]),
                SinCos::RangeReduced => ("range-reduced", [0, 90, 220]),
                SinCos::Native => ("native", [0, 160, 60]),
            };
            let filled = lighting == LightingMode::PerPixel;
            series.push(Series {
                label: format!(
                    "{name}, {}",
                    if filled { "per-pixel" } else { "per-vertex" }
                ),
                colour,
                filled,
                points: measured
                    .iter()
                    .filter(|(m, l, _)| *m == mode && *l == lighting)
                    .map(|&(_, _, p)| p)
                    .collect(),
            });
        }
    }
    series
}

/// Writes target/bench/water_pareto.png and returns its path.
fn save_plot(adapter: &str, measured: &[(SinCos, LightingMode, (f64, f64))]) -> PathBuf {
    let path = scene_tests::BenchReport::dir().join("water_pareto.png");
    let title = format!(
        "Lit water {W}x{H}: RMS error against GPU frame time ({} grids per series)\n{adapter}",
        SIZES.len()
    );
    let labels = Labels {
        title: &title,
        x: "GPU frame time (ms)",
        y: "RMS error vs f64 reference (8-bit LSB)",
    };
    save_pareto_plot(&labels, &plot_series(measured), &path).unwrap();
    path
}

fn main() {
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    let mut report = scene_tests::BenchReport::default();
    let mut line = |s: String| report.line(s);
    let t = Instant::now();
    let (reference_scene, _) = scene(512, SinCos::RangeReduced, LightingMode::PerPixel);
    let reference = rasterize_with(&reference_scene, W as usize, H as usize, true);
    line(format!(
        "adapter: {}; {W}x{H}; reference: exact surface, 512x512 cells, per-pixel, f64 ({:.1} s)\n",
        r.gpu.describe(),
        t.elapsed().as_secs_f64()
    ));
    line("| sin/cos | cells | lighting | frame ms | max err (LSB) | RMS err (LSB) | max height err | max normal err | Pareto |".into());
    line("|---|---|---|---|---|---|---|---|---|".into());
    let mut rows = Vec::new();
    let mut points = Vec::new();
    let configurations = (SinCos::ALL.len() * SIZES.len() * 2) as u64;
    let mut progress = scene_tests::progress::Progress::new("water bench", configurations);
    for mode in SinCos::ALL {
        for cells in SIZES {
            for lighting in [LightingMode::PerVertex, LightingMode::PerPixel] {
                progress.inc(1);
                let (s, water) = scene(cells, mode, lighting);
                for _ in 0..3 {
                    r.render_and_wait(&s, W, H).unwrap();
                }
                let frame_ms = median(
                    (0..15)
                        .map(|_| {
                            let t = Instant::now();
                            r.render_and_wait(&s, W, H).unwrap();
                            t.elapsed().as_secs_f64() * 1e3
                        })
                        .collect(),
                );
                let image = r.render(&s, W, H).unwrap();
                let diff = reference.compare(&image);
                let probed = r.probe_vertices(&s, water).unwrap();
                let mesh = s.world.get::<&Mesh>(water).unwrap().clone();
                let waves = s.world.get::<&WaterWaves>(water).unwrap().clone();
                let (mut eh, mut en) = (0.0f64, 0.0f64);
                for (v, vtx) in probed.iter().zip(&mesh.vertices) {
                    let (p, n) =
                        water_surface(&waves, s.time.seconds, vtx.position.as_dvec3(), true);
                    eh = eh.max((v.color1.x as f64 - p.y).abs());
                    let g = DVec3::new(v.color1.y as f64, v.color1.z as f64, v.color1.w as f64);
                    en = en.max((g - n).abs().max_element());
                }
                points.push((frame_ms, diff.rms_lsb.max(1e-3)));
                rows.push((
                    mode,
                    cells,
                    lighting,
                    frame_ms,
                    diff.max_lsb,
                    diff.rms_lsb,
                    eh,
                    en,
                ));
            }
        }
    }
    let front = pareto_front(&points);
    progress.finish();
    for (i, (mode, cells, lighting, ms, max, rms, eh, en)) in rows.iter().enumerate() {
        line(format!(
            "| {mode:?} | {cells}x{cells} | {lighting:?} | {ms:.2} | {max} | {rms:.3} | {eh:.2e} | {en:.2e} | {} |",
            if front.contains(&i) { "yes" } else { "" }
        ));
    }
    let measured: Vec<_> = rows
        .iter()
        .zip(&points)
        .map(|(row, &p)| (row.0, row.2, p))
        .collect();
    let plot = save_plot(&r.gpu.describe(), &measured);
    line(format!("\nplot: {}", plot.display()));
    report.save("water.md");
}
