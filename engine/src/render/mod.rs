//! The render side: extract -> prepare -> graph passes on wgpu. Nothing here is needed to
//! describe a scene; game code uses the components and [`Renderer`].

pub mod aged_cache;
pub mod batch;
pub mod extract;
pub mod frame_bindings;
pub mod gbuffer;
pub mod gpu;
pub mod graph;
pub mod grow_buffer;
pub mod mesh_cache;
pub mod pipeline_cache;
pub mod pipelines;
pub mod prepare;
pub mod present;
pub mod probe;
pub mod raw;
pub mod readback;
pub mod renderer;
pub mod shaders;
pub mod simple_pipeline;
pub mod storage_array;
pub mod targets;

pub use batch::RenderOptions;
pub use gbuffer::GBuffer;
pub use gpu::GpuContext;
pub use prepare::PreparedFrame;
pub use probe::ProbedVertex;
pub use renderer::{FrameRequest, FrameStats, Renderer};
