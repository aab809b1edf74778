//! Keeps `engine/examples/texture_ops.rs` (the sheet of every texture operation) working:
//! its golden image (2 LSB, 0.1 % outliers, as every golden), one pipeline per distinct
//! chain, and the same picture from the run-time combiner (one shader for every op).

#[path = "../../engine/examples/texture_ops.rs"]
#[allow(dead_code)] // the example's `main` is not called here
mod example;

use engine::golden::{self, Tolerance};
use engine::overlay::Font;
use engine::FrameRequest;
use scene_tests::{max_lsb_diff, renderer, root};

#[test]
fn the_texture_ops_sheet_matches_its_golden_specialised_and_at_run_time() {
    let Some(mut r) = renderer() else { return };
    let (scene, labels) = example::build(&root().join("assets")).unwrap();
    let font = Font::load(root().join("assets/fonts/font5x7.png")).unwrap();
    let (w, h) = example::SIZE;
    let frame = |r: &mut engine::Renderer| {
        let request = FrameRequest {
            overlay: Some((&font, &labels)),
            read_back: true,
            ..FrameRequest::default()
        };
        r.render_frame(&scene, w, h, request).unwrap().unwrap()
    };
    let image = frame(&mut r);
    let specialised_pipelines = r.pipeline_count();
    let path = root().join("tests/golden/example_texture_ops.png");
    let report = golden::check(
        &image,
        path,
        Tolerance::with_outlier_fraction(2, 0.001, w, h),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    println!("{report}");
    assert!(
        specialised_pipelines == 25,
        "{specialised_pipelines} pipelines"
    );
    // the run-time combiner draws the same sheet
    r.options.specialisation = false;
    let uber = frame(&mut r);
    let lsb = max_lsb_diff(&image, &uber, 4);
    assert!(lsb <= 1, "run-time combiner differs by {lsb} LSB");
}
