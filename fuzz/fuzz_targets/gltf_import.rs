//! glTF / GLB import from memory (`engine::load_gltf_bytes`), no external files: a model
//! whose every vertex is finite and every index in range, or an error naming the file,
//! never a panic.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    match engine::load_gltf_bytes(data, Path::new("fuzz.gltf"), None) {
        Ok(model) => {
            assert!(!model.parts.is_empty());
            for part in &model.parts {
                let mesh = &part.mesh;
                assert!(part.world_from_object.is_finite());
                assert!(mesh.indices.len() % 3 == 0);
                let n = mesh.vertices.len();
                assert!(mesh.indices.iter().all(|&i| (i as usize) < n));
                for v in &mesh.vertices {
                    assert!(v.position.is_finite() && v.normal.is_finite());
                    assert!(v.color1.is_finite() && v.texcoord.is_finite());
                }
            }
            let merged = model.merged();
            assert!(merged.vertices.iter().all(|v| v.position.is_finite()));
        }
        Err(e) => assert!(e.to_string().starts_with("fuzz.gltf: ")),
    }
});
