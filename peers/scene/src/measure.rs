//! What both peers measure the same way: time to the first steady frame, peak memory, and
//! the output line format.
//!
//! Time to first frame: which frame first equals the steady-state image.
//!
//! Every frame is read back and hashed. The run stops once the image has not changed for
//! [`STEADY_FRAMES`] frames and [`STEADY_SECONDS`], and no pipeline has been pending for as
//! many frames (Bevy compiles pipelines asynchronously, so its first frames can be empty and
//! a slow compile must not pass for a steady image); after [`MAX_SECONDS`] the run gives up
//! ([`Steady::timed_out`]). The first frame equal to the steady image is the one after the
//! last change.

use std::hash::{Hash, Hasher};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// Frames the image must stay unchanged.
pub const STEADY_FRAMES: u32 = 20;
/// Seconds the image must stay unchanged.
pub const STEADY_SECONDS: f64 = 2.0;
/// Longest run, seconds.
pub const MAX_SECONDS: f64 = 120.0;

/// The change tracker.
pub struct Steady {
    start: Instant,
    frames: u32,
    last_hash: Option<u64>,
    changed_frame: u32,
    changed_at: Instant,
    changed_unix_ns: u128,
    busy_frame: Option<u32>,
}

impl Default for Steady {
    fn default() -> Self {
        Self {
            start: Instant::now(),
            frames: 0,
            last_hash: None,
            changed_frame: 0,
            changed_at: Instant::now(),
            changed_unix_ns: 0,
            busy_frame: None,
        }
    }
}

fn unix_ns() -> u128 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap_or(Duration::ZERO)
        .as_nanos()
}

impl Steady {
    /// Records a finished frame's pixels; `busy`: pipelines were still compiling.
    pub fn frame(&mut self, pixels: &[u8], busy: bool) {
        if busy {
            self.busy_frame = Some(self.frames);
        }
        let mut h = std::hash::DefaultHasher::new();
        pixels.hash(&mut h);
        let hash = h.finish();
        if self.last_hash != Some(hash) {
            self.last_hash = Some(hash);
            self.changed_frame = self.frames;
            self.changed_at = Instant::now();
            self.changed_unix_ns = unix_ns();
        }
        self.frames += 1;
    }

    /// Whether the image has been steady long enough (or the run timed out).
    pub fn settled(&self) -> bool {
        let steady_for = self.frames - self.changed_frame;
        let idle_for = self.busy_frame.map_or(self.frames, |b| self.frames - b - 1);
        (steady_for > STEADY_FRAMES
            && idle_for >= STEADY_FRAMES
            && self.changed_at.elapsed().as_secs_f64() >= STEADY_SECONDS)
            || self.timed_out()
    }

    /// Whether [`MAX_SECONDS`] passed without a steady image.
    pub fn timed_out(&self) -> bool {
        self.start.elapsed().as_secs_f64() >= MAX_SECONDS
    }

    /// Wall clock (ns since the Unix epoch) when the first steady frame had finished.
    pub fn first_unix_ns(&self) -> u128 {
        self.changed_unix_ns
    }

    /// Its frame number (0: the very first frame).
    pub fn first_frame(&self) -> u32 {
        self.changed_frame
    }
}

/// Renders `warmup` untimed frames, then `frames` timed ones (`frame` returns once the GPU
/// finished its frame), and prints the `frame_ms` and `cpu_ms_per_frame` lines.
pub fn time_frames<E>(
    warmup: u32,
    frames: u32,
    mut frame: impl FnMut() -> Result<(), E>,
) -> Result<(), E> {
    let mut frame_ms = Vec::new();
    let mut cpu = CpuSplit::default();
    for k in 0..warmup + frames {
        if k == warmup {
            cpu = CpuSplit::now();
        }
        let t = Instant::now();
        frame()?;
        if k >= warmup {
            frame_ms.push(t.elapsed().as_secs_f64() * 1e3);
        }
    }
    println!("frame_ms {}", join(&frame_ms));
    // app, driver (vertex stage), rasteriser (pixel stage): see CpuSplit
    println!(
        "cpu_ms_per_frame {}",
        CpuSplit::now().per_frame_ms(&cpu, frames)
    );
    Ok(())
}

/// Numbers as one space-separated line (3 decimals).
fn join(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:.3}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Peak resident set of this process, KiB (`VmHWM` in /proc/self/status; 0 if unknown).
pub fn peak_rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        })
        .unwrap_or(0)
}

/// CPU seconds used so far, by who used them. On a machine without a GPU, Mesa's software
/// Vulkan driver is the GPU and its threads show where the "GPU" time goes:
/// - `app`: the main thread and the threads the application named itself (Bevy's task
///   pools): the engine's own CPU work;
/// - `driver`: the unnamed threads (they carry the process's name): lavapipe's queue thread,
///   which runs the vertex stage, clipping, triangle setup and binning, and the driver's
///   other, mostly idle, helpers;
/// - `raster`: the `llvmpipe-N` threads, which rasterise and run the pixel stage.
///
/// Mesa's shader disk-cache thread (`...:disk$N`) counts as `driver`. On a real GPU the
/// last two are near zero. From /proc/self/task/*/schedstat (nanoseconds on the CPU) and
/// the thread names in .../stat; zeros where /proc is missing.
#[derive(Clone, Copy, Debug, Default)]
pub struct CpuSplit {
    /// The application's threads, seconds.
    pub app: f64,
    /// The driver's unnamed threads (vertex stage, setup), seconds.
    pub driver: f64,
    /// The rasteriser threads (pixel stage), seconds.
    pub raster: f64,
}

impl CpuSplit {
    /// The split now.
    pub fn now() -> Self {
        let pid = std::process::id().to_string();
        let own = std::fs::read_to_string("/proc/self/comm").unwrap_or_default();
        let own = own.trim();
        let mut split = Self::default();
        let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
            return split;
        };
        for task in tasks.flatten() {
            let Ok(stat) = std::fs::read_to_string(task.path().join("stat")) else {
                continue;
            };
            // pid (comm) state ...: comm may hold spaces, the fields follow the last ')'
            let (Some(open), Some(close)) = (stat.find('('), stat.rfind(')')) else {
                continue;
            };
            let comm = &stat[open + 1..close];
            // schedstat: nanoseconds on the CPU, nanoseconds waiting, time slices
            let seconds = std::fs::read_to_string(task.path().join("schedstat"))
                .ok()
                .and_then(|t| t.split_whitespace().next()?.parse::<u64>().ok())
                .unwrap_or(0) as f64
                * 1e-9;
            let main = task.file_name().to_str() == Some(pid.as_str());
            if comm.starts_with("llvmpipe") {
                split.raster += seconds;
            } else if !main && (comm == own || comm.contains(":disk$")) {
                split.driver += seconds;
            } else {
                split.app += seconds;
            }
        }
        split
    }

    /// `self - earlier`, per frame of `frames`, milliseconds: "app driver raster".
    pub fn per_frame_ms(&self, earlier: &Self, frames: u32) -> String {
        let ms = |a: f64, b: f64| (a - b) * 1e3 / frames.max(1) as f64;
        format!(
            "{:.2} {:.2} {:.2}",
            ms(self.app, earlier.app),
            ms(self.driver, earlier.driver),
            ms(self.raster, earlier.raster)
        )
    }
}
