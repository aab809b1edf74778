//! `StorageArray<T>`: one read-only storage binding of the frame's bind group: a growable GPU
//! buffer, a CPU mirror of what it holds, and a change-detected upload.
//!
//! Change detection: each frame's slice is compared with the mirror element by element and
//! only the differing runs are written (runs are joined across gaps of up to
//! [`JOIN_GAP`] equal elements, so a scattered change costs few `write_buffer` calls). When
//! the slice no longer fits, the buffer is replaced by one of the next power of two bytes at
//! or above what is needed, and everything is written; the caller must then rebuild the
//! bind group.

use crate::render::resources::grow_buffer::GrowBuffer;

/// Equal elements between two changed runs that still join them into one write.
pub const JOIN_GAP: usize = 4;

/// What one [`StorageArray::upload`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Upload {
    /// The buffer was replaced (the bind group must be rebuilt).
    pub grew: bool,
    /// Elements written this frame.
    pub written: usize,
}

/// A read-only storage buffer at `binding` of bind group 0, with a CPU mirror.
pub struct StorageArray<T> {
    binding: u32,
    buffer: GrowBuffer,
    mirror: Vec<T>,
    runs: Vec<std::ops::Range<usize>>,
}

impl<T: bytemuck::Pod + PartialEq> StorageArray<T> {
    /// An array at `binding` with room for `initial_len` elements (at least one: storage
    /// bindings may not be empty).
    pub fn new(
        device: &wgpu::Device,
        label: &'static str,
        binding: u32,
        initial_len: usize,
    ) -> Self {
        let bytes = (initial_len.max(1) * std::mem::size_of::<T>()) as u64;
        Self {
            binding,
            buffer: GrowBuffer::new(device, label, bytes, wgpu::BufferUsages::STORAGE),
            mirror: Vec::new(),
            runs: Vec::new(),
        }
    }

    /// The bind-group entry of this array.
    pub fn entry(&self) -> wgpu::BindGroupEntry<'_> {
        wgpu::BindGroupEntry {
            binding: self.binding,
            resource: self.buffer.buffer.as_entire_binding(),
        }
    }

    /// Makes room for `new` (growing the buffer if needed), then writes the runs that differ
    /// from the mirror (everything after growing) and remembers `new`.
    pub fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, new: &[T]) -> Upload {
        let bytes = (new.len().max(1) * std::mem::size_of::<T>()) as u64;
        let grew = self.buffer.reserve(device, bytes);
        let mut written = 0;
        changed_runs(&self.mirror, new, grew, &mut self.runs);
        for run in &self.runs {
            let offset = (run.start * std::mem::size_of::<T>()) as u64;
            queue.write_buffer(
                &self.buffer.buffer,
                offset,
                bytemuck::cast_slice(&new[run.clone()]),
            );
            written += run.len();
        }
        apply_runs(&mut self.mirror, new, &self.runs);
        Upload { grew, written }
    }
}

/// Makes `mirror` equal to `new` by copying only `runs` (from [`changed_runs`], which
/// cover every element that differs or lies past the mirror's end): a static frame copies
/// nothing.
pub fn apply_runs<T: Copy>(mirror: &mut Vec<T>, new: &[T], runs: &[std::ops::Range<usize>]) {
    mirror.truncate(new.len());
    for run in runs {
        let kept = mirror.len().min(run.end);
        if run.start < kept {
            mirror[run.start..kept].copy_from_slice(&new[run.start..kept]);
        }
        if run.end > mirror.len() {
            let from = mirror.len();
            mirror.extend_from_slice(&new[from..run.end]);
        }
    }
}

/// The index runs of `new` to write: where it differs from `old` (or lies past its end),
/// every element when `all`; runs closer than [`JOIN_GAP`] equal elements are joined.
/// `runs` is cleared first (scratch reused across frames).
pub fn changed_runs<T: PartialEq>(
    old: &[T],
    new: &[T],
    all: bool,
    runs: &mut Vec<std::ops::Range<usize>>,
) {
    let differs = |k: usize| all || k >= old.len() || old[k] != new[k];
    runs.clear();
    for k in (0..new.len()).filter(|&k| differs(k)) {
        match runs.last_mut() {
            Some(last) if k - last.end <= JOIN_GAP => last.end = k + 1,
            _ => runs.push(k..k + 1),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn runs<T: PartialEq>(old: &[T], new: &[T], all: bool) -> Vec<std::ops::Range<usize>> {
        let mut out = vec![7..9, 1..2]; // cleared first
        changed_runs(old, new, all, &mut out);
        out
    }

    #[test]
    fn applying_the_runs_makes_the_mirror_equal() {
        // deterministic pseudo-random old/new pairs of every length relation
        let mut x = 0x9e37_79b9_u64;
        let mut next = |m: u64| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % m) as u32
        };
        for case in 0..2000 {
            let old: Vec<u32> = (0..next(40)).map(|_| next(3)).collect();
            let new: Vec<u32> = (0..next(40)).map(|_| next(3)).collect();
            let mut runs = Vec::new();
            changed_runs(&old, &new, case % 7 == 0, &mut runs);
            let mut mirror = old.clone();
            apply_runs(&mut mirror, &new, &runs);
            assert_eq!(mirror, new, "old {old:?}");
        }
    }

    #[test]
    fn runs_cover_exactly_the_changes_joined_across_small_gaps() {
        let old = [0u32; 20];
        let mut new = old;
        new[2] = 1;
        new[6] = 1; // gap of 3 equal elements: joined
        new[15] = 1; // gap of 8: a new run
        assert_eq!(runs(&old, &new, false), vec![2..7, 15..16]);
        assert_eq!(runs(&old, &new, true), vec![0..20]);
        assert!(runs(&old, &old, false).is_empty());
        // growth: elements past the old end are always written
        assert_eq!(runs(&old[..4], &[0u32; 12], false), vec![4..12]);
        // (and joined with a change 3 equal elements before the old end)
        assert_eq!(runs(&old[..10], &new[..12], false), vec![2..12]);
        // gap of exactly JOIN_GAP joins, one more does not
        let mut a = [0u32; 12];
        a[0] = 1;
        a[1 + JOIN_GAP] = 1;
        assert_eq!(runs(&[0; 12], &a, false), vec![0..JOIN_GAP + 2]);
        let mut b = [0u32; 12];
        b[0] = 1;
        b[2 + JOIN_GAP] = 1;
        assert_eq!(runs(&[0; 12], &b, false).len(), 2);
    }
}
