//! The command line end to end: `render` (bad input exits non-zero without writing; output
//! never replaces a file that is not a PNG), argument errors (clap's, exit code 2, before
//! any file or device opens) and every command's `--help`.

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
fn time_beyond_the_scene_time_range_exits_non_zero() {
    // 1e39 is a finite f64 but an infinite f32: the frame would be blank (exit 0) before.
    let dir = temp_dir("time");
    let out = dir.join("out.png");
    let demo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes/demo.ron");
    for t in ["1e39", "2e7"] {
        let run = game()
            .arg("render")
            .arg(&demo)
            .arg("--out")
            .arg(&out)
            .args(["--time", t])
            .output()
            .unwrap();
        assert!(!run.status.success(), "--time {t}");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.contains("out of range"), "{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!out.exists(), "no PNG may be written for --time {t}");
    }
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

/// Runs `game ARGS`, expecting an argument error: exit code 2, no panic; returns stderr.
fn arg_error(args: &[&str]) -> String {
    let run = game().args(args).output().unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr).into_owned();
    assert_eq!(run.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

#[test]
fn levels_other_than_one_and_two_are_rejected_and_nothing_is_written() {
    let dir = temp_dir("level");
    let out = dir.join("play");
    // 4294967297 = 2^32 + 1 once wrapped to level 1.
    for level in ["4294967297", "3", "0", "-1", "two"] {
        let stderr = arg_error(&[
            "play",
            "--headless",
            "--frames",
            "1",
            "--out",
            out.to_str().unwrap(),
            "--level",
            level,
        ]);
        assert!(
            stderr.contains("--level") && stderr.contains(level),
            "{stderr}"
        );
        assert!(!out.exists(), "nothing may be written for --level {level}");
    }
    // Without the `play` word too.
    let stderr = arg_error(&["--headless", "--level", "4294967297"]);
    assert!(stderr.contains("--level"), "{stderr}");
}

#[test]
fn zero_or_junk_sizes_are_rejected() {
    let dir = temp_dir("size");
    let png = dir.join("out.png");
    let demo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes/demo.ron");
    for size in ["0x10", "10x0", "640", "axb", "x"] {
        let stderr = arg_error(&[
            "render",
            demo.to_str().unwrap(),
            "--out",
            png.to_str().unwrap(),
            "--size",
            size,
        ]);
        assert!(
            stderr.contains("--size") && stderr.contains(size),
            "{stderr}"
        );
        assert!(!png.exists(), "no PNG may be written for --size {size}");
    }
    let stderr = arg_error(&["play", "--headless", "--size", "0x10"]);
    assert!(stderr.contains("at least 1"), "{stderr}");
    arg_error(&["fps", "--size", "0x10"]);
}

#[test]
fn other_bad_arguments_are_clear_errors() {
    let stderr = arg_error(&["render", "a.ron", "-o", "a.png", "--time", "inf"]);
    assert!(
        stderr.contains("--time") && stderr.contains("finite"),
        "{stderr}"
    );
    let stderr = arg_error(&["render", "a.ron", "-o", "a.png", "--lighting", "flat"]);
    assert!(
        stderr.contains("per-vertex") && stderr.contains("per-pixel"),
        "{stderr}"
    );
    let stderr = arg_error(&["render", "a.ron"]);
    assert!(stderr.contains("--out"), "{stderr}");
    for frames in ["many", "-3"] {
        let stderr = arg_error(&["play", "--frames", frames]);
        assert!(stderr.contains("--frames"), "{stderr}");
    }
    let stderr = arg_error(&["fps", "--frames", "0"]);
    assert!(
        stderr.contains("--frames") && stderr.contains("at least 1"),
        "{stderr}"
    );
    let stderr = arg_error(&["play", "--levle", "2"]);
    assert!(stderr.contains("--level"), "a suggestion: {stderr}");
    arg_error(&["dance"]);
}

/// Runs `game ARGS`, expecting help on stdout and success; returns stdout.
fn help(args: &[&str]) -> String {
    let run = game().args(args).output().unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
    assert!(run.status.success(), "{args:?}: {stdout}");
    assert!(stdout.contains("Usage: game"), "{stdout}");
    stdout
}

const PLAY_FLAGS: [&str; 9] = [
    "--headless",
    "--frames",
    "--script",
    "--screenshot-every",
    "--out",
    "--size",
    "--level",
    "--seed",
    "--assets",
];

#[test]
fn every_command_has_help_listing_its_flags() {
    for args in [&["--help"][..], &["-h"], &["help"]] {
        let top = help(args);
        for word in ["play", "fps", "render", "--headless"] {
            assert!(top.contains(word), "{args:?} lists {word}: {top}");
        }
    }
    for args in [&["play", "--help"][..], &["help", "play"]] {
        let play = help(args);
        for flag in PLAY_FLAGS {
            assert!(play.contains(flag), "play help lists {flag}: {play}");
        }
        assert!(
            play.contains("960x540") && play.contains("out/play"),
            "{play}"
        );
    }
    let render = help(&["render", "--help"]);
    for flag in [
        "--lighting",
        "--time",
        "--size",
        "--out",
        "-o",
        "per-vertex",
        "per-pixel",
    ] {
        assert!(render.contains(flag), "render help lists {flag}: {render}");
    }
    let fps = help(&["fps", "--help"]);
    for flag in ["--size", "--frames", "120"] {
        assert!(fps.contains(flag), "fps help lists {flag}: {fps}");
    }
}
