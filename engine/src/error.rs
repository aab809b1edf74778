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
    /// A shader failed validation.
    #[error(transparent)]
    Shader(#[from] ShaderError),
    /// The scene references a program that is not in its library.
    #[error("entity uses shader program {0} which is not registered")]
    UnknownProgram(u32),
    /// wgpu reported a validation or out-of-memory error.
    #[error("GPU error: {0}")]
    Gpu(String),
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
