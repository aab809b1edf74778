//! The `render` subcommand end to end: bad input exits non-zero without writing; output
//! never replaces a file that is not a PNG.

use std::path::Path;
use std::process::Command;

fn game() -> Command {
    Command::new(env!("CARGO_BIN_EXE_game"))
}

fn temp_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("engine-cli-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn bad_scene_exits_non_zero_and_writes_nothing() {
    let dir = temp_dir("bad");
    let scene = dir.join("bad.ron");
    std::fs::write(&scene, "(\n  lights: [(range: -3.0)],\n)\n").unwrap();
    let out = dir.join("out.png");
    let run = game()
        .arg("render")
        .arg(&scene)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("bad.ron:2:") && stderr.contains("lights[0].range"),
        "{stderr}"
    );
    assert!(!out.exists(), "no PNG may be written for a bad scene");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn good_scene_renders_and_never_replaces_a_non_png() {
    if let Err(e) = engine::Renderer::headless() {
        panic!("no GPU adapter: {e}. Install mesa-vulkan-drivers (see README).");
    }
    let dir = temp_dir("ok");
    let out = dir.join("demo.png");
    let demo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes/demo.ron");
    let run = game()
        .arg("render")
        .arg(&demo)
        .arg("--out")
        .arg(&out)
        .args(["--size", "64x48"])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (64, 48));

    let notes = dir.join("notes.txt");
    std::fs::write(&notes, "my notes").unwrap();
    let run = game()
        .arg("render")
        .arg(&demo)
        .arg("--out")
        .arg(&notes)
        .output()
        .unwrap();
    assert!(!run.status.success());
    assert_eq!(std::fs::read_to_string(&notes).unwrap(), "my notes");

    let run = game()
        .arg("render")
        .arg(&demo)
        .arg("--out")
        .arg(&out)
        .args(["--size", "0x10"])
        .output()
        .unwrap();
    assert!(!run.status.success());
    assert!(!String::from_utf8_lossy(&run.stderr).contains("panicked"));
}
