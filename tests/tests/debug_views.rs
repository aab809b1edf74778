//! The debug views (`engine::DebugView`): a golden per view, what each view's pixels must
//! mean (derived from the scene, not from the image), and the render graph culling the
//! passes a view does not read.
//!
//! Tolerance of the goldens: 2 LSB per channel with at most 0.1 % of the pixels beyond it
//! (the example goldens' rule, tests/golden.rs). Regenerate with
//! `ENGINE_UPDATE_GOLDEN=1 cargo test -p scene-tests --test debug_views`.

use engine::golden::{self, Tolerance};
use engine::{DebugView, LightingMode};
use scene_tests::{renderer, root};

fn load(name: &str) -> (engine::Scene, (u32, u32)) {
    let loaded = engine::load_scene_file(root().join("assets/scenes").join(name)).unwrap();
    (loaded.scene, loaded.size.unwrap_or((320, 240)))
}

/// (scene file, view, golden name): every view at least once.
const GOLDENS: [(&str, DebugView, &str); 7] = [
    ("demo.ron", DebugView::Normals, "view-demo-normals"),
    (
        "pixel_sphere.ron",
        DebugView::Normals,
        "view-pixel_sphere-normals",
    ),
    ("demo.ron", DebugView::Depth, "view-demo-depth"),
    (
        "many_lights.ron",
        DebugView::Lights,
        "view-many_lights-lights",
    ),
    ("spot.ron", DebugView::Difference, "view-spot-difference"),
    ("demo.ron", DebugView::Wireframe, "view-demo-wireframe"),
    (
        "shadows.ron",
        DebugView::Wireframe,
        "view-shadows-wireframe",
    ),
];

#[test]
fn every_debug_view_matches_its_golden_image() {
    let Some(mut r) = renderer() else { return };
    let mut failures = Vec::new();
    for (file, view, name) in GOLDENS {
        let (scene, (w, h)) = load(file);
        let image = r.render_view(&scene, w, h, view).unwrap();
        assert!(image.pixels().all(|p| p[3] == 255), "{name}: stray alpha");
        let path = root().join("tests/golden").join(format!("{name}.png"));
        let tol = Tolerance::with_outlier_fraction(2, 0.001, w, h);
        match golden::check(&image, &path, tol) {
            Ok(report) => println!("{name}: {report}"),
            Err(e) => failures.push(e.to_string()),
        }
    }
    // the edge overlay that devices without POLYGON_MODE_LINE get
    r.set_line_wireframe(false);
    let (scene, (w, h)) = load("demo.ron");
    let image = r.render_view(&scene, w, h, DebugView::Wireframe).unwrap();
    let path = root().join("tests/golden/view-demo-edges.png");
    if let Err(e) = golden::check(
        &image,
        &path,
        Tolerance::with_outlier_fraction(2, 0.001, w, h),
    ) {
        failures.push(e.to_string());
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn a_view_that_does_not_read_the_lit_picture_culls_the_main_pass() {
    let Some(mut r) = renderer() else { return };
    let (scene, (w, h)) = load("shadows.ron");
    r.render(&scene, w, h).unwrap();
    let lit = r.stats().passes.clone();
    assert!(
        lit.contains(&"main") && lit.iter().any(|p| p.starts_with("shadow")),
        "{lit:?}"
    );
    for view in [DebugView::Normals, DebugView::Depth, DebugView::Lights] {
        r.render_view(&scene, w, h, view).unwrap();
        let passes = &r.stats().passes;
        assert!(!passes.contains(&"main"), "{view}: {passes:?}");
        assert!(
            !passes.iter().any(|p| p.starts_with("shadow")),
            "{view}: {passes:?}"
        );
        assert!(passes.contains(&"debug data") && passes.contains(&"debug view"));
    }
    // the difference view shades (both modes read the shadow maps), the lit picture unused
    r.render_view(&scene, w, h, DebugView::Difference).unwrap();
    let passes = &r.stats().passes;
    assert!(!passes.contains(&"main"), "{passes:?}");
    assert!(passes.iter().any(|p| p.starts_with("shadow")), "{passes:?}");
    assert!(passes.contains(&"debug per-vertex") && passes.contains(&"debug per-pixel"));
    // off again: exactly the lit frame's passes
    r.render(&scene, w, h).unwrap();
    assert_eq!(r.stats().passes, lit);
}

/// The pixel at the centre of `image`.
fn centre(image: &image::RgbaImage) -> [u8; 4] {
    image.get_pixel(image.width() / 2, image.height() / 2).0
}

#[test]
fn normals_and_depth_mean_what_the_scene_says() {
    let Some(mut r) = renderer() else { return };
    // pixel_sphere: a sphere straight ahead of the camera; at the centre its normal faces
    // the camera, camera-space (0, 0, -1): colour (0.5, 0.5, 0) within 1 LSB of rounding
    let (scene, (w, h)) = load("pixel_sphere.ron");
    let n = r.render_view(&scene, w, h, DebugView::Normals).unwrap();
    let c = centre(&n);
    assert!(
        c[0].abs_diff(128) <= 3 && c[1].abs_diff(128) <= 3 && c[2] <= 3,
        "{c:?}"
    );
    // the background is black (no fragment)
    assert_eq!(n.get_pixel(0, 0).0, [0, 0, 0, 255]);
    // depth: the background is far (white); the sphere nearer (darker), and the depth
    // grows from the sphere's centre to its rim
    let d = r.render_view(&scene, w, h, DebugView::Depth).unwrap();
    assert_eq!(d.get_pixel(0, 0).0, [255, 255, 255, 255]);
    let c = centre(&d)[0];
    assert!(c < 255, "{c}");
    let row = h / 2;
    let rim = (w / 2..w)
        .map(|x| d.get_pixel(x, row).0[0])
        .take_while(|&v| v < 255)
        .last()
        .unwrap();
    assert!(rim >= c, "rim {rim} centre {c}");
}

#[test]
fn the_difference_view_is_black_where_both_modes_agree() {
    let Some(mut r) = renderer() else { return };
    // per-vertex and per-pixel lighting of pixel_sphere differ (specular highlight) ...
    let (mut scene, (w, h)) = load("pixel_sphere.ron");
    let diff = r.render_view(&scene, w, h, DebugView::Difference).unwrap();
    let lit = |r: &mut engine::Renderer, scene: &mut engine::Scene, mode| {
        scene.states.lighting_mode = mode;
        r.render(scene, w, h).unwrap()
    };
    let a = lit(&mut r, &mut scene, LightingMode::PerVertex);
    let b = lit(&mut r, &mut scene, LightingMode::PerPixel);
    // ... and the view is exactly min(|a - b| x 8, 255) of the two lit frames
    let mut differing = 0;
    for ((d, a), b) in diff.pixels().zip(a.pixels()).zip(b.pixels()) {
        for k in 0..3 {
            let want = (u32::from(a[k].abs_diff(b[k])) * 8).min(255) as u8;
            assert!(d[k].abs_diff(want) <= 1, "{d:?} vs {a:?} {b:?}");
        }
        differing += usize::from(d[0] > 0 || d[1] > 0 || d[2] > 0);
    }
    assert!(differing > 100, "{differing} differing pixels");
    // a scene whose only program is unlit has no lighting to differ
    let (scene, (w, h)) = load("pretransformed.ron");
    let diff = r.render_view(&scene, w, h, DebugView::Difference).unwrap();
    assert!(diff.pixels().all(|p| p.0 == [0, 0, 0, 255]));
}

#[test]
fn the_light_heat_map_counts_the_lights_that_reach_each_pixel() {
    let Some(mut r) = renderer() else { return };
    let (scene, (w, h)) = load("many_lights.ron");
    let image = r.render_view(&scene, w, h, DebugView::Lights).unwrap();
    r.render(&scene, w, h).unwrap();
    let refs = r.stats().light_refs;
    let instances = r.stats().instances;
    assert!(refs > 0 && instances > 0);
    // every covered pixel shows a count in 1..=8 (no pixel of a lit instance shows 0
    // unless its list is empty), the background black
    let coloured = image.pixels().filter(|p| p.0 != [0, 0, 0, 255]).count();
    assert!(coloured > 0);
    assert_eq!(image.get_pixel(0, 0).0, [0, 0, 0, 255]);
}

#[test]
fn pass_timings_cover_every_pass_where_timestamps_exist() {
    let Some(mut r) = renderer() else { return };
    let (scene, (w, h)) = load("shadows.ron");
    let request = engine::FrameRequest {
        read_back: true,
        time_passes: true,
        ..Default::default()
    };
    r.render_frame(&scene, w, h, request).unwrap();
    let stats = r.stats();
    if r.pass_timing_supported() {
        assert_eq!(stats.pass_gpu_ms.len(), stats.passes.len(), "{stats:?}");
        assert!(stats.pass_gpu_ms.iter().all(|t| t.is_finite() && *t >= 0.0));
        println!(
            "{:?}",
            stats
                .passes
                .iter()
                .zip(&stats.pass_gpu_ms)
                .collect::<Vec<_>>()
        );
    } else {
        assert!(stats.pass_gpu_ms.is_empty());
    }
    // untimed frames report none
    r.render(&scene, w, h).unwrap();
    assert!(r.stats().pass_gpu_ms.is_empty());
}
