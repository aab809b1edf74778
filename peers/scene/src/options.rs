//! The run options both peers take (`peer-engine run`, `bevy-peer`), declared once.

use std::path::PathBuf;

/// Parses a target size `WxH` (each 1..=16384 pixels), for both peers' `--size`.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once('x').ok_or("expected WxH, e.g. 640x360")?;
    let n = |v: &str| {
        v.parse::<u32>()
            .ok()
            .filter(|&n| (1..=16384).contains(&n))
            .ok_or(format!("{v}: not a size in 1..=16384"))
    };
    Ok((n(w)?, n(h)?))
}

/// How to run one measurement of a scene description.
#[derive(clap::Args, Clone, Debug)]
pub struct RunOptions {
    /// The description (.ron, from `peer-engine export`).
    pub scene: PathBuf,
    /// Target size in pixels, WxH.
    #[arg(long, value_parser = parse_size)]
    pub size: (u32, u32),
    /// Frames to time (after the warm-up).
    #[arg(long, default_value_t = 60)]
    pub frames: u32,
    /// Untimed frames first (after Bevy's steady image: its pipelines compile
    /// asynchronously).
    #[arg(long, default_value_t = 5)]
    pub warmup: u32,
    /// Writes the last frame as a PNG.
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Measures time to the first steady frame instead of frame times.
    #[arg(long)]
    pub ttff: bool,
}
