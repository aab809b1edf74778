//! Fog: GPU frame time of each fog mode against no fog, on the fog sheet's avenue
//! (`engine/examples/fog_sheet.rs`, 640x360), with each image's error against the f64 raster
//! with fog (`scene_tests::raster_fog`: max and rms LSB away from silhouettes). Three more
//! rows draw 96 pre-transformed (XYZRHW) screen quads alone, unfogged, fogged from their
//! specular alpha (vertex LINEAR) and from their screen z (table LINEAR), against the
//! unfogged quads.
//!
//! Timing as the textures bench: median of 30 frames, each timed until `device.poll`
//! reports the GPU finished, rows round-robin over 3 rounds, the median round kept.
//!
//! `cargo bench -p scene-tests --bench fog` (writes target/bench/fog.md, fog.png and
//! fog_xyzrhw.png).

#[path = "../../engine/examples/fog_sheet.rs"]
#[allow(dead_code)] // reason: only build_scene and TILES are used here
mod fog_sheet;

use engine::glam::Vec4;
use engine::{FogMode, Mesh, MeshData, PretransformedVertex, Renderer, Scene};

const W: u32 = 640;
const H: u32 = 360;

/// 96 screen quads (16 x 6, 40 x 20 pixels, 38 x 18 drawn): depth 0.05 to 0.95 and
/// specular alpha 1 to 0 across, rhw 1.
fn overlay() -> Mesh {
    let (mut vertices, mut indices) = (Vec::new(), Vec::new());
    for j in 0..6 {
        for i in 0..16 {
            let t = i as f32 / 15.0;
            let (x, y) = (i as f32 * 40.0, 240.0 + j as f32 * 20.0);
            let base = vertices.len() as u32;
            for (dx, dy) in [(0.0, 0.0), (38.0, 0.0), (38.0, 18.0), (0.0, 18.0)] {
                vertices.push(PretransformedVertex {
                    position: Vec4::new(x + dx, y + dy, 0.05 + 0.9 * t, 1.0),
                    color1: Vec4::new(0.91, 0.81, 0.31, 1.0),
                    color2: Vec4::new(0.0, 0.0, 0.0, 1.0 - t),
                    ..Default::default()
                });
            }
            indices.extend([0, 1, 2, 0, 2, 3].map(|k| base + k));
        }
    }
    Mesh::new(MeshData::pretransformed(&vertices, indices, true, true))
}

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
    // the pre-transformed rows: the quads alone, against themselves without fog
    let first_overlay = rows.len();
    for (name, table) in [
        ("xyzrhw, no fog", None),
        ("xyzrhw, vertex (spec. alpha)", Some(false)),
        ("xyzrhw, table (screen z)", Some(true)),
    ] {
        let mut s = Scene::new();
        s.world.spawn((engine::Camera::default(),));
        s.states.lighting = false;
        s.states.fog_enable = table.is_some();
        s.states.fog_color = Vec4::new(0.3, 0.35, 0.5, 1.0);
        (s.states.fog_vertex_mode, s.states.fog_table_mode) = match table {
            Some(true) => (FogMode::None, FogMode::Linear),
            _ => (FogMode::Linear, FogMode::None),
        };
        s.world.spawn((overlay(),));
        rows.push((name.into(), s));
    }
    let scenes: Vec<&Scene> = rows.iter().map(|(_, s)| s).collect();
    let times = scene_tests::interleaved_frame_ms(&mut r, &scenes, W, H);
    let mut report = scene_tests::BenchReport::default();
    report.line(format!("adapter: {adapter}\n"));
    report.line(format!(
        "the fog sheet's avenue (24 pillars, 125 ground tiles, one directional light) at {W}x{H}\n"
    ));
    report.line("| fog | GPU frame ms | vs no fog | max LSB vs f64 raster | rms LSB |".into());
    report.line("|---|---|---|---|---|".into());
    let mut series = Vec::new();
    for (i, (name, s)) in rows.iter().enumerate() {
        let base = times[if i < first_overlay { 0 } else { first_overlay }];
        let ms = times[i];
        let colour = if i < first_overlay {
            i
        } else {
            i - first_overlay
        };
        let (row, point) = scene_tests::error_row(
            &mut r,
            (name, s),
            (W, H),
            (ms, base),
            (colour, !name.contains("table")),
        );
        report.line(row);
        series.push(point);
    }
    report.save("fog.md");
    // two plots: the avenue's modes, and the pre-transformed quads (another scene)
    let overlay = series.split_off(first_overlay);
    let plots = vec![
        ("fog.png", "the avenue", series),
        ("fog_xyzrhw.png", "96 pre-transformed quads", overlay),
    ];
    scene_tests::save_error_plots("Fog modes", (W, H), &adapter, plots);
}
