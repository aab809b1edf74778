//! `GpuTimer`: GPU time per render-graph pass from timestamp queries written between the
//! passes (`TIMESTAMP_QUERY` + `TIMESTAMP_QUERY_INSIDE_ENCODERS`; lavapipe has both). The
//! graph's executor writes one timestamp before its first pass and one after each; the
//! differences, times the queue's timestamp period, are each pass's GPU time.

use crate::error::RenderError;

/// Timestamps a frame can hold: one before the first pass and one after each of at most
/// `MAX_TIMESTAMPS - 1` passes (a longer frame times its first 63).
pub const MAX_TIMESTAMPS: u32 = 64;

/// The query set and buffers of the pass timings.
pub(crate) struct GpuTimer {
    pub(crate) set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
}

/// The features timing needs.
pub(crate) const TIMER_FEATURES: wgpu::Features =
    wgpu::Features::TIMESTAMP_QUERY.union(wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS);

impl GpuTimer {
    /// A timer on `device`, or `None` where the device lacks [`TIMER_FEATURES`].
    pub(crate) fn new(device: &wgpu::Device) -> Option<Self> {
        if !device.features().contains(TIMER_FEATURES) {
            return None;
        }
        let size = u64::from(MAX_TIMESTAMPS) * 8;
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(Self {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("pass timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: MAX_TIMESTAMPS,
            }),
            resolve: buffer(
                "pass timestamps resolve",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            read: buffer(
                "pass timestamps read",
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            ),
        })
    }

    /// Records the resolve of the first `count` timestamps and their copy to the CPU.
    pub(crate) fn resolve(&self, encoder: &mut wgpu::CommandEncoder, count: u32) {
        let count = count.min(MAX_TIMESTAMPS);
        if count == 0 {
            return;
        }
        encoder.resolve_query_set(&self.set, 0..count, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, u64::from(count) * 8);
    }

    /// After the submit: waits for the GPU and returns each pass's time in milliseconds
    /// (`count` timestamps: `count - 1` passes).
    pub(crate) fn read(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        count: u32,
    ) -> Result<Vec<f64>, RenderError> {
        let count = count.min(MAX_TIMESTAMPS);
        if count < 2 {
            return Ok(Vec::new());
        }
        let slice = self.read.slice(..u64::from(count) * 8);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        let fail = |e: String| RenderError::Readback(format!("pass timestamps: {e}"));
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| fail(e.to_string()))?;
        rx.recv()
            .map_err(|e| fail(e.to_string()))?
            .map_err(|e| fail(e.to_string()))?;
        let ticks: Vec<u64> = {
            let mapped = self
                .read
                .get_mapped_range(..u64::from(count) * 8)
                .map_err(|e| fail(e.to_string()))?;
            bytemuck::pod_collect_to_vec(&mapped[..])
        };
        self.read.unmap();
        let period_ns = f64::from(queue.get_timestamp_period());
        Ok(ticks
            .windows(2)
            .map(|w| w[1].saturating_sub(w[0]) as f64 * period_ns * 1e-6)
            .collect())
    }
}
