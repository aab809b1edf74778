//! The draw order, and the instance slots each (pipeline, mesh) bucket keeps across frames.
//!
//! Grouped: by (group, mesh rank), entity order inside a bucket (a stable counting sort;
//! the number of buckets is small). Each bucket owns a range of instance slots with slack,
//! kept from frame to frame while its count fits, so removing an entity shifts only the
//! rest of its own bucket and adding one at the end of a bucket shifts nothing; unused
//! slots are [`HOLE`]. A new or outgrown bucket gets a new range after the others; ranges
//! are compacted when they hold more than twice what is drawn.
//! Not grouped: entity order.

use super::groups::Groups;
use super::Staged;
use crate::render::shaders::pipelines::PipelineKey;
use rustc_hash::FxHashMap;

/// Marks an unused instance slot in the draw order.
pub(super) const HOLE: u32 = u32::MAX;

/// The id of a bucket: its group's pipeline key and its (mesh id, texture set). Texture
/// sets are numbered per frame, so a bucket keeps its slots across frames while the
/// frame's sets keep their order (always, when the textured entities do not change).
type BucketId = (PipelineKey, super::groups::RankId);

/// Where a bucket's instances live.
#[derive(Clone, Copy, Debug)]
struct BucketSlot {
    base: u32,
    capacity: u32,
}

/// The bucket-slot stage: each bucket's slot range, kept across frames.
#[derive(Default)]
pub(super) struct Buckets {
    /// Objects per dense bucket, then each bucket's next free slot.
    counts: Vec<u32>,
    slots: FxHashMap<BucketId, BucketSlot>,
}

impl Buckets {
    /// Puts `order` (sort key, index into `staged`) into draw order: bucket slots when
    /// `grouped` (holes for unused slots), else entity order.
    pub fn order(
        &mut self,
        order: &mut Vec<(u64, u32)>,
        staged: &[Staged],
        groups: &Groups,
        grouped: bool,
    ) {
        let (group_keys, rank_meshes) = (groups.keys(), groups.rank_meshes());
        let ranks = rank_meshes.len().max(1);
        let buckets = group_keys.len().max(1) * ranks;
        if !grouped || buckets > 4 * staged.len() + 64 {
            if !order.is_sorted_by_key(|(k, _)| *k) {
                order.sort_unstable_by_key(|(k, _)| *k);
            }
            return;
        }
        let dense = |st: &Staged| st.group as usize * ranks + st.rank as usize;
        let id = |b: usize| (group_keys[b / ranks], rank_meshes[b % ranks]);
        self.counts.clear();
        self.counts.resize(buckets, 0);
        // blended objects are the transparent phase, in no bucket
        for st in staged.iter().filter(|st| !st.blended) {
            self.counts[dense(st)] += 1;
        }
        let len = self.assign_slots(id);
        // Reuse `counts` as each bucket's next free slot.
        for (b, count) in self.counts.iter_mut().enumerate() {
            if *count > 0 {
                *count = self.slots[&id(b)].base;
            }
        }
        order.clear();
        order.resize(len as usize, (0, HOLE));
        for (i, st) in staged.iter().enumerate().filter(|(_, st)| !st.blended) {
            let next = &mut self.counts[dense(st)];
            order[*next as usize] = (0, i as u32);
            *next += 1;
        }
    }

    /// Keeps every bucket (dense index -> id by `id`) that still fits where it is; a new or
    /// outgrown bucket gets a fresh range after the others. When the ranges hold more than
    /// twice what is drawn, they are compacted first. Returns the end of the ranges.
    fn assign_slots(&mut self, id: impl Fn(usize) -> BucketId) -> u32 {
        let drawn: u32 = self.counts.iter().sum();
        if self.end() > 2 * drawn + 64 {
            self.slots.clear();
        }
        let mut next = self.end();
        for (b, &count) in self.counts.iter().enumerate() {
            if count > 0 && self.slots.get(&id(b)).is_none_or(|s| s.capacity < count) {
                let capacity = count + count / 4 + 4;
                self.slots.insert(
                    id(b),
                    BucketSlot {
                        base: next,
                        capacity,
                    },
                );
                next += capacity;
            }
        }
        self.end()
    }

    /// The end of the last range.
    fn end(&self) -> u32 {
        self.slots
            .values()
            .map(|s| s.base + s.capacity)
            .max()
            .unwrap_or(0)
    }
}
