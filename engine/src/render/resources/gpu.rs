//! `GpuContext`: the wgpu instance, adapter, device and queue, created headless.

use crate::error::RenderError;

/// A wgpu device and queue. Headless: no surface is needed (lavapipe works where no GPU is).
/// Cloning shares the device (several renderers may draw with one).
#[derive(Clone)]
pub struct GpuContext {
    /// The adapter in use.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
}

impl GpuContext {
    /// Creates a device on the first adapter wgpu offers through Vulkan or GL (Mesa's
    /// llvmpipe/lavapipe on a machine without a GPU). `WGPU_BACKEND` may narrow the choice.
    pub fn headless() -> Result<Self, RenderError> {
        let backends = if std::env::var_os("WGPU_BACKEND").is_none() {
            wgpu::Backends::VULKAN | wgpu::Backends::GL
        } else {
            wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all())
        };
        Self::headless_on(backends)
    }

    /// A headless device on one of `backends` (e.g. `wgpu::Backends::GL` to check the GL
    /// path: lavapipe's Vulkan and llvmpipe's GL give the same images).
    pub fn headless_on(backends: wgpu::Backends) -> Result<Self, RenderError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        desc.backends = backends;
        let instance = wgpu::Instance::new(desc);
        let adapter =
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))
                .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        Self::from_adapter(adapter)
    }

    /// Creates the device on a given adapter, with the adapter's own limits.
    pub fn from_adapter(adapter: wgpu::Adapter) -> Result<Self, RenderError> {
        let limits = adapter.limits();
        Self::from_adapter_with_limits(adapter, limits)
    }

    /// Creates the device on a given adapter with explicit `limits` (each within the
    /// adapter's), e.g. a small `max_buffer_size` to see what a smaller GPU would refuse.
    pub fn from_adapter_with_limits(
        adapter: wgpu::Adapter,
        limits: wgpu::Limits,
    ) -> Result<Self, RenderError> {
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("engine device"),
            // BC textures, border colours and filtered f32 textures where the adapter has
            // them; 32-bit float depth with stencil (pipelines::depth_format)
            // wireframe lines and pass timestamps (the debug views) where it has them
            required_features: adapter.features()
                & (crate::render::resources::texture_cache::TextureCaps::WANTED
                    | wgpu::Features::DEPTH32FLOAT_STENCIL8
                    | wgpu::Features::POLYGON_MODE_LINE
                    | crate::render::resources::gpu_timer::TIMER_FEATURES),
            required_limits: limits,
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        Ok(Self {
            adapter,
            device,
            queue,
        })
    }

    /// A one-line description of the adapter (name, backend, driver).
    pub fn describe(&self) -> String {
        let info = self.adapter.get_info();
        format!(
            "{} ({:?}, {} {})",
            info.name, info.backend, info.driver, info.driver_info
        )
    }

    /// Blocks until all submitted GPU work has finished.
    pub fn wait_idle(&self) -> Result<(), RenderError> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| RenderError::Readback(e.to_string()))
    }
}
