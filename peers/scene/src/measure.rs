//! What both peers measure the same way: time to the first steady frame, peak memory, and
//! the output line format.
//!
//! Time to first frame: which frame first equals the steady-state image.
//!
//! Every frame is read back and hashed. The run stops once the image has not changed for
//! [`STEADY_FRAMES`] frames and [`STEADY_SECONDS`] (or after [`MAX_SECONDS`]); the first
//! frame equal to the steady image is the one after the last change. The Bevy peer applies
//! the same rule (its pipelines compile asynchronously, so its first frames can be empty).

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
    /// Records a finished frame's pixels.
    pub fn frame(&mut self, pixels: &[u8]) {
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

    /// Whether the image has been steady long enough (or the run is over).
    pub fn settled(&self) -> bool {
        let steady_for = self.frames - self.changed_frame;
        (steady_for > STEADY_FRAMES && self.changed_at.elapsed().as_secs_f64() >= STEADY_SECONDS)
            || self.start.elapsed().as_secs_f64() >= MAX_SECONDS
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

/// Numbers as one space-separated line (3 decimals).
pub fn join(values: &[f64]) -> String {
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

/// CPU seconds the application's own threads have used so far: the main thread and the
/// threads the application named itself (Bevy's task pools). Mesa's threads, the stand-in
/// GPU on a machine without one, are left out: the `llvmpipe-N` rasterisers, lavapipe's
/// queue thread (unnamed: it carries the process's name, and runs the vertex stage) and
/// the shader disk cache (`...:disk$N`). From /proc/self/task/*/stat, clock-tick
/// resolution (10 ms per thread); 0 where /proc is missing.
pub fn app_cpu_seconds() -> f64 {
    let pid = std::process::id().to_string();
    let own = std::fs::read_to_string("/proc/self/comm").unwrap_or_default();
    let own = own.trim();
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
        return 0.0;
    };
    let mut ticks = 0u64;
    for task in tasks.flatten() {
        let Ok(stat) = std::fs::read_to_string(task.path().join("stat")) else {
            continue;
        };
        // pid (comm) state ...: comm may hold spaces, the fields follow the last ')'
        let (Some(open), Some(close)) = (stat.find('('), stat.rfind(')')) else {
            continue;
        };
        let comm = &stat[open + 1..close];
        let main = task.file_name().to_str() == Some(pid.as_str());
        let mesa = comm == own || comm.starts_with("llvmpipe") || comm.contains(":disk$");
        if !main && mesa {
            continue;
        }
        let fields: Vec<&str> = stat[close + 1..].split_whitespace().collect();
        // after the comm: state is field 0, utime field 11, stime field 12
        let field = |k: usize| {
            fields
                .get(k)
                .and_then(|v| v.parse::<u64>().ok())
                .unwrap_or(0)
        };
        ticks += field(11) + field(12);
    }
    ticks as f64 / CLOCK_TICKS_PER_SECOND
}

/// The kernel's USER_HZ for /proc times: 100 on Linux (fixed by the kernel ABI).
const CLOCK_TICKS_PER_SECOND: f64 = 100.0;
