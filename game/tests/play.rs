//! The game played end to end: headless scripted play (deterministic, checks the game state
//! and a golden screenshot), both levels, input errors, and the windowed game under Xvfb.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

fn game() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_game"));
    c.current_dir(root());
    c
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("engine-play-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn state(out: &Path) -> std::collections::HashMap<String, String> {
    let text = std::fs::read_to_string(out.join("state.txt")).unwrap();
    text.split_whitespace()
        .filter_map(|kv| kv.split_once('='))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn play_headless(out: &Path, extra: &[&str]) -> std::process::Output {
    let run = game()
        .args(["play", "--headless", "--size", "640x360", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    run
}

#[test]
fn scripted_headless_play_guides_a_boat_deterministically() {
    let script = root().join("game/tests/scripts/guide.txt");
    let args = [
        "--frames",
        "1000",
        "--screenshot-every",
        "500",
        "--script",
        script.to_str().unwrap(),
    ];
    let (a, b) = (temp_dir("a"), temp_dir("b"));
    for out in [&a, &b] {
        let run = play_headless(out, &args);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
    }
    let s = state(&a);
    println!("state: {s:?}");
    assert_eq!(s["steps"], "1000");
    assert!(
        s["saved"].parse::<u32>().unwrap() >= 1,
        "a boat made it home"
    );
    assert!(
        s["guided"].parse::<u32>().unwrap() >= 1,
        "it was guided by the beam"
    );
    assert!(
        s["ripples"].parse::<u32>().unwrap() >= 1,
        "the stone started a ripple"
    );
    assert_eq!(s["score"], s["saved"]);
    // Same script, same seed: byte-identical state and screenshots.
    assert_eq!(
        std::fs::read(a.join("state.txt")).unwrap(),
        std::fs::read(b.join("state.txt")).unwrap()
    );
    for shot in ["frame-00500.png", "frame-01000.png"] {
        assert_eq!(
            std::fs::read(a.join(shot)).unwrap(),
            std::fs::read(b.join(shot)).unwrap(),
            "{shot} differs between runs"
        );
    }
    let image = image::open(a.join("frame-00500.png")).unwrap().to_rgba8();
    let golden = root().join("tests/golden/game-level1-00500.png");
    let tolerance = engine::golden::Tolerance::with_outlier_fraction(2, 0.002, 640, 360);
    let report =
        engine::golden::check(&image, &golden, tolerance).unwrap_or_else(|e| panic!("{e}"));
    println!("{report}");
}

#[test]
fn the_p_key_draws_the_sea_with_the_assembly_pair() {
    let script = root().join("game/tests/scripts/asm_sea.txt");
    let out = temp_dir("asm-sea");
    let args = [
        "--frames",
        "300",
        "--screenshot-every",
        "300",
        "--script",
        script.to_str().unwrap(),
    ];
    let run = play_headless(&out, &args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let image = image::open(out.join("frame-00300.png")).unwrap().to_rgba8();
    let golden = root().join("tests/golden/game-level1-asm-sea.png");
    let tolerance = engine::golden::Tolerance::with_outlier_fraction(2, 0.002, 640, 360);
    let report =
        engine::golden::check(&image, &golden, tolerance).unwrap_or_else(|e| panic!("{e}"));
    println!("{report}");
    // the engine's water at the same step differs
    let plain = temp_dir("plain-sea");
    let run = play_headless(&plain, &args[..4]);
    assert!(run.status.success());
    let water = image::open(plain.join("frame-00300.png"))
        .unwrap()
        .to_rgba8();
    let differing = image
        .pixels()
        .zip(water.pixels())
        .filter(|(a, b)| a.0.iter().zip(b.0).any(|(x, y)| x.abs_diff(y) > 8))
        .count();
    assert!(
        differing > 20_000,
        "only {differing} pixels differ from the engine's water"
    );
}

/// Plays headless with `args` into a fresh `name` directory and checks the frame of step
/// `frame` against `golden` (the game's golden tolerance).
fn frame_matches_golden(name: &str, args: &[&str], frame: u32, golden: &str) {
    let out = temp_dir(name);
    let run = play_headless(&out, args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let image = image::open(out.join(format!("frame-{frame:05}.png")))
        .unwrap()
        .to_rgba8();
    let tolerance = engine::golden::Tolerance::with_outlier_fraction(2, 0.002, 640, 360);
    let report = engine::golden::check(&image, root().join(golden), tolerance)
        .unwrap_or_else(|e| panic!("{e}"));
    println!("{report}");
}

/// The cove at step 300 with the engine's water: the three coloured spots and the beam
/// cast the boats' and rocks' shadows on the sea (shadow maps).
#[test]
fn the_cove_matches_its_golden_with_the_spots_shadows() {
    let args = [
        "--level",
        "2",
        "--frames",
        "300",
        "--screenshot-every",
        "300",
    ];
    frame_matches_golden("cove", &args, 300, "tests/golden/game-level2-00300.png");
}

/// The cove's assembly sea: the same registered pair with the level's warm glow as the
/// water's pixel constant c0 (`ShaderConstants::set_pixel`).
#[test]
fn the_p_key_in_the_cove_draws_the_pair_with_the_coves_glow() {
    let script = root().join("game/tests/scripts/asm_sea.txt");
    let args = [
        "--level",
        "2",
        "--frames",
        "300",
        "--screenshot-every",
        "300",
        "--script",
        script.to_str().unwrap(),
    ];
    frame_matches_golden(
        "asm-sea-cove",
        &args,
        300,
        "tests/golden/game-level2-asm-sea.png",
    );
}

#[test]
fn the_screenshot_key_writes_a_png_and_says_where() {
    let out = temp_dir("shot");
    let script = out.join("shot.txt");
    std::fs::write(&script, "30 key_down F12\n31 key_up F12\n40 key_down F12\n").unwrap();
    let run = play_headless(
        &out,
        &["--frames", "60", "--script", script.to_str().unwrap()],
    );
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stdout = String::from_utf8_lossy(&run.stdout);
    for n in ["0000", "0001"] {
        let path = out.join(format!("screenshot-{n}.png"));
        assert!(stdout.contains(&path.display().to_string()), "{stdout}");
        let img = image::open(&path).unwrap();
        assert_eq!((img.width(), img.height()), (640, 360));
    }
}

#[test]
fn level_two_plays_and_the_night_can_end() {
    let out = temp_dir("level2");
    // No input: boats wander unguided onto rocks or out to sea; three losses end the night.
    let run = play_headless(&out, &["--level", "2", "--frames", "5400", "--seed", "3"]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let s = state(&out);
    println!("state: {s:?}");
    assert_eq!(s["level"], "2");
    assert!(s["spawned"].parse::<u32>().unwrap() >= 3);
    assert!(
        s["lost"].parse::<u32>().unwrap() >= 1,
        "unguided boats are lost"
    );
}

#[test]
fn bad_scripts_and_options_are_clear_errors() {
    let out = temp_dir("bad");
    let script = out.join("bad.txt");
    std::fs::write(&script, "1 key_down Space\n2 dance wildly\n").unwrap();
    let run = play_headless(&out, &["--script", script.to_str().unwrap()]);
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("bad.txt:2:") && stderr.contains("dance"),
        "{stderr}"
    );
    let run = play_headless(&out, &["--level", "7"]);
    assert!(!run.status.success());
    assert!(String::from_utf8_lossy(&run.stderr).contains("--level"));
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

#[test]
fn missing_or_broken_assets_are_clear_errors() {
    let dir = temp_dir("assets");
    let assets = dir.join("assets");
    copy_dir(&root().join("assets"), &assets);
    std::fs::remove_file(assets.join("fonts/font5x7.png")).unwrap();
    let run = play_headless(
        &dir,
        &["--assets", assets.to_str().unwrap(), "--frames", "5"],
    );
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("font5x7.png"), "{stderr}");
    std::fs::copy(
        root().join("assets/fonts/font5x7.png"),
        assets.join("fonts/font5x7.png"),
    )
    .unwrap();
    std::fs::write(assets.join("audio/bell.wav"), b"RIFF....WAVEjunk").unwrap();
    let run = play_headless(
        &dir,
        &["--assets", assets.to_str().unwrap(), "--frames", "5"],
    );
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("bell.wav") && stderr.contains("not a playable sound"),
        "{stderr}"
    );
    std::fs::copy(
        root().join("assets/audio/bell.wav"),
        assets.join("audio/bell.wav"),
    )
    .unwrap();
    let glb = std::fs::read(assets.join("meshes/boat.glb")).unwrap();
    std::fs::write(assets.join("meshes/boat.glb"), &glb[..glb.len() / 2]).unwrap();
    let run = play_headless(
        &dir,
        &["--assets", assets.to_str().unwrap(), "--frames", "5"],
    );
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("boat.glb"), "{stderr}");
}

#[test]
fn without_a_display_the_game_says_how_to_play_headless() {
    let run = game()
        .arg("play")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("--headless"), "{stderr}");
}

#[test]
fn windowed_game_under_xvfb_renders_and_quits_on_scripted_escape() {
    let Some(xvfb) = common::Xvfb::start(40, "1280x720x24") else {
        return;
    };
    let dir = temp_dir("xvfb");
    let script = dir.join("esc.txt");
    std::fs::write(&script, "90 key_down Escape\n").unwrap();
    let run = game()
        .args(["play", "--size", "640x360", "--script"])
        .arg(&script)
        .env("DISPLAY", &xvfb.display)
        .env_remove("WAYLAND_DISPLAY")
        .output();
    drop(xvfb);
    let run = run.unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "stdout: {stdout}\nstderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let frames: u64 = stdout
        .split("rendered ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or(0);
    println!("{stdout}");
    assert!(frames > 0, "frames were rendered: {stdout}");
    assert!(
        stdout.contains("in 91 steps"),
        "quit on the scripted Esc: {stdout}"
    );
}
