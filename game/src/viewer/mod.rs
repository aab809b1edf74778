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
    /// GPU milliseconds per pass (empty when the device has no timestamp queries).
    pub gpu_ms: Vec<f64>,
}

/// The viewer, as a [`Game`] the engine's app loop runs (windowed or headless).
pub struct Viewer {
    path: PathBuf,
    scene: Scene,
    /// The scene before the last reload, kept until the new one rendered once.
    previous: Option<Scene>,
    /// The scene file's own camera (what `Home` goes back to).
    scene_camera: Camera,
    camera: ViewCamera,
    watch: Option<FileWatch>,
    /// Watched files (the scene file first).
    files: Vec<PathBuf>,
    error: Option<String>,
    warnings: Vec<String>,
    reloads: u64,
    time: f64,
    paused: bool,
    view: DebugView,
    show_passes: bool,
    show_help: bool,
    passes: PassList,
    /// The lighting mode chosen with `L` (kept across reloads; None: the scene's).
    lighting: Option<LightingMode>,
    /// The scene file's `size`, if it gives one.
    size: Option<(u32, u32)>,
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

impl Viewer {
    /// Loads `path` and starts watching it and what it refers to. A scene that does not
    /// load is an error here (there is no last good scene yet to show).
    pub fn open(path: impl AsRef<Path>, options: ViewOptions) -> Result<Self, String> {
        let path = path.as_ref().to_path_buf();
        let loaded = engine::load_scene_file(&path).map_err(|e| e.to_string())?;
        let scene_camera = Camera::active(&loaded.scene.world).unwrap_or_else(fallback_camera);
        let time = match options.time {
            Some(t) => engine::scene::Time::check_seconds(t).map_err(|e| e.to_string())?,
            None => loaded.scene.time.seconds,
        };
        let (watch, error) = match FileWatch::new() {
            Ok(w) => (Some(w), None),
            Err(e) => (None, Some(format!("{e}; edits are not picked up"))),
        };
        let mut viewer = Self {
            path,
            scene: Scene::default(),
            previous: None,
            scene_camera,
            camera: ViewCamera::from_scene(&scene_camera, CameraMode::Orbit),
            watch,
            files: Vec::new(),
            error,
            warnings: Vec::new(),
            reloads: 0,
            time,
            paused: options.paused,
            view: options.view,
            show_passes: false,
            show_help: false,
            passes: PassList::default(),
            lighting: None,
            size: None,
            log: false,
        };
        viewer.install(loaded);
        Ok(viewer)
    }

    /// Prints reloads and errors on standard output from now on.
    pub fn with_log(mut self) -> Self {
        self.log = true;
        self
    }

    /// Makes `loaded` the shown scene and watches its files.
    fn install(&mut self, loaded: LoadedScene) {
        let LoadedScene {
            mut scene,
            warnings,
            files,
            size,
        } = loaded;
        self.size = size;
        if Camera::active(&scene.world).is_none() {
            scene.world.spawn((fallback_camera(),));
        }
        if let Some(mode) = self.lighting {
            scene.states.lighting_mode = mode;
        }
        self.warnings = warnings.iter().map(|w| w.to_string()).collect();
        self.files = files;
        if let Some(watch) = &mut self.watch {
            for failed in watch.set_files(&self.files) {
                self.warnings.push(format!("not watched: {failed}"));
            }
        }
        self.scene = scene;
        self.apply_camera_and_time(0.0);
    }

    /// Loads the scene file again: on success the new scene replaces the shown one (a
    /// camera the user moved stays where it is; otherwise the new file's camera is taken);
    /// on failure the shown scene stays and the error is kept for the overlay.
    pub fn reload(&mut self) {
        match engine::load_scene_file(&self.path) {
            Ok(loaded) => {
                let new_camera =
                    Camera::active(&loaded.scene.world).unwrap_or_else(fallback_camera);
                if !self.camera.moved {
                    self.camera = ViewCamera::from_scene(&new_camera, self.camera.mode);
                }
                self.scene_camera = new_camera;
                let old = std::mem::take(&mut self.scene);
                self.previous = Some(old);
                self.install(loaded);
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
                // A newly referenced file that is broken is watched too, so fixing it
                // reloads.
                if !self.files.contains(&e.file) {
                    self.files.push(e.file.clone());
                    if let Some(watch) = &mut self.watch {
                        watch.set_files(&self.files);
                    }
                }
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
        self.size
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

    /// Writes the viewer's camera and clock into the scene.
    fn apply_camera_and_time(&mut self, dt: f64) {
        let camera = self.camera.camera();
        let active = self
            .scene
            .world
            .query_mut::<(engine::hecs::Entity, &mut Camera)>()
            .without::<&RenderTarget>()
            .into_iter()
            .min_by_key(|(e, _)| e.id());
        if let Some((_, c)) = active {
            *c = camera;
        }
        self.scene.time.seconds = self.time;
        self.scene.time.delta = dt;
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
            self.camera = ViewCamera::from_scene(&self.scene_camera, self.camera.mode);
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
            let mode = match self.scene.states.lighting_mode {
                LightingMode::PerVertex => LightingMode::PerPixel,
                LightingMode::PerPixel => LightingMode::PerVertex,
            };
            self.lighting = Some(mode);
            self.scene.states.lighting_mode = mode;
        }
    }

    /// Advances the scene clock by one step: running, or scrubbed with the arrow keys.
    fn advance_clock(&mut self, step: &Step<'_>) -> f64 {
        let scrub = f64::from(u8::from(step.input.is_down(Key::Right)))
            - f64::from(u8::from(step.input.is_down(Key::Left)));
        let rate = if self.paused { 0.0 } else { 1.0 } + scrub * SCRUB_RATE;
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
        &self.scene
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
        };
    }

    fn frame_failed(&mut self, error: &RenderError) -> bool {
        let Some(previous) = self.previous.take() else {
            return false; // the first scene fails: nothing to fall back to
        };
        self.scene = previous;
        self.apply_camera_and_time(0.0);
        self.fail(format!("{}: {error}", self.path.display()));
        true
    }
}
