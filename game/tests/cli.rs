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
    for t in ["1e39", "2e9"] {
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
        for word in ["play", "fps", "render", "view", "--headless"] {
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
    assert!(
        render.contains("--view") && render.contains("normals"),
        "{render}"
    );
    let view = help(&["view", "--help"]);
    for flag in [
        "--time",
        "--paused",
        "--view",
        "--size",
        "--script",
        "wireframe",
    ] {
        assert!(view.contains(flag), "view help lists {flag}: {view}");
    }
    let fps = help(&["fps", "--help"]);
    for flag in ["--size", "--frames", "120"] {
        assert!(fps.contains(flag), "fps help lists {flag}: {fps}");
    }
}

/// Runs `cmd` (stdin from `input`), killing it after 20 s so a hang fails the test instead
/// of blocking it; returns its output.
fn run_bounded(mut cmd: Command, input: &[u8]) -> std::process::Output {
    use std::io::{Read, Write};
    use std::process::Stdio;
    let mut child = cmd
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    // A child that never reads its stdin must not block the test either.
    std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let mut pipes = [
        Box::new(child.stdout.take().unwrap()) as Box<dyn Read + Send>,
        Box::new(child.stderr.take().unwrap()),
    ]
    .map(|mut pipe| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            let _ = pipe.read_to_end(&mut bytes);
            bytes
        })
    })
    .into_iter();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(20);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{cmd:?} did not finish in 20 s (a hang)");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let stdout = pipes.next().unwrap().join().unwrap();
    let stderr = pipes.next().unwrap().join().unwrap();
    std::process::Output {
        status,
        stdout,
        stderr,
    }
}

/// Runs `cmd` bounded, expecting it to fail with exit code 1 and no panic; its stderr.
fn fails(cmd: Command) -> String {
    let shown = format!("{cmd:?}");
    let run = run_bounded(cmd, b"");
    let stderr = String::from_utf8_lossy(&run.stderr).into_owned();
    assert_eq!(run.status.code(), Some(1), "{shown}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

/// `game render SCENE --out OUT`.
fn render(scene: impl AsRef<std::ffi::OsStr>, out: impl AsRef<std::ffi::OsStr>) -> Command {
    let mut cmd = game();
    cmd.arg("render").arg(scene).arg("--out").arg(out);
    cmd
}

/// `game play --headless --frames 3 --size 64x36 --out OUT ARGS`.
fn play(out: &Path, args: &[&std::ffi::OsStr]) -> Command {
    let mut cmd = game();
    cmd.args([
        "play",
        "--headless",
        "--frames",
        "3",
        "--size",
        "64x36",
        "--out",
    ])
    .arg(out)
    .args(args);
    cmd
}

fn mkfifo(path: &Path) {
    let made = Command::new("mkfifo").arg(path).status().unwrap();
    assert!(made.success(), "mkfifo {}", path.display());
}

fn demo() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes/demo.ron")
}

#[test]
fn render_never_replaces_folders_fifos_devices_or_links() {
    let dir = temp_dir("dest");
    let fifo = dir.join("pipe.png");
    mkfifo(&fifo);
    let png = dir.join("real.png");
    image::RgbaImage::new(2, 2).save(&png).unwrap();
    let link = dir.join("link.png");
    std::os::unix::fs::symlink(&png, &link).unwrap();
    let notes = dir.join("notes.txt");
    std::fs::write(&notes, "my notes").unwrap();
    let with_slash = format!("{}/", dir.display());
    let below_file = format!("{}/x.png", notes.display());
    for (out, expected) in [
        (with_slash.as_str(), "names a folder, not a file"),
        (dir.to_str().unwrap(), "is an existing folder"),
        (fifo.to_str().unwrap(), "not a regular file (it is a FIFO)"),
        ("/dev/full", "not a regular file (it is a character device)"),
        (link.to_str().unwrap(), "is a symbolic link"),
        (below_file.as_str(), "notes.txt exists and is not a folder"),
    ] {
        let stderr = fails(render(demo(), out));
        assert!(
            stderr.contains(out) && stderr.contains(expected),
            "{out}: {stderr}"
        );
        assert!(!stderr.contains("Not a directory"), "{stderr}");
    }
    assert!(std::fs::symlink_metadata(&link).unwrap().is_symlink());
    assert_eq!(
        image::open(&png).unwrap().width(),
        2,
        "the target is untouched"
    );
    assert_eq!(std::fs::read_to_string(&notes).unwrap(), "my notes");
    let entries = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(entries, 4, "nothing was written beside them");
}

#[test]
fn render_to_stdout_writes_the_png_there() {
    if let Err(e) = engine::Renderer::headless() {
        panic!("no GPU adapter: {e}. Install mesa-vulkan-drivers (see README).");
    }
    for out in ["-", "/dev/stdout"] {
        let mut cmd = render(demo(), out);
        cmd.args(["--size", "16x12"]);
        let run = run_bounded(cmd, b"");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(run.status.success(), "{out}: {stderr}");
        let img = image::load_from_memory(&run.stdout).unwrap();
        assert_eq!((img.width(), img.height()), (16, 12));
        assert!(stderr.contains("standard output"), "{stderr}");
    }
    assert!(std::fs::symlink_metadata("/dev/stdout")
        .unwrap()
        .is_symlink());
}

#[test]
fn inputs_that_are_not_regular_files_are_refused_without_hanging() {
    let dir = temp_dir("inputs");
    let fifo = dir.join("pipe");
    mkfifo(&fifo);
    let out = dir.join("out.png");
    for scene in [fifo.as_path(), Path::new("/dev/zero"), dir.as_path()] {
        let stderr = fails(render(scene, &out));
        assert!(
            stderr.contains(&*scene.to_string_lossy()) && stderr.contains("not a regular file"),
            "{stderr}"
        );
    }
    for (name, object) in [
        ("wgsl.ron", "mesh: Cube(size: 1.0), program: Wgsl(\"pipe\")"),
        ("gltf.ron", "mesh: Gltf(path: \"pipe\")"),
    ] {
        let scene = dir.join(name);
        std::fs::write(&scene, format!("(\n  objects: [({object})],\n)\n")).unwrap();
        let stderr = fails(render(&scene, &out));
        assert!(
            stderr.contains(&format!("{name}:2:")) && stderr.contains("not a regular file"),
            "{stderr}"
        );
    }
    for script in [fifo.as_path(), Path::new("/dev/zero")] {
        let stderr = fails(play(
            &dir.join("play"),
            &["--script".as_ref(), script.as_ref()],
        ));
        assert!(stderr.contains("not a regular file"), "{stderr}");
    }
    assert!(!out.exists());
}

#[test]
fn scene_size_zero_is_a_located_error() {
    let dir = temp_dir("size0");
    let scene = dir.join("zero.ron");
    std::fs::write(&scene, "(\n  size: (0, 0),\n)\n").unwrap();
    let out = dir.join("out.png");
    let stderr = fails(render(&scene, &out));
    assert!(
        stderr.contains("zero.ron:2:") && stderr.contains("field `size`"),
        "{stderr}"
    );
    assert!(!out.exists());
}

#[test]
fn play_out_must_be_a_folder_and_screenshots_every_zero_is_refused() {
    let dir = temp_dir("playout");
    let file = dir.join("state");
    std::fs::write(&file, "x").unwrap();
    let fifo = dir.join("pipe");
    mkfifo(&fifo);
    for out in [&file, &fifo] {
        let stderr = fails(play(out, &[]));
        assert!(
            stderr.contains("exists and is not a folder") && !stderr.contains("File exists"),
            "{stderr}"
        );
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
    let stderr = arg_error(&["play", "--headless", "--screenshot-every", "0"]);
    assert!(
        stderr.contains("--screenshot-every") && stderr.contains("leave it out"),
        "{stderr}"
    );
}

#[test]
fn scripts_with_trailing_words_are_errors_and_stdin_scripts_play() {
    let dir = temp_dir("script");
    let script = dir.join("junk.txt");
    std::fs::write(&script, "\u{feff}1 key_down Space\n2 key_up Space now\n").unwrap();
    let out = dir.join("play");
    let stderr = fails(play(&out, &["--script".as_ref(), script.as_ref()]));
    assert!(
        stderr.contains("junk.txt:2:") && stderr.contains("unexpected `now`"),
        "{stderr}"
    );
    let cmd = play(&out, &["--script".as_ref(), "-".as_ref()]);
    let run = run_bounded(cmd, b"\xef\xbb\xbf1 key_down Space\n2 key_up Space\n");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(out.join("state.txt").is_file());
}

/// A Ripple.vsh render writes alpha (1 - cos) / 2: opaque by default, kept with
/// `--keep-alpha`.
#[test]
fn render_writes_opaque_pngs_unless_asked_to_keep_alpha() {
    if let Err(e) = engine::Renderer::headless() {
        panic!("no GPU adapter: {e}. Install mesa-vulkan-drivers (see README).");
    }
    let ripple = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes/ripple.ron");
    for keep in [false, true] {
        let mut cmd = render(&ripple, "-");
        cmd.args(["--size", "32x24"]);
        if keep {
            cmd.arg("--keep-alpha");
        }
        let run = run_bounded(cmd, b"");
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let img = image::load_from_memory(&run.stdout).unwrap().to_rgba8();
        let translucent = img.pixels().filter(|p| p.0[3] < 255).count();
        if keep {
            assert!(translucent > 0, "--keep-alpha keeps the written alpha");
        } else {
            assert_eq!(translucent, 0, "opaque by default");
        }
    }
}
