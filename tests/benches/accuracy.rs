//! Accuracy against time: every example scene in both lighting modes.
//!
//! For each: GPU frame time (median of 30 frames, each timed until `device.poll` reports the
//! GPU finished, after 3 warm-up frames), the f64 CPU reference time (median of 3 rasters),
//! and the 8-bit image's error against the f64 reference (max and RMS in LSB, away from
//! silhouettes). A second table gives how far per-vertex lighting is from per-pixel (both
//! f64 references, [0, 1] units).
//!
//! `cargo bench -p scene-tests --bench accuracy` (writes target/bench/accuracy.md too).

use std::time::Instant;

use engine::{LightingMode, Renderer, Scene};
use scene_tests::raster::{rasterize, RefImage};
use scene_tests::scene_files;

use scene_tests::{gpu_frame_ms, median};

fn reference(scene: &Scene, w: u32, h: u32) -> (RefImage, f64) {
    let mut times = Vec::new();
    let mut image = None;
    for _ in 0..3 {
        let t = Instant::now();
        image = Some(rasterize(scene, w as usize, h as usize));
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    (image.unwrap(), median(times))
}

fn main() {
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    let mut report = scene_tests::BenchReport::default();
    let mut line = |s: String| report.line(s);
    line(format!("adapter: {}\n", r.gpu.describe()));
    line("| scene | resolution | mode | GPU frame ms | f64 reference ms | max err (LSB) | RMS err (LSB) |".into());
    line("|---|---|---|---|---|---|---|".into());
    let mut mode_gap = Vec::new();
    let files = scene_files("assets/scenes");
    let mut progress = scene_tests::progress::Progress::new("accuracy bench", files.len() as u64);
    for file in files {
        progress.inc(1);
        let loaded = engine::load_scene_file(&file).unwrap();
        if loaded.scene.states.shade_mode != engine::ShadeMode::Gouraud {
            continue; // the CPU raster interpolates (Gouraud) only
        }
        let name = file.file_stem().unwrap().to_string_lossy().into_owned();
        let (w, h) = loaded.size.unwrap_or((320, 240));
        let mut refs = Vec::new();
        for mode in [LightingMode::PerVertex, LightingMode::PerPixel] {
            let mut scene = engine::load_scene_file(&file).unwrap().scene;
            scene.states.lighting_mode = mode;
            let gpu = gpu_frame_ms(&mut r, &scene, w, h);
            let image = r.render(&scene, w, h).unwrap();
            let (reference, ref_ms) = reference(&scene, w, h);
            let d = reference.compare(&image);
            line(format!(
                "| {name} | {w}x{h} | {mode:?} | {gpu:.3} | {ref_ms:.1} | {} | {:.4} |",
                d.max_lsb, d.rms_lsb
            ));
            refs.push(reference);
        }
        let (max, rms) = refs[0].difference(&refs[1]);
        mode_gap.push((name, max, rms));
    }
    line("\nPer-vertex against per-pixel lighting (f64 references, [0, 1] units, rgb):\n".into());
    line("| scene | max | RMS |".into());
    line("|---|---|---|".into());
    progress.finish();
    for (name, max, rms) in mode_gap {
        line(format!("| {name} | {max:.4} | {rms:.5} |"));
    }
    report.save("accuracy.md");
}
