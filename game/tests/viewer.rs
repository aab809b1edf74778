//! The scene viewer (`game view`): reload on save driven headless in a temp folder (an edit
//! of the scene file or of a texture it uses reloads within a second; a broken edit keeps
//! the last good frame, bit for bit, and names file:line:column), the render-error
//! fallback, and the viewer window under Xvfb (opens, reloads once, quits on a scripted
//! Esc).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use engine::app::{Game, Input, Step};
use engine::audio::Audio;
use engine::{DebugView, Renderer};
use game::viewer::{ViewOptions, Viewer};

mod common;
use common::KillOnDrop;

/// How long a test waits for a reload before it fails (the issue asks for one second; the
/// wait is longer so that a loaded CI machine reports the latency instead of timing out).
const PATIENCE: Duration = Duration::from_secs(5);

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("engine-viewer-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A textured quad on a coloured background; `clear` is the third line of the file.
fn scene_text(clear: &str) -> String {
    format!(
        "(\n    size: (64, 48),\n    clear_color: {clear},\n    \
         states: (lighting: false, cull_mode: None),\n    \
         camera: LookAt(eye: (0.0, 0.0, -4.0), target: (0.0, 0.0, 0.0), fov_y_deg: 60.0),\n    \
         objects: [(\n        mesh: Vertices(\n            \
         positions: [(-1.0, -1.0, 0.0), (-1.0, 1.0, 0.0), (1.0, -1.0, 0.0), (1.0, 1.0, 0.0)],\n            \
         texcoords: [(0.0, 1.0), (0.0, 0.0), (1.0, 1.0), (1.0, 0.0)],\n            \
         topology: TriangleStrip,\n        ),\n        \
         textures: [(path: \"tex.png\")],\n    )],\n)\n"
    )
}

fn write_texture(path: &Path, rgb: [u8; 3]) {
    let image = image::RgbaImage::from_pixel(4, 4, image::Rgba([rgb[0], rgb[1], rgb[2], 255]));
    // Written next to the target and renamed over it, as editors save.
    let tmp = path.with_extension("tmp.png");
    image.save(&tmp).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

/// Runs one viewer step (no input).
fn step(viewer: &mut Viewer, n: u64) {
    let input = Input::default();
    let mut audio = Audio::silent();
    let mut step = Step {
        input: &input,
        dt: 1.0 / 60.0,
        step: n,
        audio: &mut audio,
        quit: false,
    };
    viewer.update(&mut step);
}

/// Steps the viewer until `done` holds; returns how long that took (fails after
/// [`PATIENCE`]).
fn step_until(viewer: &mut Viewer, what: &str, done: impl Fn(&Viewer) -> bool) -> Duration {
    let start = Instant::now();
    let mut n = 0;
    while !done(viewer) {
        assert!(start.elapsed() < PATIENCE, "no {what} within {PATIENCE:?}");
        step(viewer, n);
        n += 1;
        std::thread::sleep(Duration::from_millis(10));
    }
    start.elapsed()
}

fn frame(renderer: &mut Renderer, viewer: &Viewer) -> image::RgbaImage {
    renderer
        .render_view(viewer.scene(), 64, 48, viewer.debug_view())
        .unwrap()
}

fn centre_and_corner(image: &image::RgbaImage) -> ([u8; 4], [u8; 4]) {
    (image.get_pixel(32, 24).0, image.get_pixel(1, 1).0)
}

#[test]
fn edits_reload_and_a_broken_edit_keeps_the_last_good_frame() {
    let dir = temp_dir("reload");
    let scene = dir.join("scene.ron");
    std::fs::write(&scene, scene_text("(0.0, 0.0, 1.0, 1.0)")).unwrap();
    write_texture(&dir.join("tex.png"), [255, 0, 0]);
    let mut viewer = Viewer::open(&scene, ViewOptions::default()).unwrap();
    assert_eq!(viewer.files().len(), 2, "{:?}", viewer.files());
    let mut renderer = Renderer::headless().unwrap();
    let first = frame(&mut renderer, &viewer);
    assert_eq!(
        centre_and_corner(&first),
        ([255, 0, 0, 255], [0, 0, 255, 255])
    );

    // 1. the scene file: a new clear colour
    std::fs::write(&scene, scene_text("(0.0, 1.0, 0.0, 1.0)")).unwrap();
    let took = step_until(&mut viewer, "reload", |v| v.reloads() == 1);
    println!("scene edit reloaded after {took:?}");
    assert!(took < Duration::from_secs(1), "reloaded after {took:?}");
    let good = frame(&mut renderer, &viewer);
    assert_eq!(
        centre_and_corner(&good),
        ([255, 0, 0, 255], [0, 255, 0, 255])
    );

    // 2. a broken edit: the error names file:line:column, the frame stays bit-identical
    std::fs::write(&scene, scene_text("(0.0, \"green\", 0.0, 1.0)")).unwrap();
    let took = step_until(&mut viewer, "error", |v| v.error().is_some());
    println!("broken edit reported after {took:?}");
    assert!(took < Duration::from_secs(1), "reported after {took:?}");
    let error = viewer.error().unwrap().to_string();
    let at = format!("{}:3:", scene.display());
    assert!(error.contains(&at), "`{error}` names {at}");
    assert!(error.contains("clear_color"), "`{error}` names the field");
    assert_eq!(viewer.reloads(), 1);
    assert!(
        frame(&mut renderer, &viewer) == good,
        "the last good frame stays"
    );
    let mut text = engine::overlay::OverlayText::default();
    viewer.overlay(&mut text, (640, 360));
    let shown: String = text.lines.iter().map(|l| l.text.as_str()).collect();
    assert!(
        shown.contains("scene.ron:3:"),
        "the overlay shows it: {shown}"
    );

    // 3. fixed, saved by rename: the error is gone
    let tmp = dir.join("scene.ron.tmp");
    std::fs::write(&tmp, scene_text("(1.0, 1.0, 0.0, 1.0)")).unwrap();
    std::fs::rename(&tmp, &scene).unwrap();
    step_until(&mut viewer, "reload", |v| v.reloads() == 2);
    assert_eq!(viewer.error(), None);
    let fixed = frame(&mut renderer, &viewer);
    assert_eq!(centre_and_corner(&fixed).1, [255, 255, 0, 255]);

    // 4. a file the scene refers to: the texture
    write_texture(&dir.join("tex.png"), [0, 0, 255]);
    let took = step_until(&mut viewer, "reload", |v| v.reloads() == 3);
    println!("texture edit reloaded after {took:?}");
    assert!(took < Duration::from_secs(1), "reloaded after {took:?}");
    let retextured = frame(&mut renderer, &viewer);
    assert_eq!(centre_and_corner(&retextured).0, [0, 0, 255, 255]);

    // 5. a reference to a file that does not exist yet: an error; creating the file (the
    // scene file untouched) reloads
    let text = scene_text("(1.0, 1.0, 0.0, 1.0)").replace("tex.png", "new.png");
    std::fs::write(&scene, text).unwrap();
    step_until(&mut viewer, "error", |v| v.error().is_some());
    assert!(
        viewer.error().unwrap().contains("new.png"),
        "{:?}",
        viewer.error()
    );
    write_texture(&dir.join("new.png"), [0, 255, 0]);
    step_until(&mut viewer, "reload", |v| v.reloads() == 4);
    assert_eq!(viewer.error(), None);
    let created = frame(&mut renderer, &viewer);
    assert_eq!(centre_and_corner(&created).0, [0, 255, 0, 255]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_scene_camera_is_shown_exactly_until_it_is_moved() {
    let dir = temp_dir("camera");
    let scene = dir.join("scene.ron");
    // rolled 90 degrees (up along +x) and looking straight down: neither is a yaw/pitch
    let text = scene_text("(0.0, 0.0, 1.0, 1.0)").replace(
        "camera: LookAt(eye: (0.0, 0.0, -4.0), target: (0.0, 0.0, 0.0), fov_y_deg: 60.0)",
        "camera: LookAt(eye: (0.0, 4.0, 0.0), target: (0.0, 0.0, 0.0), up: (1.0, 0.0, 0.0), fov_y_deg: 60.0)",
    );
    std::fs::write(&scene, text).unwrap();
    write_texture(&dir.join("tex.png"), [255, 0, 0]);
    let file_camera = engine::Camera::active(&engine::load_scene_file(&scene).unwrap().scene.world);
    let mut viewer = Viewer::open(&scene, ViewOptions::default()).unwrap();
    step(&mut viewer, 0);
    let shown = engine::Camera::active(&viewer.scene().world);
    assert_eq!(shown, file_camera, "not moved: the file's camera as it is");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_scene_that_fails_to_render_after_a_reload_falls_back_to_the_last_good_one() {
    let dir = temp_dir("fallback");
    let scene = dir.join("scene.ron");
    std::fs::write(&scene, scene_text("(0.0, 0.0, 1.0, 1.0)")).unwrap();
    write_texture(&dir.join("tex.png"), [255, 0, 0]);
    let mut viewer = Viewer::open(&scene, ViewOptions::default()).unwrap();
    let failure = engine::RenderError::Internal("a test failure");
    assert!(
        !viewer.frame_failed(&failure),
        "the first scene has nothing to fall back to"
    );
    std::fs::write(&scene, scene_text("(0.0, 1.0, 0.0, 1.0)")).unwrap();
    viewer.reload();
    assert_eq!(viewer.scene().clear_color.y, 1.0);
    assert!(viewer.frame_failed(&failure));
    assert_eq!(
        viewer.scene().clear_color.z,
        1.0,
        "the scene before it is back"
    );
    assert!(viewer.error().unwrap().contains("a test failure"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_start_options_set_the_clock_and_the_view() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes/water.ron");
    let options = ViewOptions {
        time: Some(3.5),
        view: DebugView::Normals,
        paused: true,
    };
    let mut viewer = Viewer::open(&path, options).unwrap();
    step(&mut viewer, 0);
    assert_eq!(viewer.time(), 3.5, "paused: the clock stands");
    assert_eq!(viewer.scene().time.seconds, 3.5);
    assert_eq!(viewer.debug_view(), DebugView::Normals);
    assert_eq!(viewer.files().len(), 1, "water.ron reads no other file");
    let bad = Viewer::open(dir_that_does_not_exist(), ViewOptions::default());
    assert!(bad.is_err());
}

fn dir_that_does_not_exist() -> PathBuf {
    std::env::temp_dir().join("engine-viewer-missing/none.ron")
}

/// Reads `child`'s standard output line by line on a thread.
fn lines_of(child: &mut std::process::Child) -> std::sync::mpsc::Receiver<String> {
    use std::io::BufRead;
    let out = child.stdout.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(out).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

/// Waits for a line containing `what` (all lines seen go into `seen`).
fn wait_line(rx: &std::sync::mpsc::Receiver<String>, what: &str, seen: &mut Vec<String>) {
    let deadline = Instant::now() + Duration::from_secs(60);
    while !seen.iter().any(|l| l.contains(what)) {
        let left = deadline.saturating_duration_since(Instant::now());
        match rx.recv_timeout(left) {
            Ok(line) => seen.push(line),
            Err(_) => panic!("no `{what}` line; stdout so far: {seen:?}"),
        }
    }
}

#[test]
fn the_viewer_window_opens_reloads_once_and_quits_on_a_scripted_escape() {
    let Some(xvfb) = common::Xvfb::start(240, "800x600x24") else {
        return;
    };
    let dir = temp_dir("xvfb");
    let scene = dir.join("scene.ron");
    std::fs::write(&scene, scene_text("(0.0, 0.0, 1.0, 1.0)")).unwrap();
    write_texture(&dir.join("tex.png"), [255, 0, 0]);
    // Esc after 20 s of steps: time to open, reload and show the reloaded scene.
    std::fs::write(dir.join("esc.txt"), "1200 key_down Escape\n").unwrap();
    let mut viewer = KillOnDrop(
        Command::new(env!("CARGO_BIN_EXE_game"))
            .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join(".."))
            .arg("view")
            .arg(&scene)
            .arg("--script")
            .arg(dir.join("esc.txt"))
            .env("DISPLAY", &xvfb.display)
            .env_remove("WAYLAND_DISPLAY")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap(),
    );
    let rx = lines_of(&mut viewer.0);
    let mut seen = Vec::new();
    wait_line(&rx, "viewing", &mut seen);
    std::thread::sleep(Duration::from_millis(500));
    std::fs::write(&scene, scene_text("(0.0, 1.0, 0.0, 1.0)")).unwrap();
    wait_line(&rx, "reloaded", &mut seen);
    let status = viewer.0.wait().unwrap();
    let mut stderr = String::new();
    if let Some(mut e) = viewer.0.stderr.take() {
        use std::io::Read;
        let _ = e.read_to_string(&mut stderr);
    }
    // the reader thread ends at end of file: everything it read arrives before that
    while let Ok(line) = rx.recv_timeout(Duration::from_secs(10)) {
        seen.push(line);
    }
    println!("{}", seen.join("\n"));
    assert!(status.success(), "stdout: {seen:?}\nstderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let last = seen.last().cloned().unwrap_or_default();
    assert!(
        last.contains("in 1201 steps; 1 reloads"),
        "quit on the scripted Esc after one reload: {seen:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The file names (not folders) `scene` depends on, as `LoadedScene::files` lists them.
fn watched(scene: &str) -> Vec<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/scenes")
        .join(scene);
    let loaded = engine::load_scene_file(&path).unwrap();
    assert_eq!(loaded.files[0], path, "the scene file comes first");
    loaded
        .files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect()
}

#[test]
fn the_watched_files_are_the_scene_and_every_file_it_reads() {
    assert_eq!(watched("water.ron"), ["water.ron"]);
    // textures, each once though two objects use them
    assert_eq!(
        watched("psh_dot3.ron")[1..]
            .iter()
            .filter(|f| f.ends_with(".png"))
            .count(),
        2
    );
    assert!(watched("psh_dot3.ron").iter().any(|f| f.ends_with(".psh")));
    assert!(watched("ripple_vsh.ron")
        .iter()
        .any(|f| f.ends_with(".vsh")));
    // a glTF scene: the glTF and the image it refers to (its buffer is a data: URI)
    assert_eq!(
        watched("gltf_scene.ron"),
        ["gltf_scene.ron", "lit_scene.gltf", "bricks.png"]
    );
}
