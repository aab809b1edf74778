//! Keeps `engine/examples/blend_sheet.rs` (each blend mode over one backdrop) working: its
//! golden image (2 LSB, 0.1 % outliers, as every golden), and each tile's 8-bit image
//! against the f64 raster with blending in 8-bit steps (`scene_tests::raster_blend`):
//! within 1 LSB away from silhouettes, the target's alpha too.

#[path = "../../engine/examples/blend_sheet.rs"]
#[allow(dead_code)] // the example's `main` is not called here
mod example;

use engine::golden::{self, Tolerance};
use engine::overlay::Font;
use scene_tests::raster::rasterize;
use scene_tests::{renderer, root};

#[test]
fn the_blend_sheet_matches_its_golden_and_each_tile_the_f64_raster() {
    let Some(mut r) = renderer() else { return };
    let font = Font::load(root().join("assets/fonts/font5x7.png")).unwrap();
    let sheet = example::render_sheet(&mut r, &font).unwrap();
    let (w, h) = example::SIZE;
    let path = root().join("tests/golden/example_blend_sheet.png");
    let report = golden::check(
        &sheet,
        path,
        Tolerance::with_outlier_fraction(2, 0.001, w, h),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    println!("{report}");
    println!("| blend | compared | silhouette | max LSB | rms LSB |");
    println!("|---|---|---|---|---|");
    for (i, (label, ..)) in example::TILES.iter().enumerate() {
        let (tw, th) = example::TILE;
        let scene = example::build_scene(i);
        let img = r.render(&scene, tw, th).unwrap();
        let reference = rasterize(&scene, tw as usize, th as usize);
        let diff = reference.compare(&img);
        let alpha = reference.alpha_lsb(&img);
        assert!(alpha <= 1, "{label}: the target's alpha {alpha} LSB off");
        println!(
            "| {label} | {} | {} | {} | {:.3} |",
            diff.compared, diff.silhouette, diff.max_lsb, diff.rms_lsb
        );
        assert!(diff.compared > (tw * th / 2) as usize, "{label}: {diff:?}");
        assert!(diff.max_lsb <= 1, "{label}: {diff:?}");
    }
}
