//! `Audio`: looping ambience and one-shot effects through rodio. Without a sound device the
//! game runs silent: one log line, never a panic or a hang.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::file_input::{read_input, SOUND_LIMIT};

/// A sound file could not be loaded.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct AudioError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong.
    pub message: String,
}

/// The audio output, or silence.
pub struct Audio {
    sink: Option<rodio::MixerDeviceSink>,
    sounds: HashMap<String, Arc<[u8]>>,
    loops: Vec<rodio::Player>,
    /// One-shot effects started (counted even when silent, for tests).
    pub effects_played: usize,
}

impl Audio {
    /// Opens the default output device; on failure logs once and stays silent.
    pub fn open() -> Self {
        let sink = match rodio::DeviceSinkBuilder::open_default_sink() {
            Ok(mut sink) => {
                sink.log_on_drop(false);
                Some(sink)
            }
            Err(e) => {
                log::warn!("no audio device ({e}): running silent");
                eprintln!("audio: no sound device ({e}); running silent");
                None
            }
        };
        Self {
            sink,
            sounds: HashMap::new(),
            loops: Vec::new(),
            effects_played: 0,
        }
    }

    /// No device at all (headless play, tests).
    pub fn silent() -> Self {
        Self {
            sink: None,
            sounds: HashMap::new(),
            loops: Vec::new(),
            effects_played: 0,
        }
    }

    /// Whether sound is actually playing somewhere.
    pub fn is_audible(&self) -> bool {
        self.sink.is_some()
    }

    /// Loads a sound file (WAV) under `name`, decoding it once to check it. Errors name the
    /// file (missing, unreadable, not a supported sound).
    pub fn load(&mut self, name: &str, path: impl AsRef<Path>) -> Result<(), AudioError> {
        let path = path.as_ref();
        let err = |message: String| AudioError {
            path: path.to_path_buf(),
            message,
        };
        let bytes: Arc<[u8]> = read_input(path, SOUND_LIMIT, "sound")
            .map_err(|e| err(format!("cannot read: {e}")))?
            .into();
        rodio::Decoder::new(std::io::Cursor::new(bytes.clone()))
            .map_err(|e| err(format!("not a playable sound: {e}")))?;
        self.sounds.insert(name.to_string(), bytes);
        Ok(())
    }

    fn source(&self, name: &str) -> Option<rodio::Decoder<std::io::Cursor<Arc<[u8]>>>> {
        let bytes = self.sounds.get(name)?.clone();
        rodio::Decoder::new(std::io::Cursor::new(bytes)).ok()
    }

    /// Starts `name` looping forever at `volume` (0..1).
    pub fn play_loop(&mut self, name: &str, volume: f32) {
        use rodio::Source;
        let (Some(sink), Some(source)) = (&self.sink, self.source(name)) else {
            return;
        };
        let player = rodio::Player::connect_new(sink.mixer());
        player.append(source.repeat_infinite().amplify(volume.clamp(0.0, 1.0)));
        self.loops.push(player);
    }

    /// Plays `name` once at `volume` (0..1).
    pub fn play(&mut self, name: &str, volume: f32) {
        use rodio::Source;
        self.effects_played += 1;
        if let (Some(sink), Some(source)) = (&self.sink, self.source(name)) {
            sink.mixer().add(source.amplify(volume.clamp(0.0, 1.0)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sounds_load_and_bad_files_are_errors() {
        let mut a = Audio::silent();
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/audio");
        for name in ["waves", "splash", "bell", "crash"] {
            a.load(name, format!("{dir}/{name}.wav")).unwrap();
        }
        a.play("splash", 0.5);
        a.play_loop("waves", 0.3);
        assert_eq!(a.effects_played, 1);
        let e = a.load("x", "no/such.wav").unwrap_err().to_string();
        assert!(
            e.contains("no/such.wav") && e.contains("cannot read"),
            "{e}"
        );
        let tmp = std::env::temp_dir().join(format!("engine-audio-{}.wav", std::process::id()));
        std::fs::write(&tmp, b"RIFF nonsense").unwrap();
        let e = a.load("x", &tmp).unwrap_err().to_string();
        assert!(e.contains("not a playable sound"), "{e}");
        let e = a.load("x", "/dev/zero").unwrap_err().to_string();
        assert!(
            e.contains("/dev/zero") && e.contains("not a regular file"),
            "{e}"
        );
    }
}
