//! The command line, declared with clap's derive API: `game [play] ...`, `game fps ...`,
//! `game render ...` and `game view ...`. Every value is typed and checked here (sizes, level, finite time), so a
//! bad argument is a clap error (exit code 2, the usage, no panic) before any file, window or
//! device opens.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// A width and height in pixels, each at least 1.
pub type Size = (u32, u32);

/// Lighthouse keeper, the engine's sample game, and a headless scene renderer.
///
/// With no command, or with only play options (`game --headless ...`), the game is played.
#[derive(Debug, Parser)]
#[command(
    name = "game",
    args_conflicts_with_subcommands = true,
    after_help = "Without a display, play headless:\n  \
                  game play --headless --frames 600 --screenshot-every 120 --out out/play"
)]
pub struct Cli {
    /// What to do; `play` when left out.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Play options given without the `play` word.
    #[command(flatten, next_help_heading = "Play options (the same as `game play`)")]
    pub play: PlayArgs,
}

impl Cli {
    /// The command to run: the subcommand given, else `play` with the top-level play options.
    pub fn into_command(self) -> Command {
        self.command.unwrap_or(Command::Play(self.play))
    }
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Plays Lighthouse keeper in a window (Esc quits), or headless with --headless.
    ///
    /// --headless runs the same game loop without a window or audio device, with scripted
    /// input, writing screenshots every K steps and the final state (state.txt) into --out.
    /// The game steps at a fixed 1/60 s and its random numbers are seeded, so the same script
    /// and seed always give the same game.
    Play(PlayArgs),
    /// Measures frames per second of both levels (headless, same renderer).
    ///
    /// Each level plays 1200 steps (20 s) unmeasured first, so boats are out on the water,
    /// then renders --frames frames; prints a Markdown table per level and size.
    Fps(FpsArgs),
    /// Renders a scene file headless (no display needed) and writes a PNG.
    ///
    /// A bad scene exits non-zero naming file:line:column and writes nothing; an existing
    /// file is only replaced if it is a PNG (never a folder, FIFO, device or symbolic link);
    /// `--out -` writes the PNG to standard output.
    Render(RenderArgs),
    /// Shows a scene file in a window and reloads it whenever it or a file it refers to is
    /// saved.
    ///
    /// Mouse drag turns the camera, the wheel zooms, WASD / QE move, C toggles orbit and
    /// fly, Home goes back to the scene's camera; Space pauses the scene clock, Left / Right
    /// scrub it; 0-5 pick a debug view, T lists the frame's passes with GPU times, F1 lists
    /// every key, F12 takes a screenshot, Esc quits. A broken edit keeps the last good scene
    /// on screen, with the error (file:line:column) in the overlay.
    View(ViewArgs),
}

/// Options of `game play` (also accepted without the `play` word). Numeric options take a
/// negative value as their (rejected) value, so the error names the option.
#[derive(Debug, Args)]
pub struct PlayArgs {
    /// Play without a window or audio device (scripted input; screenshots and state.txt go to
    /// --out).
    #[arg(long)]
    pub headless: bool,
    /// Stop after N fixed steps of 1/60 s [default: 600 headless; windowed: until Esc].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub frames: Option<u64>,
    /// Scripted input: lines `STEP ACTION [ARGS]` (key_down Space, mouse_move 320 180, ...).
    #[arg(long, value_name = "FILE")]
    pub script: Option<PathBuf>,
    /// Headless: also write frame-NNNNN.png every K steps, K at least 1 (leave it out for no
    /// screenshots).
    #[arg(
        long,
        value_name = "K",
        value_parser = parse_every,
        allow_negative_numbers = true
    )]
    pub screenshot_every: Option<u64>,
    /// Headless: the folder for screenshots and state.txt, created if missing; an existing
    /// path that is not a folder is an error (windowed, F12 writes into ./screenshots).
    #[arg(long, value_name = "DIR", default_value = "out/play")]
    pub out: PathBuf,
    /// Window (or headless frame) size in pixels, WIDTHxHEIGHT, each side at least 1.
    #[arg(long, value_name = "WxH", default_value = "960x540", value_parser = parse_size)]
    pub size: Size,
    /// The level: 1 (the harbour) or 2 (a cove lit by three sweeping coloured spot lights).
    #[arg(
        long,
        value_name = "1|2",
        default_value_t = 1,
        value_parser = parse_level,
        allow_negative_numbers = true
    )]
    pub level: u32,
    /// Seed for the random numbers (any non-negative integer).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1,
        allow_negative_numbers = true
    )]
    pub seed: u64,
    /// The assets folder [default: ./assets if it exists, else the repository's assets/].
    #[arg(long, value_name = "DIR")]
    pub assets: Option<PathBuf>,
}

/// Options of `game fps`.
#[derive(Debug, Args)]
pub struct FpsArgs {
    /// Measure at this size only, WIDTHxHEIGHT in pixels, each side at least 1 [default:
    /// 640x360 and 1280x720].
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<Size>,
    /// Frames to time for each level and size (at least 1).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 120,
        value_parser = parse_count,
        allow_negative_numbers = true
    )]
    pub frames: u64,
}

/// Arguments of `game render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The scene file to render (RON, see assets/scenes/).
    #[arg(value_name = "SCENE.ron")]
    pub scene: PathBuf,
    /// The PNG to write, or `-` for standard output. An existing file is only replaced if it
    /// is a regular file holding a PNG (folders, FIFOs, devices and symbolic links are
    /// refused); missing parent folders are created.
    #[arg(short, long, value_name = "FILE.png")]
    pub out: PathBuf,
    /// Image size in pixels, WIDTHxHEIGHT, each side at least 1 [default: the scene's size,
    /// else 640x480].
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<Size>,
    /// Lighting, overriding the scene's lighting_mode [default: the scene's, else per-vertex].
    #[arg(long, value_enum, value_name = "MODE")]
    pub lighting: Option<Lighting>,
    /// Scene time in seconds, any finite number (water and ripple scenes animate with it)
    /// [default: the scene's].
    #[arg(
        long,
        value_name = "SECONDS",
        value_parser = parse_time,
        allow_negative_numbers = true
    )]
    pub time: Option<f64>,
    /// Render a debug view instead of the lit picture: lit, normals, depth, lights,
    /// difference or wireframe (see `game view`'s keys 0-5).
    #[arg(long, value_name = "NAME", default_value = "lit", value_parser = parse_view)]
    pub view: engine::DebugView,
    /// Keep the render target's alpha in the PNG (by default it is written opaque, as a
    /// D3D9 back buffer is presented; the alpha is what the pixel stages wrote).
    #[arg(long)]
    pub keep_alpha: bool,
}

/// Arguments of `game view`.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// The scene file to show (RON, see assets/scenes/).
    #[arg(value_name = "SCENE.ron")]
    pub scene: PathBuf,
    /// Scene time to start at, seconds, any finite number [default: the scene's].
    #[arg(
        long,
        value_name = "SECONDS",
        value_parser = parse_time,
        allow_negative_numbers = true
    )]
    pub time: Option<f64>,
    /// Start with the scene clock paused.
    #[arg(long)]
    pub paused: bool,
    /// The debug view to start with: lit, normals, depth, lights, difference or wireframe.
    #[arg(long, value_name = "NAME", default_value = "lit", value_parser = parse_view)]
    pub view: engine::DebugView,
    /// Window size in pixels, WIDTHxHEIGHT [default: the scene's size, else 960x540].
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<Size>,
    /// Scripted input (as `game play --script`), for tests and demos.
    #[arg(long, value_name = "FILE")]
    pub script: Option<PathBuf>,
    /// Stop after N fixed steps of 1/60 s [default: until Esc or the window closes].
    #[arg(long, value_name = "N", value_parser = parse_count, allow_negative_numbers = true)]
    pub frames: Option<u64>,
    /// The assets folder (the overlay font) [default: ./assets if it exists, else the
    /// repository's assets/].
    #[arg(long, value_name = "DIR")]
    pub assets: Option<PathBuf>,
}

/// Parses a debug view name (`normals`; see [`engine::DebugView::TABLE`]).
pub fn parse_view(s: &str) -> Result<engine::DebugView, String> {
    s.trim().parse()
}

/// `--lighting`: how a scene is lit (the engine's [`engine::LightingMode`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Lighting {
    /// D3D9's: light each vertex, interpolate the lit colours.
    PerVertex,
    /// The same equations for each pixel.
    PerPixel,
}

impl From<Lighting> for engine::LightingMode {
    fn from(l: Lighting) -> Self {
        match l {
            Lighting::PerVertex => engine::LightingMode::PerVertex,
            Lighting::PerPixel => engine::LightingMode::PerPixel,
        }
    }
}

/// Parses `WIDTHxHEIGHT` (`640x480`; `x` or `X`, spaces around the numbers allowed), each
/// side a whole number of pixels, at least 1.
pub fn parse_size(s: &str) -> Result<Size, String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or("expected WIDTHxHEIGHT, like 640x480")?;
    let side = |v: &str, what: &str| -> Result<u32, String> {
        let v = v.trim();
        let n: u32 = v
            .parse()
            .map_err(|_| format!("the {what} `{v}` is not a whole number of pixels"))?;
        if n == 0 {
            return Err(format!(
                "the {what} must be at least 1 (sizes are at least 1x1)"
            ));
        }
        Ok(n)
    };
    Ok((side(w, "width")?, side(h, "height")?))
}

/// Parses a level number: 1 or 2 (anything else, `4294967297` included, is an error).
pub fn parse_level(s: &str) -> Result<u32, String> {
    match s.trim().parse::<u64>() {
        Ok(n @ 1..=2) => Ok(n as u32),
        _ => Err("there are two levels: 1 and 2".into()),
    }
}

/// Parses a whole number, at least 1.
pub fn parse_count(s: &str) -> Result<u64, String> {
    match s.trim().parse::<u64>() {
        Ok(0) => Err("must be at least 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err("expected a whole number, at least 1".into()),
    }
}

/// Parses `--screenshot-every`: a whole number of steps, at least 1.
pub fn parse_every(s: &str) -> Result<u64, String> {
    match s.trim().parse::<u64>() {
        Ok(0) => Err("must be at least 1; leave it out for no screenshots".into()),
        Ok(n) => Ok(n),
        Err(_) => Err("expected a whole number of steps, at least 1".into()),
    }
}

/// Parses a finite number of seconds (`7.5`, `-2`, `1e3`; not `inf` or `NaN`).
pub fn parse_time(s: &str) -> Result<f64, String> {
    let t: f64 = s
        .trim()
        .parse()
        .map_err(|_| "expected a number of seconds, like 7.5".to_string())?;
    if !t.is_finite() {
        return Err("the time must be finite".into());
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_command_line_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn sizes_parse_and_junk_is_rejected() {
        assert_eq!(parse_size("640x480"), Ok((640, 480)));
        assert_eq!(parse_size(" 1 X 2 "), Ok((1, 2)));
        for bad in [
            "0x10",
            "10x0",
            "640",
            "x",
            "ax2",
            "-1x2",
            "4294967296x1",
            "",
        ] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn times_must_be_finite_numbers() {
        assert_eq!(parse_time("7.5"), Ok(7.5));
        assert_eq!(parse_time("-2"), Ok(-2.0));
        for bad in ["inf", "-inf", "NaN", "1e999", "soon", ""] {
            assert!(parse_time(bad).is_err(), "{bad}");
        }
    }

    fn parse(args: &[&str]) -> Result<Command, clap::Error> {
        Cli::try_parse_from(std::iter::once("game").chain(args.iter().copied()))
            .map(Cli::into_command)
    }

    #[test]
    fn play_is_the_default_with_or_without_the_word() {
        for args in [&[][..], &["play"], &["--headless", "--level", "2"]] {
            let Ok(Command::Play(p)) = parse(args) else {
                panic!("{args:?} plays");
            };
            assert_eq!(p.size, (960, 540));
            assert_eq!(p.seed, 1);
            assert_eq!(p.out, PathBuf::from("out/play"));
            assert_eq!(p.headless, !args.is_empty() && args[0] == "--headless");
            assert_eq!(p.level, if p.headless { 2 } else { 1 });
        }
        assert!(parse(&["--headless", "play"]).is_err());
        assert!(parse(&["dance"]).is_err());
    }

    #[test]
    fn levels_are_one_or_two() {
        for bad in ["0", "3", "4294967297", "-1", "one"] {
            assert!(parse(&["play", "--level", bad]).is_err(), "{bad}");
        }
    }

    #[test]
    fn render_takes_a_scene_an_output_and_typed_options() {
        let args = [
            "render",
            "s.ron",
            "-o",
            "o.png",
            "--lighting",
            "per-pixel",
            "--time",
            "-1.5",
        ];
        let Ok(Command::Render(r)) = parse(&args) else {
            panic!("render parses");
        };
        assert_eq!(r.scene, PathBuf::from("s.ron"));
        assert_eq!(r.out, PathBuf::from("o.png"));
        assert_eq!(r.lighting, Some(Lighting::PerPixel));
        assert_eq!(r.time, Some(-1.5));
        assert!(parse(&["render", "s.ron"]).is_err(), "--out is required");
        assert!(
            parse(&["render", "--out", "o.png"]).is_err(),
            "a scene is required"
        );
        assert!(parse(&["render", "a.ron", "b.ron", "-o", "o.png"]).is_err());
        assert!(parse(&["render", "s.ron", "-o", "o.png", "--lighting", "flat"]).is_err());
    }

    #[test]
    fn view_takes_a_scene_and_typed_options() {
        let args = [
            "view", "s.ron", "--time", "2", "--view", "Normals", "--paused",
        ];
        let Ok(Command::View(v)) = parse(&args) else {
            panic!("view parses");
        };
        assert_eq!(v.scene, PathBuf::from("s.ron"));
        assert_eq!((v.time, v.paused, v.size), (Some(2.0), true, None));
        assert_eq!(v.view, engine::DebugView::Normals);
        let e = parse(&["view", "s.ron", "--view", "x-ray"]).unwrap_err();
        assert!(e.to_string().contains("normals"), "{e}");
        assert!(parse(&["view"]).is_err(), "a scene is required");
        let Ok(Command::Render(r)) = parse(&["render", "s.ron", "-o", "o.png"]) else {
            panic!("render parses");
        };
        assert_eq!(
            r.view,
            engine::DebugView::Off,
            "render draws the lit picture by default"
        );
    }

    #[test]
    fn fps_defaults_to_120_frames_at_two_sizes() {
        let Ok(Command::Fps(f)) = parse(&["fps"]) else {
            panic!("fps parses");
        };
        assert_eq!((f.frames, f.size), (120, None));
        assert!(parse(&["fps", "--frames", "0"]).is_err());
    }

    #[test]
    fn screenshots_every_zero_steps_is_an_error() {
        let Ok(Command::Play(p)) = parse(&["play", "--screenshot-every", "5"]) else {
            panic!("parses");
        };
        assert_eq!(p.screenshot_every, Some(5));
        let e = parse(&["play", "--screenshot-every", "0"]).unwrap_err();
        assert!(e.to_string().contains("leave it out"), "{e}");
        assert!(parse(&["play", "--screenshot-every", "-1"]).is_err());
    }
}
