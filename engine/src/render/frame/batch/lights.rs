//! Light culling: an object keeps only the lights whose range reaches its bounding sphere,
//! in camera space where D3D9 measures range (exact: a light beyond range adds exactly 0).
//! Lists keep the lights' frame order, so sums match the unculled ones bit for bit, and
//! equal lists are stored once.

use std::hash::BuildHasher;

use glam::Vec3;

use crate::light::LightKind;
use crate::render::frame::extract::ExtractedLight;
use rustc_hash::FxBuildHasher;

/// Lights sorted by camera-space x, for culling by a sweep: an object tests only the
/// point and spot lights whose x lies within its radius plus the largest reach.
#[derive(Default)]
struct LightSweep {
    /// (x, reach, index) of point and spot lights, by x.
    local: Vec<(f32, f32, u32)>,
    /// Positions by light index.
    positions: Vec<Vec3>,
    /// Directional lights (always kept).
    directional: Vec<u32>,
    max_reach: f32,
}

impl LightSweep {
    /// Rebuilds the sweep for this frame's lights (reusing its storage).
    fn rebuild(&mut self, lights: &[ExtractedLight]) {
        self.local.clear();
        self.directional.clear();
        self.positions.clear();
        self.positions.extend(lights.iter().map(|l| l.position));
        self.max_reach = 0.0;
        for (i, l) in lights.iter().enumerate() {
            if l.kind == LightKind::Directional {
                self.directional.push(i as u32);
            } else {
                // D3D9 lights a vertex at d <= range; the margin covers f32 rounding.
                let reach = l.range * (1.0 + 1e-5) + 1e-5;
                self.max_reach = self.max_reach.max(reach);
                self.local.push((l.position.x, reach, i as u32));
            }
        }
        // The order of equal x does not matter (the result is a mask).
        self.local.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    }

    /// The indices (ascending, as the unculled order, so sums match bit for bit) of the
    /// lights reaching the sphere. `mask` is scratch: one bit per light.
    fn reaching(&self, centre: Vec3, radius: f32, mask: &mut Vec<u64>, out: &mut Vec<u32>) {
        mask.clear();
        mask.resize(self.positions.len().div_ceil(64), 0);
        for &i in &self.directional {
            mask[i as usize / 64] |= 1 << (i % 64);
        }
        let lo = centre.x - radius - self.max_reach;
        let hi = centre.x + radius + self.max_reach;
        let start = self.local.partition_point(|l| l.0 < lo);
        for &(x, reach, i) in &self.local[start..] {
            if x > hi {
                break;
            }
            let r = reach + radius;
            if self.positions[i as usize].distance_squared(centre) <= r * r {
                mask[i as usize / 64] |= 1 << (i % 64);
            }
        }
        out.clear();
        for (w, &word) in mask.iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                out.push(w as u32 * 64 + bits.trailing_zeros());
                bits &= bits - 1;
            }
        }
    }
}

/// The distinct light lists of a frame, each stored once in the light-index buffer: a
/// hash table of (offset, length, hash) entries whose keys are the stored lists themselves
/// (no allocation per list once sizes settle).
#[derive(Default)]
struct ListSet {
    table: hashbrown::HashTable<(u32, u32, u64)>,
}

impl ListSet {
    fn clear(&mut self) {
        self.table.clear();
    }

    /// The offset of `list` in `indices`, appending it when not stored yet.
    fn offset_of(&mut self, list: &[u32], indices: &mut Vec<u32>) -> u32 {
        let hash = FxBuildHasher.hash_one(list);
        let stored = |&(offset, len, _): &(u32, u32, u64)| {
            indices[offset as usize..(offset + len) as usize] == *list
        };
        if let Some(&(offset, _, _)) = self.table.find(hash, stored) {
            return offset;
        }
        let offset = indices.len() as u32;
        indices.extend_from_slice(list);
        self.table
            .insert_unique(hash, (offset, list.len() as u32, hash), |e| e.2);
        offset
    }
}

/// The light-culling stage, with its scratch.
#[derive(Default)]
pub(super) struct LightCuller {
    sweep: LightSweep,
    lists: ListSet,
    mask: Vec<u64>,
    list: Vec<u32>,
    count: u32,
}

impl LightCuller {
    /// Starts a frame with these lights (the full list, `0..count`, is at offset 0 of the
    /// light-index buffer).
    pub fn begin_frame(&mut self, lights: &[ExtractedLight]) {
        self.sweep.rebuild(lights);
        self.lists.clear();
        self.count = lights.len() as u32;
    }

    /// The light list (offset into `indices`, count) of an object with this camera-space
    /// bounding sphere; every light when there is no sphere (culling off, or a projective
    /// matrix).
    pub fn list_for(&mut self, sphere: Option<(Vec3, f32)>, indices: &mut Vec<u32>) -> (u32, u32) {
        let Some((centre, radius)) = sphere else {
            return (0, self.count);
        };
        self.sweep
            .reaching(centre, radius, &mut self.mask, &mut self.list);
        if self.list.len() == self.count as usize {
            return (0, self.count);
        }
        let offset = self.lists.offset_of(&self.list, indices);
        (offset, self.list.len() as u32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Equal lists are stored once, different ones each once, even when they share a hash.
    #[test]
    fn equal_lists_are_stored_once() {
        let mut set = ListSet::default();
        let mut indices = vec![0, 1, 2, 3];
        let a = set.offset_of(&[1, 3], &mut indices);
        let b = set.offset_of(&[2], &mut indices);
        assert_eq!((a, b), (4, 6));
        assert_eq!(set.offset_of(&[1, 3], &mut indices), a);
        assert_eq!(set.offset_of(&[2], &mut indices), b);
        let empty = set.offset_of(&[], &mut indices);
        assert_eq!(set.offset_of(&[], &mut indices), empty);
        assert_eq!(indices, [0, 1, 2, 3, 1, 3, 2]);
        // a forced collision: another list ([1, 3] at 4) stored under [0, 2]'s hash
        let h = FxBuildHasher.hash_one([0u32, 2].as_slice());
        set.table.insert_unique(h, (4, 2, h), |e| e.2);
        let c = set.offset_of(&[0, 2], &mut indices);
        assert_eq!(c, 7);
        assert_eq!(set.offset_of(&[0, 2], &mut indices), c);
        assert_eq!(&indices[7..], [0, 2]);
    }
}
