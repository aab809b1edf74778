//! The render side: extract -> prepare -> graph passes on wgpu. Nothing here is needed to
//! describe a scene; game code uses the components and [`Renderer`].

pub mod extract;
pub mod gpu;
pub mod graph;
pub mod mesh_cache;
pub mod pipelines;
pub mod raw;
pub mod readback;
pub mod renderer;
pub mod shaders;
pub mod targets;

pub use gpu::GpuContext;
pub use renderer::{FrameStats, ProbedVertex, Renderer};
