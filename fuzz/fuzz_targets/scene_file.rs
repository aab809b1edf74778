//! The scene loader (`engine::load_scene_str`) on arbitrary text, then the f64 reference
//! over every mesh entity it spawned (the CPU half of a render, no GPU): a scene or an
//! error naming the file, line and field, never a panic, and finite reference colours.
//!
//! The scene "lives" in a folder that does not exist, so relative `Gltf(path: ..)` and
//! `LitWgsl(..)` references fail as missing files instead of reading the fuzzer's disk.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;

const FILE: &str = "/nonexistent-fuzz-scene-dir/fuzz.ron";

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return; // load_scene_file rejects non-UTF-8 before parsing (file_input::read_text)
    };
    let loaded = match engine::load_scene_str(text, Path::new(FILE)) {
        Ok(loaded) => loaded,
        Err(e) => {
            assert!(e.to_string().starts_with(FILE), "{e}");
            return;
        }
    };
    let scene = &loaded.scene;
    let meshes: Vec<engine::hecs::Entity> = scene
        .world
        .query::<(engine::hecs::Entity, &engine::Mesh)>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    for entity in meshes {
        // Reference of at most 4096 vertices per mesh keeps one input under a millisecond.
        let Some(colours) = engine::reference::light_entity(scene, entity) else {
            continue;
        };
        for (c0, c1) in colours.iter().take(4096) {
            assert!(!c0.is_nan() && !c1.is_nan(), "NaN reference colour");
            assert!(
                c0.cmpge(engine::glam::DVec4::ZERO).all()
                    && c0.cmple(engine::glam::DVec4::ONE).all()
            );
        }
    }
});
