//! The GL path (llvmpipe through EGL) draws the same pictures as Vulkan (lavapipe): every
//! example scene against its golden, flat shading included (GL's provoking vertex is the
//! last, so the engine draws flat meshes from rotated index copies).

use engine::golden::{self, Tolerance};
use engine::{GpuContext, Renderer};
use scene_tests::{root, scene_files};

#[test]
fn gl_backend_matches_the_goldens() {
    let gpu = match GpuContext::headless_on(engine::wgpu::Backends::GL) {
        Ok(gpu) => gpu,
        Err(e) => {
            assert_ne!(
                std::env::var("CI").as_deref(),
                Ok("true"),
                "no GL adapter: {e} (tests/run-all.sh installs libegl1 libegl-mesa0 libgl1-mesa-dri)"
            );
            eprintln!("SKIPPED: no GL adapter ({e})");
            return;
        }
    };
    println!("adapter: {}", gpu.describe());
    let mut r = Renderer::new(gpu);
    let mut failures = Vec::new();
    for file in scene_files("assets/scenes") {
        let loaded = engine::load_scene_file(&file).unwrap();
        let (w, h) = loaded.size.unwrap_or((320, 240));
        let stem = file.file_stem().unwrap().to_string_lossy().into_owned();
        let image = r.render(&loaded.scene, w, h).unwrap();
        let path = root().join("tests/golden").join(format!("{stem}.png"));
        // GL filters a cube map per face (wgpu's GL backend leaves seamless cube filtering
        // off), Vulkan across face edges: pixels on the seams may differ
        let cube_seams = stem == "env_map";
        let outliers = if cube_seams { 0.005 } else { 0.001 };
        let tol = Tolerance::with_outlier_fraction(2, outliers, w, h);
        // compare only: never rewrite Vulkan's goldens from the GL path
        match golden::compare(&image, &path, tol, false) {
            Ok(report) => println!("GL {report}"),
            Err(e) => failures.push(e.to_string()),
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}
