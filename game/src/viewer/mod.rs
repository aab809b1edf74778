//! `game view SCENE.ron`: a live window on a scene file for people writing scenes and games.
//!
//! - The scene is shown from its own camera; `C` toggles an orbit and a fly camera (mouse
//!   drag turns, the wheel zooms or sets the speed, WASD / QE move), `Home` goes back to
//!   the scene's camera.
//! - Animated scenes run on the scene clock: `Space` pauses, `Left` / `Right` scrub it
//!   ([`SCRUB_RATE`] seconds per second), `--time` sets where it starts.
//! - The scene file and every file it refers to are watched ([`watch::FileWatch`]); a
//!   change reloads the scene. A broken edit never closes the window: the last good scene
//!   stays on screen and the error (`file:line:column: field: message`) is drawn in the
//!   overlay until the files load again. A scene that loads but fails to render (a WGSL
//!   program the device rejects) is treated the same way.
//! - `0`..`5` pick a debug view ([`DebugView::TABLE`]), `V` cycles them, `T` lists the
//!   frame's render-graph passes with their GPU times (where timestamp queries exist),
//!   `L` switches per-vertex and per-pixel lighting, `F1` shows the keys. The engine's own
//!   keys still work: F12 screenshot, F3 frame time, Esc quits.

pub mod orbit;
pub mod overlay;
pub mod watch;

use std::path::{Path, PathBuf};

use engine::app::{Game, Key, Step};
use engine::overlay::OverlayText;
use engine::render::FrameStats;
use engine::scene::{LoadedScene, Scene};
use engine::{Camera, DebugView, LightingMode, RenderError, RenderTarget};

use orbit::{CameraMode, ViewCamera};
use watch::FileWatch;

/// Scene seconds per second while `Left` or `Right` is held.
pub const SCRUB_RATE: f64 = 2.0;

/// How the viewer starts.
#[derive(Clone, Copy, Debug, Default)]
pub struct ViewOptions {
    /// Scene time to start at, seconds (None: the scene's own).
    pub time: Option<f64>,
    /// The debug view to start with.
    pub view: DebugView,
    /// Start with the clock paused.
    pub paused: bool,
}

/// The frame's passes as the overlay lists them: name and GPU milliseconds when timed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PassList {
    /// Pass names in the order they ran.
    pub names: Vec<&'static str>,
    /// GPU milliseconds per pass (empty when the frame was not timed or the device has no
    /// timestamp queries).
    pub gpu_ms: Vec<f64>,
    /// Whether the frame was asked to time its passes.
    pub timed: bool,
}

/// What one load of the scene file gives the viewer.
struct Shown {
    scene: Scene,
    /// The scene file's own camera (what `Home` goes back to).
    scene_camera: Camera,
    warnings: Vec<String>,
    /// The scene file's `size`, if it gives one.
    size: Option<(u32, u32)>,
}

/// The viewer, as a [`Game`] the engine's app loop runs (windowed or headless).
pub struct Viewer {
    path: PathBuf,
    shown: Shown,
    /// The last scene that rendered, kept after a reload until the new one rendered once.
    previous: Option<Shown>,
    camera: ViewCamera,
    watch: Option<FileWatch>,
    /// Watched files (the scene file first).
    files: Vec<PathBuf>,
    /// The last load's or render's error (shown until a reload succeeds).
    error: Option<String>,
    /// Problems of the viewer itself (a folder that cannot be watched).
    notes: Vec<String>,
    reloads: u64,
    time: f64,
    paused: bool,
    view: DebugView,
    show_passes: bool,
    show_help: bool,
    passes: PassList,
    /// The lighting mode chosen with `L` (kept across reloads; None: the scene's).
    lighting: Option<LightingMode>,
    /// Lines printed on standard output as things happen (reloads, errors), for logs and
    /// the tests that drive a viewer process.
    log: bool,
}

/// The camera a scene without one is shown from: 10 units before the origin, looking at it.
fn fallback_camera() -> Camera {
    Camera::look_at_perspective(
        engine::glam::Vec3::new(0.0, 3.0, -10.0),
        engine::glam::Vec3::ZERO,
        engine::glam::Vec3::Y,
        std::f32::consts::FRAC_PI_4,
        0.1,
        1000.0,
    )
}

/// What the viewer keeps of a loaded scene (a scene without a camera gets
/// [`fallback_camera`]).
fn shown(loaded: LoadedScene) -> Shown {
    let LoadedScene {
        mut scene,
        warnings,
        size,
        ..
    } = loaded;
    let scene_camera = Camera::active(&scene.world).unwrap_or_else(|| {
        scene.world.spawn((fallback_camera(),));
        fallback_camera()
    });
    Shown {
        scene,
        scene_camera,
        warnings: warnings.iter().map(|w| w.to_string()).collect(),
        size,
    }
}

impl Viewer {
    /// Loads `path` and starts watching it and what it refers to. A scene that does not
    /// load is an error here (there is no last good scene yet to show).
    pub fn open(path: impl AsRef<Path>, options: ViewOptions) -> Result<Self, String> {
        let path = path.as_ref().to_path_buf();
        let (loaded, files) = engine::load_scene_file_tracked(&path);
        let shown = shown(loaded.map_err(|e| e.to_string())?);
        let time = match options.time {
            Some(t) => engine::scene::Time::check_seconds(t).map_err(|e| e.to_string())?,
            None => shown.scene.time.seconds,
        };
        let (watch, notes) = match FileWatch::new() {
            Ok(w) => (Some(w), Vec::new()),
            Err(e) => (None, vec![format!("{e}; edits are not picked up")]),
        };
        let mut viewer = Self {
            path,
            camera: ViewCamera::from_scene(&shown.scene_camera, CameraMode::Orbit),
            shown,
            previous: None,
            watch,
            files: Vec::new(),
            error: None,
            notes,
            reloads: 0,
            time,
            paused: options.paused,
            view: options.view,
            show_passes: false,
            show_help: false,
            passes: PassList::default(),
            lighting: None,
            log: false,
        };
        viewer.watch_files(files);
        viewer.apply_camera_and_time(0.0);
        Ok(viewer)
    }

    /// Prints reloads and errors on standard output from now on.
    pub fn with_log(mut self) -> Self {
        self.log = true;
        self
    }

    /// Watches `files` (the viewer's notes say which folders could not be watched).
    fn watch_files(&mut self, files: Vec<PathBuf>) {
        self.files = files;
        self.notes.retain(|n| !n.starts_with("not watched"));
        if let Some(watch) = &mut self.watch {
            for failed in watch.set_files(&self.files) {
                self.notes.push(format!("not watched: {failed}"));
            }
        }
    }

    /// Loads the scene file again: on success the new scene replaces the shown one (a
    /// camera the user moved stays where it is; otherwise the new file's camera is taken);
    /// on failure the shown scene stays and the error is kept for the overlay. Either way
    /// the files the load read, or tried to read, are watched from now on (so creating or
    /// fixing a newly referenced file reloads).
    pub fn reload(&mut self) {
        let (loaded, files) = engine::load_scene_file_tracked(&self.path);
        match loaded {
            Ok(loaded) => {
                let mut new = shown(loaded);
                if let Some(mode) = self.lighting {
                    new.scene.states.lighting_mode = mode;
                }
                if !self.camera.moved {
                    self.camera = ViewCamera::from_scene(&new.scene_camera, self.camera.mode);
                }
                let old = std::mem::replace(&mut self.shown, new);
                // Keep the last scene that rendered (not one that never got a frame).
                self.previous.get_or_insert(old);
                self.watch_files(files);
                self.apply_camera_and_time(0.0);
                self.error = None;
                self.reloads += 1;
                if self.log {
                    println!(
                        "reloaded {} ({} files watched)",
                        self.path.display(),
                        self.files.len()
                    );
                }
            }
            Err(e) => {
                let mut watched = self.files.clone();
                watched.extend(files.into_iter().filter(|f| !self.files.contains(f)));
                self.watch_files(watched);
                self.fail(e.to_string());
            }
        }
    }

    /// Keeps `message` as the error to show (and prints it once when logging).
    fn fail(&mut self, message: String) {
        if self.log && self.error.as_deref() != Some(message.as_str()) {
            println!("error: {message}");
        }
        self.error = Some(message);
    }

    /// The error the overlay shows (the last reload's), if any.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// How many reloads succeeded.
    pub fn reloads(&self) -> u64 {
        self.reloads
    }

    /// The files watched: the scene file, then each file it refers to.
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }

    /// The scene file's `size` (pixels), if it gives one.
    pub fn scene_size(&self) -> Option<(u32, u32)> {
        self.shown.size
    }

    /// The scene clock, seconds.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The camera state.
    pub fn view_camera(&self) -> &ViewCamera {
        &self.camera
    }

    /// The passes of the last frame.
    pub fn passes(&self) -> &PassList {
        &self.passes
    }

    /// Writes the viewer's camera and clock into the scene. Until the camera is moved the
    /// scene's own camera is shown as the file gives it (roll, any up vector, explicit
    /// matrices).
    fn apply_camera_and_time(&mut self, dt: f64) {
        let camera = match self.camera.moved {
            true => self.camera.camera(),
            false => self.shown.scene_camera,
        };
        let scene = &mut self.shown.scene;
        let active = scene
            .world
            .query_mut::<(engine::hecs::Entity, &mut Camera)>()
            .without::<&RenderTarget>()
            .into_iter()
            .min_by_key(|(e, _)| e.id());
        if let Some((_, c)) = active {
            *c = camera;
        }
        scene.time.seconds = self.time;
        scene.time.delta = dt;
    }

    /// The viewer's own keys.
    fn keys(&mut self, step: &Step<'_>) {
        let input = step.input;
        for c in '0'..='9' {
            if input.just_pressed(Key::Char(c)) {
                if let Some(view) = DebugView::from_key(c) {
                    self.view = view;
                }
            }
        }
        if input.just_pressed(Key::Char('V')) {
            let table = DebugView::TABLE;
            let at = table.iter().position(|i| i.view == self.view).unwrap_or(0);
            self.view = table[(at + 1) % table.len()].view;
        }
        if input.just_pressed(Key::Char('C')) {
            self.camera.mode = match self.camera.mode {
                CameraMode::Orbit => CameraMode::Fly,
                CameraMode::Fly => CameraMode::Orbit,
            };
        }
        if input.just_pressed(Key::Home) {
            self.camera = ViewCamera::from_scene(&self.shown.scene_camera, self.camera.mode);
        }
        if input.just_pressed(Key::Space) {
            self.paused = !self.paused;
        }
        if input.just_pressed(Key::Char('T')) {
            self.show_passes = !self.show_passes;
        }
        if input.just_pressed(Key::F(1)) {
            self.show_help = !self.show_help;
        }
        if input.just_pressed(Key::Char('L')) {
            let mode = match self.shown.scene.states.lighting_mode {
                LightingMode::PerVertex => LightingMode::PerPixel,
                LightingMode::PerPixel => LightingMode::PerVertex,
            };
            self.lighting = Some(mode);
            self.shown.scene.states.lighting_mode = mode;
        }
    }

    /// Advances the scene clock by one step: at 1 s/s while running, 0 while paused, and
    /// at +-[`SCRUB_RATE`] while `Right` / `Left` is held (paused or not).
    fn advance_clock(&mut self, step: &Step<'_>) -> f64 {
        let scrub = f64::from(u8::from(step.input.is_down(Key::Right)))
            - f64::from(u8::from(step.input.is_down(Key::Left)));
        let rate = match (scrub != 0.0, self.paused) {
            (true, _) => scrub * SCRUB_RATE,
            (false, true) => 0.0,
            (false, false) => 1.0,
        };
        let dt = rate * step.dt;
        let limit = engine::scene::Time::MAX_SECONDS;
        self.time = (self.time + dt).clamp(-limit, limit);
        dt
    }
}

impl Game for Viewer {
    fn update(&mut self, step: &mut Step<'_>) {
        if self.watch.as_mut().is_some_and(FileWatch::changed) {
            self.reload();
        }
        self.keys(step);
        self.camera.update(step.input, step.dt as f32);
        let dt = self.advance_clock(step);
        self.apply_camera_and_time(dt);
    }

    fn scene(&self) -> &Scene {
        &self.shown.scene
    }

    fn overlay(&self, text: &mut OverlayText, size: (u32, u32)) {
        overlay::draw(self, text, size);
    }

    fn debug_view(&self) -> DebugView {
        self.view
    }

    fn time_passes(&self) -> bool {
        self.show_passes
    }

    fn frame_done(&mut self, stats: &FrameStats) {
        // The new scene rendered: the one before it is no longer needed.
        self.previous = None;
        self.passes = PassList {
            names: stats.passes.clone(),
            gpu_ms: stats.pass_gpu_ms.clone(),
            timed: self.show_passes,
        };
    }

    fn frame_failed(&mut self, error: &RenderError) -> bool {
        let message = format!("{}: {error}", self.path.display());
        if let Some(previous) = self.previous.take() {
            // The reloaded scene does not render: back to the last one that did.
            self.shown = previous;
            self.reloads = self.reloads.saturating_sub(1);
            if !self.camera.moved {
                self.camera = ViewCamera::from_scene(&self.shown.scene_camera, self.camera.mode);
            }
            self.apply_camera_and_time(0.0);
            self.fail(message);
            return true;
        }
        if self.view != DebugView::Off {
            // The scene renders lit but not in this view: back to the lit picture.
            self.view = DebugView::Off;
            self.fail(message);
            return true;
        }
        false // nothing rendered yet, or the lit scene itself fails: the app reports it
    }
}
