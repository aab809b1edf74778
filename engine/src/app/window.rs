//! The windowed runner: winit 0.30 window, wgpu surface (non-sRGB format, FIFO when offered,
//! frame rate capped), fixed-step updates decoupled from rendering; resize, minimise
//! (0 x 0: no rendering) and focus loss handled.

use std::sync::Arc;
use std::time::{Duration, Instant};

use winit::application::ApplicationHandler;
use winit::event::{ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

use super::{AppConfig, AppError, Driver, Game, InputEvent, Key, MouseButton};
use crate::audio::Audio;
use crate::error::RenderError;
use crate::{FrameRequest, GpuContext, Renderer};

/// What a windowed run did.
#[derive(Clone, Debug, Default)]
pub struct WindowReport {
    /// Frames presented.
    pub frames: u64,
    /// Fixed steps run.
    pub steps: u64,
}

struct Gfx {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
}

struct App<'g, G: Game> {
    game: &'g mut G,
    driver: Driver,
    gfx: Option<Gfx>,
    error: Option<AppError>,
    instance: Option<wgpu::Instance>,
    last_update: Instant,
    accumulator: f64,
    last_frame: Instant,
    next_frame: Instant,
    report: WindowReport,
    screenshot: bool,
}

fn key_of(code: KeyCode) -> Option<Key> {
    use KeyCode::*;
    Some(match code {
        Escape => Key::Escape,
        Space => Key::Space,
        Enter | NumpadEnter => Key::Enter,
        ArrowLeft => Key::Left,
        ArrowRight => Key::Right,
        ArrowUp => Key::Up,
        ArrowDown => Key::Down,
        Home => Key::Home,
        Tab => Key::Tab,
        F1 => Key::F(1),
        F2 => Key::F(2),
        F3 => Key::F(3),
        F4 => Key::F(4),
        F5 => Key::F(5),
        F6 => Key::F(6),
        F7 => Key::F(7),
        F8 => Key::F(8),
        F9 => Key::F(9),
        F10 => Key::F(10),
        F11 => Key::F(11),
        F12 => Key::F(12),
        other => {
            let name = format!("{other:?}");
            let c = name
                .strip_prefix("Key")
                .or_else(|| name.strip_prefix("Digit"))?;
            if c.len() != 1 {
                return None;
            }
            Key::Char(c.chars().next()?)
        }
    })
}

impl<G: Game> App<'_, G> {
    fn create(&mut self, event_loop: &ActiveEventLoop) -> Result<(), AppError> {
        let (w, h) = self.driver.config.size;
        let attrs = Window::default_attributes()
            .with_title(self.driver.config.title.clone())
            .with_inner_size(winit::dpi::PhysicalSize::new(w, h));
        let window = Arc::new(
            event_loop
                .create_window(attrs)
                .map_err(|e| AppError::Window(e.to_string()))?,
        );
        let mut desc = wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
            event_loop.owned_display_handle(),
        ));
        if std::env::var_os("WGPU_BACKEND").is_none() {
            desc.backends = wgpu::Backends::VULKAN | wgpu::Backends::GL;
        }
        let instance = wgpu::Instance::new(desc);
        let surface = instance
            .create_surface(window.clone())
            .map_err(|e| AppError::Window(format!("cannot create a surface: {e}")))?;
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            compatible_surface: Some(&surface),
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let gpu = GpuContext::from_adapter(adapter)?;
        let caps = surface.get_capabilities(&gpu.adapter);
        // No sRGB encode (D3D9 writes colours unchanged): prefer a UNORM surface format.
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or(caps.formats.first().copied())
            .ok_or_else(|| AppError::Window("the surface offers no formats".into()))?;
        // lavapipe lists Immediate first: choose FIFO (vsync) when offered, and cap the rate.
        let present_mode = if caps.present_modes.contains(&wgpu::PresentMode::Fifo) {
            wgpu::PresentMode::Fifo
        } else {
            caps.present_modes
                .first()
                .copied()
                .unwrap_or(wgpu::PresentMode::Fifo)
        };
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
            desired_maximum_frame_latency: 2,
        };
        if size.width > 0 && size.height > 0 {
            surface.configure(&gpu.device, &config);
        }
        self.driver.input.window_size = (size.width, size.height);
        log::info!(
            "window: {} on {}, {format:?}, {present_mode:?}",
            self.driver.config.title,
            gpu.describe()
        );
        self.gfx = Some(Gfx {
            window,
            surface,
            config,
            renderer: Renderer::new(gpu),
        });
        self.instance = Some(instance);
        Ok(())
    }

    fn resize(&mut self, width: u32, height: u32) {
        self.driver.input.window_size = (width, height);
        if let Some(g) = &mut self.gfx {
            if width > 0 && height > 0 {
                g.config.width = width;
                g.config.height = height;
                g.surface.configure(&g.renderer.gpu.device, &g.config);
            }
        }
    }

    fn frame(&mut self) -> Result<(), AppError> {
        let Some(g) = &mut self.gfx else {
            return Ok(());
        };
        let size = g.window.inner_size();
        if size.width == 0 || size.height == 0 {
            return Ok(()); // minimised
        }
        let texture = match g.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(())
            }
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                g.surface.configure(&g.renderer.gpu.device, &g.config);
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Validation => return Err(RenderError::Surface.into()),
        };
        let (w, h) = (g.config.width, g.config.height);
        let view = texture.texture.create_view(&Default::default());
        let text = self.driver.overlay(&*self.game, (w, h), false);
        let frame = g.renderer.render_frame(
            self.game.scene(),
            w,
            h,
            FrameRequest {
                overlay: Some((&self.driver.font, &text)),
                present: Some((&view, g.config.format)),
                read_back: self.screenshot,
                debug_view: self.game.debug_view(),
                time_passes: self.game.time_passes(),
            },
        );
        let image = match frame {
            Ok(image) => image,
            // The game switched to a scene that renders: the next frame shows it.
            Err(e) if self.game.frame_failed(&e) => return Ok(()),
            Err(e) => return Err(e.into()),
        };
        self.game.frame_done(g.renderer.stats());
        g.renderer.gpu.queue.present(texture);
        if let Some(image) = image {
            self.screenshot = false;
            self.driver.save_screenshot(&image)?;
        }
        let now = Instant::now();
        self.driver.frame_ms = (now - self.last_frame).as_secs_f64() * 1e3;
        self.last_frame = now;
        self.report.frames += 1;
        Ok(())
    }
}

impl<G: Game> ApplicationHandler for App<'_, G> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_none() {
            if let Err(e) = self.create(event_loop) {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let input = &mut self.driver.input;
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => self.resize(size.width, size.height),
            WindowEvent::Focused(false) => input.apply(InputEvent::FocusLost),
            WindowEvent::KeyboardInput { event, .. } => {
                if let PhysicalKey::Code(code) = event.physical_key {
                    if let Some(key) = key_of(code) {
                        input.apply(match event.state {
                            ElementState::Pressed => InputEvent::KeyDown(key),
                            ElementState::Released => InputEvent::KeyUp(key),
                        });
                    }
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let b = match button {
                    winit::event::MouseButton::Left => MouseButton::Left,
                    winit::event::MouseButton::Right => MouseButton::Right,
                    winit::event::MouseButton::Middle => MouseButton::Middle,
                    _ => return,
                };
                input.apply(match state {
                    ElementState::Pressed => InputEvent::MouseDown(b),
                    ElementState::Released => InputEvent::MouseUp(b),
                });
            }
            WindowEvent::MouseWheel { delta, .. } => input.apply(InputEvent::Wheel(match delta {
                winit::event::MouseScrollDelta::LineDelta(_, y) => y,
                // a trackpad's pixels: about 40 per line
                winit::event::MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
            })),
            WindowEvent::CursorMoved { position, .. } => input.apply(InputEvent::MouseMove(
                glam::Vec2::new(position.x as f32, position.y as f32),
            )),
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.frame() {
                    self.error = Some(e);
                    event_loop.exit();
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        // Fixed-step updates, decoupled from rendering (at most 8 steps to catch up).
        let now = Instant::now();
        let dt = self.driver.config.fixed_dt;
        self.accumulator += (now - self.last_update).as_secs_f64();
        self.last_update = now;
        let mut steps = 0;
        while self.accumulator >= dt && steps < 8 && !self.driver.quit {
            if self.driver.step(self.game) {
                self.screenshot = true;
            }
            self.accumulator -= dt;
            steps += 1;
        }
        if steps == 8 {
            self.accumulator = 0.0;
        }
        self.report.steps = self.driver.step;
        if self.driver.quit {
            event_loop.exit();
            return;
        }
        if now >= self.next_frame {
            if let Some(g) = &self.gfx {
                g.window.request_redraw();
            }
            let period = Duration::from_secs_f64(1.0 / self.driver.config.max_fps.max(1.0));
            self.next_frame = (self.next_frame + period).max(now);
        }
        let next_step = now + Duration::from_secs_f64((dt - self.accumulator).max(0.0));
        event_loop.set_control_flow(ControlFlow::WaitUntil(next_step.min(self.next_frame)));
    }
}

/// Runs `game` in a window until Esc, the window closes, the game quits or the config's
/// step limit. Audio opens the default device (silent, with one log line, if none).
pub fn run_windowed<G: Game>(game: &mut G, config: AppConfig) -> Result<WindowReport, AppError> {
    let driver = Driver::new(config, Audio::open())?;
    let event_loop = EventLoop::new().map_err(|e| {
        AppError::Window(format!(
            "cannot open a window ({e}); without a display use `play --headless`"
        ))
    })?;
    let now = Instant::now();
    let mut app = App {
        game,
        driver,
        gfx: None,
        error: None,
        instance: None,
        last_update: now,
        accumulator: 0.0,
        last_frame: now,
        next_frame: now,
        report: WindowReport::default(),
        screenshot: false,
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| AppError::Window(e.to_string()))?;
    if let Some(e) = app.error {
        return Err(e);
    }
    Ok(app.report)
}
