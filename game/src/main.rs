//! The sample game: "Lighthouse keeper" (see `lighthouse.rs`), plus the headless `render`
//! subcommand for scene files:
//!
//! ```text
//! game [play] [--headless] [--frames N] [--script FILE] [--screenshot-every K] [--out DIR]
//!      [--size WxH] [--level 1|2] [--seed S]
//! game fps [--size WxH] [--frames N]
//! game render SCENE.ron --out FILE.png [--size WxH] [--lighting per-vertex|per-pixel]
//!     [--time SECONDS]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};

mod level;
mod lighthouse;
mod rng;

const USAGE: &str = "usage:
  game [play] [--headless] [--frames N] [--script FILE] [--screenshot-every K] [--out DIR]
              [--size WxH] [--level 1|2] [--seed S] [--assets DIR]
      Plays Lighthouse keeper in a window (Esc quits). --headless runs the same game loop
      without a window or audio device, with scripted input, writing screenshots every K
      frames and the final state (state.txt) into DIR (default out/play).
  game fps [--size WxH] [--frames N]
      Measures frames per second of both levels (headless, same renderer).
  game render SCENE.ron --out FILE.png [--size WxH] [--lighting per-vertex|per-pixel]
              [--time SECONDS]
      Renders a scene file headless (no display needed) and writes a PNG.
      --lighting overrides the scene's lighting_mode (default: the scene's, per-vertex).
      --time sets the scene time in seconds (water and ripple scenes animate with it).";

struct RenderArgs {
    scene: PathBuf,
    out: PathBuf,
    size: Option<(u32, u32)>,
    lighting: Option<engine::LightingMode>,
    time: Option<f64>,
}

fn parse_size(s: &str) -> Result<(u32, u32)> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .context("--size must look like 640x480")?;
    let w: u32 = w
        .trim()
        .parse()
        .context("--size width must be a positive integer")?;
    let h: u32 = h
        .trim()
        .parse()
        .context("--size height must be a positive integer")?;
    if w == 0 || h == 0 {
        bail!("--size must be at least 1x1");
    }
    Ok((w, h))
}

fn parse_render(args: &[String]) -> Result<RenderArgs> {
    let mut scene = None;
    let mut out = None;
    let mut size = None;
    let mut lighting = None;
    let mut time = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" | "-o" => {
                out = Some(PathBuf::from(it.next().context("--out needs a file name")?))
            }
            "--size" => size = Some(parse_size(it.next().context("--size needs WxH")?)?),
            "--time" => {
                let t: f64 = it
                    .next()
                    .context("--time needs seconds")?
                    .parse()
                    .context("--time must be a number of seconds")?;
                if !t.is_finite() {
                    bail!("--time must be finite");
                }
                time = Some(t);
            }
            "--lighting" => {
                lighting = Some(match it.next().map(String::as_str) {
                    Some("per-vertex") => engine::LightingMode::PerVertex,
                    Some("per-pixel") => engine::LightingMode::PerPixel,
                    _ => bail!("--lighting must be per-vertex or per-pixel"),
                })
            }
            s if s.starts_with('-') => bail!("unknown option {s}\n{USAGE}"),
            s => {
                if scene.replace(PathBuf::from(s)).is_some() {
                    bail!("only one scene file may be given\n{USAGE}");
                }
            }
        }
    }
    Ok(RenderArgs {
        scene: scene.with_context(|| format!("no scene file given\n{USAGE}"))?,
        out: out.with_context(|| format!("--out FILE.png is required\n{USAGE}"))?,
        size,
        lighting,
        time,
    })
}

fn render(args: RenderArgs) -> Result<()> {
    let mut loaded = engine::load_scene_file(&args.scene)?;
    if let Some(mode) = args.lighting {
        loaded.scene.states.lighting_mode = mode;
    }
    if let Some(t) = args.time {
        loaded.scene.time.seconds = t;
    }
    for w in &loaded.warnings {
        eprintln!("{}: {w}", args.scene.display());
    }
    let (width, height) = args.size.or(loaded.size).unwrap_or((640, 480));
    let mut renderer = engine::Renderer::headless()?;
    let image = renderer.render(&loaded.scene, width, height)?;
    engine::image_io::save_png(&image, &args.out)?;
    println!(
        "rendered {} at {width}x{height} on {} -> {}",
        args.scene.display(),
        renderer.gpu.describe(),
        args.out.display()
    );
    Ok(())
}

struct PlayArgs {
    headless: bool,
    frames: Option<u64>,
    script: Option<PathBuf>,
    screenshot_every: Option<u64>,
    out: PathBuf,
    size: (u32, u32),
    level: u32,
    seed: u64,
    assets: Option<PathBuf>,
}

fn parse_play(args: &[String]) -> Result<PlayArgs> {
    let mut p = PlayArgs {
        headless: false,
        frames: None,
        script: None,
        screenshot_every: None,
        out: PathBuf::from("out/play"),
        size: (960, 540),
        level: 1,
        seed: 1,
        assets: None,
    };
    let mut it = args.iter();
    let number = |v: Option<&String>, what: &str| -> Result<u64> {
        v.with_context(|| format!("{what} needs a number"))?
            .parse()
            .with_context(|| format!("{what} must be a non-negative integer"))
    };
    while let Some(a) = it.next() {
        match a.as_str() {
            "--headless" => p.headless = true,
            "--frames" => p.frames = Some(number(it.next(), "--frames")?),
            "--script" => {
                p.script = Some(PathBuf::from(it.next().context("--script needs a file")?))
            }
            "--screenshot-every" => {
                p.screenshot_every = Some(number(it.next(), "--screenshot-every")?)
            }
            "--out" => p.out = PathBuf::from(it.next().context("--out needs a directory")?),
            "--size" => p.size = parse_size(it.next().context("--size needs WxH")?)?,
            "--level" => {
                p.level = number(it.next(), "--level")? as u32;
                if !(1..=2).contains(&p.level) {
                    bail!("--level must be 1 or 2");
                }
            }
            "--seed" => p.seed = number(it.next(), "--seed")?,
            "--assets" => {
                p.assets = Some(PathBuf::from(
                    it.next().context("--assets needs a directory")?,
                ))
            }
            other => bail!("unknown option {other}\n{USAGE}"),
        }
    }
    Ok(p)
}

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

fn play(p: PlayArgs) -> Result<()> {
    let assets = assets(p.assets.as_ref());
    // The boat mesh loads here; the font and sounds load before the window or device opens.
    let mut game =
        lighthouse::Lighthouse::new(p.level, p.seed, &assets).map_err(anyhow::Error::msg)?;
    if p.headless {
        let frames = p.frames.unwrap_or(600);
        std::fs::create_dir_all(&p.out)
            .with_context(|| format!("cannot create {}", p.out.display()))?;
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
        std::fs::write(&state_path, &state)
            .with_context(|| format!("cannot write {}", state_path.display()))?;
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
    let has_display =
        std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    if !has_display {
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

fn fps(args: &[String]) -> Result<()> {
    let mut size = None;
    let mut frames = 120u64;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--size" => size = Some(parse_size(it.next().context("--size needs WxH")?)?),
            "--frames" => {
                frames = it
                    .next()
                    .context("--frames needs N")?
                    .parse()
                    .context("--frames")?
            }
            other => bail!("unknown option {other}\n{USAGE}"),
        }
    }
    let assets = assets(None);
    let mut renderer = engine::Renderer::headless()?;
    let font = engine::overlay::Font::load(assets.join("fonts/font5x7.png"))?;
    let sizes = match size {
        Some(s) => vec![s],
        None => vec![(640, 360), (1280, 720)],
    };
    println!("adapter: {}", renderer.gpu.describe());
    println!("| level | size | entities | lights | draws | FPS | ms/frame |");
    println!("|---|---|---|---|---|---|---|");
    for level in [1, 2] {
        for &(w, h) in &sizes {
            let mut game =
                lighthouse::Lighthouse::new(level, 1, &assets).map_err(anyhow::Error::msg)?;
            let mut audio = engine::audio::Audio::silent();
            let input = engine::app::Input::default();
            // play 20 s first so boats are out on the water
            for step in 0..1200 {
                let mut s = engine::app::Step {
                    input: &input,
                    dt: 1.0 / 60.0,
                    step,
                    audio: &mut audio,
                    quit: false,
                };
                engine::app::Game::update(&mut game, &mut s);
            }
            let start = std::time::Instant::now();
            for step in 0..frames {
                let mut s = engine::app::Step {
                    input: &input,
                    dt: 1.0 / 60.0,
                    step: 1200 + step,
                    audio: &mut audio,
                    quit: false,
                };
                engine::app::Game::update(&mut game, &mut s);
                let mut text = engine::overlay::OverlayText::default();
                engine::app::Game::overlay(&game, &mut text, (w, h));
                renderer.render_frame(
                    engine::app::Game::scene(&game),
                    w,
                    h,
                    engine::FrameRequest {
                        overlay: Some((&font, &text)),
                        ..Default::default()
                    },
                )?;
            }
            let secs = start.elapsed().as_secs_f64();
            let scene = engine::app::Game::scene(&game);
            let entities = scene.world.len();
            let lights = renderer.stats().lights;
            println!(
                "| {level} | {w}x{h} | {entities} | {lights} | {} | {:.1} | {:.2} |",
                renderer.stats().draws,
                frames as f64 / secs,
                secs * 1e3 / frames as f64
            );
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("render") => parse_render(&args[1..]).and_then(render),
        Some("play") => parse_play(&args[1..]).and_then(play),
        None => parse_play(&[]).and_then(play),
        Some(a) if a.starts_with("--") => parse_play(&args).and_then(play),
        Some("fps") => fps(&args[1..]),
        Some("-h" | "--help" | "help") => {
            println!("{USAGE}");
            Ok(())
        }
        _ => Err(anyhow::anyhow!("{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
