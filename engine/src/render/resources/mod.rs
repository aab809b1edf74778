//! GPU resources kept across frames: the device, the shared mesh buffers, growable buffers
//! and the pools of transient targets, freed when no frame used them for a while.

pub mod aged_cache;
pub mod gpu;
pub(crate) mod gpu_timer;
pub mod grow_buffer;
pub mod mesh_cache;
pub mod targets;
pub mod texture_cache;
mod texture_upload;
