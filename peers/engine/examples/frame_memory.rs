//! Memory per frame: renders an engine scene file again and again (each frame waited for)
//! and prints the peak resident set every 500 frames, then the growth per frame.
//!
//! `cargo run --release -p peer-engine --example frame_memory -- SCENE.ron [FRAMES]`
//!
//! The peer comparison found the engine's resident set growing with every frame on
//! lavapipe's Vulkan device for lit scenes (peers/README.md, "Memory"; fixed since, kept by
//! tests/tests/frame_memory.rs): this was the reproducer. A flat line is the healthy result.

use std::path::PathBuf;

use anyhow::{Context, Result};

fn main() -> Result<()> {
    let mut args = std::env::args().skip(1);
    let scene = PathBuf::from(
        args.next()
            .context("usage: frame_memory SCENE.ron [FRAMES]")?,
    );
    let frames: u32 = match args.next() {
        None => 3000,
        Some(f) => f
            .parse()
            .ok()
            .filter(|&n| n >= 1)
            .with_context(|| format!("FRAMES: {f} is not a whole number of at least 1"))?,
    };
    let loaded = engine::load_scene_file(&scene)?;
    let mut r = engine::Renderer::headless()?;
    println!("{} on {}", scene.display(), r.gpu.describe());
    r.render_and_wait(&loaded.scene, 64, 36)?;
    let first = peer_scene::measure::peak_rss_kib();
    for frame in 1..=frames {
        r.render_and_wait(&loaded.scene, 64, 36)?;
        if frame % 500 == 0 {
            println!(
                "frame {frame}: peak RSS {} KiB",
                peer_scene::measure::peak_rss_kib()
            );
        }
    }
    let grown = peer_scene::measure::peak_rss_kib().saturating_sub(first);
    println!(
        "grew {grown} KiB over {frames} frames ({:.1} KiB per frame)",
        grown as f64 / frames as f64
    );
    Ok(())
}
