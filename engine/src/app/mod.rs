//! The app loop: a game implements [`Game`]; the engine runs it windowed (winit + a wgpu
//! surface) or headless (scripted input, screenshots), with a fixed-timestep update loop
//! decoupled from rendering, an overlay (the game's text, plus a frame-time readout on F3),
//! a screenshot key (F12) and Esc to quit.

pub mod input;
pub mod script;
mod window;

use std::path::{Path, PathBuf};

use crate::audio::Audio;
use crate::debug_view::DebugView;
use crate::error::RenderError;
use crate::image_io::save_png;
use crate::overlay::{Font, OverlayText};
use crate::render::FrameStats;
use crate::scene::Scene;
use crate::{FrameRequest, Renderer};

pub use input::{Input, InputEvent, Key, MouseButton};
pub use script::{Script, ScriptError};
pub use window::run_windowed;

/// What one fixed update step sees and may ask for.
pub struct Step<'a> {
    /// Input state for this step.
    pub input: &'a Input,
    /// Fixed step length, seconds.
    pub dt: f64,
    /// Step number since start.
    pub step: u64,
    /// Audio (silent when there is no device or in headless play).
    pub audio: &'a mut Audio,
    /// Set to quit after this step.
    pub quit: bool,
}

/// A game the engine can run.
pub trait Game {
    /// Advances the game by one fixed step.
    fn update(&mut self, step: &mut Step<'_>);
    /// The scene to draw now.
    fn scene(&self) -> &Scene;
    /// The game's overlay text for a target of `size` pixels.
    fn overlay(&self, text: &mut OverlayText, size: (u32, u32));
    /// What frames show: the lit picture (the default) or a debug view of it.
    fn debug_view(&self) -> DebugView {
        DebugView::Off
    }
    /// Whether frames time each render-graph pass on the GPU (default off: a timed frame
    /// waits for the GPU).
    fn time_passes(&self) -> bool {
        false
    }
    /// Called after each rendered frame with its statistics (passes that ran, their GPU
    /// times when timed, draws, culling).
    fn frame_done(&mut self, stats: &FrameStats) {
        let _ = stats;
    }
    /// Called when a frame of [`Game::scene`] failed to render. Return true when the game
    /// handled it (it showed the error and switched to a scene that renders: the app skips
    /// the frame and goes on); the default, false, ends the app with the error.
    fn frame_failed(&mut self, error: &RenderError) -> bool {
        let _ = error;
        false
    }
}

/// How the app runs.
#[derive(Clone, Debug)]
pub struct AppConfig {
    /// Window title.
    pub title: String,
    /// Initial window (or headless frame) size in pixels.
    pub size: (u32, u32),
    /// Fixed update step, seconds (default 1/60).
    pub fixed_dt: f64,
    /// Frame-rate cap for the window, frames per second.
    pub max_fps: f64,
    /// The overlay font (a PNG atlas, see [`Font::load`]).
    pub font: PathBuf,
    /// Scripted input, by step (windowed or headless).
    pub script: Option<Script>,
    /// Stop after this many steps (None: until quit).
    pub max_steps: Option<u64>,
    /// Where the screenshot key writes.
    pub screenshot_dir: PathBuf,
    /// Sounds (name, WAV file) loaded before anything opens; games play them by name.
    pub sounds: Vec<(String, PathBuf)>,
}

impl Default for AppConfig {
    fn default() -> Self {
        Self {
            title: "engine".into(),
            size: (1280, 720),
            fixed_dt: 1.0 / 60.0,
            max_fps: 60.0,
            font: PathBuf::from("assets/fonts/font5x7.png"),
            script: None,
            max_steps: None,
            screenshot_dir: PathBuf::from("screenshots"),
            sounds: Vec::new(),
        }
    }
}

/// App errors: assets, GPU, window, files.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// The font could not be loaded.
    #[error(transparent)]
    Asset(#[from] crate::overlay::AssetError),
    /// Rendering failed.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The window or event loop failed.
    #[error("window: {0}")]
    Window(String),
    /// Writing a file failed.
    #[error(transparent)]
    Image(#[from] crate::error::ImageError),
    /// A sound could not be loaded.
    #[error(transparent)]
    Audio(#[from] crate::audio::AudioError),
}

/// Engine-side state shared by both runners: input, script, overlay toggles, timing.
pub(crate) struct Driver {
    pub input: Input,
    pub audio: Audio,
    pub font: Font,
    pub config: AppConfig,
    pub step: u64,
    pub show_frame_time: bool,
    pub frame_ms: f64,
    pub message: Option<(String, u64)>,
    pub quit: bool,
}

impl Driver {
    /// Loads the font and the sounds: every asset error comes before a window or device.
    pub fn new(config: AppConfig, mut audio: Audio) -> Result<Self, AppError> {
        let font = Font::load(&config.font)?;
        for (name, path) in &config.sounds {
            audio.load(name, path)?;
        }
        Ok(Self {
            input: Input::with_window_size(config.size),
            audio,
            font,
            config,
            step: 0,
            show_frame_time: false,
            frame_ms: 0.0,
            message: None,
            quit: false,
        })
    }

    /// Runs one fixed step: scripted events, engine keys, the game's update.
    /// Returns true when a screenshot was asked for.
    pub fn step<G: Game>(&mut self, game: &mut G) -> bool {
        if let Some(script) = &self.config.script {
            for e in script.at(self.step) {
                self.input.apply(e);
            }
        }
        if self.input.just_pressed(Key::Escape) {
            self.quit = true;
        }
        if self.input.just_pressed(Key::F(3)) {
            self.show_frame_time = !self.show_frame_time;
        }
        let screenshot = self.input.just_pressed(Key::F(12));
        let mut step = Step {
            input: &self.input,
            dt: self.config.fixed_dt,
            step: self.step,
            audio: &mut self.audio,
            quit: false,
        };
        game.update(&mut step);
        self.quit |= step.quit;
        self.input.end_step();
        self.step += 1;
        if self.config.max_steps.is_some_and(|m| self.step >= m) {
            self.quit = true;
        }
        screenshot
    }

    /// The overlay for this frame: the game's text plus the engine's readouts.
    pub fn overlay<G: Game>(&self, game: &G, size: (u32, u32), headless: bool) -> OverlayText {
        let mut text = OverlayText::default();
        game.overlay(&mut text, size);
        let scale = (size.1 as f32 / 360.0).max(1.0).floor();
        if self.show_frame_time {
            let line = if headless {
                format!(
                    "STEP {}  DT {:.1} MS (HEADLESS)",
                    self.step,
                    self.config.fixed_dt * 1e3
                )
            } else {
                format!(
                    "{:.1} MS  {:.0} FPS",
                    self.frame_ms,
                    1000.0 / self.frame_ms.max(1e-3)
                )
            };
            text.line(
                line,
                (size.0 as f32 - 200.0 * scale, 8.0 * scale),
                scale,
                [0.7, 1.0, 0.7, 1.0],
            );
        }
        if let Some((m, until)) = &self.message {
            if self.step < *until {
                text.line(
                    m.clone(),
                    (8.0 * scale, size.1 as f32 - 20.0 * scale),
                    scale,
                    [1.0, 1.0, 0.6, 1.0],
                );
            }
        }
        text
    }

    /// Writes a screenshot into the screenshot directory under the next free number.
    pub fn save_screenshot(&mut self, image: &image::RgbaImage) -> Result<PathBuf, AppError> {
        let dir = &self.config.screenshot_dir;
        let path = (0..100_000)
            .map(|n| dir.join(format!("screenshot-{n:04}.png")))
            .find(|p| !p.exists())
            .unwrap_or_else(|| dir.join("screenshot-overflow.png"));
        save_png(image, &path)?;
        println!("screenshot written to {}", path.display());
        self.message = Some((format!("SAVED {}", path.display()), self.step + 120));
        Ok(path)
    }
}

/// What a headless run did.
#[derive(Clone, Debug, Default)]
pub struct HeadlessReport {
    /// Steps run.
    pub steps: u64,
    /// Screenshots written, in order.
    pub screenshots: Vec<PathBuf>,
}

/// Runs `game` without a window: `frames` fixed steps (one frame each) with the config's
/// script, no audio device, a screenshot every `screenshot_every` steps into `out`
/// (`frame-NNNNN.png`; `None` or `Some(0)`: none, the game's CLI refuses 0). Deterministic:
/// the same script gives the same states and images. Files are written as
/// [`crate::image_io::save_png`] writes them (an existing non-PNG is never replaced).
pub fn run_headless<G: Game>(
    game: &mut G,
    config: AppConfig,
    frames: u64,
    screenshot_every: Option<u64>,
    out: &Path,
) -> Result<HeadlessReport, AppError> {
    let (w, h) = config.size;
    let mut driver = Driver::new(config, Audio::silent())?;
    let mut renderer = Renderer::headless()?;
    let mut report = HeadlessReport::default();
    while driver.step < frames && !driver.quit {
        let shot_key = driver.step(game);
        let every = screenshot_every.is_some_and(|k| k > 0 && driver.step % k == 0);
        if every || shot_key {
            let text = driver.overlay(game, (w, h), true);
            let frame = renderer.render_frame(
                game.scene(),
                w,
                h,
                FrameRequest {
                    overlay: Some((&driver.font, &text)),
                    read_back: true,
                    debug_view: game.debug_view(),
                    time_passes: game.time_passes(),
                    ..Default::default()
                },
            );
            let image = match frame {
                Ok(image) => image.ok_or(RenderError::Internal("the readback pass did not run"))?,
                Err(e) if game.frame_failed(&e) => continue,
                Err(e) => return Err(e.into()),
            };
            game.frame_done(renderer.stats());
            if every {
                let path = out.join(format!("frame-{:05}.png", driver.step));
                save_png(&image, &path)?;
                report.screenshots.push(path);
            }
            if shot_key {
                driver.save_screenshot(&image)?;
            }
        }
    }
    report.steps = driver.step;
    Ok(report)
}
