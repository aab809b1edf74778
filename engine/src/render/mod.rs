//! The render side, in the order a frame runs: `frame` (extract -> batch -> prepare),
//! [`graph`] (passes ordered by the resources they read and write), `passes` (probe,
//! G-buffer, present, readback) and [`shadow`] (the shadow maps' planning and passes), with
//! `shaders` (WGSL, variants, naga validation, pipeline cache) and `resources` (device,
//! mesh buffers, target pools) beside them. Nothing here
//! is needed to describe a scene; game code uses the components and [`Renderer`].
//!
//! The public surface is [`Renderer`] and what it returns, the [`graph`] API, and the
//! [`bench`] module (the frame's systems, for benchmarks that time them alone).

pub(crate) mod frame;
pub mod graph;
pub(crate) mod limits;
pub(crate) mod passes;
pub mod renderer;
pub(crate) mod resources;
pub mod shaders;
pub mod shadow;
pub mod stats;

pub use frame::batch::RenderOptions;
pub use frame::prepared::PreparedFrame;
pub use limits::TARGET_MEMORY_BUDGET;
pub use passes::gbuffer::GBuffer;
pub use passes::probe::ProbedVertex;
pub use renderer::{FrameRequest, FrameStats, Renderer};
pub use resources::aged_cache::KEEP_FRAMES;
pub use resources::gpu::GpuContext;

/// The frame's systems one by one, for benchmarks that time them without the GPU (the
/// batching bench compares them with a raw hecs loop). Not needed to render.
pub mod bench {
    pub use super::frame::batch::{Batch, Batcher, GroupId};
    pub use super::frame::extract::{extract_into, normal_matrix, packed_sources, ExtractedFrame};
    pub use super::frame::raw::InstanceRaw;
    pub use super::frame::staging::FrameStaging;
    pub use super::frame::texture_sets::needs_manual;
    pub use super::shaders::pipelines::PipelineKey;
}
