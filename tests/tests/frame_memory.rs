//! Rendering the same scene again and again must not grow the process. Its own test binary
//! (one test), so no other test allocates beside it.
//!
//! Regression: on lavapipe (Mesa 22.3) the engine's lit pipelines branched on a
//! uniform-buffer value inside their light loop, and lavapipe recompiled them on every bind
//! and kept every copy: about 300 KiB per frame for `point.ron` (see `FRAME_BINDING` in
//! engine/src/render/frame/bindings.rs).

/// The resident set now, KiB (`VmRSS`).
fn rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("VmRSS in /proc/self/status")
}

/// Frames rendered after the warm-up.
const FRAMES: u64 = 400;
/// Allowed growth over them, KiB: 8 MiB, room for allocator noise and a seventeenth of what
/// the defect grew here (136 MiB for `point.ron` alone in a debug build).
const MAX_GROWTH_KIB: u64 = 8 << 10;

#[test]
fn lit_scenes_render_in_constant_memory() {
    let Some(mut r) = scene_tests::renderer() else {
        return;
    };
    // textured scenes too: their stage blocks are storage, not uniform (same reason)
    for name in [
        "point.ron",
        "pixel_quad.ron",
        "spot.ron",
        "textured_cube.ron",
        "address_modes.ron",
    ] {
        let path = scene_tests::root().join("assets/scenes").join(name);
        let scene = engine::load_scene_file(&path).unwrap().scene;
        for _ in 0..50 {
            r.render_and_wait(&scene, 64, 36).unwrap();
        }
        let before = rss_kib();
        for _ in 0..FRAMES {
            r.render_and_wait(&scene, 64, 36).unwrap();
        }
        let grown = rss_kib().saturating_sub(before);
        assert!(
            grown <= MAX_GROWTH_KIB,
            "{name}: grew {grown} KiB over {FRAMES} frames (at most {MAX_GROWTH_KIB})"
        );
    }
}
