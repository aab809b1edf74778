//! The parser fuzz targets' regressions (`fuzz/regressions/TARGET/*`) through the same
//! entry points as the targets (`fuzz/fuzz_targets/*.rs`), in the test command: each input
//! loads or fails with an error naming its file, never panics. Also runs each target's seed
//! files, so the harness itself is exercised even while a folder is empty.

use std::path::{Path, PathBuf};

use scene_tests::root;

fn inputs(dirs: &[&str]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in dirs {
        let Ok(entries) = std::fs::read_dir(root().join(dir)) else {
            continue;
        };
        out.extend(entries.map(|e| e.unwrap().path()).filter(|p| p.is_file()));
    }
    out.sort();
    out
}

#[test]
fn scene_file_inputs_load_or_fail_with_a_located_error() {
    let files = inputs(&[
        "fuzz/regressions/scene_file",
        "assets/scenes",
        "tests/scenes",
    ]);
    assert!(files.len() >= 10);
    for f in files
        .iter()
        .filter(|f| f.extension().is_none_or(|e| e != "md"))
    {
        let bytes = std::fs::read(f).unwrap();
        let Ok(text) = std::str::from_utf8(&bytes) else {
            continue;
        };
        let name = Path::new("/nonexistent-fuzz-scene-dir/fuzz.ron");
        if let Err(e) = engine::load_scene_str(text, name) {
            assert!(
                e.to_string().starts_with(&*name.to_string_lossy()),
                "{}: {e}",
                f.display()
            );
        }
    }
}

#[test]
fn gltf_inputs_import_or_fail_with_an_error_naming_the_file() {
    let files = inputs(&["fuzz/regressions/gltf_import", "assets/meshes"]);
    assert!(files
        .iter()
        .any(|f| f.extension().is_some_and(|e| e == "glb")));
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        match engine::load_gltf_bytes(&bytes, Path::new("fuzz.gltf"), None) {
            Ok(model) => assert!(model.parts.iter().all(|p| p.world_from_object.is_finite())),
            Err(e) => assert!(e.to_string().starts_with("fuzz.gltf: "), "{e}"),
        }
    }
}

#[test]
fn texture_inputs_load_or_fail_with_an_error_naming_the_file() {
    let files = inputs(&["fuzz/regressions/texture_file", "assets/textures"]);
    assert!(files
        .iter()
        .any(|f| f.extension().is_some_and(|e| e == "dds")));
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        for name in ["fuzz.dds", "fuzz.tga"] {
            let options = engine::TextureLoadOptions { mip_levels: 0 };
            match engine::texture::load_texture_bytes(&bytes, name, options) {
                Ok(t) => t.check().unwrap(),
                Err(e) => assert!(e.to_string().starts_with(name), "{}: {e}", f.display()),
            }
        }
    }
}

#[test]
fn script_inputs_parse_or_fail_on_a_line() {
    let files = inputs(&["fuzz/regressions/input_script", "game/tests/scripts"]);
    assert!(!files.is_empty());
    for f in &files {
        let text = String::from_utf8_lossy(&std::fs::read(f).unwrap()).into_owned();
        if let Err(e) = engine::app::script::Script::parse(&text, Path::new("fuzz.txt")) {
            assert!(e.to_string().starts_with("fuzz.txt"), "{e}");
        }
    }
}

#[test]
fn an_in_memory_gltf_with_an_external_buffer_is_an_error_not_a_read() {
    let json = br#"{"asset":{"version":"2.0"},"buffers":[{"uri":"data.bin","byteLength":4}]}"#;
    let e = engine::load_gltf_bytes(json, Path::new("mem.gltf"), None).unwrap_err();
    assert!(e.to_string().contains("external file \"data.bin\""), "{e}");
}

#[test]
fn ps_asm_inputs_assemble_or_fail_with_a_located_error() {
    let files = inputs(&["fuzz/regressions/ps_asm", "assets/shaders"]);
    let mut assembled = 0;
    for f in files.iter().filter(|f| {
        f.parent().is_some_and(|d| d.ends_with("ps_asm"))
            || f.extension().is_some_and(|e| e == "psh")
    }) {
        let text = String::from_utf8_lossy(&std::fs::read(f).unwrap()).into_owned();
        match engine::ps_asm::assemble(&text, "fuzz.psh") {
            Ok(program) => {
                let asm = engine::ps_asm::PsAsm {
                    program,
                    constants: [[0.5; 4]; 8],
                };
                assert!(engine::ps_asm::wgsl::translate(&asm, 6, 0x3f, None)
                    .contains("fn pixel_shader"));
                assembled += 1;
            }
            Err(e) => assert!(e.to_string().starts_with("fuzz.psh:"), "{e}"),
        }
    }
    assert!(assembled >= 4, "the example .psh files assemble");
}
