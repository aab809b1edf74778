//! Render-graph passes beside the main one (`renderer.rs`): the vertex probe and the
//! per-pixel G-buffer (exact f32 outputs for tests), presenting onto a surface, and copying
//! targets back to the CPU, and render targets' views (`targets`).

pub mod debug;
pub mod gbuffer;
pub mod main;
pub mod present;
pub mod probe;
pub mod readback;
pub mod targets;
