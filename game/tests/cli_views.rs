//! The command line's debug views and viewer: `render --view NAME` writes the debug
//! view's golden (the same image the renderer's own test checks), a bad name is clap's
//! error, and `view` without a display says how to render headless instead.

use std::path::Path;
use std::process::Command;

fn game() -> Command {
    Command::new(env!("CARGO_BIN_EXE_game"))
}

fn temp_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("engine-cli-views-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `game render SCENE --out OUT`.
fn render(scene: impl AsRef<std::ffi::OsStr>, out: impl AsRef<std::ffi::OsStr>) -> Command {
    let mut cmd = game();
    cmd.arg("render").arg(scene).arg("--out").arg(out);
    cmd
}

fn demo() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes/demo.ron")
}

#[test]
fn render_view_writes_the_debug_views_golden() {
    let dir = temp_dir("view");
    let out = dir.join("normals.png");
    let run = render(demo(), &out)
        .args(["--view", "normals"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("(view normals)"), "{stdout}");
    // the golden of tests/tests/debug_views.rs, under its tolerance
    let golden =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/golden/view-demo-normals.png");
    let image = image::open(&out).unwrap().to_rgba8();
    let tol =
        engine::golden::Tolerance::with_outlier_fraction(2, 0.001, image.width(), image.height());
    if let Err(e) = engine::golden::compare(&image, &golden, tol, false) {
        panic!("{e}");
    }
    let bad = render(demo(), dir.join("x.png"))
        .args(["--view", "x-ray"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("normals"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn view_without_a_display_says_how_to_render_headless() {
    let run = game()
        .args(["view"])
        .arg(demo())
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("no display") && stderr.contains("render"),
        "{stderr}"
    );
}
