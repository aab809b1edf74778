//! Engine error types.

use std::path::PathBuf;

/// A shader failed to parse or validate.
#[derive(Debug, thiserror::Error)]
#[error("shader `{program}` ({variant}): {line}:{column}: {message}")]
pub struct ShaderError {
    /// Program name.
    pub program: String,
    /// Which variant (e.g. `gouraud`, `flat`).
    pub variant: String,
    /// 1-based line in the program's own source (0 when unknown or in the shared interface).
    pub line: u32,
    /// 1-based column.
    pub column: u32,
    /// What naga said.
    pub message: String,
}

/// Errors from rendering.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No GPU adapter (not even a software one such as lavapipe) was found.
    #[error("no wgpu adapter found (install mesa-vulkan-drivers for a CPU rasteriser): {0}")]
    NoAdapter(String),
    /// The device could not be created.
    #[error("could not create a wgpu device: {0}")]
    Device(String),
    /// The target size is unusable.
    #[error("invalid target size {width}x{height} (each side 1..={max})")]
    BadSize {
        /// Width requested.
        width: u32,
        /// Height requested.
        height: u32,
        /// Largest side supported.
        max: u32,
    },
    /// A shader failed to preprocess, parse or validate (at registration or, for a
    /// variant first needed by a frame, at draw time).
    #[error(transparent)]
    Shader(#[from] ShaderError),
    /// The scene references a program that is not in its library.
    #[error("entity uses shader program {0} which is not registered")]
    UnknownProgram(u32),
    /// A pipeline key names a program source the scene's library does not hold.
    #[error("no program with source hash {0:016x} in the scene's library")]
    UnknownProgramSource(u64),
    /// A pass needs entry points the program does not define.
    #[error("shader `{program}` ({variant}) has no {entry_points} entry points")]
    MissingEntryPoints {
        /// Program name.
        program: String,
        /// Which variant.
        variant: String,
        /// The vertex/fragment entry points the pass needs, e.g. `vs_probe/fs_probe`.
        entry_points: String,
    },
    /// An engine pass shader (overlay, present) failed naga validation.
    #[error("{pass} shader: {message}")]
    PassShader {
        /// The pass.
        pass: String,
        /// naga's report.
        message: String,
    },
    /// The entity asked for (vertex probe) has no `Mesh`.
    #[error("entity {0} has no Mesh")]
    MissingMesh(String),
    /// wgpu reported a validation error for the frame.
    #[error("wgpu validation error: {0}")]
    Validation(String),
    /// Waiting for the GPU, or mapping a readback buffer, failed.
    #[error("GPU readback failed: {0}")]
    Readback(String),
    /// The window surface reported a validation error.
    #[error("surface validation error")]
    Surface,
    /// The render graph could not schedule the frame's passes.
    #[error("render graph: {0}")]
    Graph(#[from] crate::render::graph::GraphError),
    /// An internal invariant of the renderer did not hold (a bug: please report it).
    #[error("internal renderer error: {0}")]
    Internal(&'static str),
    /// The scene has no camera entity.
    #[error("the scene has no Camera")]
    NoCamera,
}

/// Errors writing images.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// Encoding or writing failed.
    #[error("could not write {path}: {message}")]
    Write {
        /// Destination.
        path: PathBuf,
        /// Cause.
        message: String,
    },
}
