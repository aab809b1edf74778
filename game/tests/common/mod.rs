//! What the game's windowed tests share: an Xvfb display for the test's lifetime.

use std::path::PathBuf;
use std::process::{Child, Command, Stdio};

/// Kills the child process when dropped (a failing test leaves nothing running).
pub struct KillOnDrop(pub Child);

impl Drop for KillOnDrop {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A running Xvfb server, stopped when dropped.
pub struct Xvfb {
    /// The `DISPLAY` to give the game (`:N`).
    pub display: String,
    _server: KillOnDrop,
}

fn find_xvfb() -> Option<PathBuf> {
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|p| p.join("Xvfb"))
            .find(|p| p.is_file())
    })
}

impl Xvfb {
    /// Starts Xvfb on display `:base + pid % 200` with a `WxHx24` screen. Without Xvfb: a
    /// failure under `CI=true`, else `None` after printing `SKIPPED` (the caller returns).
    pub fn start(base: u32, screen: &str) -> Option<Self> {
        let Some(xvfb) = find_xvfb() else {
            assert_ne!(
                std::env::var("CI").as_deref(),
                Ok("true"),
                "Xvfb is missing (tests/run-all.sh installs xvfb)"
            );
            eprintln!("SKIPPED: no Xvfb on this machine (apt install xvfb)");
            return None;
        };
        let display = format!(":{}", base + std::process::id() % 200);
        let server = Command::new(xvfb)
            .args([display.as_str(), "-screen", "0", screen, "-nolisten", "tcp"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(800));
        Some(Self {
            display,
            _server: KillOnDrop(server),
        })
    }
}
