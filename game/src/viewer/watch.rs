//! `FileWatch`: tells the viewer when the scene file or a file it refers to changed on disk
//! (the `notify` crate: inotify on Linux). The folders holding the files are watched (an
//! editor that saves by writing a new file and renaming it over the old one replaces the
//! file's inode, which a watch on the file itself would lose), and events are kept only
//! for the watched files. Bursts of events (an editor's write, truncate, rename) are
//! settled: [`FileWatch::changed`] reports a change once no event came for
//! [`SETTLE`].

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

use notify::{RecursiveMode, Watcher};

/// How long the files must stay quiet after an event before a change is reported.
pub const SETTLE: Duration = Duration::from_millis(100);

/// Watches a set of files.
pub struct FileWatch {
    watcher: notify::RecommendedWatcher,
    events: Receiver<notify::Result<notify::Event>>,
    /// The watched files, as absolute paths (folder canonicalised, file name kept).
    files: HashSet<PathBuf>,
    folders: HashSet<PathBuf>,
    /// When the last event for a watched file came (a change not yet reported).
    pending: Option<Instant>,
}

/// `path` with its folder made absolute and canonical (the file itself may not exist
/// yet: a broken reference is watched until it appears).
fn absolute(path: &Path) -> PathBuf {
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let folder = folder.canonicalize().unwrap_or(folder);
    match path.file_name() {
        Some(name) => folder.join(name),
        None => folder,
    }
}

impl FileWatch {
    /// A watch with no files yet.
    pub fn new() -> Result<Self, String> {
        let (tx, events) = channel();
        let watcher = notify::recommended_watcher(tx)
            .map_err(|e| format!("cannot watch files for changes: {e}"))?;
        Ok(Self {
            watcher,
            events,
            files: HashSet::new(),
            folders: HashSet::new(),
            pending: None,
        })
    }

    /// Watches exactly `files` from now on (the folders no longer needed are released).
    /// Returns the folders that could not be watched, with the reason (a folder that does
    /// not exist yet); they are tried again at the next call.
    pub fn set_files(&mut self, files: &[PathBuf]) -> Vec<String> {
        self.files = files.iter().map(|f| absolute(f)).collect();
        let folders: HashSet<PathBuf> = self
            .files
            .iter()
            .filter_map(|f| f.parent().map(Path::to_path_buf))
            .collect();
        for gone in self.folders.difference(&folders) {
            let _ = self.watcher.unwatch(gone);
        }
        let mut failed = Vec::new();
        let mut watched = folders.clone();
        for folder in folders.difference(&self.folders) {
            if let Err(e) = self.watcher.watch(folder, RecursiveMode::NonRecursive) {
                failed.push(format!("{}: {e}", folder.display()));
                watched.remove(folder); // tried again at the next set_files
            }
        }
        self.folders = watched;
        failed
    }

    /// The number of files watched.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// Whether no file is watched.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// Takes the events that came; true once a watched file changed and then stayed
    /// quiet for [`SETTLE`] (reported once per settled burst).
    pub fn changed(&mut self) -> bool {
        self.changed_at(Instant::now())
    }

    fn changed_at(&mut self, now: Instant) -> bool {
        while let Ok(event) = self.events.try_recv() {
            let Ok(event) = event else { continue };
            if matches!(event.kind, notify::EventKind::Access(_)) {
                continue;
            }
            if event
                .paths
                .iter()
                .any(|p| self.files.contains(&absolute(p)))
            {
                self.pending = Some(now);
            }
        }
        match self.pending {
            Some(at) if now.duration_since(at) >= SETTLE => {
                self.pending = None;
                true
            }
            _ => false,
        }
    }
}
