//! The sample game's binary. For now it has the headless `render` subcommand:
//!
//! ```text
//! game render SCENE.ron --out FILE.png [--size WxH] [--lighting per-vertex|per-pixel]
//!     [--time SECONDS]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};

const USAGE: &str = "usage:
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

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("render") => parse_render(&args[1..]).and_then(render),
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
