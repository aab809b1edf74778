//! `peer-engine`: the engine's side of the Bevy comparison (`peers/README.md`).
//!
//! ```text
//! peer-engine export --out DIR [--assets DIR]     write the shared scene descriptions
//! peer-engine run SCENE.ron --size WxH [--frames N] [--warmup W]
//!     [--lighting per-pixel|per-vertex] [--png FILE] [--ttff]
//! ```
//!
//! `run` prints the lines `peers/bench.py` reads (the Bevy peer prints the same ones):
//! `adapter`, `frame_ms` (one number per measured frame, each timed until the GPU finished),
//! `cpu_ms_per_frame` (CPU ms per timed frame of the application's threads, the driver's
//! and the rasteriser's: `peer_scene::measure::CpuSplit`), `rss_kib` (peak resident set,
//! `VmHWM`), and with `--ttff` instead of timing: `first_steady_unix_ns` (wall clock when
//! the first frame equal to the steady image had finished) and `first_steady_frame`.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use engine::{LightingMode, Renderer};
use peer_scene::options::RunOptions;
use peer_scene::{measure, PeerScene};

mod export;
mod import;
#[cfg(test)]
mod tests;

#[derive(Parser)]
#[command(about = "The engine's side of the Bevy comparison (peers/README.md)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Writes the shared scene descriptions into a folder.
    Export {
        /// Folder for the .ron files (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// The game's assets folder (default: the repository's).
        #[arg(long)]
        assets: Option<PathBuf>,
    },
    /// Puts same-height PNGs side by side (4-pixel grey gaps) into one opaque PNG.
    Montage {
        /// The PNG to write.
        #[arg(long)]
        out: PathBuf,
        /// The pictures, left to right.
        #[arg(required = true)]
        pictures: Vec<PathBuf>,
    },
    /// Renders a description headless and prints its timings.
    Run {
        #[command(flatten)]
        options: RunOptions,
        /// Lighting mode (Bevy shades per pixel).
        #[arg(long, value_enum, default_value_t = Lighting::PerPixel)]
        lighting: Lighting,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum Lighting {
    PerPixel,
    PerVertex,
}

/// The game's level 1 after `steps` fixed 1/60 s steps with no input, without its textures
/// (the shared description has none yet: both peers draw the untextured level).
fn played_level_one(assets: &Path, steps: u64) -> Result<game::lighthouse::Lighthouse> {
    let mut level = game::lighthouse::Lighthouse::new(1, 1, assets).map_err(anyhow::Error::msg)?;
    level.play_unattended(0..steps, &mut engine::audio::Audio::silent());
    level.strip_textures();
    level.strip_fog();
    level.strip_shadows();
    Ok(level)
}

/// The shared scenes, described. Scene 1 and 2 are `cubes` cubes in Bevy's `many_cubes` and
/// `many_lights` shapes (the batching bench's grid); scene 3 is the game's level 1 after
/// 20 s of play (boats out, as `game fps` measures it).
fn scenes(assets: &Path, cubes: usize) -> Result<Vec<PeerScene>> {
    use engine::app::Game;
    let level = played_level_one(assets, 1200)?;
    use scene_tests::bench_scenes::{cubes_one_directional_eight_local, cubes_point_lights};
    [
        ("cubes_9_lights", &cubes_one_directional_eight_local(cubes)),
        ("cubes_64_point", &cubes_point_lights(cubes)),
        ("level1", level.scene()),
    ]
    .into_iter()
    .map(|(name, scene)| export::describe(name, scene).with_context(|| format!("scene {name}")))
    .collect()
}

/// The repository's assets folder.
fn repository_assets() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}

fn export(out: &Path, assets: Option<PathBuf>) -> Result<()> {
    let assets = assets.unwrap_or_else(repository_assets);
    engine::file_output::ensure_folder(out).map_err(|e| anyhow::anyhow!("--out: {e}"))?;
    for d in scenes(&assets, 10_000)? {
        let path = out.join(format!("{}.ron", d.name));
        engine::file_output::write_atomic(&path, d.to_ron().as_bytes())
            .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
        println!(
            "{}: {} objects, {} meshes, {} lights",
            path.display(),
            d.objects.len(),
            d.meshes.len(),
            d.lights.len()
        );
    }
    Ok(())
}

/// Gap between pictures, pixels.
const MONTAGE_GAP: u32 = 4;

fn montage(out: &Path, pictures: &[PathBuf]) -> Result<()> {
    let images = pictures
        .iter()
        .map(|p| {
            image::open(p)
                .map(|i| i.to_rgba8())
                .with_context(|| format!("cannot read {}", p.display()))
        })
        .collect::<Result<Vec<_>>>()?;
    let height = images[0].height();
    if let Some((p, i)) = pictures
        .iter()
        .zip(&images)
        .find(|(_, i)| i.height() != height)
    {
        anyhow::bail!(
            "{}: {} pixels tall, the first is {height}",
            p.display(),
            i.height()
        );
    }
    let gaps = MONTAGE_GAP * (images.len() as u32 - 1);
    let width = images.iter().map(|i| i.width()).sum::<u32>() + gaps;
    let mut sheet = image::RgbaImage::from_pixel(width, height, image::Rgba([96, 96, 96, 255]));
    let mut x = 0;
    for i in &images {
        for (px, py, p) in i.enumerate_pixels() {
            sheet.put_pixel(x + px, py, image::Rgba([p[0], p[1], p[2], 255]));
        }
        x += i.width() + MONTAGE_GAP;
    }
    engine::image_io::save_png(&sheet, out)?;
    Ok(())
}

fn run(a: &RunOptions, lighting: Lighting) -> Result<()> {
    let description = PeerScene::load(&a.scene)?;
    let mut scene = import::build(&description)?;
    scene.states.lighting_mode = match lighting {
        Lighting::PerPixel => LightingMode::PerPixel,
        Lighting::PerVertex => LightingMode::PerVertex,
    };
    let mut r = Renderer::headless()?;
    println!("adapter {}", r.gpu.describe());
    let (w, h) = a.size;
    if a.ttff {
        let mut steady = measure::Steady::default();
        while !steady.settled() {
            let image = r.render(&scene, w, h)?;
            // the engine compiles its pipelines inside the frame: never busy after it
            steady.frame(image.as_raw(), false);
        }
        if steady.timed_out() {
            anyhow::bail!("no steady image within {} s", measure::MAX_SECONDS);
        }
        println!("first_steady_unix_ns {}", steady.first_unix_ns());
        println!("first_steady_frame {}", steady.first_frame());
    } else {
        measure::time_frames(a.warmup, a.frames, || r.render_and_wait(&scene, w, h))?;
        println!("draws {}", r.stats().draws);
    }
    if let Some(png) = &a.png {
        let image = r.render(&scene, w, h)?;
        engine::image_io::save_png(&image, png)?;
    }
    println!("rss_kib {}", measure::peak_rss_kib());
    Ok(())
}

fn main() -> Result<()> {
    match Cli::parse().command {
        Command::Export { out, assets } => export(&out, assets),
        Command::Montage { out, pictures } => montage(&out, &pictures),
        Command::Run { options, lighting } => run(&options, lighting),
    }
}
