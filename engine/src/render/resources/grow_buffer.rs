//! `GrowBuffer`: a GPU buffer that is replaced by a larger one when a frame needs more room.

use crate::render::limits::grown_capacity;

/// A buffer with a capacity that only grows (to the next power of two, capped at the
/// device's `max_buffer_size`).
pub struct GrowBuffer {
    /// The current buffer.
    pub buffer: wgpu::Buffer,
    capacity: u64,
    usage: wgpu::BufferUsages,
    label: &'static str,
}

impl GrowBuffer {
    /// A buffer of `capacity` bytes with `usage` (+ COPY_DST).
    pub fn new(
        device: &wgpu::Device,
        label: &'static str,
        capacity: u64,
        usage: wgpu::BufferUsages,
    ) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: capacity,
            usage,
            mapped_at_creation: false,
        });
        Self {
            buffer,
            capacity,
            usage,
            label,
        }
    }

    /// Makes room for `size` bytes; returns true when the buffer was replaced. The new
    /// capacity is the next power of two, capped at the device's `max_buffer_size`. A
    /// `size` beyond that limit keeps the old buffer (writes past it are then validation
    /// errors of the frame's error scope); callers that can name what is too large check
    /// the limit first (the mesh cache does).
    pub fn reserve(&mut self, device: &wgpu::Device, size: u64) -> bool {
        self.reserve_within(device, size, u64::MAX)
    }

    /// [`GrowBuffer::reserve`] with the capacity also capped at `limit` bytes (a storage
    /// buffer bound whole: the device's `max_storage_buffer_binding_size`).
    pub fn reserve_within(&mut self, device: &wgpu::Device, size: u64, limit: u64) -> bool {
        if size <= self.capacity {
            return false;
        }
        let limit = limit.min(device.limits().max_buffer_size);
        let Some(capacity) = grown_capacity(size, limit) else {
            return false;
        };
        *self = Self::new(device, self.label, capacity, self.usage);
        true
    }

    /// Current capacity in bytes.
    pub fn capacity(&self) -> u64 {
        self.capacity
    }
}
