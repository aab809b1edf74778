//! `bevy-peer`: Bevy's side of the comparison (`peers/README.md`). Renders a shared scene
//! description headless into an image, times each frame until the GPU finished, and prints
//! the lines `peers/bench.py` reads (the same as `peer-engine run`).
//!
//! ```text
//! bevy-peer SCENE.ron --size WxH [--frames N] [--warmup W] [--png FILE] [--ttff]
//! ```
//!
//! Settings (the same work as the engine's): MSAA off, tonemapping and deband dither off,
//! no bloom or other post-processing (not compiled in), no shadows, exposure 1, automatic
//! batching and default frustum culling on, pipelined rendering off (each frame must end
//! with the GPU finished to be timed), no window (so no vsync).

use std::sync::atomic::Ordering;

use bevy::app::{AppExit, PluginsState};
use bevy::image::Image;
use bevy::prelude::*;
use bevy::render::pipelined_rendering::PipelinedRenderingPlugin;
use bevy::render::render_resource::{TextureFormat, TextureUsages};
use bevy::window::ExitCondition;
use clap::Parser;
use peer_scene::options::RunOptions;
use peer_scene::{measure, PeerScene};

mod capture;
mod scene;
mod water;

#[derive(Parser, Clone)]
#[command(about = "Bevy's side of the engine comparison (peers/README.md)")]
struct Args {
    #[command(flatten)]
    options: RunOptions,
}

#[derive(Resource)]
struct Description(PeerScene);

fn setup(
    mut commands: Commands,
    d: Res<Description>,
    capture: Res<capture::Capture>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut water: ResMut<Assets<water::WaterMaterial>>,
) {
    let stores = scene::Stores {
        meshes: &mut meshes,
        materials: &mut materials,
        water: &mut water,
    };
    scene::spawn(&mut commands, &d.0, stores, capture.target.clone());
}

fn target_image(w: u32, h: u32) -> Image {
    // UNORM without sRGB encode, as the engine's target
    let mut image = Image::new_target_texture(w, h, TextureFormat::Rgba8Unorm, None);
    image.texture_descriptor.usage |= TextureUsages::COPY_SRC;
    image
}

/// Pipelines Bevy is still compiling (queued or in flight).
fn pipelines_pending(app: &App) -> bool {
    app.sub_app(bevy::render::RenderApp)
        .world()
        .get_resource::<bevy::render::render_resource::PipelineCache>()
        .is_some_and(|c| c.waiting_pipelines().next().is_some())
}

/// Runs frames until the image is steady and no pipeline is pending (first frames can be
/// empty while pipelines compile); returns the steady image, or None after
/// `measure::MAX_SECONDS`.
fn until_steady(app: &mut App, shared: &capture::Shared, report: bool) -> Option<Vec<u8>> {
    let mut steady = measure::Steady::default();
    let mut last = Vec::new();
    shared.read_back.store(true, Ordering::Relaxed);
    while !steady.settled() {
        app.update();
        let pixels = shared.pixels.lock().ok().and_then(|mut p| p.take());
        if let Some(p) = pixels {
            steady.frame(&p, pipelines_pending(app));
            last = p;
        }
    }
    shared.read_back.store(false, Ordering::Relaxed);
    if steady.timed_out() {
        eprintln!("error: no steady image within {} s", measure::MAX_SECONDS);
        return None;
    }
    if report {
        println!("first_steady_unix_ns {}", steady.first_unix_ns());
        println!("first_steady_frame {}", steady.first_frame());
    }
    Some(last)
}

/// Writes the frame (RGBA8 rows) as an opaque PNG.
fn save_png(path: &std::path::Path, (w, h): (u32, u32), pixels: Vec<u8>) -> Result<(), String> {
    let Some(rgba) = image::RgbaImage::from_raw(w, h, pixels) else {
        return Err("no whole frame was read back".into());
    };
    // opaque, as the engine's PNGs
    let rgba = image::RgbaImage::from_fn(w, h, |x, y| {
        let p = rgba.get_pixel(x, y);
        image::Rgba([p[0], p[1], p[2], 255])
    });
    rgba.save(path)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn runner(mut app: App, args: RunOptions, shared: capture::Shared) -> AppExit {
    while app.plugins_state() == PluginsState::Adding {
        bevy::tasks::tick_global_task_pools_on_main_thread();
    }
    app.finish();
    app.cleanup();
    let adapter = app
        .sub_app(bevy::render::RenderApp)
        .world()
        .get_resource::<bevy::render::renderer::RenderAdapterInfo>()
        .map(|i| format!("{} ({:?})", i.name, i.backend))
        .unwrap_or_default();
    println!("adapter {adapter}");
    // Pipelines compile asynchronously: before timing, run until the image is steady (the
    // engine compiles its pipelines before its first frame returns).
    let Some(mut image) = until_steady(&mut app, &shared, args.ttff) else {
        return AppExit::error();
    };
    if !args.ttff {
        let Ok(()) =
            measure::time_frames::<std::convert::Infallible>(args.warmup, args.frames, || {
                app.update();
                Ok(())
            });
        shared.read_back.store(true, Ordering::Relaxed);
        app.update();
        if let Some(p) = shared.pixels.lock().ok().and_then(|mut p| p.take()) {
            image = p;
        }
    }
    if let Some(png) = &args.png {
        if let Err(e) = save_png(png, args.size, image) {
            eprintln!("error: {e}");
            return AppExit::error();
        }
    }
    println!("rss_kib {}", measure::peak_rss_kib());
    AppExit::Success
}

fn main() -> AppExit {
    let args = Args::parse().options;
    let description = match PeerScene::load(&args.scene) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return AppExit::error();
        }
    };
    let (w, h) = args.size;
    let shared = capture::Shared::default();
    let mut app = App::new();
    app.add_plugins(
        DefaultPlugins
            .set(WindowPlugin {
                primary_window: None,
                exit_condition: ExitCondition::DontExit,
                ..default()
            })
            .set(bevy::log::LogPlugin {
                level: bevy::log::Level::WARN,
                ..default()
            })
            .disable::<PipelinedRenderingPlugin>(),
    )
    .add_plugins((water::WaterPlugin, capture::CapturePlugin))
    .insert_resource(Description(description))
    .add_systems(Startup, setup);
    let target = app
        .world_mut()
        .resource_mut::<Assets<Image>>()
        .add(target_image(w, h));
    app.insert_resource(capture::Capture {
        target,
        shared: shared.clone(),
        size: (w, h),
    });
    let run_args = args.clone();
    app.set_runner(move |app| runner(app, run_args, shared));
    app.run()
}
