//! `AgedCache`: a map of GPU objects that forgets entries no frame has used for a while
//! (targets and readback buffers of window sizes no longer drawn).

use std::hash::Hash;

use rustc_hash::FxHashMap;

/// Frames an unused entry is kept (a resize back and forth within this many frames reuses
/// the old targets).
pub const KEEP_FRAMES: u64 = 8;

/// Entries keyed by `K`, each remembering the frame it was last used in.
pub struct AgedCache<K, V> {
    frame: u64,
    entries: FxHashMap<K, (V, u64)>,
    created: usize,
}

impl<K, V> Default for AgedCache<K, V> {
    fn default() -> Self {
        Self {
            frame: 0,
            entries: FxHashMap::default(),
            created: 0,
        }
    }
}

impl<K: Eq + Hash, V: Clone> AgedCache<K, V> {
    /// Starts a frame and drops the entries unused for more than [`KEEP_FRAMES`] frames.
    pub fn begin_frame(&mut self) {
        self.frame += 1;
        let frame = self.frame;
        self.entries
            .retain(|_, (_, last)| frame - *last <= KEEP_FRAMES);
    }

    /// The entry for `key` (made by `make` on first use), marked used in this frame.
    pub fn get_or_make(&mut self, key: K, make: impl FnOnce() -> V) -> V {
        let frame = self.frame;
        let created = &mut self.created;
        let entry = self.entries.entry(key).or_insert_with(|| {
            *created += 1;
            (make(), frame)
        });
        entry.1 = frame;
        entry.0.clone()
    }

    /// How many entries were ever made (flat while frames reuse them).
    pub fn created(&self) -> usize {
        self.created
    }

    /// Entries held now.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether nothing is held.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unused_entries_go_after_keep_frames_and_used_ones_stay() {
        let mut c: AgedCache<u32, u32> = AgedCache::default();
        c.begin_frame();
        assert_eq!(c.get_or_make(640, || 1), 1);
        assert_eq!(c.get_or_make(1280, || 2), 2);
        for _ in 0..KEEP_FRAMES {
            c.begin_frame();
            c.get_or_make(640, || unreachable!());
        }
        assert_eq!(c.len(), 2, "1280 was used {KEEP_FRAMES} frames ago: kept");
        c.begin_frame();
        assert_eq!(c.len(), 1, "now it is older: dropped");
        assert_eq!(c.get_or_make(1280, || 3), 3, "made again on use");
        assert_eq!(c.created(), 3);
    }
}
