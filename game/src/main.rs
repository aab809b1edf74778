//! The sample game: "Lighthouse keeper" (see `lighthouse.rs`), plus `fps` (a frame-rate
//! table), the headless `render` subcommand for scene files and the `view` window on them
//! (see `viewer/`). The command line is declared
//! in `cli.rs` (clap; `game help` or `game COMMAND --help` lists every option):
//!
//! ```text
//! game [play] [--headless] [--frames N] [--script FILE] [--screenshot-every K] [--out DIR]
//!      [--size WxH] [--level 1|2] [--seed S] [--assets DIR]
//! game fps [--size WxH] [--frames N]
//! game render SCENE.ron --out FILE.png|- [--size WxH] [--lighting per-vertex|per-pixel]
//!     [--time SECONDS] [--view lit|normals|depth|lights|difference|wireframe]
//! game view SCENE.ron [--time SECONDS] [--paused] [--view NAME] [--size WxH]
//!     [--script FILE] [--frames N]
//! ```
//!
//! Without a command, or with play options only (`game --headless ...`), the game is played.
//! A bad argument exits with clap's message and code 2; any later error prints `error: ...`
//! and exits with 1.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Result};
use clap::Parser;

use cli::{Cli, Command, FpsArgs, PlayArgs, RenderArgs, ViewArgs};

mod cli;

use game::lighthouse;

/// `game render`: loads a scene file, applies the overrides, renders it headless to a PNG
/// (`--out -` or `--out /dev/stdout`: to standard output). The destination is checked
/// before the scene loads or a GPU starts.
fn render(args: RenderArgs) -> Result<()> {
    let to_stdout = engine::image_io::is_stdout(&args.out);
    if to_stdout {
        use std::io::IsTerminal;
        if std::io::stdout().is_terminal() {
            bail!(
                "--out {}: standard output is a terminal; redirect it to a file or a pipe \
                 (game render SCENE.ron --out - > image.png)",
                args.out.display()
            );
        }
    } else {
        engine::image_io::check_png_destination(&args.out)?;
    }
    let mut loaded = engine::load_scene_file(&args.scene)?;
    if let Some(mode) = args.lighting {
        loaded.scene.states.lighting_mode = mode.into();
    }
    if let Some(t) = args.time {
        loaded.scene.time.set_seconds(t)?;
    }
    for w in &loaded.warnings {
        eprintln!("{}: {w}", args.scene.display());
    }
    let (width, height) = args.size.or(loaded.size).unwrap_or((640, 480));
    let mut renderer = engine::Renderer::headless()?;
    let image = renderer.render_view(&loaded.scene, width, height, args.view)?;
    let view = match args.view {
        engine::DebugView::Off => String::new(),
        v => format!(" (view {v})"),
    };
    let done = format!(
        "rendered {}{view} at {width}x{height} on {}",
        args.scene.display(),
        renderer.gpu.describe()
    );
    let alpha = match args.keep_alpha {
        true => engine::image_io::PngAlpha::Keep,
        false => engine::image_io::PngAlpha::Opaque,
    };
    if to_stdout {
        engine::image_io::write_png_with(&image, std::io::stdout().lock(), alpha)?;
        // The PNG is on stdout: the report goes to stderr.
        eprintln!("{done} -> standard output");
    } else {
        engine::image_io::save_png_with(&image, &args.out, alpha)?;
        println!("{done} -> {}", args.out.display());
    }
    Ok(())
}

/// The assets folder: `--assets`, else ./assets, else the repository's.
fn assets(chosen: Option<&PathBuf>) -> PathBuf {
    if let Some(dir) = chosen {
        return dir.clone();
    }
    // Run from the repository root (cargo run) or next to an installed assets/ folder.
    let here = PathBuf::from("assets");
    if here.is_dir() {
        return here;
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets")
}

/// The app configuration for `game play`.
fn config(p: &PlayArgs, assets: &std::path::Path) -> Result<engine::app::AppConfig> {
    Ok(engine::app::AppConfig {
        title: "Lighthouse keeper".into(),
        size: p.size,
        font: assets.join("fonts/font5x7.png"),
        script: p
            .script
            .as_ref()
            .map(engine::app::Script::load)
            .transpose()?,
        max_steps: p.frames,
        sounds: lighthouse::SOUNDS
            .iter()
            .map(|name| (name.to_string(), assets.join(format!("audio/{name}.wav"))))
            .collect(),
        // F12 writes into the output folder when headless, else into ./screenshots
        screenshot_dir: if p.headless {
            p.out.clone()
        } else {
            PathBuf::from("screenshots")
        },
        ..Default::default()
    })
}

/// `game play`: headless (frames, screenshots, state.txt into `--out`) or in a window.
fn play(p: PlayArgs) -> Result<()> {
    let assets = assets(p.assets.as_ref());
    if p.headless {
        // Before anything loads: an --out that exists and is not a folder is an error.
        engine::file_output::check_folder(&p.out).map_err(|e| anyhow::anyhow!("--out: {e}"))?;
    }
    // The boat mesh loads here; the font and sounds load before the window or device opens.
    let mut game =
        lighthouse::Lighthouse::new(p.level, p.seed, &assets).map_err(anyhow::Error::msg)?;
    if p.headless {
        let frames = p.frames.unwrap_or(600);
        engine::file_output::ensure_folder(&p.out).map_err(|e| anyhow::anyhow!("--out: {e}"))?;
        let start = std::time::Instant::now();
        let report = engine::app::run_headless(
            &mut game,
            config(&p, &assets)?,
            frames,
            p.screenshot_every,
            &p.out,
        )?;
        let state = format!("steps={} {}\n", report.steps, game.summary());
        let state_path = p.out.join("state.txt");
        engine::file_output::write_atomic(&state_path, state.as_bytes())
            .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", state_path.display()))?;
        print!("{state}");
        println!(
            "headless: {} steps in {:.2} s, {} screenshots in {}",
            report.steps,
            start.elapsed().as_secs_f64(),
            report.screenshots.len(),
            p.out.display()
        );
        return Ok(());
    }
    if !has_display() {
        bail!(
            "no display (DISPLAY / WAYLAND_DISPLAY unset). Play headless instead:\n  \
             cargo run --release -p game -- play --headless --frames 600 --screenshot-every 120 --out out/play"
        );
    }
    let report = engine::app::run_windowed(&mut game, config(&p, &assets)?)?;
    println!(
        "rendered {} frames in {} steps; {}",
        report.frames,
        report.steps,
        game.summary()
    );
    Ok(())
}

/// Whether a window can open (X11 or Wayland).
fn has_display() -> bool {
    std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some()
}

/// `game view`: a window on a scene file that reloads it on save (see `game::viewer`).
fn view(args: ViewArgs) -> Result<()> {
    let assets = assets(args.assets.as_ref());
    if !has_display() {
        bail!(
            "no display (DISPLAY / WAYLAND_DISPLAY unset); render the scene headless instead:\n  \
             cargo run --release -p game -- render {} --out out/view.png [--view normals]",
            args.scene.display()
        );
    }
    let options = game::viewer::ViewOptions {
        time: args.time,
        view: args.view,
        paused: args.paused,
    };
    let mut viewer = game::viewer::Viewer::open(&args.scene, options)
        .map_err(anyhow::Error::msg)?
        .with_log();
    let size = args.size.or(viewer.scene_size()).unwrap_or((960, 540));
    let config = engine::app::AppConfig {
        title: format!("view {}", args.scene.display()),
        size,
        font: assets.join("fonts/font5x7.png"),
        script: args
            .script
            .as_ref()
            .map(engine::app::Script::load)
            .transpose()?,
        max_steps: args.frames,
        ..Default::default()
    };
    println!(
        "viewing {} ({} files watched; F1 lists the keys)",
        args.scene.display(),
        viewer.files().len()
    );
    let report = engine::app::run_windowed(&mut viewer, config)?;
    println!(
        "viewed {} frames in {} steps; {} reloads",
        report.frames,
        report.steps,
        viewer.reloads()
    );
    Ok(())
}

/// `game fps`: a frames-per-second table of both levels at one or two sizes.
fn fps(args: FpsArgs) -> Result<()> {
    let assets = assets(None);
    let mut renderer = engine::Renderer::headless()?;
    let font = engine::overlay::Font::load(assets.join("fonts/font5x7.png"))?;
    let sizes = match args.size {
        Some(s) => vec![s],
        None => vec![(640, 360), (1280, 720)],
    };
    println!("adapter: {}", renderer.gpu.describe());
    println!("| level | size | entities | lights | draws | FPS | ms/frame |");
    println!("|---|---|---|---|---|---|---|");
    for level in [1, 2] {
        for &size in &sizes {
            let mut game =
                lighthouse::Lighthouse::new(level, 1, &assets).map_err(anyhow::Error::msg)?;
            fps_row(&mut renderer, &font, &mut game, level, size, args.frames)?;
        }
    }
    Ok(())
}

/// Plays `game` (on `level`) 20 s unmeasured so boats are out on the water, then times
/// `frames` frames at `(w, h)` and prints one table row.
fn fps_row(
    renderer: &mut engine::Renderer,
    font: &engine::overlay::Font,
    game: &mut lighthouse::Lighthouse,
    level: u32,
    (w, h): (u32, u32),
    frames: u64,
) -> Result<()> {
    let mut audio = engine::audio::Audio::silent();
    game.play_unattended(0..1200, &mut audio);
    let input = engine::app::Input::default();
    let start = std::time::Instant::now();
    for step in 0..frames {
        let mut s = engine::app::Step {
            input: &input,
            dt: 1.0 / 60.0,
            step: 1200 + step,
            audio: &mut audio,
            quit: false,
        };
        engine::app::Game::update(game, &mut s);
        let mut text = engine::overlay::OverlayText::default();
        engine::app::Game::overlay(game, &mut text, (w, h));
        renderer.render_frame(
            engine::app::Game::scene(game),
            w,
            h,
            engine::FrameRequest {
                overlay: Some((font, &text)),
                ..Default::default()
            },
        )?;
    }
    let secs = start.elapsed().as_secs_f64();
    let entities = engine::app::Game::scene(game).world.len();
    let stats = renderer.stats();
    println!(
        "| {level} | {w}x{h} | {entities} | {} | {} | {:.1} | {:.2} |",
        stats.lights,
        stats.draws,
        frames as f64 / secs,
        secs * 1e3 / frames as f64
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // --help and `game help` print to stdout and succeed; bad arguments exit 2.
            let _ = e.print();
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
        }
    };
    let result = match cli.into_command() {
        Command::Play(p) => play(p),
        Command::Fps(f) => fps(f),
        Command::Render(r) => render(r),
        Command::View(v) => view(v),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
