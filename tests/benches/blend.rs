//! Draw states: GPU frame time of blending and the alpha test against the same scenes
//! drawn opaque, with each image's error against the f64 raster (blending in 8-bit steps,
//! `scene_tests::raster_blend`: max and rms LSB away from silhouettes).
//!
//! Rows: the blend sheet's discs (`engine/examples/blend_sheet.rs`, 3 discs over 8 stripes)
//! with blending off and in four modes, at 640x480; the foliage scene
//! (`assets/scenes/foliage.ron`, 12 textured fronds) with the alpha test off and on; and
//! the discs with a depth bias (`frag_depth` from the shader). Timing as the fog bench:
//! median of 30 frames, each timed until `device.poll` reports the GPU finished, rows
//! round-robin over 3 rounds, the median round kept.
//!
//! `cargo bench -p scene-tests --bench blend` (writes target/bench/blend.md, blend.png and
//! blend_foliage.png).

#[path = "../../engine/examples/blend_sheet.rs"]
#[allow(dead_code)] // reason: only build_scene and TILES are used here
mod blend_sheet;

use engine::{DrawStates, Renderer, Scene};
use scene_tests::root;

const W: u32 = 640;
const H: u32 = 480;

/// `scene` with every entity's draw states changed by `f`.
fn restate(mut scene: Scene, f: impl Fn(&mut DrawStates)) -> Scene {
    for d in scene.world.query_mut::<&mut DrawStates>() {
        f(d);
    }
    scene
}

fn rows() -> Vec<(String, Scene)> {
    let mut rows = vec![(
        "discs, opaque".to_string(),
        restate(blend_sheet::build_scene(0), |d| {
            d.alpha_blend_enable = false
        }),
    )];
    for i in [0, 1, 6, 10] {
        let label = blend_sheet::TILES[i].0.to_lowercase();
        rows.push((format!("discs, {label}"), blend_sheet::build_scene(i)));
    }
    rows.push((
        "discs, opaque + depth bias".to_string(),
        restate(blend_sheet::build_scene(0), |d| {
            d.alpha_blend_enable = false;
            d.depth_bias = -1e-4;
            d.slope_scale_depth_bias = 1.0;
        }),
    ));
    let foliage = || {
        engine::load_scene_file(root().join("assets/scenes/foliage.ron"))
            .unwrap()
            .scene
    };
    rows.push((
        "foliage, no alpha test".to_string(),
        restate(foliage(), |d| d.alpha_test_enable = false),
    ));
    rows.push(("foliage, alpha test".to_string(), foliage()));
    rows
}

fn main() {
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    let adapter = r.gpu.describe();
    let rows = rows();
    let scenes: Vec<&Scene> = rows.iter().map(|(_, s)| s).collect();
    let times = scene_tests::interleaved_frame_ms(&mut r, &scenes, W, H);
    let mut report = scene_tests::BenchReport::default();
    report.line(format!("adapter: {adapter}\n"));
    report.line(format!(
        "{W}x{H}; each row against its scene's first (opaque) row\n"
    ));
    report.line(
        "| draw states | GPU frame ms | vs opaque | max LSB vs f64 raster | rms LSB |".into(),
    );
    report.line("|---|---|---|---|---|".into());
    let mut series = Vec::new();
    let foliage = rows
        .iter()
        .position(|(n, _)| n.starts_with("foliage"))
        .unwrap();
    for (i, (name, s)) in rows.iter().enumerate() {
        let base = times[if i < foliage { 0 } else { foliage }];
        let ms = times[i];
        let (row, point) = scene_tests::error_row(
            &mut r,
            (name, s),
            (W, H),
            (ms, base),
            (i, name.starts_with("discs")),
        );
        report.line(row);
        series.push(point);
    }
    report.save("blend.md");
    // two plots: the discs, and the foliage (another scene)
    let foliage_series = series.split_off(foliage);
    let plots = vec![
        ("blend.png", "the blend sheet's discs", series),
        ("blend_foliage.png", "alpha-tested foliage", foliage_series),
    ];
    scene_tests::save_error_plots("Draw states", (W, H), &adapter, plots);
}
