//! `GrowBuffer`: a GPU buffer that is replaced by a larger one when a frame needs more room.

/// A buffer with a capacity that only grows (to the next power of two).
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

    /// Makes room for `size` bytes; returns true when the buffer was replaced.
    pub fn reserve(&mut self, device: &wgpu::Device, size: u64) -> bool {
        if size <= self.capacity {
            return false;
        }
        *self = Self::new(device, self.label, size.next_power_of_two(), self.usage);
        true
    }

    /// Current capacity in bytes.
    pub fn capacity(&self) -> u64 {
        self.capacity
    }
}
