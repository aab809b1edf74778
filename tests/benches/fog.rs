//! Fog: GPU frame time of each fog mode against no fog, on the fog sheet's avenue
//! (`engine/examples/fog_sheet.rs`, 640x360), with each image's error against the f64 raster
//! with fog (`scene_tests::raster_fog`: max and rms LSB away from silhouettes).
//!
//! Timing as the textures bench: median of 30 frames, each timed until `device.poll`
//! reports the GPU finished, rows round-robin over 3 rounds, the median round kept.
//!
//! `cargo bench -p scene-tests --bench fog` (writes target/bench/fog.md and fog.png).

#[path = "../../engine/examples/fog_sheet.rs"]
#[allow(dead_code)] // reason: only build_scene and TILES are used here
mod fog_sheet;

use engine::{FogMode, Renderer, Scene};
use scene_tests::plot::{save_pareto_plot, Labels, Series};
use scene_tests::raster::rasterize;
use scene_tests::{gpu_frame_ms, median};

const W: u32 = 640;
const H: u32 = 360;

fn main() {
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    let adapter = r.gpu.describe();
    let mut rows: Vec<(String, Scene)> = vec![{
        let mut s = fog_sheet::build_scene(0);
        s.states.fog_enable = false;
        ("no fog".to_string(), s)
    }];
    for (i, (label, ..)) in fog_sheet::TILES.iter().enumerate() {
        rows.push((label.to_lowercase(), fog_sheet::build_scene(i)));
    }
    let mut table_z = fog_sheet::build_scene(0);
    (
        table_z.states.fog_vertex_mode,
        table_z.states.fog_table_mode,
    ) = (FogMode::None, FogMode::Exp);
    rows.push(("table exp (w)".into(), table_z));
    let mut times = vec![Vec::new(); rows.len()];
    for _round in 0..3 {
        for (i, (_, s)) in rows.iter().enumerate() {
            times[i].push(gpu_frame_ms(&mut r, s, W, H));
        }
    }
    let mut report = scene_tests::BenchReport::default();
    report.line(format!("adapter: {adapter}\n"));
    report.line(format!(
        "the fog sheet's avenue (24 pillars, 125 ground tiles, one directional light) at {W}x{H}\n"
    ));
    report.line("| fog | GPU frame ms | vs no fog | max LSB vs f64 raster | rms LSB |".into());
    report.line("|---|---|---|---|---|".into());
    let base = median(times[0].clone());
    let mut series = Vec::new();
    for (i, (name, s)) in rows.iter().enumerate() {
        let ms = median(times[i].clone());
        let img = r.render(s, W, H).unwrap();
        let diff = rasterize(s, W as usize, H as usize).compare(&img);
        report.line(format!(
            "| {name} | {ms:.3} | {:.2}x | {} | {:.3} |",
            ms / base,
            diff.max_lsb,
            diff.rms_lsb
        ));
        series.push(Series {
            label: name.clone(),
            colour: [
                [40, 40, 40],
                [30, 90, 200],
                [200, 60, 40],
                [40, 150, 60],
                [150, 60, 170],
                [200, 140, 30],
                [20, 160, 170],
                [120, 120, 120],
            ][i % 8],
            filled: !name.starts_with("table"),
            points: vec![(ms, diff.rms_lsb.max(0.001))],
        });
    }
    report.save("fog.md");
    let path = scene_tests::BenchReport::dir().join("fog.png");
    let title = format!("Fog modes {W}x{H}: error against GPU frame time\n{adapter}");
    let labels = Labels {
        title: &title,
        x: "GPU frame time (ms)",
        y: "RMS error vs f64 raster (8-bit LSB, floor 0.001)",
    };
    save_pareto_plot(&labels, &series, &path).unwrap();
    println!("plot: {}", path.display());
}
