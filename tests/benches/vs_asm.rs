//! vs_1_1 assembly against the built-in program it matches: GPU frame time of Ripple.vsh
//! translated from its text (`assets/scenes/ripple_vsh.ron`) and of the built-in ripple
//! program (`assets/scenes/ripple.ron`) on grids of 64 and 256 cells a side, at 640x360,
//! with each image's error against the f64 raster (the interpreter drives the assembly's).
//! Timing as the fog bench: median of 30 frames until `device.poll` reports the GPU
//! finished, rows round-robin over 3 rounds.
//!
//! `cargo bench -p scene-tests --bench vs_asm` (writes target/bench/vs_asm.md and
//! vs_asm.png).

use engine::{primitives, Mesh, Renderer, Scene};
use scene_tests::root;

const W: u32 = 640;
const H: u32 = 360;

/// `file`'s scene with its grid at `cells` a side.
fn scene(file: &str, cells: u32) -> Scene {
    let mut s = engine::load_scene_file(root().join("assets/scenes").join(file))
        .unwrap()
        .scene;
    for mesh in s.world.query_mut::<&mut Mesh>() {
        *mesh = Mesh::new(primitives::ripple_grid(cells, 2.0));
    }
    s
}

fn main() {
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    let adapter = r.gpu.describe();
    let mut rows = Vec::new();
    for cells in [64, 256] {
        rows.push((
            format!("built-in ripple, {cells}x{cells}"),
            scene("ripple.ron", cells),
        ));
        rows.push((
            format!("ripple.vsh, {cells}x{cells}"),
            scene("ripple_vsh.ron", cells),
        ));
    }
    let scenes: Vec<&Scene> = rows.iter().map(|(_, s)| s).collect();
    let times = scene_tests::interleaved_frame_ms(&mut r, &scenes, W, H);
    let mut report = scene_tests::BenchReport::default();
    report.line(format!("adapter: {adapter}\n"));
    report.line(format!(
        "{W}x{H}, t = 12 s; each assembly row against the built-in above it\n"
    ));
    report
        .line("| program | GPU frame ms | vs built-in | max LSB vs f64 raster | rms LSB |".into());
    report.line("|---|---|---|---|---|".into());
    let mut series = Vec::new();
    for (i, (name, s)) in rows.iter().enumerate() {
        let base = times[i - i % 2];
        let ms = times[i];
        let (row, point) =
            scene_tests::error_row(&mut r, (name, s), (W, H), (ms, base), (i, i % 2 == 1));
        report.line(row);
        series.push(point);
    }
    report.save("vs_asm.md");
    let plots = vec![("vs_asm.png", "Ripple.vsh", series)];
    scene_tests::save_error_plots("vs_1_1 assembly", (W, H), &adapter, plots);
}
