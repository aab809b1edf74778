//! Golden images of every example scene (and the per-pixel forms of the per-pixel scenes).
//!
//! Tolerance: 2 LSB per channel, with at most 0.1 % of the pixels beyond it (edge pixels
//! whose coverage rounds differently on another rasteriser). The goldens were made on
//! llvmpipe (Mesa 22.3.6, LLVM 15.0.6) through Vulkan; see tests/golden/README.md.
//! Regenerate with `ENGINE_UPDATE_GOLDEN=1 cargo test -p scene-tests --test golden`.
//!
//! `ENGINE_GOLDEN_SCENES=ripple,water` checks only the scenes with those file stems (a
//! mutation run judging water code need not render all 33 scenes); a stem with no scene
//! file fails the test.

use engine::golden::{self, Tolerance};
use engine::LightingMode;
use scene_tests::{renderer, root, scene_files};

#[test]
fn every_example_scene_matches_its_golden_image() {
    let Some(mut r) = renderer() else { return };
    println!("adapter: {}", r.gpu.describe());
    let files = scene_files("assets/scenes");
    let stem_of = |f: &std::path::Path| f.file_stem().unwrap().to_string_lossy().into_owned();
    let only = only_scenes(&files.iter().map(|f| stem_of(f)).collect::<Vec<_>>());
    let mut failures = Vec::new();
    let mut checked = 0;
    for file in files {
        let stem = stem_of(&file);
        if only.as_ref().is_some_and(|o| !o.contains(&stem)) {
            continue;
        }
        let loaded = engine::load_scene_file(&file).unwrap();
        let (w, h) = loaded.size.unwrap_or((320, 240));
        let mut variants = vec![(stem.clone(), LightingMode::PerVertex)];
        if stem.starts_with("pixel_") || stem == "water" {
            variants.push((format!("{stem}-per_pixel"), LightingMode::PerPixel));
        }
        for (name, mode) in variants {
            let mut scene = engine::load_scene_file(&file).unwrap().scene;
            scene.states.lighting_mode = mode;
            let path = root().join("tests/golden").join(format!("{name}.png"));
            let tol = Tolerance::with_outlier_fraction(2, 0.001, w, h);
            match golden::check_scene(&mut r, &scene, w, h, &path, tol) {
                Ok(report) => println!("{report}"),
                Err(e) => failures.push(e.to_string()),
            }
            checked += 1;
        }
    }
    let least = only.as_ref().map_or(11, Vec::len);
    assert!(checked >= least, "only {checked} goldens checked");
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// The stems ENGINE_GOLDEN_SCENES names (distinct, empty entries dropped), each one of
/// `stems`; `None` when it is unset (every scene).
fn only_scenes(stems: &[String]) -> Option<Vec<String>> {
    let only = std::env::var("ENGINE_GOLDEN_SCENES").ok()?;
    let mut named: Vec<String> = only
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(str::to_owned)
        .collect();
    named.sort();
    named.dedup();
    let unknown: Vec<&String> = named.iter().filter(|s| !stems.contains(s)).collect();
    assert!(
        unknown.is_empty(),
        "ENGINE_GOLDEN_SCENES names no scene file: {unknown:?}"
    );
    println!("ENGINE_GOLDEN_SCENES: only {}", named.join(", "));
    Some(named)
}
